#!/usr/bin/env bash
# The reduced-scale reproduction of the paper, end to end, on 2 cores (called by `make demo`,
# which builds LIGGGHTS and the venv first):
#   agglomerate templates -> tensile and compression tests -> bed generation ->
#   bed compression at 35 C for three loads (37 and 39 C too if the time budget allows)
#   -> effects comparison -> numbers, plots, pictures and report in results/demo/.
# Options are passed on to `python -m spdem.scenes demo` (see --help), e.g.
#   scripts/demo.sh --loads 0.5 1.4 2.8 4.7 --budget 1800
# Environment: DEMO_OUT (results/demo), DEMO_TIMEOUT (seconds, default 3600).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
OUT=${DEMO_OUT:-results/demo}
TIMEOUT=${DEMO_TIMEOUT:-3600}
[ -x build/bin/liggghts ] || { echo "demo: build/bin/liggghts is missing (make liggghts)" >&2; exit 1; }
[ -x "$PY" ] || { echo "demo: $PY is missing (make venv)" >&2; exit 1; }
mkdir -p "$OUT"
start=$(date +%s)
set +e
timeout "$TIMEOUT" "$PY" -m spdem.scenes demo --out "$OUT" --work "$OUT/runs" "$@" 2>&1 | tee "$OUT/demo.log"
rc=${PIPESTATUS[0]}
set -e
end=$(date +%s)
echo "demo: finished with exit code $rc in $((end - start)) s; results in $OUT (summary.md, report/report.md)" | tee -a "$OUT/demo.log"
exit "$rc"
