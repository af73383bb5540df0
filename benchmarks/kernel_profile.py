#!/usr/bin/env python3
"""Where hooke/bond's instructions go: a profile by function of the BPM comparison's specimen
(benchmarks/decks/lattice_tensile.liggghts, 5680 sub-particles, 15,540 bonds; see bpm_compare.py).

Two callgrind runs of different length; each function's own (exclusive) instructions in the
longer less those in the shorter, per atom-step: set-up and the first neighbour list drop out.
The functions are listed by cost, with their share of the total, and grouped by where they
live (the bond law in plugin/, LIGGGHTS' pair loop and contact history, neighbour lists,
integration, the rest).

Usage: benchmarks/kernel_profile.py [--steps 100 300] [--model bond|stock] [--out FILE.md]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bpm_compare import command, natoms, run, workdir  # noqa: E402

# function-name patterns -> group (first match wins)
GROUPS = [
    (r"NormalModel<\d+>::", "hooke/bond's law (plugin/: pair_force, separated_geometry)"),
    (
        r"Granular|PairGran|ContactHistory|CollisionData|contact_history|surfacesIntersect|SurfaceModel",
        "pair loop, contact history",
    ),
    (r"Neigh|NPair|NBin|NStencil|bin_atoms|half_", "neighbour lists"),
    (r"FixNVESphere|FixMove|initial_integrate|final_integrate|Verlet", "integration (and the end layers' move)"),
    (r"Comm|Irregular|pack_|unpack_|reverse_comm|forward_comm", "communication (ghost atoms, one rank)"),
    (
        r"memset|memcpy|memmove|__libc|malloc|free|operator new|operator delete",
        "C library (zeroing the force arrays, copies)",
    ),
    (r"sqrt|exp|pow|log|__ieee754", "libm"),
]


def per_function(cg_out: Path) -> dict[str, int]:
    """Each function's exclusive instruction count (callgrind_annotate, no inclusive sums)."""
    text = subprocess.run(
        ["callgrind_annotate", "--inclusive=no", "--threshold=100", str(cg_out)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    out: dict[str, int] = {}
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+)\s+(?:\([^)]*\)\s+)?(.+?)\s*$", line)
        if not m or ":" not in m.group(2):
            continue
        name = m.group(2).split(":", 1)[1].strip()
        name = re.sub(r"\s*\[[^\]]*\]$", "", name)  # the object file
        out[name] = out.get(name, 0) + int(m.group(1).replace(",", ""))
    return out


def group_of(name: str) -> str:
    for pattern, group in GROUPS:
        if re.search(pattern, name):
            return group
    return "other"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, nargs=2, default=[100, 300], help="the two run lengths")
    ap.add_argument("--model", choices=["bond", "stock"], default="bond")
    ap.add_argument("--top", type=int, default=15)
    ap.add_argument("--out", type=Path, help="write the Markdown tables here")
    args = ap.parse_args()
    counts = []
    with tempfile.TemporaryDirectory() as tmp:
        for s in args.steps:
            d = workdir(Path(tmp), f"{args.model}{s}")
            out = run(command(args.model, {"steps": s, "every": s}), d, valgrind=True)
            counts.append(per_function(d / "cg.out"))
            n = natoms(out)
    scale = n * (args.steps[1] - args.steps[0])
    diff = {k: (counts[1].get(k, 0) - counts[0].get(k, 0)) / scale for k in set(counts[0]) | set(counts[1])}
    total = sum(diff.values())
    ranked = sorted(((v, k) for k, v in diff.items() if v > 0), reverse=True)
    groups: dict[str, float] = {}
    for v, k in ranked:
        groups[group_of(k)] = groups.get(group_of(k), 0.0) + v
    lines = [
        f"Model `{args.model}`, {n} sub-particles, callgrind's count of {args.steps[1]} steps less that of "
        f"{args.steps[0]}: **{total:.0f} instructions per atom-step** (`benchmarks/kernel_profile.py`).",
        "",
        "| where | instructions per atom-step | share |",
        "|---|---|---|",
        *(f"| {g} | {v:.0f} | {100 * v / total:.1f} % |" for g, v in sorted(groups.items(), key=lambda x: -x[1])),
        "",
        "| function | instructions per atom-step | share |",
        "|---|---|---|",
        *(f"| `{k[:110]}` | {v:.0f} | {100 * v / total:.1f} % |" for v, k in ranked[: args.top]),
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
