"""The ``Scene`` base class and the helpers the scene modules share: seeds, the decks' number
format (``deck_number``, the templates' ``g`` filter), the bond laws' pair_style words, the
material and template of resolved values.

A scene turns a flat dict of parameter values (spdem.scenes.schema) into the context a jinja2
template prints (``context()``), with the input files the deck needs (``inputs``). Every scene
lists the effects it switches on (``effects``): the rendered deck holds exactly those and the
header of the deck names them.

Scenes (one module each, by name in spdem.scenes.registry):

- ``agglomerate``: a sphere (or the tensile cylinder) of sub-particles packed by a body
  force towards its centre (axis), bonded, written as a sphere file.
- ``tensile``: the cylinder template pulled apart at its end layers.
- ``compression``: the sphere template squeezed between two plates (moving meshes).
- ``bed_generation``: copies of the agglomerate template inserted in the cylinder and
  settled under gravity until at rest; a restart file of the bed.
- ``bed_compression``: the bed softened to a temperature's set (ramp), loaded by a
  servo-controlled plate (or, at load 0, left under its own weight) until the porosity
  stops changing; ``bed_ramp`` its softening ramp alone.
"""

from __future__ import annotations

import math
import os
from collections import OrderedDict
from pathlib import Path
from typing import Any, TypeVar

from spdem.scenes.context import SceneContext
from spdem.scenes.errors import SceneError
from spdem.scenes.material import (
    Material,
    choose_timestep,
    damping_ratio,
    dt_limit,
    gamman_for_restitution,
    material,
    temperature_factor,
)
from spdem.scenes.schema import COMMON, MODEL, Param
from spdem.scenes.sets import load_set
from spdem.scenes.spheres import read_spheres
from spdem.scenes.template_library import library_template

C = TypeVar("C", bound=SceneContext)
DEFAULT_GAP = {"paper": 0.001, "reduced": 0.001}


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


def deck_number(x: float) -> str:
    """A number as the decks print it: an int as it is, a float to 6 significant digits (%g);
    the templates' ``g`` filter."""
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
            raise SceneError(
                unknown[0], f"unknown parameter for scene '{self.name}' (known: {', '.join(sorted(spec))})"
            )
        defaults = {k: p.default for k, p in spec.items()}
        name = given.get("set") or spec["set"].default
        if name:
            for k, val in load_set(str(name)).scene_values(self.name, set(spec)).items():
                defaults[k] = spec[k].parse(k, val)
        out = {}
        for k, p in spec.items():
            out[k] = p.parse(k, given[k]) if k in given else defaults[k]
        return out

    def common(self, v: dict[str, Any]) -> dict[str, Any]:
        """The common fields of the scene's context (SceneContext) from resolved values: the
        keyword arguments its context class is built with, beside the scene's own."""
        mat = scene_material(v)
        f, fsrc = temperature_factor(v["temperature"], v["allow_extrapolation"])
        zeta = damping_ratio(v["restitution"])
        return dict(
            scene=self.name,
            title=self.title,
            template=self.template,
            scale=v["scale"],
            mat=mat,
            factor=f,
            factor_source=fsrc,
            temperature=v["temperature"],
            restitution=v["restitution"],
            gamman=gamman_for_restitution(v["restitution"], mat.kn, mat.mass),
            zeta=zeta,
            rolling_factor=v["rolling_factor"],
            twisting_factor=v["twisting_factor"],
            shear_yield=v["shear_yield"],
            bond_reference=v["bond_reference"],
            strength_weibull=v["strength_weibull"],
            strength_seed=v["strength_seed"],
            pair_laws=pair_laws(v),
            seeds=seeds(v["seed"]),
            skin=0.2 * mat.r_sub,
            effects_all=v["effects_all"],
            dt_crit=dt_limit(mat, f, zeta),
            parameter_set=parameter_set_record(v),
            dt=choose_timestep(mat, f, v["dt_factor"], v["timestep"], zeta=zeta),
        )

    def finish(self, ctx: C, v: dict[str, Any], default_thermo: int) -> C:
        """The output intervals, the 'everything on' deck, the bond laws' effects and the shown
        parameters (every scene's context has ``ntypes``)."""
        ctx.thermo_every = v["thermo_every"] or default_thermo
        if v["effects_all"]:
            ctx.extra = dict(gravity=True, walls=True)
            ctx.ntypes = 2
            ctx.thermo_every = 100
            ctx.dump_every = 100
            ctx.effects["everything on"] = "comparison deck: + gravity, box walls, dump and thermo every 100 steps"
        if v["creep_stress_exponent"] < 1.0:
            raise SceneError(
                "creep_stress_exponent", f"must be >= 1 (1: linear creep), got {v['creep_stress_exponent']:g}"
            )
        if v["creep_min_length"] > 1.0:
            raise SceneError(
                "creep_min_length",
                f"must be at most 1 (a fraction of the formed length), got {v['creep_min_length']:g}",
            )
        if 0.0 < v["strength_weibull"] < 0.5:
            raise SceneError("strength_weibull", f"must be 0 (no scatter) or >= 0.5, got {v['strength_weibull']:g}")
        effects = ctx.effects
        if v["creep_time"] > 0 and "bonds" in effects:
            effects["bonds"] += (
                f"; creep: the force beyond {deck_number(v['creep_yield'])} of the strength relaxes with tau "
                f"{deck_number(v['creep_time'])} s x f^{deck_number(v['creep_exponent'])} (bondCreepTime)"
                + (
                    f", rate to the power {deck_number(v['creep_stress_exponent'])} of the force (Norton)"
                    if v["creep_stress_exponent"] != 1.0
                    else ""
                )
            )
        if v["adhesion"] and "bonds" in effects:
            effects["bonds"] += (
                f"; adhesion: touching sub-particles of an agglomerate bond again after "
                f"{deck_number(v['adhesion_age'])} s at {deck_number(v['adhesion_strength'])} of the strength (bondAdhesion)"
            )
        if v["strength_weibull"] > 0 and "bonds" in effects:
            effects["bonds"] += (
                f"; strengths scattered: R_NB, R_TB times a Weibull factor (modulus {deck_number(v['strength_weibull'])}, "
                f"unit mean, seed {v['strength_seed']}) drawn per bond"
            )
        if v["bond_reference"] == "contact" and "bonds" in effects:
            effects["bonds"] += (
                "; rest length r_i + r_j (bondReferenceFormation off): a bond formed across a gap starts in tension"
            )
        if v["shear_yield"] and "bonds" in effects:
            effects["bonds"] += (
                "; beyond mu F_N + R_TB a bond slips back to mu F_N and holds (bondShearYield): only tension breaks it"
            )
        shown = OrderedDict()
        shown["scale"] = (
            f"{ctx.scale} (r_i {deck_number(ctx.mat.r_sub)} m, {deck_number(ctx.mat.sub_per_radius)} per agglomerate radius 5.5 mm)"
        )
        shown["temperature"] = (
            f"{deck_number(v['temperature'])} C -> factor {deck_number(ctx.factor)} ({ctx.factor_source})"
        )
        shown["time step"] = (
            f"{deck_number(ctx.dt)} s (stability limit dt_crit {deck_number(ctx.dt_crit)} s at that factor)"
        )
        for k in sorted(v):
            if k in ("scale", "temperature"):
                continue
            val = v[k]
            if isinstance(val, str) and os.sep in val:
                val = Path(val).name  # paths by name only: the deck must not depend on where it was rendered
            shown[k] = (
                ",".join(deck_number(x) for x in val)
                if isinstance(val, list)
                else (deck_number(val) if isinstance(val, float) else str(val))
            )
        ctx.shown_params = shown
        ctx.set_about = set_about(self.name, v)
        ctx.values = v
        return ctx

    def context(self, v: dict[str, Any], rundir: Path | None) -> SceneContext:  # pragma: no cover
        raise NotImplementedError


def steps_for(t: float, dt: float) -> int:
    return max(1, int(math.ceil(t / dt - 1e-9)))


def _kw(member: str, value: object) -> str:
    """``keyword value`` with the model table's name for an option (value already formatted)."""
    return f"{MODEL.keyword(member)} {value}"


def pair_laws(v: dict[str, Any]) -> str:
    """The optional laws' pair_style keywords (empty when all are off: the deck is unchanged)."""
    n = deck_number
    words = []
    if v["strength_weibull"] > 0:
        words.append(f"{_kw('strength_weibull', n(v['strength_weibull']))} {_kw('strength_seed', v['strength_seed'])}")
    if v["creep_time"] > 0:
        words.append(
            " ".join(_kw(k, n(v[k])) for k in ("creep_time", "creep_exponent", "creep_yield", "creep_max_stretch"))
        )
        for k in ("creep_stress_exponent", "creep_min_length"):
            if v[k] != MODEL.default(k):
                words.append(_kw(k, n(v[k])))
        if v["creep_shear_yield"] is not None:
            words.append(_kw("creep_shear_yield", n(v["creep_shear_yield"])))
        if v["creep_hardening"] > 0:
            words.append(_kw("creep_hardening", n(v["creep_hardening"])))
    if v["adhesion"]:
        words.append(
            f"{_kw('adhesion', 'on')} {_kw('adhesion_age', n(v['adhesion_age']))} "
            f"{_kw('adhesion_strength', n(v['adhesion_strength']))}"
        )
    return "".join(" " + w for w in words)


def hooke_bond_arguments(
    factor: str | float,
    until: int | str,
    bond_gap: float,
    rolling_factor: float,
    twisting_factor: float,
    shear_yield: bool,
    reference: str = "formation",
) -> str:
    """The arguments of ``pair_style gran model hooke/bond`` every scene gives (the optional laws'
    follow: ``pair_laws``): the temperature factor (a number or v_name), the formation window
    (bonds across the template's gap, rest length at formation, formed until step ``until``),
    the bond moments' factors, eq. 5's slip. Names from the model's keyword table."""
    n = deck_number
    words = [
        _kw("temperature_factor", factor),
        _kw("bond_gap", n(bond_gap)),
        _kw("reference_formation", "on" if reference == "formation" else "off"),
        _kw("bond_form_until", until),
        _kw("rolling_factor", n(rolling_factor)),
        _kw("twisting_factor", n(twisting_factor)),
    ]
    if shear_yield:
        words.append(_kw("shear_yield", "on"))
    return " ".join(words)


def scene_material(v: dict[str, Any]) -> Material:
    """The sub-particle material of resolved scene values (scale, resolution, K_T/K_N and any
    K_N, R_NB, R_TB, mu a parameter set or the user gave)."""
    return material(v["scale"], v["sub_per_radius"], v["kt_ratio"], kn=v["kn"], rnb=v["rnb"], rtb=v["rtb"], mu=v["mu"])


# the set README.md's table and make demo give for a scale: at 5 per radius the calibrated
# reduced5, at the paper's the paper's own Table 1 (table1, nothing fitted); bed_compression,
# bed_ramp and cohesive_zone take the set of the bed they load
README_SETS = {"reduced": "reduced5", "paper": "table1"}
BED_LOADING = ("bed_compression", "bed_ramp", "cohesive_zone")


def set_about(scene: str, v: dict[str, Any]) -> list[str]:
    """The deck header's plain words on its parameter set: which it is, what it was fitted to,
    and without one, that the deck is not calibrated and how to render the deck of README.md's
    table (README_SETS)."""
    name = v.get("set")
    paper = v["scale"] == "paper"
    if name:
        ps = load_set(str(name))
        fitted = ", ".join(str(k) for k in ps.meta.get("fitted_to", [])) or "nothing (every number a prediction)"
        lines = [f"{ps.name} ({ps.record()['path']})", f"fitted to: {fitted}"]
        if ps.meta.get("note"):
            lines.append(f"note: {ps.meta['note']}")
        if ps.name == README_SETS.get(v["scale"]):
            lines.append("the set of README.md's table and of make demo at this scale (their numbers come from it)")
        return lines
    table_set = README_SETS.get(v["scale"], "reduced5")
    first = "bed_generation" if scene in BED_LOADING else scene
    command = f"python -m spdem.scenes render {first} --out DIR --set set={table_set}"
    if first != scene:
        command += f"; then {scene} with --set bed=DIR"
    return [
        "none: "
        + (
            "Table 1 as the paper states it"
            if paper
            else "Table 1 rescaled to this scale (K_N ~ r_i, R_NB, R_TB ~ r_i^2)"
        )
        + ", with the project's defaults for what the paper leaves open",
        "(K_T/K_N 2/7, no strength scatter, the packed templates): not calibrated and not a set of README.md's",
        "table, so its numbers differ from that table's and from make demo's. The table's deck "
        f"(set {table_set}): {command}",
    ]


def parameter_set_record(v: dict[str, Any]) -> dict | None:
    if not v.get("set"):
        return None
    return load_set(str(v["set"])).record()


def template_for(v: dict[str, Any], shape: str, radius: float, param: str = "template"):
    path = v.get(param)
    if not path and v.get("set"):
        path = load_set(str(v["set"])).template(shape, radius)
    path = path or library_template(v["scale"], shape, radius, v["sub_per_radius"] if v["scale"] == "reduced" else None)
    sf = read_spheres(Path(path), param)
    mat = scene_material(v)
    rs = float(sf.r.max())
    if abs(rs - mat.r_sub) > 1e-6 * mat.r_sub or abs(float(sf.r.min()) - mat.r_sub) > 1e-6 * mat.r_sub:
        raise SceneError(
            param,
            f"{path}: sub-particle radius {rs:g} m does not match the {v['scale']} scale "
            f"(r_i {mat.r_sub:g} m); pick the template of that scale",
        )
    if sf.header.get("shape") and sf.header["shape"] != shape:
        raise SceneError(param, f"{path} is a {sf.header['shape']} template; this scene needs a {shape}")
    return sf


def bond_gap_for(v: dict[str, Any], sf=None) -> float:
    if v["bond_gap"] is not None:
        return float(v["bond_gap"])
    if sf is not None and "bond_gap" in sf.header:
        return float(sf.header["bond_gap"])
    return DEFAULT_GAP[v["scale"]]
