#!/usr/bin/env bash
# The loss ablation on patch networks: the paper's network (the reference network on the paper's input: base
# duplicate, xyz) and the reference network as configured (base interp, sensor features), each trained with CD,
# auction EMD and SWD (p = 1, the paper's), at the comparison's budget (config `reference`, EPOCHS epochs of 72
# steps; scripts/train_comparison.sh runs them).
#   scripts/train_network_losses.sh sweep [KITTI_DIR]   seed 0 at every learning rate of LRS, per network and loss
#   scripts/train_network_losses.sh final [KITTI_DIR]   seeds 1, 2 at the rate the sweep chose on validation
#                                                       (scripts/lr_choice.py WORK: WORK/lr_choice.json); seed 0 is
#                                                       the sweep's run at that rate (linked, not trained again)
# Trained on the train split of SPLITS, validated on its validation split every epoch; the rate is chosen by the
# last epoch's validation F@0.1. Run names: <paper|reference>-<loss>-lr<rate> (sweep), <paper|reference>-<loss>-s<seed>.
# Environment: LRS (default "3e-4 1e-3 3e-3"), EPOCHS (default 24), JOBS, PCDIST, SPLITS, ONLY (as train_comparison.sh),
#   WORK (default results/training/network-losses).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?usage: scripts/train_network_losses.sh sweep|final [KITTI_DIR]}
kitti=${2:-../shared/data/kitti}
[[ $mode == sweep || $mode == final ]] || { echo "train_network_losses: mode must be sweep or final, got $mode" >&2; exit 2; }
work=${WORK:-results/training/network-losses}
mkdir -p "$work/$mode"
networks=("paper|--base duplicate --sensor-features false" "reference|--base interp --sensor-features true")
runs=$work/$mode/runs.txt
: > "$runs"
for net in "${networks[@]}"; do
  for loss in cd emd swd; do
    if [[ $mode == sweep ]]; then
      for lr in ${LRS:-3e-4 1e-3 3e-3}; do
        echo "${net%%|*}-$loss-lr$lr|--loss $loss ${net#*|} --learning-rate $lr --seed 0" >> "$runs"
      done
    else
      [[ -f $work/lr_choice.json ]] || { echo "train_network_losses: $work/lr_choice.json not found (run the sweep, then scripts/lr_choice.py $work)" >&2; exit 2; }
      lr=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]]["learning_rate"])' \
        "$work/lr_choice.json" "${net%%|*}-$loss")
      chosen=$(ls "$work/sweep/${net%%|*}-$loss"-lr*.pt | /usr/bin/python3 -c 'import sys
for p in sys.stdin.read().split():
    if float(p.rsplit("-lr", 1)[1][:-3]) == float(sys.argv[1]): print(p)' "$lr")
      [[ -n $chosen ]] || { echo "train_network_losses: no sweep run of ${net%%|*}-$loss at $lr" >&2; exit 2; }
      for ext in pt pt.jsonl; do ln -sfr "${chosen%.pt}.$ext" "$work/final/${net%%|*}-$loss-s0.$ext"; done
      for seed in 1 2; do echo "${net%%|*}-$loss-s$seed|--loss $loss ${net#*|} --learning-rate $lr --seed $seed" >> "$runs"; done
    fi
  done
done
RUNS=$runs WORK=$work/$mode bash scripts/train_comparison.sh "$kitti"
