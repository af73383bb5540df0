#!/usr/bin/env python3
"""Instructions per atom-step of the creep laws against the laws off (docs/performance.md).

The bonded block of benchmarks/decks/kernel_block.in (1000 sub-particles), lists rebuilt every
100 steps, callgrind's count of 350 steps less that of 150 (set-up and the first list removed),
one binary for every row; a few minutes under valgrind.

Usage: benchmarks/creep_cost.py [--binary build/bin/liggghts] [--tag TAG]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from contact_kernel import LIGGGHTS, instructions  # noqa: E402

PREAMBLE = "neigh_modify every 100 check no"
LAWS = {
    "laws off": "",
    "creep n=1 yield 0.15 e_max 2 + adhesion": (
        "bondCreepTime 1e-4 bondCreepYield 0.15 bondCreepMaxStretch 2.0 bondAdhesion on"
    ),
    "creep n=2 yield 0 e_max 0.5 + adhesion (reduced5_creep's law)": (
        "bondCreepTime 1e-4 bondCreepYield 0 bondCreepStressExponent 2 bondCreepMaxStretch 0.5 bondAdhesion on"
    ),
    "creep n=3 yield 0 e_max 0.5 + adhesion": (
        "bondCreepTime 1e-4 bondCreepYield 0 bondCreepStressExponent 3 bondCreepMaxStretch 0.5 bondAdhesion on"
    ),
}


def per_atom_step(binary: Path, extra: str, work: Path) -> float:
    """Instructions per atom-step of steps 150-350."""
    long = instructions("bond", 1000, 350, work / "long", binary, extra, PREAMBLE)
    short = instructions("bond", 1000, 150, work / "short", binary, extra, PREAMBLE)
    return (long - short) / (1000 * 200)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", type=Path, default=LIGGGHTS)
    ap.add_argument("--tag", default="", help="first column of each printed row")
    args = ap.parse_args()
    base = None
    with tempfile.TemporaryDirectory() as tmp:
        for name, extra in LAWS.items():
            per = per_atom_step(args.binary.resolve(), extra, Path(tmp) / str(len(name)))
            base = base or per
            print(f"| {args.tag} | {name} | {per:.0f} | {per / base:.2f} |", flush=True)


if __name__ == "__main__":
    main()
