#!/usr/bin/env bash
# make validate: the long validation runs of docs/validation.md (not part of the suite).
#   1. tensile test at the paper's scale, K_T/K_N = 2/7 (default) and 0.1 (calibrated)
#   2. tensile at the reduced scale for the same two K_T, and two rolling stiffnesses
#   3. compression at the paper's scale
#   4. hard cases at full scale: the paper-scale tensile at the stability limit and at
#      ten times the pulling speed
# Results: results/validate/<case>/ (run directories) and results/validate/summary.md.
# Each run directory is resumable: a finished run is skipped on the next call.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
PY=.venv/bin/python
OUT=${VALIDATE_OUT:-results/validate}
mkdir -p "$OUT"
run() {  # name scene params...
  local name=$1 scene=$2; shift 2
  local sets=(); for p in "$@"; do sets+=(--set "$p"); done
  if [ -f "$OUT/$name/done.json" ]; then echo "[validate] $name: done before, skipped"; return; fi
  echo "[validate] $name: $scene $*"
  $PY -m spdem.scenes render "$scene" --out "$OUT/$name" "${sets[@]}" --run --np "${NP:-1}" --timeout 20000 \
    || echo "[validate] $name FAILED (see $OUT/$name/run.out)"
}
run tensile_paper_kt2_7   tensile scale=paper strain_max=0.08
run tensile_paper_kt0.1   tensile scale=paper kt_ratio=0.1 strain_max=0.08
for kt in 0.285714 0.1; do for rf in 0.25 0.02; do
  run "tensile_reduced_kt${kt}_rf${rf}" tensile kt_ratio=$kt rolling_factor=$rf twisting_factor=$rf strain_max=0.08
done; done
run compression_paper     compression scale=paper
run hard_tensile_paper_dtcrit tensile scale=paper kt_ratio=0.1 dt_factor=0.299 strain_max=0.05
run hard_tensile_paper_10x    tensile scale=paper kt_ratio=0.1 pull_speed=1.0 strain_max=0.05
$PY benchmarks/summarise_validation.py "$OUT" > "$OUT/summary.md"
cat "$OUT/summary.md"
