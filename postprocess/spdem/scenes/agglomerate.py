"""The agglomerate scene: a sphere (or the tensile cylinder) of sub-particles packed by a body
force towards its centre (axis), bonded, written as a sphere file.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

from spdem.scenes.context import SceneContext
from spdem.scenes.errors import SceneError
from spdem.scenes.material import check_packing_fraction, shape_volume, sub_particles_for
from spdem.scenes.scene import Scene, bond_gap_for, deck_number, steps_for
from spdem.scenes.schema import Param
from spdem.targets import PAPER


# ----------------------------------------------------------------------------- agglomerate
@dataclass(kw_only=True)
class AgglomerateContext(SceneContext):
    shape: str
    radius: float
    length: float
    N: int
    packing_fraction: float
    insert_fraction: float
    insert_radius: float
    box: list[float]
    ntypes: int
    compaction_accel: float
    drag_time: float
    drag_gamma: float
    v_rest: float
    check_steps: int
    max_checks: int
    relax_steps: int
    bond_gap: float
    template_out: str
    pack_friction: float
    pack_rotation: bool


class Agglomerate(Scene):
    name = "agglomerate"
    title = "pack, bond and save an agglomerate template (sphere, or the tensile cylinder)"
    template = "agglomerate.in.j2"
    params = {
        "shape": Param(
            "sphere",
            "sphere (bed, compression) or cylinder (tensile specimen, axis x)",
            "choice",
            ("sphere", "cylinder"),
        ),
        "radius": Param(PAPER.bed_agglomerate_radius, "sphere / cylinder radius (m)", positive=True, unit="m"),
        "length": Param(PAPER.tensile_length, "cylinder length (m)", positive=True, unit="m"),
        "packing_fraction": Param(
            0.5, "sub-particle volume / shape volume (sets the number of sub-particles)", positive=True
        ),
        "insert_fraction": Param(0.15, "volume fraction of the loose insertion", positive=True),
        "compaction_accel": Param(200.0, "body acceleration towards the centre/axis (m/s2)", positive=True),
        "drag_time": Param(2e-3, "drag time constant m/gamma of fix viscous during packing (s)", positive=True),
        "v_rest": Param(5e-3, "packing ends when the rms speed is below this (m/s)", positive=True),
        "check_time": Param(1e-3, "interval of the rest check (s)", positive=True),
        "max_time": Param(0.1, "longest packing time (s)", positive=True),
        "relax_time": Param(2e-3, "run of the free bonded agglomerate after bonding (s)", nonneg=True),
        "pack_friction": Param(
            None,
            "sliding friction between sub-particles while packing (default: the material's mu); "
            "friction jams the packing looser (0.5: core 0.52 instead of 0.63, 0.60 with rotation)",
            nonneg=True,
        ),
        "pack_rotation": Param(
            False, "sub-particles rotate while packing (fix nve/sphere; default translation only)", "bool"
        ),
    }

    def context(self, v, rundir=None) -> AgglomerateContext:
        common = self.common(v)
        mat = common["mat"]
        check_packing_fraction(v["packing_fraction"])
        if not v["insert_fraction"] < min(0.3, v["packing_fraction"]):
            raise SceneError(
                "insert_fraction", f"must be below 0.3 and below packing_fraction, got {v['insert_fraction']:g}"
            )
        shape, R, L = v["shape"], v["radius"], v["length"]
        if R < 2 * mat.r_sub:
            raise SceneError("radius", f"{R:g} m is smaller than two sub-particle radii ({2 * mat.r_sub:g} m)")
        n = sub_particles_for(shape_volume(shape, R, L), mat.r_sub, v["packing_fraction"])
        ratio = v["packing_fraction"] / v["insert_fraction"]
        rins = R * ratio ** (1.0 / 3.0) if shape == "sphere" else R * math.sqrt(ratio)
        m = 3 * mat.r_sub
        if shape == "sphere":
            box = [-(rins + m), rins + m] * 3
            box = [box[0], box[1], box[0], box[1], box[0], box[1]]
            ntypes = 1
        else:
            if L < 4 * mat.r_sub:
                raise SceneError("length", f"{L:g} m is shorter than four sub-particle radii")
            box = [-m, L + m, -(rins + m), rins + m, -(rins + m), rins + m]
            ntypes = 2
        dt = common["dt"]
        check = steps_for(v["check_time"], dt)
        ctx = AgglomerateContext(
            **common,
            shape=shape,
            radius=R,
            length=L,
            N=n,
            packing_fraction=v["packing_fraction"],
            insert_fraction=v["insert_fraction"],
            insert_radius=rins,
            box=box,
            ntypes=ntypes,
            compaction_accel=v["compaction_accel"],
            drag_time=v["drag_time"],
            drag_gamma=mat.mass / v["drag_time"],
            v_rest=v["v_rest"],
            check_steps=check,
            max_checks=max(1, int(math.ceil(v["max_time"] / v["check_time"]))),
            relax_steps=steps_for(v["relax_time"], dt) if v["relax_time"] > 0 else 0,
            bond_gap=bond_gap_for(v),
            template_out="agglomerate.txt",
            pack_friction=mat.mu if v["pack_friction"] is None else v["pack_friction"],
            pack_rotation=v["pack_rotation"],
        )
        ctx.effects = OrderedDict(
            [
                ("gravity", "none"),
                (
                    "packing",
                    f"body force {deck_number(v['compaction_accel'])} m/s2 towards the {'centre' if shape == 'sphere' else 'axis'} "
                    f"+ drag (fix viscous, {deck_number(v['drag_time'])} s), removed before bonding; friction {deck_number(ctx.pack_friction)}"
                    + (
                        f" (the material's {deck_number(mat.mu)} from bonding on)"
                        if ctx.pack_friction != mat.mu
                        else ""
                    )
                    + ("; rotation on" if v["pack_rotation"] else "; translation only"),
                ),
                ("walls", "two end planes (x = 0, L) while packing" if shape == "cylinder" else "none"),
                (
                    "bonds",
                    f"formed once at the end of packing, gap {deck_number(ctx.bond_gap)}, stress-free rest lengths; "
                    "bond rolling/twisting springs",
                ),
                ("damping", f"contact damping (restitution {deck_number(v['restitution'])})"),
                ("loading", "none"),
                (
                    "outputs",
                    f"thermo every {check} steps (rms speed, bonds); sphere file, formed.dump, final.dump at the end; no dumps during the run",
                ),
                ("restart", "none (short run)"),
            ]
        )
        return self.finish(ctx, v, check)
