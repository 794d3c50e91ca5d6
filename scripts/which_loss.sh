#!/usr/bin/env bash
# Scores the loss ablation once on every test set and writes results/which_loss.{md,json}:
#   scripts/which_loss.sh KITTI_DIR [MODELS_DIR]     (MODELS_DIR default build/refiner-losses/final)
# Test sets, by name from SPLITS (default data/splits.json), never used for a choice:
#   kitti    the KITTI test split (000006, 000007: front-camera crops), rings from the firing order
#   hdl64    simulated HDL-64E streets of the simulated test split (seeds 1001-1060)
#   waymo64  simulated Waymo-like 64-beam streets (2001-2020), a sensor the learners never trained on
#   hdl32    simulated 32-beam HDL-32E-like streets (3001-3020), another one
#   The simulated scans are cropped like the KITTI samples (`pcdist simulate --crop-kitti`), ring ids in a
#   ring column (.ply).
# Each scan is decimated to one ring in FACTOR (default 2: its even rings); duplicate and interp (`pcdist upsample baseline`) and every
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
models=${2:-build/refiner-losses/final}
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
# the test scans: name<TAB>set<TAB>how (kitti NAME | sensor SEED)
mapfile -t scans < <(/usr/bin/python3 - "$splits" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for name in s["kitti"]["test"]:
    print(f"{name}\tkitti\tkitti {name}")
for sensor, parts in s["simulated"].items():
    t = parts.get("test")
    if t:
        for seed in range(t["first_seed"], t["first_seed"] + t["count"]):
            print(f"{sensor}-{seed}\t{sensor}\t{sensor} {seed}")
PY
)
((${#scans[@]} > 0)) || { echo "which_loss: $splits lists no test scans" >&2; exit 2; }
for row in "${scans[@]}"; do
  IFS=$'\t' read -r name set how <<<"$row"
  mkdir -p "$work/data/$set/gt" "$work/data/$set/low"
  read -r kind arg <<<"$how"
  if [[ $kind == kitti ]]; then
    gt=$work/data/$set/gt/$name.bin low=$work/data/$set/low/$name.bin
    [[ -f $kitti/$name.bin ]] || { echo "which_loss: $kitti/$name.bin not found" >&2; exit 2; }
    ln -sf "$(realpath "$kitti/$name.bin")" "$gt"
  else
    gt=$work/data/$set/gt/$name.ply low=$work/data/$set/low/$name.ply
    [[ -f $gt ]] || "$pcdist" simulate --sensor "$kind" --seed "$arg" --crop-kitti --out "$gt" >/dev/null
  fi
  [[ -f $low ]] || "$pcdist" decimate "$gt" "$low" --keep even --factor "${FACTOR:-2}" >/dev/null
done
sets=$(printf '%s\n' "${scans[@]}" | cut -f2 | sort -u)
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
