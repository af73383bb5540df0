#!/usr/bin/env python3
"""Table of the validation runs (scripts/validate.sh) beside the paper's numbers.

Reads every run directory below the given folder that holds a `tensile.txt` or a
`compression.txt` table (written by the scene decks), and prints Markdown: maximum
stress and the strain there, yield stress (end of linearity, 5 % below the initial
line), elongation at failure (stress below 10 % of the maximum after the peak),
compression plateau (mean stress over 20-40 % strain), broken bonds, and the
coordination number at the start.

Usage: benchmarks/summarise_validation.py RESULTS_DIR
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from spdem import quantities as q
from spdem.scenes.analysis import read_table

PAPER = {"tensile_max": 4.9e5, "tensile_strain": 0.030, "tensile_yield": 1.4e5, "elongation": 0.06,
         "plateau": 5.5e5}


def tensile_row(name: str, t: dict[str, np.ndarray], wall: str) -> str:
    e, s = t["strain"], t["stress"]
    smax, emax = q.max_stress(e, s)
    y = q.yield_stress(e, s, method="deviation")
    el = q.elongation_at_failure(e, s)
    z = 2 * t["intact"][0] / t["atoms"][0]
    return (f"| {name} | {t['atoms'][0]:.0f} | {z:.2f} | {y.stress if y else float('nan'):.3g} | {smax:.3g} "
            f"({smax / PAPER['tensile_max'] - 1:+.0%}) | {100 * emax:.2f} | "
            f"{'-' if el is None else f'{100 * el:.1f}'} | {t['broken'][-1]:.0f} | {wall} |")


def compression_row(name: str, t: dict[str, np.ndarray], wall: str) -> str:
    e, s = t["strain"], t["stress"]
    plateau = q.plateau_stress(e, s, 0.2, 0.4) if e.max() >= 0.4 else float("nan")
    z = 2 * t["intact"][0] / t["atoms"][0]
    return (f"| {name} | {t['atoms'][0]:.0f} | {z:.2f} | {plateau:.3g} ({plateau / PAPER['plateau'] - 1:+.0%}) | "
            f"{100 * e.max():.0f} | {t['broken'][-1]:.0f} | {t['broken'][-1] / t['atoms'][0]:.3f} | {wall} |")


def wall_time(run: Path) -> str:
    done = run / "done.json"
    if done.exists():
        info = json.loads(done.read_text())
        for key in ("wall_time", "wall", "seconds"):
            if key in info:
                return f"{float(info[key]):.0f} s"
    return "-"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", type=Path)
    args = ap.parse_args()
    tens, comp = [], []
    for run in sorted(p for p in args.results.iterdir() if p.is_dir()):
        if (run / "tensile.txt").exists():
            tens.append(tensile_row(run.name, read_table(run / "tensile.txt"), wall_time(run)))
        if (run / "compression.txt").exists():
            comp.append(compression_row(run.name, read_table(run / "compression.txt"), wall_time(run)))
    print("## Tensile\n")
    print("| run | sub-particles | coordination | yield (Pa) | max stress (Pa) (vs 4.9e5) | strain at max (%) "
          "| elongation at failure (%) | broken bonds | wall |")
    print("|---|---|---|---|---|---|---|---|---|")
    print(f"| paper | 5250 | 5.26 | 1.4e5 | 4.9e5 | 3.0 | about 6 | progressive | - |")
    print("\n".join(tens))
    print("\n## Compression\n")
    print("| run | sub-particles | coordination | plateau (Pa) (vs 5.5e5) | max strain (%) | broken bonds "
          "| broken per particle | wall |")
    print("|---|---|---|---|---|---|---|---|")
    print("| paper | 1268 | 5.27 | 5.5e5 | 40 | few | small | - |")
    print("\n".join(comp))


if __name__ == "__main__":
    main()
