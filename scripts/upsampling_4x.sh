#!/usr/bin/env bash
# The 4x task, as the lidar super-resolution papers report it (LiDAR-SR, ILN, TULIP: KITTI's 64 beams from 16):
# one ring in 4 kept, three new rings between kept rings. Trains the ring refiner at 4x with its Huber supervision
# and with the set loss the 2x ablation chose on validation (results/which_loss.json), the learning rate of each
# chosen on validation by a seed-0 sweep, then three seeds; scores interp, duplicate and every model once on every
# test set, with range images on each sensor's grid (KITTI: TULIP's 64 x 1024), and writes
# results/upsampling_4x.{md,json} with scene intervals.
#   scripts/upsampling_4x.sh [KITTI_DIR]     (default ../shared/data/kitti)
# Environment: WORK (default build/refiner-4x: the runs), JOBS (default 2), PCDIST (the binary the runs train
#   with, default build/cli/pcdist), PCDIST_BUILD_DIR (the binary that scores), REUSE=1 (keep the scores that are
#   newer than their model). Finished runs are skipped, so an interrupted study continues where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
kitti=${1:-../shared/data/kitti}
[[ -d $kitti ]] || { echo "upsampling_4x: $kitti is not a folder of KITTI scans" >&2; exit 2; }
work=${WORK:-build/refiner-4x}
best=$(/usr/bin/python3 -c 'import json; print(json.load(open("results/which_loss.json"))["best_set_loss_on_validation"])')
export FACTOR=4 WORK=$work ONLY="huber-.*|$best-.*"
bash scripts/train_refiner_losses.sh sweep "$kitti"
/usr/bin/python3 scripts/lr_choice.py "$work"
bash scripts/train_refiner_losses.sh final "$kitti"
unset ONLY
RANGE_IMAGES=sensor WORK=build/upsampling-4x OUT=results/upsampling_4x COMMAND="bash scripts/upsampling_4x.sh $kitti" \
  PCDIST_BUILD_DIR=${PCDIST_BUILD_DIR:-build} bash scripts/which_loss.sh "$kitti" "$work/final"
