#!/usr/bin/env bash
# The comparison study, scored on every test set by two protocols, and its table (scripts/comparison_study_table.py):
#   scripts/comparison.sh KITTI_DIR [MODELS_DIR]     (MODELS_DIR default results/training/comparison)
# Methods: duplicate and interp (`pcdist upsample baseline`); every run of scripts/train_comparison.sh in MODELS_DIR
# that reached its planned epochs (<network>-<base>-<features>-s<seed>: ours, punet, 3pu, pugan); and the ring
# refiner, trained with the loss the loss study chose on validation (results/which_loss.json), as ring-<loss>-s<seed>
# from REFINERS (default results/training/refiner-losses/final); and the loss study on the patch networks,
# <paper|reference>-<loss>-s<seed> from LOSSES (default results/training/network-losses/final: scripts/train_network_losses.sh).
# Test sets (SETS, default "kitti hdl64 waymo64"): scripts/test_sets.sh, the 2x task (even rings kept), the first
# SCANS_PER_SET (default 20) scans of each: 2 KITTI, 20 HDL-64E and 20 Waymo-like streets (about 50 methods x 42 scans
# x 2 protocols is some 4 CPU-hours).
# Protocols, reported separately:
#   whole   each method upsamples the whole low-resolution scan (a patch network tiles it: overlapping
#           patches, each output point kept from one patch; inference.hpp), scored with `pcdist evaluate`
#   native  the scan cut into non-overlapping patches of PATCH (default 4096) low points, about 2 PATCH
#           ground-truth points (`pcdist partition`: every point goes to the patch of its nearest low point). A patch
#           network runs on each 1024-point tile of a patch alone, as in training (`upsample run --native-patches`);
#           duplicate, interp and the ring refiner upsample the whole scan and their output is cut the same way.
#           Each patch is scored as a scan of its own; the patches of a scan are nested in it (scene intervals).
# Writes WORK/eval/<set>/<method>{,_native}.json, OUT/logs/ (the training logs), OUT.md and OUT.json.
# Environment: PCDIST_BUILD_DIR (default build), SPLITS, SETS, PATCH, SCANS_PER_SET (0: every scan of each set), JOBS (default 2), WORK (default build/comparison-scores), OUT (default results/comparison_study),
#   ONLY (a regex over method names), REUSE=1 (keep the evaluations in WORK/eval newer than their model).
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: scripts/comparison.sh KITTI_DIR [MODELS_DIR]"
kitti=${1:?$usage}
models=${2:-results/training/comparison}
[[ -d $kitti ]] || { echo "comparison: $kitti is not a folder of KITTI scans" >&2; exit 2; }
build=${PCDIST_BUILD_DIR:-build}
pcdist=$(realpath "$build/cli/pcdist")
work=${WORK:-build/comparison-scores}
out=${OUT:-results/comparison_study}
patch=${PATCH:-4096}
refiners=${REFINERS:-results/training/refiner-losses/final}
loss_study=${LOSSES:-results/training/network-losses/final}
export OMP_WAIT_POLICY=passive OPENBLAS_NUM_THREADS=1
start=$(date +%s)
# shellcheck disable=SC2086
sets=$(NATIVE_PATCHES=$patch SCANS_PER_SET=${SCANS_PER_SET:-20} bash scripts/test_sets.sh "$kitti" "$work/data" ${SETS:-kitti hdl64 waymo64})
rm -rf "$work/models" "$out/logs" && mkdir -p "$work/models" "$work/eval" "$out/logs"
# evaluations of another selection (sets, scans, patch size) are no use to REUSE
selection="sets $(echo $sets) scans ${SCANS_PER_SET:-20} patch $patch splits $(cksum < "${SPLITS:-data/splits.json}")"
if [[ ${REUSE:-0} != 1 || $(cat "$work/eval/selection" 2>/dev/null) != "$selection" ]]; then
  rm -rf "$work/eval" "$work/pred" && mkdir -p "$work/eval"
fi
echo "$selection" > "$work/eval/selection"
methods=(duplicate interp)
add() {  # add MODEL.pt as method NAME when its training reached its planned epochs
  local src=$1 name=$2
  [[ -f $src && -f $src.jsonl ]] || return 0
  [[ -z ${ONLY:-} ]] || [[ $name =~ ^(${ONLY})$ ]] || return 0
  if ! /usr/bin/python3 scripts/table_support.py finished "$src.jsonl"; then
    echo "comparison: $src has not reached its planned epochs: left out" >&2; return 0
  fi
  ln -s "$(realpath "$src")" "$work/models/$name.pt"
  cp "$src.jsonl" "$out/logs/$name.pt.jsonl"
  methods+=("$name")
}
for f in "$models"/{ours,punet,3pu,pugan}-*-s[0-9]*.pt; do add "$f" "$(basename "$f" .pt)"; done
for f in "$loss_study"/{paper,reference}-*-s[0-9]*.pt; do add "$f" "$(basename "$f" .pt)"; done
loss=$(/usr/bin/python3 -c 'import json; print(json.load(open("results/which_loss.json"))["best_set_loss_on_validation"])')
for f in "$refiners/$loss"-s[0-9]*.pt; do add "$f" "ring-$(basename "$f" .pt)"; done
echo "comparison: ${#methods[@]} methods on $(echo $sets | wc -w) test sets" >&2
for set in $sets; do for m in "${methods[@]}"; do echo "$set $m"; done; done |
  xargs -P "${JOBS:-2}" -I{} bash -c '
    set -euo pipefail
    read -r set m <<<"$1"
    pcdist=$2 work=$3 patch=$4
    data=$work/data/$set model=$work/models/$m.pt
    ev=$work/eval/$set/$m.json ev_native=$work/eval/$set/${m}_native.json
    if [[ ${REUSE:-0} == 1 && -f $ev && -f $ev_native ]] && [[ ! -e $model || $ev -nt $model ]]; then exit 0; fi
    pred=$work/pred/$set/$m native=$work/pred/$set/${m}_native
    rm -rf "$pred" "$native" && mkdir -p "$pred" "$native" "$work/eval/$set"
    for low in "$data/low"/*; do
      scan=$(basename "$low")
      case $m in
        duplicate|interp) "$pcdist" upsample baseline --method "$m" "$low" "$pred/$scan" >/dev/null ;;
        *) "$pcdist" upsample run --model "$model" --threads 1 "$low" "$pred/$scan" >/dev/null ;;
      esac
      case $m in
        duplicate|interp|ring-*) "$pcdist" partition "$low" "$pred/$scan" --points "$patch" --out "$native" >/dev/null ;;
        *) "$pcdist" upsample run --model "$model" --threads 1 --native-patches "$patch" "$low" "$native" >/dev/null ;;
      esac
    done
    "$pcdist" evaluate --pred-dir "$pred" --gt-dir "$data/gt" --low-dir "$data/low" --label "$m" --threads 1 --format json --out "$ev"
    "$pcdist" evaluate --pred-dir "$native" --gt-dir "$data/gt_native" --low-dir "$data/low_native" --label "$m" --threads 1 \
      --format json --out "$ev_native"
    echo "comparison: $set $m scored" >&2' _ {} "$pcdist" "$work" "$patch"
for f in "$work"/eval/*/*.json; do  # REUSE=1 may have kept the evaluation of a method not scored this time
  m=$(basename "$f" .json); m=${m%_native}
  [[ " ${methods[*]} " == *" $m "* ]] || rm -f "$f"
done
/usr/bin/python3 scripts/comparison_study_table.py --evals "$work/eval" --logs "$out/logs" --patch "$patch" \
  --command "${COMMAND:-bash scripts/comparison.sh $kitti $models}" --out "$out.md" --json "$out.json"
echo "== comparison took $(( $(date +%s) - start )) s"
