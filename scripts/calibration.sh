#!/usr/bin/env bash
# The metric calibration table (part of the README's main job): every metric on known corruptions of held-out
# ground-truth scans -> results/calibration.{json,md,csv}, plots/calibration.{png,svg}.
#   scripts/calibration.sh [KITTI_DIR]   real scans 000006 and 000007 (held out from every training run)
#   scripts/calibration.sh               two simulated HDL-64E-like scans (seeds 101, 102; not used in training)
# Environment: PCDIST_BUILD_DIR, PATCHES (default 2 per scan).
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist
export OMP_WAIT_POLICY=passive
start=$(date +%s)
if [[ $# -ge 1 && -n $1 ]]; then
  scans=("$1/000006.bin" "$1/000007.bin")
  for s in "${scans[@]}"; do [[ -f $s ]] || { echo "calibration: $s not found" >&2; exit 2; }; done
  what="bash scripts/calibration.sh $1"
else
  mkdir -p build/calibration
  scans=()
  for seed in 101 102; do
    "$pcdist" simulate --sensor hdl64 --seed "$seed" --out "build/calibration/sim_$seed.ply" >/dev/null
    scans+=("build/calibration/sim_$seed.ply")
  done
  what="bash scripts/calibration.sh"
fi
"$pcdist" calibrate "${scans[@]}" --patches "${PATCHES:-2}" --out results/calibration.json
/usr/bin/python3 scripts/calibration_table.py results/calibration.json --command "$what" \
  --md results/calibration.md --csv results/calibration.csv
if command -v gnuplot >/dev/null; then gnuplot plots/calibration.gp && echo "== wrote plots/calibration.{png,svg}"; fi
echo "== calibration took $(( $(date +%s) - start )) s"
