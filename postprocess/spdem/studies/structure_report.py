"""The structure study's table and pictures (spdem.studies.structure): per recipe the templates'
packing and coordination, the specimens' numbers against the paper (mean +- standard deviation
over the seeds), the radial profiles, and each recipe's first seed's curves.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from spdem.outputs.plots import _save, plot_specimen_curves, pyplot
from spdem.readers.run_outputs import read_table
from spdem.scenes.recipes import RECIPES
from spdem.studies.calibrate import score
from spdem.studies.structure import summarise
from spdem.targets import TARGETS

COLUMNS = [  # (key, heading, scale, digits)
    ("cylinder_R5_5mm_packing", "packing in R (cylinder)", 1.0, 3),
    ("cylinder_R5_5mm_support_packing", "packing in its support radius (cylinder)", 1.0, 3),
    ("cylinder_R5_5mm_coordination", "coordination (cylinder)", 1.0, 2),
    ("sphere_R7_5mm_coordination", "coordination (sphere 7.5)", 1.0, 2),
    ("cylinder_R5_5mm_gap", "bond gap (cylinder)", 1.0, 3),
    ("tensile_max", "tensile max (kPa)", 1e-3, 0),
    ("tensile_strain_at_max", "strain at max (%)", 100.0, 2),
    ("tensile_yield", "yield (kPa)", 1e-3, 0),
    ("tensile_elongation", "elongation (%)", 100.0, 2),
    ("compression_plateau", "plateau (kPa)", 1e-3, 0),
    ("compression_whole", "whole at 40 %", 1.0, 3),
]
PAPER_ROW = {t.name: t.paper for t in TARGETS} | {
    "cylinder_R5_5mm_packing": 0.5,
    "cylinder_R5_5mm_coordination": 5.26,
    "sphere_R7_5mm_coordination": 5.27,
}
TARGET_OF = {t.name: t for t in TARGETS}


def _cell(key: str, stats: tuple[float, float, int] | None, scale: float, digits: int) -> str:
    if stats is None:
        return "-"
    mean, sd, n = stats
    text = f"{mean * scale:.{digits}f}"
    if n > 1:
        text += f" +- {sd * scale:.{digits}f}"
    t = TARGET_OF.get(key)
    if t is not None:
        text += " (met)" if abs(t.error(mean)) <= 1.0 else " (missed)"
    return text


def recipe_score(stats: dict[str, tuple[float, float, int]]) -> float:
    """The calibration's score (sum of squared errors in tolerance units) of the seeds' means."""
    return score({t.name: stats[t.name][0] if t.name in stats else None for t in TARGETS})[0]


def structure_table(points: list[dict]) -> str:
    s = summarise(points)
    seeds = {r: sorted(p["seed"] for p in points if p["recipe"] == r) for r in s}
    head = "| recipe (seeds) | " + " | ".join(h for _, h, _, _ in COLUMNS) + " | score |"
    rule = "|---" * (len(COLUMNS) + 2) + "|"
    paper = (
        "| paper | "
        + " | ".join((f"{PAPER_ROW[k] * sc:.{d}f}" if k in PAPER_ROW else "") for k, _, sc, d in COLUMNS)
        + " | 0 |"
    )
    rows = [
        f"| {r} ({', '.join(map(str, seeds[r]))}) | "
        + " | ".join(_cell(k, s[r].get(k), sc, d) for k, _, sc, d in COLUMNS)
        + f" | {recipe_score(s[r]):.3g} |"
        for r in s
    ]
    return "\n".join([head, rule, paper, *rows])


def plot_profiles(points: list[dict], out: Path) -> Path:
    """Packing and coordination against r/R for the cylinder and the 7.5 mm sphere, the first
    seed of each recipe."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    first = {}
    for p in points:
        first.setdefault(p["recipe"], p)
    for col, key in enumerate(("cylinder_R5_5mm", "sphere_R7_5mm")):
        for recipe, p in first.items():
            prof = p["templates"][key]["profile"]
            x = np.asarray(prof["r_over_R"])
            axes[0, col].plot(x, prof["packing"], marker="o", label=recipe)
            axes[1, col].plot(x, prof["coordination"], marker="o", label=recipe)
        axes[0, col].set_title(key.replace("_", " ").replace("R5 5mm", "R 5.5 mm").replace("R7 5mm", "R 7.5 mm"))
        axes[0, col].set_ylabel("packing fraction (by centre, per shell)")
        axes[1, col].set_ylabel("coordination (bonds per sub-particle)")
        axes[1, col].set_xlabel("r / R (from the axis / the centre)")
        axes[0, col].axhline(0.5, color="0.4", ls="--", lw=0.8)
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    return _save(fig, out)


def write_structure_report(study: Path, out: Path | None = None) -> Path:
    """study/structure.md (table), structure_profiles.png, structure_tensile.png and
    structure_compression.png (each recipe's first seed)."""
    study = Path(study)
    out = Path(out or study)
    out.mkdir(parents=True, exist_ok=True)
    points = [json.loads(f.read_text()) for f in sorted(study.glob("*/point.json"))]  # finished so far
    if not points:
        raise FileNotFoundError(f"{study} holds no finished point (*/point.json)")
    points.sort(key=lambda p: (RECIPES.index(p["recipe"]) if p["recipe"] in RECIPES else 99, p["seed"]))
    values = points[0].get("values", {"set": "table1"})
    plot_profiles(points, out / "structure_profiles.png")
    for scene in ("tensile", "compression"):
        curves = {}
        for p in points:
            if p["recipe"] in curves:
                continue
            table = study / f"{p['recipe']}_s{p['seed']}" / "specimens" / scene / f"{scene}.txt"
            if table.is_file():
                curves[p["recipe"]] = read_table(table)
        if curves:
            plot_specimen_curves(curves, out / f"structure_{scene}.png", mode=scene)  # type: ignore[arg-type]
    md = out / "structure.md"
    md.write_text(
        f"Specimen values: {values}\n\n" + structure_table(points) + "\n\n"
        "Mean +- sample standard deviation over the seeds; (met)/(missed) against the project's "
        "acceptance band around the paper's value (spdem.targets.ACCEPTANCE); score: the calibration's "
        "(sum over the six targets of the squared error in tolerance units) of the means.\n"
    )
    return md
