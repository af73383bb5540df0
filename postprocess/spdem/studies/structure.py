"""The structure study (issue 28, docs/structure.md): agglomerate templates built by each recipe
(spdem.scenes.recipes, plus the shipped LIGGGHTS-packed ones) and seed, measured (packing,
coordination, radial profiles) and tested as specimens with one parameter set (default
``table1``: the paper's Table 1 unchanged, nothing fitted), the tensile test and the
compression of spdem.studies.specimens. Resumable: a recipe's templates and a finished
specimen pair are kept and re-used (``python -m spdem.scenes structure --out DIR``).
"""

from __future__ import annotations

import json
import os
import statistics
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from spdem.scenes.material import material, shape_volume, sub_particles_for
from spdem.scenes.recipes import PYTHON_RECIPES, RECIPES, build, radial_profile
from spdem.scenes.registry import get_scene
from spdem.scenes.sets import template_key
from spdem.scenes.spheres import measure, read_spheres
from spdem.scenes.template_library import library_template, write_template
from spdem.studies.specimens import measure_specimens
from spdem.targets import PAPER

# the specimens' shapes: (shape, radius, length)
SHAPES = {
    template_key("cylinder", PAPER.tensile_radius): ("cylinder", PAPER.tensile_radius, PAPER.tensile_length),
    template_key("sphere", PAPER.compression_radius): ("sphere", PAPER.compression_radius, 0.0),
    template_key("sphere", PAPER.bed_agglomerate_radius): ("sphere", PAPER.bed_agglomerate_radius, 0.0),
}
NUMBERS = (
    "tensile_max",
    "tensile_strain_at_max",
    "tensile_yield",
    "tensile_elongation",
    "compression_plateau",
    "compression_whole",
)


def recipe_templates(out: Path, recipe: str, seed: int, scale: str = "paper", spr: float | None = None) -> dict:
    """The recipe's three templates in ``out`` (made once) and their measures (templates.json)."""
    out.mkdir(parents=True, exist_ok=True)
    record = out / "templates.json"
    if record.is_file():
        return _located(json.loads(record.read_text()), out)
    mat = material(scale, spr)
    made: dict[str, Any] = {}
    for key, (shape, radius, length) in SHAPES.items():
        if recipe in PYTHON_RECIPES:
            n = sub_particles_for(shape_volume(shape, radius, length), mat.r_sub, 0.5)
            t0 = time.time()
            b = build(recipe, shape, radius, mat.r_sub, n, length, seed)
            xyz = b.xyz - b.xyz.mean(0)
            path = out / f"{key}.txt"
            write_template(
                path,
                xyz,
                mat.r_sub,
                shape,
                scale,
                radius,
                length,
                b.bond_gap,
                b.coordination,
                f"{recipe}: {b.note} (python -m spdem.scenes structure)",
            )
            seconds = round(time.time() - t0, 1)
        else:  # packed: the shipped LIGGGHTS templates (one seed)
            path = library_template(scale, shape, radius, spr if scale == "reduced" else None, "packed")
            seconds = None
        sf = read_spheres(path)
        gap = float(sf.header["bond_gap"])
        m = measure(sf.xyz, sf.r, shape, gap, None, radius, length or None).as_dict()
        m.update(
            template=os.path.relpath(path, out),  # relative: the folder may be moved or cloned
            bond_gap=gap,
            seconds=seconds,
            profile=radial_profile(sf.xyz, float(sf.r[0]), shape, gap, radius, length),
        )
        made[key] = m
    record.write_text(json.dumps(made, indent=1) + "\n")
    return _located(made, out)


def _located(made: dict, out: Path) -> dict:
    """The record with each template's path made absolute against the record's folder (a
    relative path is the record's own; an absolute one, as older records hold, is kept)."""
    return {k: {**m, "template": str((out / m["template"]).resolve())} for k, m in made.items()}


def _scale_of(values: dict[str, Any]) -> tuple[str, float | None]:
    """(scale, sub-particles per radius) of the specimens, as the tensile scene resolves the
    values (their own, else their set's, else the defaults)."""
    v = get_scene("tensile").resolve(values)
    return str(v["scale"]), v["sub_per_radius"]


def run_point(out: Path, recipe: str, seed: int, values: dict[str, Any]) -> dict:
    """Templates and specimens of one recipe and seed (both re-used when finished)."""
    d = out / f"{recipe}_s{seed}"
    temps = recipe_templates(d / "templates", recipe, seed, *_scale_of(values))
    t0 = time.time()
    numbers = measure_specimens(d / "specimens", values, {k: Path(m["template"]) for k, m in temps.items()})
    point = {"recipe": recipe, "seed": seed, "values": values, "templates": temps, "numbers": numbers}
    wall = d / "wall.json"
    if not wall.is_file():
        wall.write_text(json.dumps({"specimens_s": round(time.time() - t0, 1)}) + "\n")
    point["wall"] = json.loads(wall.read_text())
    (d / "point.json").write_text(json.dumps(point, indent=1) + "\n")
    return point


def run_study(
    out: Path,
    recipes: list[str],
    seeds: list[int],
    values: dict[str, Any],
    jobs: int = 2,
    log=print,
) -> list[dict]:
    """Every recipe x seed (``packed``: seed 1 only, its shipped templates), ``jobs`` at a time."""
    out.mkdir(parents=True, exist_ok=True)
    # seed by seed, so that every recipe has its first seed measured early
    todo = [(r, s) for s in seeds for r in recipes if r != "packed" or s == seeds[0]]
    bad = [r for r in recipes if r not in RECIPES]
    if bad:
        raise ValueError(f"unknown recipe(s) {bad}: known {', '.join(RECIPES)}")

    # the templates first, here (pure Python: a worker thread would outlive a SIGTERM); then the
    # specimens, whose LIGGGHTS runs the signal handler ends
    for recipe, seed in todo:
        log(f"[structure] templates of {recipe} seed {seed}")
        recipe_templates(out / f"{recipe}_s{seed}" / "templates", recipe, seed, *_scale_of(values))

    def one(rs: tuple[str, int]) -> dict:
        p = run_point(out, rs[0], rs[1], values)
        n = p["numbers"]
        log(
            f"[structure] {rs[0]} seed {rs[1]}: tensile {n.get('tensile_max', float('nan')):.3g} Pa at "
            f"{100 * (n.get('tensile_strain_at_max') or float('nan')):.2f} %, plateau "
            f"{n.get('compression_plateau', float('nan')):.3g} Pa"
        )
        return p

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        points = list(pool.map(one, todo))
    return points


def summarise(points: list[dict]) -> dict[str, dict[str, tuple[float, float, int]]]:
    """Per recipe: each number's (mean, sample standard deviation or 0, count) over the seeds;
    the template measures too (packing and coordination of each shape)."""
    by: dict[str, list[dict]] = {}
    for p in points:
        row = dict(p["numbers"])
        for key, m in p["templates"].items():
            row[f"{key}_packing"] = m["nominal_packing_fraction"]
            row[f"{key}_support_packing"] = m["packing_fraction"]
            row[f"{key}_coordination"] = m["coordination"]
            row[f"{key}_gap"] = m["bond_gap"]
        by.setdefault(p["recipe"], []).append(row)
    out: dict[str, dict[str, tuple[float, float, int]]] = {}
    for recipe, rows in by.items():
        out[recipe] = {}
        for k in rows[0]:
            vals = [float(r[k]) for r in rows if r.get(k) is not None]
            if vals:
                sd = statistics.stdev(vals) if len(vals) > 1 else 0.0
                out[recipe][k] = (statistics.fmean(vals), sd, len(vals))
    return out
