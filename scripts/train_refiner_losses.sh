#!/usr/bin/env bash
# The loss ablation on the ring refiner (upsampler/include/pcdist/upsampler/ring_refiner.hpp), a learner that
# can beat interp: the refiner trained with each set loss between a patch's refined new points and the
# dropped-ring points of that patch (cd, auction emd, swd p = 1 as in the paper, swd p = 2, the debiased
# Sinkhorn divergence, hd) and with its Huber supervision to assigned true points (the upper bound).
#   scripts/train_refiner_losses.sh sweep [KITTI_DIR]   seed 0 at every learning rate of LRS, per loss
#   scripts/train_refiner_losses.sh final [KITTI_DIR]   every seed of SEEDS at the learning rate the sweep
#                                                       chose per loss on validation (WORK/lr_choice.json)
# Trains on the train split of SPLITS (KITTI 000000-000004 and simulated streets 1-7), validates on its
# validation split (KITTI 000005, streets 25-31) every epoch, keeps the best epoch by validation F@0.1 of the
# new points and stops after PATIENCE epochs without a better one. The test split is not touched here
# (scripts/which_loss.sh scores it once).
# Environment: FACTOR (default 2: the k x task, one ring in k kept; 4: the 16 -> 64 beam task),
#   JOBS (default 2), SEEDS (default "0 1 2"), LRS (default "3e-4 1e-3 3e-3"), EPOCHS (default 25),
#   PATIENCE (default 5), WORK (default results/training/refiner-losses), PCDIST (default build/cli/pcdist),
#   SPLITS (default data/splits.json), ONLY (a regex over run names).
# Per run: WORK/<mode>/<run>.pt, .pt.jsonl (learning curve), .out. A finished run (its log has a stop line) is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?usage: scripts/train_refiner_losses.sh sweep|final [KITTI_DIR]}
kitti=${2:-../shared/data/kitti}
[[ $mode == sweep || $mode == final ]] || { echo "train_refiner_losses: mode must be sweep or final, got $mode" >&2; exit 2; }
[[ -d $kitti ]] || { echo "train_refiner_losses: $kitti is not a folder of KITTI scans" >&2; exit 2; }
pcdist=${PCDIST:-build/cli/pcdist}
work=${WORK:-results/training/refiner-losses}
splits=${SPLITS:-data/splits.json}
export OMP_WAIT_POLICY=passive
mkdir -p "$work/$mode"
# name|loss arguments. Sinkhorn: the default blur 0.1 m, at most 300 iterations at the target blur after epsilon
# scaling per solve (a fixed budget, as GeomLoss's epsilon scaling uses; converging each of the three solves to
# 1e-5 costs ~10x more per step). Its learning rate is not swept (SWEEP_SINKHORN=1 sweeps it too): at a budget of
# 50 iterations no rate beat interp on validation, and a sweep at 300 costs more than every other loss together.
losses=("huber|"
  "cd|--loss cd"
  "emd|--loss emd"
  "swd-p1|--loss swd"
  "swd-p2|--loss swd --loss-option p=2"
  "sinkhorn|--loss sinkhorn --loss-option debiased=true --loss-option max_iterations=300"
  "hd|--loss hd")
runs=()
if [[ $mode == sweep ]]; then
  for spec in "${losses[@]}"; do
    [[ ${spec%%|*} == sinkhorn && ${SWEEP_SINKHORN:-0} != 1 ]] && continue
    for lr in ${LRS:-3e-4 1e-3 3e-3}; do runs+=("${spec%%|*}-lr$lr|${spec#*|} --learning-rate $lr --seed 0"); done
  done
else
  choice=$work/lr_choice.json
  [[ -f $choice ]] || { echo "train_refiner_losses: $choice not found (run the sweep, then scripts/lr_choice.py)" >&2; exit 2; }
  for spec in "${losses[@]}"; do
    name=${spec%%|*}
    # a loss the sweep did not cover trains at the refiner's default rate, 1e-3
    lr=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1])).get(sys.argv[2], {"learning_rate": 1e-3})["learning_rate"])' "$choice" "$name")
    for seed in ${SEEDS:-0 1 2}; do runs+=("$name-s$seed|${spec#*|} --learning-rate $lr --seed $seed"); done
  done
fi
printf '%s\n' "${runs[@]}" | { if [[ -n ${ONLY:-} ]]; then grep -E "^(${ONLY})\|" || true; else cat; fi; } |
  xargs -P "${JOBS:-2}" -I{} bash -c '
    name=${1%%|*}; args=${1#*|}; out=$3/$name.pt
    if grep -q "\"event\":\"stop\"" "$out.jsonl" 2>/dev/null; then echo "== $name: done" >&2; exit 0; fi
    echo "== $name: $args" >&2
    # shellcheck disable=SC2086
    if "$2" upsample train --model ring --data "kitti:$4+sim:7" --splits "$5" --train-split train --val-split validation \
        --epochs "$6" --patience "$7" --factor "$8" --threads 1 --out "$out" $args > "$3/$name.out" 2>&1; then
      tail -1 "$3/$name.out" >&2
    else
      echo "== $name FAILED (see $3/$name.out)" >&2
    fi' _ {} "$pcdist" "$work/$mode" "$kitti" "$splits" "${EPOCHS:-25}" "${PATIENCE:-5}" "${FACTOR:-2}"
echo "== train_refiner_losses $mode: runs in $work/$mode"
