#!/usr/bin/env bash
# The loss ablation (part of the README's main job): trains the reference upsampler (config quick) with
# cd, emd and swd — same seed, data and budget — evaluates each on held-out patches and writes
# results/ablation.json, results/ablation.md, results/ablation_views/ and plots/ablation.png
# (SEED other than 0: results/ablation_seed<SEED>.{json,md} only).
#   scripts/ablation.sh [KITTI_DIR]   real scans: trains on frames 000000-000005, evaluates on 000006-000007
#   scripts/ablation.sh               simulated scans (8 streets, 2 held out)
# Environment: SEED (default 0), EPOCHS (default: the quick configuration's), PCDIST_BUILD_DIR.
# Models and logs go to build/ablation-<data>-seed<SEED>/ (an interrupted run resumes there).
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist
seed=${SEED:-0}
if [[ $# -ge 1 && -n $1 ]]; then
  [[ -f $1/000000.bin ]] || { echo "ablation: $1 has no KITTI scans (000000.bin ...)" >&2; exit 2; }
  data="kitti:$1"; tag=kitti
else
  data=sim; tag=sim
fi
extra=()
[[ -n ${EPOCHS:-} ]] && extra+=(--epochs "$EPOCHS")
export OMP_WAIT_POLICY=passive
start=$(date +%s)
# seed 0 is the README's table, views and figure; other seeds write results/ablation_seed<SEED>.{json,md}
if [[ $seed == 0 ]]; then
  json=results/ablation.json md=results/ablation.md views=(--views results/ablation_views)
else
  json=results/ablation_seed$seed.json md=results/ablation_seed$seed.md
  views=(--views "build/ablation-$tag-seed$seed/views")  # scratch: the README's views are seed 0's
fi
"$pcdist" upsample ablation --data "$data" --seed "$seed" "${extra[@]}" \
  --work "build/ablation-$tag-seed$seed" --json "$json" --md "$md" "${views[@]}"
if [[ $seed != 0 ]]; then
  echo "== ablation took $(( $(date +%s) - start )) s; wrote $json $md"
  exit 0
fi
if command -v gnuplot >/dev/null; then
  gnuplot plots/ablation.gp && echo "== wrote plots/ablation.png"
else
  echo "ablation: gnuplot not found, plots/ablation.png not drawn" >&2
fi
echo "== ablation took $(( $(date +%s) - start )) s; wrote results/ablation.json results/ablation.md"
