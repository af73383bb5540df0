"""The five scenes: their parameters, the effects each one needs, and the deck context.

A scene turns a flat dict of parameter values into the context a jinja2 template prints
(``context()``) and the input files the deck needs (``inputs()``). Every scene lists the
effects it switches on (``ctx['effects']``): the rendered deck holds exactly those and the
header of the deck names them.

Scenes:

- ``agglomerate``: a sphere (or the tensile cylinder) of sub-particles packed by a body
  force towards its centre (axis), bonded, written as a sphere file.
- ``tensile``: the cylinder template pulled apart at its end layers.
- ``compression``: the sphere template squeezed between two plates (moving meshes).
- ``bed_generation``: copies of the agglomerate template inserted in the cylinder and
  settled under gravity until at rest; a restart file of the bed.
- ``bed_compression``: the bed softened to a temperature's set (ramp), loaded by a
  servo-controlled plate (or, at load 0, left under its own weight) until the porosity
  stops changing.
"""

from __future__ import annotations

import json
import math
import os
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from spdem.targets import PAPER

from . import params as P
from .errors import SceneError
from .spheres import read_spheres

ROOT = P.ROOT
TEMPLATE_DIR = Path(os.environ.get("SPDEM_TEMPLATES", ROOT / "templates"))
LIBRARY = TEMPLATE_DIR / "agglomerates"


# ----------------------------------------------------------------------------- parameters
@dataclass(frozen=True)
class Param:
    default: Any
    help: str
    kind: str = "float"         # float | int | bool | str | choice | path | floats
    choices: tuple = ()
    minimum: float | None = None    # inclusive
    positive: bool = False          # > 0
    nonneg: bool = False            # >= 0
    unit: str = ""

    def parse(self, name: str, value: Any) -> Any:
        if value is None:
            return None
        k = self.kind
        try:
            if k == "float":
                v = float(value)
                if not math.isfinite(v):
                    raise ValueError
            elif k == "int":
                v = int(float(value))
                if float(value) != v:
                    raise ValueError
            elif k == "bool":
                if isinstance(value, bool):
                    v = value
                elif str(value).lower() in ("1", "true", "yes", "on"):
                    v = True
                elif str(value).lower() in ("0", "false", "no", "off"):
                    v = False
                else:
                    raise ValueError
            elif k == "floats":
                if isinstance(value, (list, tuple)):
                    v = [float(x) for x in value]
                else:
                    v = [float(x) for x in str(value).replace(";", ",").split(",") if x.strip()]
            elif k in ("str", "path", "choice"):
                v = str(value)
            else:  # pragma: no cover
                raise AssertionError(k)
        except (TypeError, ValueError):
            raise SceneError(name, f"expected a {k} value, got {value!r}") from None
        if k == "choice" and v not in self.choices:
            raise SceneError(name, f"must be one of {', '.join(self.choices)}, got {v!r}")
        nums = v if k == "floats" else ([v] if k in ("float", "int") else [])
        for x in nums:
            if self.positive and not x > 0:
                raise SceneError(name, f"must be > 0{(' ' + self.unit) if self.unit else ''}, got {x:g}")
            if self.nonneg and x < 0:
                raise SceneError(name, f"must be >= 0{(' ' + self.unit) if self.unit else ''} (negative values are not allowed), got {x:g}")
            if self.minimum is not None and x < self.minimum:
                raise SceneError(name, f"must be >= {self.minimum:g}, got {x:g}")
        return v


COMMON: dict[str, Param] = {
    "set": Param(None, "parameter set: a name in sets/ (e.g. paper, reduced5) or a set file; its values are the "
                       "defaults of every other parameter and the templates (spdem.scenes.psets)", "str"),
    "scale": Param("reduced", "paper: Table 1 sizes; reduced: coarser sub-particles, stiffness and strength rescaled", "choice", ("paper", "reduced")),
    "sub_per_radius": Param(None, "reduced scale: agglomerate radius (5.5 mm) / sub-particle radius (default 5)", positive=True),
    "temperature": Param(30.0, "temperature (C): Table 2 at 30/35/37/39 C, else the fit ln f = -0.52 (T - 31)", unit="C"),
    "allow_extrapolation": Param(False, "allow temperatures outside [30, 39] C (fit extrapolated)", "bool"),
    "restitution": Param(0.5, "normal restitution coefficient of a sub-particle pair (sets gamman)", positive=True),
    "kt_ratio": Param(2.0 / 7.0, "K_T / K_N", positive=True),
    "kn": Param(None, "K_N at 30 C (N/m; default: Table 1, rescaled to the scale)", positive=True, unit="N/m"),
    "rnb": Param(None, "R_NB at 30 C (N; default: Table 1, rescaled to the scale)", positive=True, unit="N"),
    "rtb": Param(None, "R_TB at 30 C (N; default: Table 1, rescaled to the scale)", positive=True, unit="N"),
    "mu": Param(None, "sliding friction mu at 30 C (default: Table 1, 0.04)", nonneg=True),
    "dt_factor": Param(0.1, "time step / sqrt(m_min/k_max) (the model refuses > 0.3 exp(-2.6 zeta): 0.17 with restitution 0.5, 0.12 with 0.3)", positive=True),
    "timestep": Param(None, "explicit time step (s), checked against the stability limit", positive=True, unit="s"),
    "bond_gap": Param(None, "bonds form where distance <= (1 + bond_gap)(r_i + r_j) (default: from the template, else 0.001: touching within 0.1 % of r_i + r_j)", nonneg=True),
    "shear_yield": Param(True, "bonds slip back to F_T = mu F_N beyond the shear limit (eq. 5 read literally, bondShearYield) "
                               "and break only in tension; false: they break in shear too (the model's default)", "bool"),
    "strength_weibull": Param(0.0, "bond strength scatter: Weibull modulus m of the bonds' R_NB, R_TB factor (unit mean; "
                                   "bondStrengthWeibull); 0: every bond has R_NB, R_TB", nonneg=True),
    "strength_seed": Param(1, "seed of the bond strength draw (bondStrengthSeed)", "int", nonneg=True),
    "creep_time": Param(0.0, "bond creep: Maxwell time tau0 at 30 C (s; bondCreepTime; 0: no creep; at least 100 contact "
                             "times, docs/validation.md)", nonneg=True, unit="s"),
    "creep_exponent": Param(1.0, "bond creep: tau = tau0 f^q with the temperature factor f (bondCreepExponent q)"),
    "creep_yield": Param(0.5, "bond creep: only the force beyond this fraction of the bond's strength flows (bondCreepYield)", nonneg=True),
    "creep_max_stretch": Param(0.2, "bond creep: a bond crept beyond (1 + this) of its formed length breaks (bondCreepMaxStretch)", positive=True),
    "adhesion": Param(False, "sub-particles of an agglomerate that touch again (necking, closing cracks) bond at r_i + r_j "
                             "(bondAdhesion)", "bool"),
    "adhesion_age": Param(0.0, "adhesion: after touching this long (s; adhesionAge)", nonneg=True, unit="s"),
    "adhesion_strength": Param(0.5, "adhesion: the new bond's strength, a fraction of R_NB and R_TB (adhesionStrength)", nonneg=True),
    "rolling_factor": Param(0.25, "bond rolling stiffness K_N a^2 x this", nonneg=True),
    "twisting_factor": Param(0.5, "bond twisting stiffness K_T a^2 x this", nonneg=True),
    "seed": Param(1, "random seed index (insertion positions, orientations)", "int", nonneg=True),
    "thermo_every": Param(None, "thermo / table output interval (steps; default: the scene's)", "int", positive=True),
    "effects_all": Param(False, "the 'everything on' comparison deck: gravity, box walls, dumps and thermo every 100 steps", "bool"),
}

DEFAULT_GAP = {"paper": 0.001, "reduced": 0.001}


def library_template(scale: str, shape: str, radius: float, spr: float | None = None, structure: str = "packed") -> Path:
    """Path of the shipped sphere file for a scale, shape and structure (templates/agglomerates/):
    ``packed`` (the agglomerate scene's body-force packing) or ``smooth`` (spdem.scenes.envelope)."""
    tag = "paper" if scale == "paper" else f"reduced{(spr or 5.0):g}"
    if structure not in ("packed", "smooth"):
        raise SceneError("structure", f"must be packed or smooth, got {structure!r}")
    suffix = "" if structure == "packed" else "_smooth"
    return LIBRARY / f"{shape}_{tag}{suffix}_R{radius * 1e3:g}mm.txt"


def next_prime(n: int) -> int:
    def isprime(k: int) -> bool:
        if k < 2:
            return False
        for d in range(2, int(k**0.5) + 1):
            if k % d == 0:
                return False
        return True
    while not isprime(n):
        n += 1
    return n


def seeds(seed: int, n: int = 3) -> list[int]:
    return [next_prime(10007 + 7919 * seed + 104729 * k) for k in range(n)]


def g(x: float) -> str:
    """Compact number format used in the decks."""
    if isinstance(x, int):
        return str(x)
    return f"{x:.6g}"


# ----------------------------------------------------------------------------- scenes
class Scene:
    name = ""
    title = ""
    template = ""
    params: dict[str, Param] = {}
    defaults_override: dict[str, Any] = {}

    def all_params(self) -> dict[str, Param]:
        d = dict(COMMON)
        d.update(self.params)
        for k, v in self.defaults_override.items():
            p = d[k]
            d[k] = Param(v, p.help, p.kind, p.choices, p.minimum, p.positive, p.nonneg, p.unit)
        return d

    def resolve(self, given: dict[str, Any]) -> dict[str, Any]:
        """Defaults (the parameter set's where one is named) plus given values, each
        parsed and checked; unknown names refused."""
        spec = self.all_params()
        unknown = sorted(set(given) - set(spec))
        if unknown:
            raise SceneError(unknown[0], f"unknown parameter for scene '{self.name}' (known: {', '.join(sorted(spec))})")
        defaults = {k: p.default for k, p in spec.items()}
        name = given.get("set") or spec["set"].default
        if name:
            from .psets import load_set
            for k, val in load_set(str(name)).scene_values(self.name, set(spec)).items():
                defaults[k] = spec[k].parse(k, val)
        out = {}
        for k, p in spec.items():
            out[k] = p.parse(k, given[k]) if k in given else defaults[k]
        return out

    # common part of the context
    def base(self, v: dict[str, Any]) -> dict[str, Any]:
        mat = scene_material(v)
        f, fsrc = P.temperature_factor(v["temperature"], v["allow_extrapolation"])
        gamman = P.gamman_for_restitution(v["restitution"], mat.kn, mat.mass)
        ctx: dict[str, Any] = dict(
            scene=self.name, title=self.title, template=self.template, scale=v["scale"], mat=mat,
            factor=f, factor_source=fsrc, temperature=v["temperature"],
            restitution=v["restitution"], gamman=gamman, zeta=P.damping_ratio(v["restitution"]),
            rolling_factor=v["rolling_factor"], twisting_factor=v["twisting_factor"], shear_yield=v["shear_yield"],
            strength_weibull=v["strength_weibull"], strength_seed=v["strength_seed"], pair_laws=pair_laws(v),
            seeds=seeds(v["seed"]), skin=0.2 * mat.r_sub, wall_factor=1.0,
            extra=dict(gravity=False, walls=False), effects_all=v["effects_all"], processors="",
            dt_crit=P.dt_limit(mat, f, P.damping_ratio(v["restitution"])),
            parameter_set=parameter_set_record(v),
        )
        ctx["dt"] = P.choose_timestep(mat, f, v["dt_factor"], v["timestep"], zeta=ctx["zeta"])
        return ctx

    def finish(self, ctx: dict[str, Any], v: dict[str, Any], default_thermo: int) -> dict[str, Any]:
        ctx["thermo_every"] = v["thermo_every"] or default_thermo
        if v["effects_all"]:
            ctx["extra"] = dict(gravity=True, walls=True)
            ctx["ntypes"] = 2
            ctx["thermo_every"] = 100
            ctx["dump_every"] = 100
            ctx["effects"]["everything on"] = "comparison deck: + gravity, box walls, dump and thermo every 100 steps"
        ctx.setdefault("dump_every", 0)
        ctx.setdefault("restart_every", 0)
        if 0.0 < v["strength_weibull"] < 0.5:
            raise SceneError("strength_weibull", f"must be 0 (no scatter) or >= 0.5, got {v['strength_weibull']:g}")
        if v["creep_time"] > 0 and "bonds" in ctx["effects"]:
            ctx["effects"]["bonds"] += (f"; creep: the force beyond {g(v['creep_yield'])} of the strength relaxes with tau "
                                        f"{g(v['creep_time'])} s x f^{g(v['creep_exponent'])} (bondCreepTime)")
        if v["adhesion"] and "bonds" in ctx["effects"]:
            ctx["effects"]["bonds"] += (f"; adhesion: touching sub-particles of an agglomerate bond again after "
                                        f"{g(v['adhesion_age'])} s at {g(v['adhesion_strength'])} of the strength (bondAdhesion)")
        if v["strength_weibull"] > 0 and "bonds" in ctx["effects"]:
            ctx["effects"]["bonds"] += (f"; strengths scattered: R_NB, R_TB times a Weibull factor (modulus {g(v['strength_weibull'])}, "
                                        f"unit mean, seed {v['strength_seed']}) drawn per bond")
        if v["shear_yield"] and "bonds" in ctx["effects"]:
            ctx["effects"]["bonds"] += "; beyond mu F_N + R_TB a bond slips back to mu F_N and holds (bondShearYield): only tension breaks it"
        shown = OrderedDict()
        shown["scale"] = f"{ctx['scale']} (r_i {g(ctx['mat'].r_sub)} m, {g(ctx['mat'].sub_per_radius)} per agglomerate radius 5.5 mm)"
        shown["temperature"] = f"{g(v['temperature'])} C -> factor {g(ctx['factor'])} ({ctx['factor_source']})"
        shown["time step"] = f"{g(ctx['dt'])} s (stability limit dt_crit {g(ctx['dt_crit'])} s at that factor)"
        for k in sorted(v):
            if k in ("scale", "temperature"):
                continue
            val = v[k]
            if isinstance(val, str) and os.sep in val:
                val = Path(val).name   # paths by name only: the deck must not depend on where it was rendered
            shown[k] = ",".join(g(x) for x in val) if isinstance(val, list) else (g(val) if isinstance(val, float) else str(val))
        ctx["shown_params"] = shown
        ctx["values"] = v
        return ctx

    def context(self, v: dict[str, Any], rundir: Path | None) -> dict[str, Any]:  # pragma: no cover
        raise NotImplementedError

    def inputs(self, ctx: dict[str, Any]) -> dict[str, Callable[[Path], None] | Path]:
        """Files the deck reads: name in the run directory -> source path or writer."""
        return ctx.get("inputs", {})


def _steps(t: float, dt: float) -> int:
    return max(1, int(math.ceil(t / dt - 1e-9)))


def pair_laws(v: dict[str, Any]) -> str:
    """The optional laws' pair_style keywords (empty when all are off: the deck is unchanged)."""
    words = []
    if v["strength_weibull"] > 0:
        words.append(f"bondStrengthWeibull {g(v['strength_weibull'])} bondStrengthSeed {v['strength_seed']}")
    if v["creep_time"] > 0:
        words.append(f"bondCreepTime {g(v['creep_time'])} bondCreepExponent {g(v['creep_exponent'])} "
                     f"bondCreepYield {g(v['creep_yield'])} bondCreepMaxStretch {g(v['creep_max_stretch'])}")
    if v["adhesion"]:
        words.append(f"bondAdhesion on adhesionAge {g(v['adhesion_age'])} adhesionStrength {g(v['adhesion_strength'])}")
    return "".join(" " + w for w in words)


def scene_material(v: dict[str, Any]) -> P.Material:
    """The sub-particle material of resolved scene values (scale, resolution, K_T/K_N and any
    K_N, R_NB, R_TB, mu a parameter set or the user gave)."""
    return P.material(v["scale"], v["sub_per_radius"], v["kt_ratio"], kn=v["kn"], rnb=v["rnb"], rtb=v["rtb"], mu=v["mu"])


def parameter_set_record(v: dict[str, Any]) -> dict | None:
    if not v.get("set"):
        return None
    from .psets import load_set
    return load_set(str(v["set"])).record()


def _template_for(v: dict[str, Any], shape: str, radius: float, param: str = "template"):
    path = v.get(param)
    if not path and v.get("set"):
        from .psets import load_set
        path = load_set(str(v["set"])).template(shape, radius)
    path = path or library_template(v["scale"], shape, radius, v["sub_per_radius"] if v["scale"] == "reduced" else None)
    sf = read_spheres(Path(path), param)
    mat = scene_material(v)
    rs = float(sf.r.max())
    if abs(rs - mat.r_sub) > 1e-6 * mat.r_sub or abs(float(sf.r.min()) - mat.r_sub) > 1e-6 * mat.r_sub:
        raise SceneError(param, f"{path}: sub-particle radius {rs:g} m does not match the {v['scale']} scale "
                                f"(r_i {mat.r_sub:g} m); pick the template of that scale")
    if sf.header.get("shape") and sf.header["shape"] != shape:
        raise SceneError(param, f"{path} is a {sf.header['shape']} template; this scene needs a {shape}")
    return sf


def _gap(v: dict[str, Any], sf=None) -> float:
    if v["bond_gap"] is not None:
        return float(v["bond_gap"])
    if sf is not None and "bond_gap" in sf.header:
        return float(sf.header["bond_gap"])
    return DEFAULT_GAP[v["scale"]]


# ----------------------------------------------------------------------------- agglomerate
class Agglomerate(Scene):
    name = "agglomerate"
    title = "pack, bond and save an agglomerate template (sphere, or the tensile cylinder)"
    template = "agglomerate.in.j2"
    params = {
        "shape": Param("sphere", "sphere (bed, compression) or cylinder (tensile specimen, axis x)", "choice", ("sphere", "cylinder")),
        "radius": Param(PAPER.bed_agglomerate_radius, "sphere / cylinder radius (m)", positive=True, unit="m"),
        "length": Param(PAPER.tensile_length, "cylinder length (m)", positive=True, unit="m"),
        "packing_fraction": Param(0.5, "sub-particle volume / shape volume (sets the number of sub-particles)", positive=True),
        "insert_fraction": Param(0.15, "volume fraction of the loose insertion", positive=True),
        "compaction_accel": Param(200.0, "body acceleration towards the centre/axis (m/s2)", positive=True),
        "drag_time": Param(2e-3, "drag time constant m/gamma of fix viscous during packing (s)", positive=True),
        "v_rest": Param(5e-3, "packing ends when the rms speed is below this (m/s)", positive=True),
        "check_time": Param(1e-3, "interval of the rest check (s)", positive=True),
        "max_time": Param(0.1, "longest packing time (s)", positive=True),
        "relax_time": Param(2e-3, "run of the free bonded agglomerate after bonding (s)", nonneg=True),
        "pack_friction": Param(None, "sliding friction between sub-particles while packing (default: the material's mu); "
                                     "friction jams the packing looser (0.5: core 0.52 instead of 0.63, 0.60 with rotation)", nonneg=True),
        "pack_rotation": Param(False, "sub-particles rotate while packing (fix nve/sphere; default translation only)", "bool"),
    }

    def context(self, v, rundir=None):
        ctx = self.base(v)
        mat = ctx["mat"]
        P.check_packing_fraction(v["packing_fraction"])
        if not v["insert_fraction"] < min(0.3, v["packing_fraction"]):
            raise SceneError("insert_fraction", f"must be below 0.3 and below packing_fraction, got {v['insert_fraction']:g}")
        shape, R, L = v["shape"], v["radius"], v["length"]
        if R < 2 * mat.r_sub:
            raise SceneError("radius", f"{R:g} m is smaller than two sub-particle radii ({2 * mat.r_sub:g} m)")
        vol = 4.0 / 3.0 * math.pi * R**3 if shape == "sphere" else math.pi * R**2 * L
        n = P.sub_particles_for(vol, mat.r_sub, v["packing_fraction"])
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
        dt = ctx["dt"]
        check = _steps(v["check_time"], dt)
        ctx.update(
            shape=shape, radius=R, length=L, N=n, packing_fraction=v["packing_fraction"],
            insert_fraction=v["insert_fraction"], insert_radius=rins, box=box, ntypes=ntypes,
            compaction_accel=v["compaction_accel"], drag_time=v["drag_time"],
            drag_gamma=mat.mass / v["drag_time"], v_rest=v["v_rest"], check_steps=check,
            max_checks=max(1, int(math.ceil(v["max_time"] / v["check_time"]))),
            relax_steps=_steps(v["relax_time"], dt) if v["relax_time"] > 0 else 0,
            bond_gap=_gap(v), template_out="agglomerate.txt",
            pack_friction=mat.mu if v["pack_friction"] is None else v["pack_friction"],
            pack_rotation=v["pack_rotation"],
        )
        ctx["effects"] = OrderedDict([
            ("gravity", "none"),
            ("packing", f"body force {g(v['compaction_accel'])} m/s2 towards the {'centre' if shape == 'sphere' else 'axis'} "
                        f"+ drag (fix viscous, {g(v['drag_time'])} s), removed before bonding; friction {g(ctx['pack_friction'])}"
                        + (f" (the material's {g(mat.mu)} from bonding on)" if ctx["pack_friction"] != mat.mu else "")
                        + ("; rotation on" if v["pack_rotation"] else "; translation only")),
            ("walls", "two end planes (x = 0, L) while packing" if shape == "cylinder" else "none"),
            ("bonds", f"formed once at the end of packing, gap {g(ctx['bond_gap'])}, stress-free rest lengths; "
                      "bond rolling/twisting springs"),
            ("damping", f"contact damping (restitution {g(v['restitution'])})"),
            ("loading", "none"),
            ("outputs", f"thermo every {check} steps (rms speed, bonds); sphere file, formed.dump, final.dump at the end; no dumps during the run"),
            ("restart", "none (short run)"),
        ])
        return self.finish(ctx, v, check)


# ----------------------------------------------------------------------------- tensile
class Tensile(Scene):
    name = "tensile"
    title = "tensile test of the bonded cylinder (paper section 3.1)"
    template = "tensile.in.j2"
    params = {
        "template": Param(None, "cylinder sphere file (default: templates/agglomerates/ for the scale)", "path"),
        "pull_speed": Param(PAPER.tensile_pull_speed, "speed of each end layer, outwards (m/s)", positive=True, unit="m/s"),
        "end_layer": Param(2.0, "thickness of each end layer, in sub-particle radii", positive=True),
        "strain_max": Param(0.12, "run until this engineering strain", positive=True),
        "output_strain": Param(0.001, "table/thermo interval in strain", positive=True),
        "dump_strains": Param([0.0, 0.02, 0.05, 0.10], "strains at which a frame is written (pictures, Figure 4); empty: none", "floats", nonneg=True),
    }

    def context(self, v, rundir=None):
        ctx = self.base(v)
        mat = ctx["mat"]
        sf = _template_for(v, "cylinder", PAPER.tensile_radius)
        ext = sf.extent()
        L0 = float(ext[0, 1] - ext[0, 0])
        R = float(sf.header.get("radius", max(abs(ext[1]).max(), abs(ext[2]).max())))
        rmax = float(max(abs(ext[1]).max(), abs(ext[2]).max()))
        dt = ctx["dt"]
        vpull = v["pull_speed"]
        t_end = v["strain_max"] * L0 / (2 * vpull)
        nsteps = _steps(t_end, dt)
        out_every = max(1, int(round(v["output_strain"] * L0 / (2 * vpull) / dt)))
        dumps = sorted(set(s for s in v["dump_strains"] if s <= v["strain_max"] + 1e-12))
        dump_steps = [int(round(s * L0 / (2 * vpull) / dt)) for s in dumps]
        half = 0.5 * L0 * (1 + v["strain_max"]) + 4 * mat.r_sub
        side = rmax + 4 * mat.r_sub
        ctx.update(
            spheres="specimen.txt", nspheres=sf.n, length0=L0, radius=R, area0=math.pi * R**2,
            box=[-half, half, -side, side, -side, side], ntypes=1, bond_gap=_gap(v, sf),
            pull_speed=vpull, end_layer=v["end_layer"] * mat.r_sub, nsteps=nsteps,
            strain_max=v["strain_max"], out_every=out_every, dumps=list(zip(dumps, dump_steps)),
            inputs={"specimen.txt": sf.path}, template_coordination=sf.header.get("coordination"),
            template_path=str(sf.path),
        )
        ctx["effects"] = OrderedDict([
            ("gravity", "none"),
            ("bonds", f"formed at insertion (step 1) from the template, gap {g(ctx['bond_gap'])}; rolling/twisting springs"),
            ("walls", "none"),
            ("loading", f"end layers ({g(v['end_layer'])} r_i thick) moved apart at {g(vpull)} m/s each "
                        "(fix setforce 0 + initial velocity, no rotation); interior starts on the same linear velocity profile"),
            ("damping", f"contact damping (restitution {g(v['restitution'])})"),
            ("outputs", f"table tensile.txt and thermo every {out_every} steps ({g(v['output_strain'])} strain): force on the ends, "
                        "length, strain, stress, broken bonds; frames at strains " + (", ".join(g(s) for s in dumps) or "none")),
            ("restart", "none (short run)"),
        ])
        ctx = self.finish(ctx, v, out_every)
        if v["thermo_every"]:
            ctx["out_every"] = v["thermo_every"]
        return ctx


# ----------------------------------------------------------------------------- compression
def write_plate(path: Path, half: float, z: float = 0.0) -> Path:
    """A square plate in the plane z (two triangles), ASCII STL, normal +z."""
    a = half
    tris = [((-a, -a, z), (a, -a, z), (a, a, z)), ((-a, -a, z), (a, a, z), (-a, a, z))]
    lines = ["solid plate"]
    for t in tris:
        lines.append("  facet normal 0 0 1")
        lines.append("    outer loop")
        for p in t:
            lines.append(f"      vertex {p[0]:.9e} {p[1]:.9e} {p[2]:.9e}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid plate")
    path.write_text("\n".join(lines) + "\n")
    return path


class Compression(Scene):
    name = "compression"
    title = "uniaxial compression of the bonded sphere between two plates (paper section 3.2)"
    template = "compression.in.j2"
    params = {
        "template": Param(None, "sphere file, radius 7.5 mm (default: templates/agglomerates/ for the scale)", "path"),
        "plate_speed": Param(0.05, "speed of each plate, inwards (m/s)", positive=True, unit="m/s"),
        "strain_max": Param(0.45, "run until this engineering strain (>= 0.4)", positive=True),
        "output_strain": Param(0.002, "table/thermo interval in strain", positive=True),
        "dump_strains": Param([0.0, 0.1, 0.2, 0.3, 0.4], "strains at which a frame is written (Figure 6); empty: none", "floats", nonneg=True),
        "bond_frames": Param(True, "with every frame, the bonded pairs (bonds.compression_e*): the largest bonded cluster, "
                                   "i.e. whether the sphere is whole", "bool"),
    }

    def context(self, v, rundir=None):
        ctx = self.base(v)
        mat = ctx["mat"]
        if v["strain_max"] >= 0.9:
            raise SceneError("strain_max", f"must be below 0.9, got {v['strain_max']:g}")
        sf = _template_for(v, "sphere", PAPER.compression_radius)
        ext = sf.extent()
        H0 = float(ext[2, 1] - ext[2, 0])
        R = float(sf.header.get("radius", 0.5 * H0))
        rmax = float(abs(ext).max())
        dt = ctx["dt"]
        vp = v["plate_speed"]
        gap0 = 0.01 * mat.r_sub
        t_end = (v["strain_max"] * H0 + 2 * gap0) / (2 * vp)
        nsteps = _steps(t_end, dt)
        out_every = max(1, int(round(v["output_strain"] * H0 / (2 * vp) / dt)))
        dumps = sorted(set(s for s in v["dump_strains"] if s <= v["strain_max"] + 1e-12))
        dump_steps = [int(round((s * H0 + 2 * gap0) / (2 * vp) / dt)) for s in dumps]
        half_plate = 3.0 * rmax
        side = half_plate + 4 * mat.r_sub
        zside = rmax + 4 * mat.r_sub
        ctx.update(
            spheres="agglomerate.txt", nspheres=sf.n, radius=R, area0=math.pi * R**2, height0=H0,
            gap0=gap0, box=[-side, side, -side, side, -zside, zside], ntypes=2, bond_gap=_gap(v, sf),
            plate_speed=vp, nsteps=nsteps, strain_max=v["strain_max"], out_every=out_every,
            dumps=list(zip(dumps, dump_steps)), wall_factor=ctx["factor"], bond_frames=v["bond_frames"],
            inputs={"agglomerate.txt": sf.path, "plate.stl": lambda p, h=half_plate: write_plate(p, h)},
            template_coordination=sf.header.get("coordination"), template_path=str(sf.path),
        )
        ctx["effects"] = OrderedDict([
            ("gravity", "none"),
            ("bonds", f"formed at insertion (step 1) from the template, gap {g(ctx['bond_gap'])}; rolling/twisting springs"),
            ("walls", "two square plates (plate.stl, moved with fix move/mesh linear), force by fix mesh/surface/stress; "
                      "plate contacts hooke/stiffness with the sub-particle stiffness and friction"),
            ("loading", f"constant strain rate: each plate at {g(vp)} m/s"),
            ("damping", f"contact damping (restitution {g(v['restitution'])})"),
            ("outputs", f"table compression.txt and thermo every {out_every} steps: plate forces, gap, strain, stress, broken bonds; "
                        "frames at strains " + (", ".join(g(s) for s in dumps) or "none")
                        + (" with the bonded pairs" if v["bond_frames"] and dumps else "")),
            ("restart", "none (short run)"),
        ])
        ctx = self.finish(ctx, v, out_every)
        if v["thermo_every"]:
            ctx["out_every"] = v["thermo_every"]
        return ctx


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


BED_RESTITUTION = 0.3   # more contact damping than the specimens' 0.5, to settle sooner


class BedGeneration(Scene):
    name = "bed_generation"
    title = "packed bed: agglomerates inserted in the cylinder and settled under gravity (paper section 2.3)"
    template = "bed_generation.in.j2"
    params = {
        "template": Param(None, "agglomerate sphere file, radius 5.5 mm (default: templates/agglomerates/ for the scale)", "path"),
        "n_agg": Param(PAPER.bed_n_agglomerates, "number of agglomerates", "int", positive=True),
        "placement": Param("deposit", "deposit: copies placed one at a time (lowest of random drops, then a frictionless "
                                      "relaxation, spdem.scenes.packing) and settled; insert: LIGGGHTS insert/pack at random "
                                      "in the whole cylinder, then a fall", "choice", ("deposit", "insert")),
        "cyl_radius": Param(PAPER.bed_cylinder_radius, "cylinder radius (m)", positive=True, unit="m"),
        "cyl_height": Param(PAPER.bed_cylinder_height, "height of the insertion cylinder (m)", positive=True, unit="m"),
        "insert_velocity": Param(1.0, "initial downward speed of the inserted agglomerates (m/s; shortens the fall)", nonneg=True, unit="m/s"),
        "gravity": Param(9.81, "gravity (m/s2)", positive=True),
        "ke_ratio": Param(1e-3, "at rest: kinetic energy of the sub-particles below this fraction of the bed's potential energy M g H/2", positive=True),
        "h_tol": Param(0.1, "at rest: and the bed height changed by less than this many r_i over one check", positive=True),
        "drag_time": Param(0.02, "settling aid: time constant m/gamma of a drag (fix viscous) applied after the fall, removed before the final rest check (s); 0: none", nonneg=True, unit="s"),
        "drag_start": Param(None, "settling aid: time the drag starts (s; default: the top agglomerates' fall time onto a bed of porosity 0.42)", nonneg=True, unit="s"),
        "settle_friction": Param(None, "settling aid: sliding friction between sub-particles (and, by the wall factor, with the walls) "
                                       "while the bed falls and settles (default: the material's mu); the material's mu is "
                                       "restored before the final rest check (measured, reduced bed: mu 0.5 rests at 0.352, "
                                       "then flows again with mu 0.04: docs/validation.md)", nonneg=True),
        "check_time": Param(0.005, "interval of the rest check and of the table (s)", positive=True, unit="s"),
        "max_time": Param(1.0, "longest settling time before the final rest check (s)", positive=True, unit="s"),
        "final_time": Param(0.02, "longest final rest check without drag (s)", positive=True, unit="s"),
        "restart_time": Param(0.02, "periodic restart files every this (s) for resuming", nonneg=True, unit="s"),
        "surface_cell": Param(None, "side of the square columns whose highest sub-particle tops define the bed surface (m; default 2 R_agg)", positive=True),
    }
    defaults_override = {"restitution": BED_RESTITUTION}

    def context(self, v, rundir=None):
        ctx = self.base(v)
        mat = ctx["mat"]
        sf = _template_for(v, "sphere", PAPER.bed_agglomerate_radius)
        r_agg = float(sf.header.get("radius", PAPER.bed_agglomerate_radius))
        rb = float(max(abs(sf.extent()).max(), 1e-9))
        if v["cyl_radius"] < 1.5 * rb:
            raise SceneError("cyl_radius", f"{v['cyl_radius']:g} m is too small for agglomerates of bounding radius {rb:g} m")
        if v["cyl_height"] < 2.5 * rb:
            raise SceneError("cyl_height", f"{v['cyl_height']:g} m is too small for agglomerates of bounding radius {rb:g} m")
        dt = ctx["dt"]
        check = _steps(v["check_time"], dt)
        cell = v["surface_cell"] or 2 * r_agg
        a_cyl = math.pi * v["cyl_radius"] ** 2
        v_agg = v["n_agg"] * 4.0 / 3.0 * math.pi * r_agg**3
        frac = v_agg / (a_cyl * v["cyl_height"])
        if frac > 0.45:
            raise SceneError("n_agg", f"{v['n_agg']} agglomerates fill {frac:.2f} of the insertion cylinder; at most 0.45 can be inserted without overlaps")
        rc = v["cyl_radius"]
        box = [-(rc + 4 * mat.r_sub), rc + 4 * mat.r_sub, -(rc + 4 * mat.r_sub), rc + 4 * mat.r_sub,
               -4 * mat.r_sub, v["cyl_height"] + 2 * rb]
        if v["drag_start"] is None:
            h_est = v_agg / (a_cyl * (1.0 - 0.42))
            drop = max(0.0, v["cyl_height"] - rb - h_est)
            v0, gr = v["insert_velocity"], v["gravity"]
            drag_start = (math.sqrt(v0 * v0 + 2 * gr * drop) - v0) / gr
        else:
            drag_start = v["drag_start"]
        drag_gamma = mat.mass / v["drag_time"] if v["drag_time"] > 0 else 0.0
        inputs = {"agglomerate.txt": sf.path}
        if v["placement"] == "deposit":
            from .packing import deposit_bed
            from .spheres import support_radius
            a = support_radius(sf.xyz, sf.r)
            # a smooth envelope (support radius within 2 % of the bounding one): the deposit's
            # spheres take the bounding radius, so that the copies placed on them clear each
            # other at once (rough templates interlock: they take the mean support radius)
            c = sf.xyz.mean(0)
            rbound = float((np.linalg.norm(sf.xyz - c, axis=1) + sf.r).max())
            if a >= 0.98 * rbound:
                a = 1.003 * rbound
            seed = ctx["seeds"][0]

            def write_data(path, sf=sf, a=a, seed=seed, box=box):
                from .packing import write_bed_data
                copies = deposit_bed(sf.xyz, sf.r, v["n_agg"], rc, a, seed)
                write_bed_data(path, copies, mat.r_sub, mat.density, box)
            inputs["bed_atoms.data"] = write_data
            if v["drag_start"] is None:
                drag_start = 0.03   # deposited: the bulk has slumped into place by then
        ctx.update(
            spheres="agglomerate.txt", nspheres=sf.n, r_agg=r_agg, n_agg=v["n_agg"], cyl_radius=rc,
            cyl_height=v["cyl_height"], a_cyl=a_cyl, v_agg=v_agg, insert_velocity=v["insert_velocity"],
            gravity=v["gravity"], ke_ratio=v["ke_ratio"], h_tol=v["h_tol"] * mat.r_sub, check_steps=check,
            max_checks=max(1, int(math.ceil(v["max_time"] / v["check_time"]))),
            final_checks=max(2, int(math.ceil(v["final_time"] / v["check_time"]))),
            restart_every=_steps(v["restart_time"], dt) if v["restart_time"] > 0 else 0,
            cells=surface_cells(rc, cell), cell=cell, box=box, ntypes=2, bond_gap=_gap(v, sf),
            drag_time=v["drag_time"], drag_gamma=drag_gamma, drag_start=drag_start, fall_steps=_steps(drag_start, dt),
            settle_friction=mat.mu if v["settle_friction"] is None else v["settle_friction"],
            inputs=inputs, template_coordination=sf.header.get("coordination"), placement=v["placement"],
            processors="* * 1",
            template_path=str(sf.path), template_n=sf.n,
        )
        ctx["effects"] = OrderedDict([
            ("gravity", f"{g(v['gravity'])} m/s2 along -z"),
            ("bonds", f"formed at insertion (step 1) inside each agglomerate, gap {g(ctx['bond_gap'])}; rolling/twisting springs"),
            ("walls", "cylinder (primitive zcylinder) and bottom plane, hooke/stiffness with the sub-particle stiffness"),
            ("loading", "none (no plate, no servo)"),
            ("damping", f"contact damping (restitution {g(v['restitution'])})"),
            ("settling aid", (f"drag (fix viscous, {g(v['drag_time'])} s) from {g(drag_start)} s until the kinetic energy is below "
                              f"the rest threshold, then removed") if drag_gamma > 0 else "none"),
            ("settling friction", f"{g(ctx['settle_friction'])} between sub-particles until the kinetic energy is below the rest "
                                  f"threshold, then the material's {g(mat.mu)} for the final rest check"
                                  if ctx["settle_friction"] != mat.mu else f"the material's {g(mat.mu)} throughout"),
            ("at rest", f"without drag: kinetic energy < {g(v['ke_ratio'])} M g H/2 and height change < {g(v['h_tol'])} r_i over {g(v['check_time'])} s "
                        f"(settling at most {g(v['max_time'])} s, then at most {g(v['final_time'])} s of final check)"),
            ("outputs", f"table bed.txt and thermo every {check} steps: rms speed, surface height, porosity (eq. 6), bonds; "
                        "bed.dump and bed.restart at the end only"),
            ("restart", f"restart.a/b every {ctx['restart_every']} steps (resume)" if ctx["restart_every"] else "none"),
        ])
        return self.finish(ctx, v, check)


class BedCompression(Scene):
    ramp_only = False
    name = "bed_compression"
    title = "packed bed softened to a temperature's set and loaded on its top surface (paper section 4)"
    template = "bed_compression.in.j2"
    params = {
        "bed": Param(None, "bed_generation run directory, or a bed_ramp one (the bed softened already: no ramp here)", "path"),
        "load": Param(1.4, "pressure on the top surface (kPa); 0: no plate, the bed under its own weight", nonneg=True, unit="kPa"),
        "ramp_time": Param(0.005, "time of the ramp from 30 C to the temperature (linear in T, log-linear in f) (s)", positive=True, unit="s"),
        "vel_max": Param(1.0, "plate: largest speed (m/s; far above the bed's compaction rate, it only guards against runaway)", positive=True, unit="m/s"),
        "plate_mass": Param(None, "plate: the mass M it moves with under the load W and the bed's force (kg; default: "
                                  "0.1 of the bed's mass)", positive=True, unit="kg"),
        "plate_tau": Param(0.0, "plate: force-rate damping time tau (s): M dv/dt = F - W + tau dF/dt; the loaded phase's mean "
                                "force is then W within tau W / t (default 0: a plain mass, measured best: docs/validation.md)",
                           nonneg=True, unit="s"),
        "plate_gap": Param(0.0, "plate starts this far above the highest sub-particle top (m; 0: touching, time zero is contact)", nonneg=True, unit="m"),
        "steady_window": Param(0.02, "steady state: porosity range over this trailing time (s)", positive=True, unit="s"),
        "steady_tol": Param(0.002, "steady state: porosity change tolerance over the window", positive=True),
        "min_time": Param(0.02, "no steady state before this time after the load is applied (s)", nonneg=True, unit="s"),
        "max_time": Param(0.4, "longest loaded time (s)", positive=True, unit="s"),
        "restart_time": Param(0.02, "periodic restart files every this (s) for resuming", nonneg=True, unit="s"),
        "dt_follows_factor": Param(True, "after the ramp the time step grows with the softened stiffness (1/sqrt f)", "bool"),
        "dump_final": Param(True, "write the final frame (pictures, Figures 9-10)", "bool"),
        "dump_every": Param(0, "a frame every this many steps of the loaded phase (movies; 0: none)", "int", nonneg=True),
    }
    defaults_override = {"temperature": 35.0, "restitution": BED_RESTITUTION}
    # the material the bed was made of: taken from the bed unless given (then it must agree)
    INHERITED = ("set", "scale", "sub_per_radius", "kt_ratio", "kn", "rnb", "rtb", "mu", "restitution",
                 "rolling_factor", "twisting_factor", "shear_yield", "strength_weibull", "strength_seed",
                 "creep_time", "creep_exponent", "creep_yield", "creep_max_stretch", "adhesion", "adhesion_age",
                 "adhesion_strength")

    def resolve(self, given: dict[str, Any]) -> dict[str, Any]:
        bed = given.get("bed")
        man = Path(str(bed)) / "manifest.json" if bed else None
        if man is not None and man.is_file():
            bp = json.loads(man.read_text()).get("parameters", {})
            given = {**{k: bp[k] for k in self.INHERITED if k in bp and bp[k] is not None and k not in given}, **given}
        return super().resolve(given)

    def context(self, v, rundir=None):
        ctx = self.base(v)
        mat = ctx["mat"]
        if v["bed"] is None:
            raise SceneError("bed", "give the bed_generation (or bed_ramp) run directory (bed=DIR)")
        bed = Path(v["bed"])
        man = bed / "manifest.json"
        if not man.is_file():
            raise SceneError("bed", f"{man} does not exist: render (and run) bed_generation into {bed} first")
        bm = json.loads(man.read_text())
        if bm.get("scene") not in ("bed_generation", "bed_ramp"):
            raise SceneError("bed", f"{man} is not a bed_generation or bed_ramp run (scene {bm.get('scene')!r})")
        bp = bm["parameters"]
        for k in ("scale", "sub_per_radius", "kt_ratio", "kn", "rnb", "rtb", "mu"):
            if bp.get(k) != v[k] and not (bp.get(k) is None and v[k] is None):
                raise SceneError(k, f"{v[k]!r} differs from the bed's {bp.get(k)!r} ({man}); the bed fixes it")
        bctx = bm["context"]
        f_t = ctx["factor"]
        # the ramp starts from the set the bed was settled at (30 C, f = 1, unless the bed
        # scene was given a temperature); none when the bed already has the target's set
        f_b = float(bctx.get("factor", 1.0))
        z = ctx["zeta"]
        f_hi = max(f_b, f_t)
        dt1 = P.choose_timestep(mat, f_hi, v["dt_factor"], v["timestep"], zeta=z)
        dt2 = P.choose_timestep(mat, f_t, v["dt_factor"], v["timestep"], zeta=z) if v["dt_follows_factor"] else dt1
        ctx["dt"], ctx["dt2"] = dt1, dt2
        ctx["dt_crit"] = P.dt_limit(mat, f_hi, z)
        window = v["steady_window"]
        check_time = window / 4.0
        check = _steps(check_time, dt2)
        # the ramp ends on an output step: the loaded phase's averages (fix ave/time every
        # `check` steps) are then read at the steps they are computed at
        nramp = 0 if math.isclose(f_b, f_t, rel_tol=1e-9) else check * math.ceil(_steps(v["ramp_time"], dt1) / check)
        # a settled bed's bed.restart is copied in; a softening ramp's softened.restart is read
        # where it is (the ramp of a sweep runs after the loads are rendered)
        from_ramp = bm.get("scene") == "bed_ramp"
        restart_src = bed / ("softened.restart" if from_ramp else "bed.restart")
        if restart_src.is_file() and rundir is not None and not from_ramp:
            bed_restart, inputs = "bed.restart", {"bed.restart": restart_src}
        else:
            base = Path(rundir).resolve() if rundir is not None else Path.cwd()
            bed_restart, inputs = os.path.relpath(restart_src.resolve(), base), {}
        rc = bctx["cyl_radius"]
        load = 0.0 if self.ramp_only else v["load"]
        bed_mass = bctx["n_agg"] * bctx.get("template_n", bctx.get("nspheres", 1)) * mat.mass
        plate_mass = v["plate_mass"] if v["plate_mass"] is not None else 0.1 * bed_mass
        force = load * 1e3 * bctx["a_cyl"]
        if load > 0:
            inputs["plate.stl"] = lambda p, h=rc + 2 * mat.r_sub: write_plate(p, h)
        ctx.update(
            bed_dir=str(bed), bed_restart=bed_restart, r_agg=bctx["r_agg"], n_agg=bctx["n_agg"], cyl_radius=rc,
            a_cyl=bctx["a_cyl"], v_agg=bctx["v_agg"], cells=bctx["cells"], box=bctx["box"], ntypes=2,
            gravity=bctx["gravity"], bond_gap=bctx["bond_gap"], load=load, force=force, ramp_only=self.ramp_only,
            nramp=nramp, ln_factor=math.log(f_t), ln_factor0=math.log(f_b), factor0=f_b, bed_temperature=bp.get("temperature", 30.0),
            vel_max=v["vel_max"], plate_mass=plate_mass, plate_tau=v["plate_tau"], plate_gap=v["plate_gap"],
            check_steps=check, window_checks=4, steady_tol=v["steady_tol"],
            min_checks=int(math.ceil(v["min_time"] / (check * dt2))),
            max_checks=max(1, int(math.ceil(v["max_time"] / (check * dt2)))),
            # on an output step too: a resumed run starts where the averages are computed
            restart_every=check * math.ceil(_steps(v["restart_time"], dt2) / check) if v["restart_time"] > 0 else 0,
            wall_factor=f_t, dump_final=v["dump_final"], dump_every=v["dump_every"], inputs=inputs, skin=bctx["skin"], processors="* * 1",
            t_ramp=nramp * dt1, template_n=bctx.get("template_n", bctx.get("nspheres")), nspheres=bctx.get("nspheres"),
        )
        if v["vel_max"] >= ctx["skin"] / (2 * dt2):
            raise SceneError("vel_max", f"{v['vel_max']:g} m/s must be below skin/(2 dt) = {ctx['skin'] / (2 * dt2):.3g} m/s (servo limit)")
        ctx["effects"] = OrderedDict([
            ("gravity", f"{g(bctx['gravity'])} m/s2 along -z"),
            ("bonds", "from the bed's restart (no new bonds); rolling/twisting springs"),
            ("temperature", (f"factor ramped from the bed's {g(f_b)} to {g(f_t)} over {nramp} steps ({g(v['ramp_time'])} s), ln f linear in time "
                             f"(= linear in T), then held; time step {g(dt1)} s in the ramp, {g(dt2)} s after") if nramp else
                            f"factor {g(f_t)} throughout (the bed was settled at this temperature's set: no ramp); time step {g(dt2)} s"),
            ("walls", "cylinder and bottom (primitives); stiffness and friction at the target temperature's factor"),
            ("loading", (f"plate (plate.stl) laid on the highest sub-particle, loaded with {g(force)} N = {g(load)} kPa: it moves as a "
                         f"mass {g(plate_mass)} kg under the load and the bed's force, force-rate damping {g(v['plate_tau'])} s "
                         f"(fix mesh/surface/stress + move/mesh linear/variable)")
                        if load > 0 else ("none (the softened bed is written as softened.restart, for loads to branch from)"
                                          if self.ramp_only else "none (load 0: no plate, no servo)")),
            ("damping", f"contact damping (restitution {g(v['restitution'])})"),
            ("outputs", (f"table ramp.txt every {check} steps; softened.restart (the softened bed) at the end" if self.ramp_only else
                         f"table bed_compression.txt and thermo every {check} steps after the ramp: bed height "
                         f"({'the plate' if load > 0 else 'the highest sub-particle top, where a plate would rest'}; eq. 6), "
                         "porosity, plate force, bonds; " + ("final frame final.dump" if v["dump_final"] else "no frames"))),
            ("steady state", "none (ramp only)" if self.ramp_only else
                             f"porosity within {g(v['steady_tol'])} of every check over the last {g(window)} s, "
                             f"not before {g(v['min_time'])} s of load, at most {g(v['max_time'])} s"),
            ("restart", f"restart.a/b every {ctx['restart_every']} steps (resume)" if ctx["restart_every"] else "none"),
        ])
        return self.finish(ctx, v, check)


class BedRamp(BedCompression):
    """The softening ramp alone: the bed's set moved to the temperature's, written as
    softened.restart, so that every load of that temperature branches from one softened bed
    (``bed_compression bed=<this run>`` then has no ramp of its own)."""

    name = "bed_ramp"
    title = "packed bed softened to a temperature's set (the ramp of paper section 2.3), for loads to branch from"
    ramp_only = True


SCENES: dict[str, Scene] = {s.name: s for s in (Agglomerate(), Tensile(), Compression(), BedGeneration(), BedCompression(),
                                                 BedRamp())}


def get_scene(name: str) -> Scene:
    if name not in SCENES:
        raise SceneError("scene", f"unknown scene {name!r} (known: {', '.join(SCENES)})")
    return SCENES[name]
