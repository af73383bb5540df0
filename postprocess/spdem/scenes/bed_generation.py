"""The bed_generation scene: copies of the agglomerate template inserted in the cylinder and
settled under gravity until at rest; a restart file of the bed.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from spdem.scenes.context import Input, SceneContext
from spdem.scenes.errors import SceneError
from spdem.scenes.packing import deposit_bed, write_bed_data
from spdem.scenes.scene import Scene, bond_gap_for, deck_number, steps_for, template_for
from spdem.scenes.schema import Param
from spdem.scenes.spheres import support_radius
from spdem.targets import PAPER


# ----------------------------------------------------------------------------- bed
def surface_cells(r_cyl: float, cell: float) -> list[tuple[float, float, float, float]]:
    """Square columns (x0, x1, y0, y1) of side ``cell`` lying inside the cylinder."""
    n = int(math.floor(2 * r_cyl / cell))
    cells = []
    for i in range(n):
        for j in range(n):
            x0, y0 = -0.5 * n * cell + i * cell, -0.5 * n * cell + j * cell
            x1, y1 = x0 + cell, y0 + cell
            if max(math.hypot(x, y) for x in (x0, x1) for y in (y0, y1)) <= r_cyl + 1e-12:
                cells.append((x0, x1, y0, y1))
    if not cells:
        a = r_cyl / math.sqrt(2.0)
        cells = [(-a, a, -a, a)]
    return cells


BED_RESTITUTION = 0.3  # more contact damping than the specimens' 0.5, to settle sooner


@dataclass(kw_only=True)
class BedGenerationContext(SceneContext):
    spheres: str
    nspheres: int
    r_agg: float
    n_agg: int
    cyl_radius: float
    cyl_height: float
    a_cyl: float
    v_agg: float
    insert_velocity: float
    gravity: float
    ke_ratio: float
    h_tol: float
    check_steps: int
    max_checks: int
    final_checks: int
    max_time: float
    final_time: float
    restart_every: int = 0
    cells: list[tuple[float, float, float, float]]
    cell: float
    box: list[float]
    ntypes: int
    bond_gap: float
    drag_time: float
    drag_gamma: float
    drag_start: float
    fall_steps: int
    settle_friction: float
    inputs: dict[str, Input] = field(default_factory=dict)
    template_coordination: float | None
    placement: str
    template_path: str
    template_n: int
    settle: str = "bonded"
    rigid_relax: str = "aided"

    def manifest_context(self) -> dict:
        """As every scene's, without ``settle`` at its default (the decks rendered before it existed
        stay byte-identical, manifest included)."""
        out = super().manifest_context()
        if self.settle == "bonded":
            out.pop("settle", None)
            out.pop("rigid_relax", None)
        return out


class BedGeneration(Scene):
    name = "bed_generation"
    title = "packed bed: agglomerates inserted in the cylinder and settled under gravity (paper section 2.3)"
    template = "bed_generation.in.j2"
    params = {
        "template": Param(
            None, "agglomerate sphere file, radius 5.5 mm (default: templates/agglomerates/ for the scale)", "path"
        ),
        "n_agg": Param(PAPER.bed_n_agglomerates, "number of agglomerates", "int", positive=True),
        "placement": Param(
            "deposit",
            "deposit: copies placed one at a time (lowest of random drops, then a frictionless "
            "relaxation, spdem.scenes.packing) and settled; insert: LIGGGHTS insert/pack at random "
            "in the whole cylinder, then a fall",
            "choice",
            ("deposit", "insert"),
        ),
        "settle": Param(
            "bonded",
            "bonded: the bonded sub-particles settle (deformable agglomerates); rigid: each agglomerate "
            "settles as a rigid body (fix rigid molecule, no bonds, its inner pairs left out), then, at "
            "rest, its sub-particles are bonded in place and the bonded bed settles on (rigid_relax); "
            "resumes in either phase (assumes no deformation while settling; placement=deposit only)",
            "choice",
            ("bonded", "rigid"),
        ),
        "rigid_relax": Param(
            "aided",
            "settle=rigid, after the bonds form: aided: the bonded bed settles on as the bonded "
            "settling does (drag until calm, the material's friction, the final rest check; "
            "at most max_time in all); brief: the final rest check only (at most final_time; "
            "measured: not at rest, benchmarks/results/bed_settle_compare.md)",
            "choice",
            ("aided", "brief"),
        ),
        "cyl_radius": Param(PAPER.bed_cylinder_radius, "cylinder radius (m)", positive=True, unit="m"),
        "cyl_height": Param(PAPER.bed_cylinder_height, "height of the insertion cylinder (m)", positive=True, unit="m"),
        "insert_velocity": Param(
            1.0, "initial downward speed of the inserted agglomerates (m/s; shortens the fall)", nonneg=True, unit="m/s"
        ),
        "gravity": Param(9.81, "gravity (m/s2)", positive=True),
        "ke_ratio": Param(
            1e-3,
            "at rest: kinetic energy of the sub-particles below this fraction of the bed's potential energy M g H/2",
            positive=True,
        ),
        "h_tol": Param(
            0.1, "at rest: and the bed height changed by less than this many r_i over one check", positive=True
        ),
        "drag_time": Param(
            0.02,
            "settling aid: time constant m/gamma of a drag (fix viscous) applied after the fall, removed before the final rest check (s); 0: none",
            nonneg=True,
            unit="s",
        ),
        "drag_start": Param(
            None,
            "settling aid: time the drag starts (s; default: the top agglomerates' fall time onto a bed of porosity 0.42)",
            nonneg=True,
            unit="s",
        ),
        "settle_friction": Param(
            None,
            "settling aid: sliding friction between sub-particles (and, by the wall factor, with the walls) "
            "while the bed falls and settles (default: the material's mu); the material's mu is "
            "restored before the final rest check (measured, reduced bed: mu 0.5 rests at 0.352, "
            "then flows again with mu 0.04: docs/validation.md)",
            nonneg=True,
        ),
        "check_time": Param(0.005, "interval of the rest check and of the table (s)", positive=True, unit="s"),
        "max_time": Param(1.0, "longest settling time before the final rest check (s)", positive=True, unit="s"),
        "final_time": Param(
            0.06,
            "longest final rest check without drag (s; measured: the paper-scale gas bed came to rest 35 ms "
            "after its drag came off, docs/structure.md)",
            positive=True,
            unit="s",
        ),
        "restart_time": Param(0.02, "periodic restart files every this (s) for resuming", nonneg=True, unit="s"),
        "surface_cell": Param(
            None,
            "side of the square columns whose highest sub-particle tops define the bed surface (m; default 2 R_agg)",
            positive=True,
        ),
    }
    defaults_override = {"restitution": BED_RESTITUTION}

    def context(self, v, rundir=None) -> BedGenerationContext:
        common = self.common(v)
        mat = common["mat"]
        sf = template_for(v, "sphere", PAPER.bed_agglomerate_radius)
        r_agg = float(sf.header.get("radius", PAPER.bed_agglomerate_radius))
        rb = float(max(abs(sf.extent()).max(), 1e-9))
        if v["cyl_radius"] < 1.5 * rb:
            raise SceneError(
                "cyl_radius", f"{v['cyl_radius']:g} m is too small for agglomerates of bounding radius {rb:g} m"
            )
        if v["cyl_height"] < 2.5 * rb:
            raise SceneError(
                "cyl_height", f"{v['cyl_height']:g} m is too small for agglomerates of bounding radius {rb:g} m"
            )
        dt = common["dt"]
        check = steps_for(v["check_time"], dt)
        cell = v["surface_cell"] or 2 * r_agg
        a_cyl = math.pi * v["cyl_radius"] ** 2
        v_agg = v["n_agg"] * 4.0 / 3.0 * math.pi * r_agg**3
        frac = v_agg / (a_cyl * v["cyl_height"])
        if frac > 0.45:
            raise SceneError(
                "n_agg",
                f"{v['n_agg']} agglomerates fill {frac:.2f} of the insertion cylinder; at most 0.45 can be inserted without overlaps",
            )
        rc = v["cyl_radius"]
        box = [
            -(rc + 4 * mat.r_sub),
            rc + 4 * mat.r_sub,
            -(rc + 4 * mat.r_sub),
            rc + 4 * mat.r_sub,
            -4 * mat.r_sub,
            v["cyl_height"] + 2 * rb,
        ]
        if v["drag_start"] is None:
            h_est = v_agg / (a_cyl * (1.0 - 0.42))
            drop = max(0.0, v["cyl_height"] - rb - h_est)
            v0, gr = v["insert_velocity"], v["gravity"]
            drag_start = (math.sqrt(v0 * v0 + 2 * gr * drop) - v0) / gr
        else:
            drag_start = v["drag_start"]
        drag_gamma = mat.mass / v["drag_time"] if v["drag_time"] > 0 else 0.0
        inputs = {"agglomerate.txt": sf.path}
        rigid = v["settle"] == "rigid"
        if rigid and v["placement"] != "deposit":
            raise SceneError(
                "settle",
                "settle=rigid needs placement=deposit (the rigid bodies are read from the placed "
                "copies' data file; insert/pack creates separate sub-particles)",
            )
        if not rigid and v["rigid_relax"] != "aided":
            raise SceneError("rigid_relax", "applies to settle=rigid only")
        if rigid and v["effects_all"]:
            raise SceneError("settle", "settle=rigid has no 'everything on' comparison deck (effects_all)")
        if v["placement"] == "deposit":
            a = support_radius(sf.xyz, sf.r)
            # a smooth envelope (support radius within 2 % of the bounding one): the deposit's
            # spheres take the bounding radius, so that the copies placed on them clear each
            # other at once (rough templates interlock: they take the mean support radius)
            c = sf.xyz.mean(0)
            rbound = float((np.linalg.norm(sf.xyz - c, axis=1) + sf.r).max())
            if a >= 0.98 * rbound:
                a = 1.003 * rbound
            seed = common["seeds"][0]

            def write_data(path, sf=sf, a=a, seed=seed, box=box, molecules=False):
                copies = deposit_bed(sf.xyz, sf.r, v["n_agg"], rc, a, seed)
                write_bed_data(path, copies, mat.r_sub, mat.density, box, molecules=molecules)

            inputs["bed_atoms.data"] = write_data
            if rigid:

                def write_rigid(path, write_data=write_data):
                    write_data(path, molecules=True)

                inputs["bed_rigid.data"] = write_rigid
            if v["drag_start"] is None:
                drag_start = 0.03  # deposited: the bulk has slumped into place by then
        common["processors"] = "* * 1"  # ranks split the cylinder in x and y only
        ctx = BedGenerationContext(
            **common,
            spheres="agglomerate.txt",
            nspheres=sf.n,
            r_agg=r_agg,
            n_agg=v["n_agg"],
            cyl_radius=rc,
            cyl_height=v["cyl_height"],
            a_cyl=a_cyl,
            v_agg=v_agg,
            insert_velocity=v["insert_velocity"],
            gravity=v["gravity"],
            ke_ratio=v["ke_ratio"],
            h_tol=v["h_tol"] * mat.r_sub,
            check_steps=check,
            max_checks=max(1, int(math.ceil(v["max_time"] / v["check_time"]))),
            final_checks=max(2, int(math.ceil(v["final_time"] / v["check_time"]))),
            max_time=v["max_time"],
            final_time=v["final_time"],
            restart_every=steps_for(v["restart_time"], dt) if v["restart_time"] > 0 else 0,
            cells=surface_cells(rc, cell),
            cell=cell,
            box=box,
            ntypes=2,
            bond_gap=bond_gap_for(v, sf),
            drag_time=v["drag_time"],
            drag_gamma=drag_gamma,
            drag_start=drag_start,
            fall_steps=steps_for(drag_start, dt),
            settle_friction=mat.mu if v["settle_friction"] is None else v["settle_friction"],
            inputs=inputs,
            template_coordination=sf.header.get("coordination"),
            placement=v["placement"],
            settle=v["settle"],
            rigid_relax=v["rigid_relax"],
            template_path=str(sf.path),
            template_n=sf.n,
        )
        ctx.effects = OrderedDict(
            [
                ("gravity", f"{deck_number(v['gravity'])} m/s2 along -z"),
                (
                    "bonds",
                    f"formed at insertion (step 1) inside each agglomerate, gap {deck_number(ctx.bond_gap)}; rolling/twisting springs"
                    if not rigid
                    else f"none while the rigid bodies settle; formed in place inside each agglomerate, gap "
                    f"{deck_number(ctx.bond_gap)}, when the rigid bed is at rest; rolling/twisting springs",
                ),
                (
                    "walls",
                    "cylinder (primitive zcylinder) and bottom plane, hooke/stiffness with the sub-particle stiffness",
                ),
                ("loading", "none (no plate, no servo)"),
                ("damping", f"contact damping (restitution {deck_number(v['restitution'])})"),
                (
                    "settling aid",
                    (
                        f"drag (fix viscous, {deck_number(v['drag_time'])} s) from {deck_number(drag_start)} s until the kinetic energy is below "
                        f"the rest threshold, then removed"
                    )
                    if drag_gamma > 0
                    else "none",
                ),
                (
                    "settling friction",
                    f"{deck_number(ctx.settle_friction)} between sub-particles until the kinetic energy is below the rest "
                    f"threshold, then the material's {deck_number(mat.mu)} for the final rest check"
                    if ctx.settle_friction != mat.mu
                    else f"the material's {deck_number(mat.mu)} throughout",
                ),
                (
                    "at rest",
                    f"without drag: kinetic energy < {deck_number(v['ke_ratio'])} M g H/2 and height change < {deck_number(v['h_tol'])} r_i over {deck_number(v['check_time'])} s "
                    f"(settling at most {deck_number(v['max_time'])} s, then at most {deck_number(v['final_time'])} s of final check)",
                ),
                (
                    "outputs",
                    f"table bed.txt and thermo every {check} steps: rms speed, surface height, porosity (eq. 6), bonds; "
                    "bed.dump and bed.restart at the end only",
                ),
                (
                    "restart",
                    f"restart.a/b every {ctx.restart_every} steps (resume"
                    + (
                        "; in the phase it was in, rigid_phase.in: phase 1's files kept as rigid.restart.a/b)"
                        if rigid
                        else ")"
                    )
                    if ctx.restart_every
                    else "none",
                ),
            ]
        )
        if rigid:
            ctx.effects["rigid settling"] = (
                "each agglomerate a rigid body (fix rigid molecule; inner pairs excluded from the neighbour list) through the "
                "fall, drag and rest check above, then dissolved into its sub-particles in place (positions, velocities, "
                "spins), bonded, then "
                + (
                    "settled on as the bonded path does (drag until calm, then the final rest check)"
                    if v["rigid_relax"] == "aided"
                    else "relaxed by the final rest check (at most final_time)"
                )
                + ". Assumption: the agglomerates do "
                "not deform while settling (their own weight's deformation and any contact-driven slumping are left out)"
            )
        ctx = self.finish(ctx, v, check)
        if not rigid:  # the default, left out of the header and the manifest (decks byte-identical)
            for k in ("settle", "rigid_relax"):
                ctx.shown_params.pop(k, None)
            ctx.values = {k: val for k, val in ctx.values.items() if k not in ("settle", "rigid_relax")}
        return ctx
