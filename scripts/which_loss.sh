#!/usr/bin/env bash
# Scores the loss ablations once on every test set and writes results/which_loss.{md,json}:
#   scripts/which_loss.sh KITTI_DIR [MODELS_DIR]     (MODELS_DIR default results/training/refiner-losses/final)
# Learners: the ring refiner, MODELS_DIR/<loss>-s<seed>.pt, and the patch networks of the loss study,
# NETWORKS/<paper|reference>-<loss>-s<seed>.pt (default results/training/network-losses/final; those whose
# training reached its planned epochs; NETWORKS= leaves them out; 2x task only).
# The test sets (kitti, hdl64, waymo64, hdl32) are those of SPLITS (default data/splits.json), made by
# scripts/test_sets.sh: each scan decimated to one ring in FACTOR (default 2: its even rings). Duplicate and interp
# (`pcdist upsample baseline`) and every model (`pcdist upsample run`) upsample it; `pcdist evaluate` scores each
# method on each set (whole scans, its defaults) into WORK/eval/<set>/<method>.json. scripts/which_loss_table.py
# checks the training logs before the scoring (every run finished, the same seeds for every loss of a learner) and
# writes OUT.md and OUT.json after it; only then do the logs replace OUT/logs/ (and the learning-rate sweeps'
# choices and logs, where a sweep/ folder is beside the model folder, OUT/sweep/ and OUT/sweep/networks/). For the
# default OUT, scripts/which_loss_curves.py draws plots/which_loss_curves.png and, per patch network,
# plots/which_loss_curves_<learner>.png.
# Environment: FACTOR (default 2; the models must be trained for it), RANGE_IMAGES=sensor (score range images on
#   each set's sensor grid, `pcdist evaluate --range-image`: kitti = TULIP's 64 x 1024, else the simulated sensor's;
#   default: evaluate's 64 x 2048), PCDIST_BUILD_DIR (default build), SPLITS, JOBS (default 2), WORK (default build/which-loss),
#   NETWORKS, OUT (default results/which_loss), REUSE=1 (keep the evaluations in WORK/eval newer than their model).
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
networks=${NETWORKS-results/training/network-losses/final}
[[ ${FACTOR:-2} == 2 ]] || networks=  # the patch networks do the 2x task only
methods=(duplicate interp)
rm -rf "$work/models" && mkdir -p "$work/models"
add() {  # add MODEL.pt as a method of its own name
  ln -s "$(realpath "$1")" "$work/models/$(basename "$1")"
  methods+=("$(basename "$1" .pt)")
}
for f in "$models"/*.pt; do add "$f"; done
if [[ -n $networks ]]; then
  for f in "$networks"/{paper,reference}-*-s[0-9]*.pt; do
    [[ -f $f && -f $f.jsonl ]] || continue
    if /usr/bin/python3 scripts/table_support.py finished "$f.jsonl"; then add "$f"; else echo "which_loss: $f is unfinished: left out" >&2; fi
  done
fi
# the training logs, checked before hours of scoring (every run finished, the same seeds for every loss of a learner)
rm -rf "$work/logs" && mkdir -p "$work/logs"
for m in "${methods[@]:2}"; do cp "$(realpath "$work/models/$m.pt").jsonl" "$work/logs/$m.pt.jsonl"; done
table=(/usr/bin/python3 scripts/which_loss_table.py --evals "$work/eval" --logs "$work/logs"
  --command "${COMMAND:-bash scripts/which_loss.sh $kitti $models}" --factor "${FACTOR:-2}" --range-images "${RANGE_IMAGES:-default}"
  --out "$out.md" --json "$out.json")
"${table[@]}" --check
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
    echo "which_loss: $set $m scored" >&2' _ {} "$pcdist" "$work" "$work/models" "${FACTOR:-2}" "${RANGE_IMAGES:-}"
"${table[@]}"
# the table is written: its logs and sweeps replace the committed ones
rm -rf "$out/logs" && mkdir -p "$out" && cp -r "$work/logs" "$out/logs"
# the learning-rate sweeps the runs were chosen by (the training scripts keep them beside final/): the refiner's in
# OUT/sweep, the patch networks' in OUT/sweep/networks; a sweep that is not here (only its choice) stays as committed
copy_sweep() {  # copy_sweep FINAL_DIR DEST
  local sweep
  sweep=$(dirname "$(realpath "$1")")
  if [[ -f $sweep/lr_choice.json ]] && compgen -G "$sweep/sweep/*.pt.jsonl" >/dev/null; then
    rm -rf "$2" && mkdir -p "$2"
    cp "$sweep/lr_choice.json" "$sweep"/sweep/*.pt.jsonl "$2/"
  fi
}
copy_sweep "$models" "$out/sweep"
if [[ -n $networks && -d $networks ]]; then copy_sweep "$networks" "$out/sweep/networks"; fi
if [[ $out == results/which_loss ]]; then
  for learner in ring paper reference; do
    if [[ $learner == ring ]] || compgen -G "$out/logs/$learner-*.pt.jsonl" >/dev/null; then
      /usr/bin/python3 scripts/which_loss_curves.py "$out/logs" --learner "$learner"
    fi
  done
fi
echo "== which_loss took $(( $(date +%s) - start )) s"
