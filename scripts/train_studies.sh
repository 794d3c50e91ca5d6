#!/usr/bin/env bash
# Every training of the upsampling studies, in the order their tables need them, resumable across machines:
#   1. the loss study on the patch networks (scripts/train_network_losses.sh): the sweep, the rate chosen on
#      validation (scripts/lr_choice.py), seeds 1 and 2 at that rate;
#   2. the ring refiner at the learning rates its sweep chose on validation (results/which_loss/sweep/lr_choice.json),
#      every loss and seed
#      (scripts/train_refiner_losses.sh final; the best loss first, the comparison's "beyond the paper" row);
#   3. the comparison's 2 x 2 design, seed 0 of every network first, then seeds 1 and 2 (scripts/train_comparison.sh).
#   scripts/train_studies.sh [KITTI_DIR]      (default ../shared/data/kitti)
# The training state (checkpoints, logs) lives in results/training/ and is committed while the runs go on, so a
# fresh clone continues with the same command: a finished run is skipped and a patch network resumes at its last
# epoch. --resume refuses a binary of another revision than the run's log records, so PCDIST must be built at
# that revision (scripts/training_binary.sh REV prints one); every committed model thus comes from one revision.
# Exits 1 naming every run that did not finish (the training scripts go on past a failed run).
# KITTI_DIR must be spelled as in the runs' logs ("data"), which --resume compares.
# Environment: PCDIST (required), JOBS (default 2), TRAINING (default results/training).
set -euo pipefail
if [[ -n ${PCDIST:-} ]]; then PCDIST=$(realpath "$PCDIST"); fi  # as given, before the cd
cd "$(dirname "$0")/.."
kitti=${1:-../shared/data/kitti}
[[ -n ${PCDIST:-} && -x ${PCDIST:-} ]] || { echo "train_studies: PCDIST must name a pcdist binary (scripts/training_binary.sh REV)" >&2; exit 2; }
training=${TRAINING:-results/training}
export PCDIST JOBS=${JOBS:-2} MALLOC_MMAP_MAX_=0
say() { echo "== train_studies $(date -u +%FT%TZ): $*"; }

say "network losses: sweep"
WORK=$training/network-losses bash scripts/train_network_losses.sh sweep "$kitti"
/usr/bin/python3 scripts/lr_choice.py "$training/network-losses"
say "network losses: final"
WORK=$training/network-losses bash scripts/train_network_losses.sh final "$kitti"

say "ring refiner: final"
refiners=$training/refiner-losses
mkdir -p "$refiners"
# the rates the refiner's own sweep chose on validation (committed with results/which_loss)
[[ -f $refiners/lr_choice.json ]] || cp results/which_loss/sweep/lr_choice.json "$refiners/lr_choice.json"
best=$(/usr/bin/python3 -c 'import json; print(json.load(open("results/which_loss.json"))["best_set_loss_on_validation"])')
WORK=$refiners ONLY="$best-s[0-9]+" bash scripts/train_refiner_losses.sh final "$kitti"
WORK=$refiners bash scripts/train_refiner_losses.sh final "$kitti"

say "comparison: seed 0, then seeds 1 and 2"
WORK=$training/comparison SEEDS=0 bash scripts/train_comparison.sh "$kitti"
WORK=$training/comparison SEEDS="1 2" bash scripts/train_comparison.sh "$kitti"
# the training scripts go on past a failed run (a refused resume, say): every run must have finished here
unfinished=()
for log in "$training"/network-losses/{sweep,final}/*.pt.jsonl "$training"/refiner-losses/final/*.pt.jsonl "$training"/comparison/*.pt.jsonl; do
  [[ -e $log ]] || continue
  /usr/bin/python3 scripts/table_support.py finished "$log" || unfinished+=("$log")
done
for out in "$training"/*/*.out "$training"/*/*/*.out; do
  if [[ -e $out && ! -e ${out%.out}.pt.jsonl ]]; then unfinished+=("${out%.out} (no log: see $out)"); fi
done
if ((${#unfinished[@]})); then
  say "${#unfinished[@]} runs did not finish:"; printf '  %s\n' "${unfinished[@]}"; exit 1
fi
say "done"
