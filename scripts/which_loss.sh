#!/usr/bin/env bash
# Scores the loss ablation once on every test set and writes results/which_loss.{md,json}:
#   scripts/which_loss.sh KITTI_DIR [MODELS_DIR]     (MODELS_DIR default results/training/refiner-losses/final)
# The test sets (kitti, hdl64, waymo64, hdl32) are those of SPLITS (default data/splits.json), made by
# scripts/test_sets.sh: each scan decimated to one ring in FACTOR (default 2: its even rings). Duplicate and interp (`pcdist upsample baseline`) and every
# MODELS_DIR/<run>.pt (`pcdist upsample run`) upsample it; `pcdist evaluate` scores each method on each set
# (whole scans, its defaults). Writes WORK/eval/<set>/<method>.json, copies the training logs to OUT/logs/ (and
# the learning-rate sweep's choice and logs, when MODELS_DIR/../lr_choice.json exists, to OUT/sweep/),
# then scripts/which_loss_table.py writes OUT.md and OUT.json (and, for the default OUT,
# scripts/which_loss_curves.py plots/which_loss_curves.png).
# Environment: FACTOR (default 2; the models must be trained for it), RANGE_IMAGES=sensor (score range images on
#   each set's sensor grid, `pcdist evaluate --range-image`: kitti = TULIP's 64 x 1024, else the simulated sensor's;
#   default: evaluate's 64 x 2048), PCDIST_BUILD_DIR (default build), SPLITS, JOBS (default 2), WORK (default build/which-loss),
#   OUT (default results/which_loss), REUSE=1 (keep the evaluations in WORK/eval newer than their model).
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: scripts/which_loss.sh KITTI_DIR [MODELS_DIR]"
kitti=${1:?$usage}
models=${2:-results/training/refiner-losses/final}
[[ -d $kitti ]] || { echo "which_loss: $kitti is not a folder of KITTI scans" >&2; exit 2; }
compgen -G "$models/*.pt" >/dev/null || { echo "which_loss: no models (*.pt) in $models" >&2; exit 2; }
pcdist=$(realpath "${PCDIST_BUILD_DIR:-build}/cli/pcdist")
splits=${SPLITS:-data/splits.json}
work=${WORK:-build/which-loss}
out=${OUT:-results/which_loss}
export OMP_WAIT_POLICY=passive
start=$(date +%s)
[[ ${REUSE:-0} == 1 ]] || rm -rf "$work/eval" "$work/pred"
mkdir -p "$work/eval" "$work/pred"
sets=$(SPLITS=$splits SCANS_PER_SET=0 NATIVE_PATCHES=0 bash scripts/test_sets.sh "$kitti" "$work/data")
methods=(duplicate interp)
for f in "$models"/*.pt; do methods+=("$(basename "$f" .pt)"); done
for set in $sets; do for m in "${methods[@]}"; do echo "$set $m"; done; done |
  xargs -P "${JOBS:-2}" -I{} bash -c '
    set -euo pipefail
    read -r set m <<<"$1"
    pcdist=$2 work=$3 models=$4 factor=$5 grid=()
    [[ $6 == sensor ]] && grid=(--range-image "$set")
    pred=$work/pred/$set/$m
    ev=$work/eval/$set/$m.json
    if [[ ${REUSE:-0} == 1 && -f $ev ]] && [[ ! -f $models/$m.pt || $ev -nt $models/$m.pt ]]; then exit 0; fi
    mkdir -p "$pred" "$work/eval/$set"
    for low in "$work/data/$set/low"/*; do
      case $m in
        duplicate|interp) "$pcdist" upsample baseline --method "$m" --factor "$factor" "$low" "$pred/$(basename "$low")" >/dev/null 2>&1 ;;
        *) "$pcdist" upsample run --model "$models/$m.pt" --threads 1 "$low" "$pred/$(basename "$low")" >/dev/null 2>&1 ;;
      esac
    done
    "$pcdist" evaluate --pred-dir "$pred" --gt-dir "$work/data/$set/gt" --low-dir "$work/data/$set/low" --label "$m" \
      --factor "$factor" "${grid[@]}" --threads 1 --progress --format json --out "$ev" 2>/dev/null
    echo "which_loss: $set $m scored" >&2' _ {} "$pcdist" "$work" "$models" "${FACTOR:-2}" "${RANGE_IMAGES:-}"
rm -rf "$out/logs" && mkdir -p "$out/logs"
cp "$models"/*.pt.jsonl "$out/logs/"
# the learning-rate sweep the runs were chosen by (train_refiner_losses.sh keeps it beside final/)
sweep=$(dirname "$(realpath "$models")")
if [[ -f $sweep/lr_choice.json ]]; then
  rm -rf "$out/sweep" && mkdir -p "$out/sweep"
  cp "$sweep/lr_choice.json" "$out/sweep/"
  cp "$sweep"/sweep/*.pt.jsonl "$out/sweep/" 2>/dev/null || true
fi
/usr/bin/python3 scripts/which_loss_table.py --evals "$work/eval" --logs "$out/logs" \
  --command "${COMMAND:-bash scripts/which_loss.sh $kitti $models}" --factor "${FACTOR:-2}" --range-images "${RANGE_IMAGES:-default}" \
  --out "$out.md" --json "$out.json"
[[ $out == results/which_loss ]] && /usr/bin/python3 scripts/which_loss_curves.py "$out/logs" --out plots/which_loss_curves.png
echo "== which_loss took $(( $(date +%s) - start )) s"
