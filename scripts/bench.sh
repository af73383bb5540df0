#!/usr/bin/env bash
# make bench: regenerate the performance numbers in docs/perf/ (docs/performance.md
# quotes them). Benchmarks, not tests: ratios measured in one run on this machine.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
py=.venv/bin/python
mkdir -p docs/perf
echo "[bench] 1/3 hooke/bond vs stock hooke/stiffness (5k, 20k sub-particles)"
$py benchmarks/contact_kernel.py --sizes 5000 20000 --repeat 3 --out docs/perf/contact_kernel.md
echo "[bench] 2/3 hooke/bond vs LAMMPS bpm/rotational (lattice cylinder, 5680 sub-particles)"
$py benchmarks/bpm_compare.py --repeat 3 --out-dir docs/perf
echo "[bench] 3/3 scaling: ranks, size, memory"
$py benchmarks/scaling.py --out docs/perf/scaling.md
echo "[bench] done: docs/perf/"
