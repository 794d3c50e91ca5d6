#!/usr/bin/env bash
# The comparison trainings, like for like: every patch network in a 2 x 2 design of what it is given,
#   base      duplicate (the network's published output: PU-Net and PU-GAN regress coordinates, 3PU and ours
#             offsets on the duplicated input) | interp (new points as offsets on the interp baseline,
#             starting at it: upsampler/model_input.hpp)
#   features  xyz | sensor (each point also sees its direction and log distance to the sensor)
# for ours (the reference network with the paper's loss, SWD p = 1), PU-Net, 3PU and PU-GAN (each with its
# published objective), every seed of SEEDS, and the PointNet autoencoder (fcae: cd, emd, swd) per seed. One
# budget for all: config `reference` (batch 4 of 1024-point patches redrawn and augmented every epoch, Adam
# 1e-3 with cosine decay to 5 %) for EPOCHS epochs of 72 steps, scored at the last epoch. Data by name from
# SPLITS: trained on the train split (KITTI 000000-000004 + simulated streets 1-7), validated on the
# validation split (KITTI 000005 + streets 25-31) every epoch; the test split is scored by scripts/comparison.sh.
#   scripts/train_comparison.sh [KITTI_DIR]      (default ../shared/data/kitti)
# Environment: EPOCHS (default 24: 1728 steps), JOBS (default 2), SEEDS (default "0 1 2"),
#   WORK (default results/training/comparison), PCDIST (default build/cli/pcdist), ONLY (a regex over run names),
#   SPLITS (default data/splits.json), RUNS (a file of "name|train arguments" lines to run instead of the design:
#   scripts/train_network_losses.sh).
# Run names: <network>-<base>-<features>-s<seed> (network: ours, punet, 3pu, pugan) and fcae-<loss>-s<seed>.
# Seed 0 of every cell first. Every run resumes where it stopped (--resume; refused if its provenance differs,
# the code revision included) and a finished run is skipped, so the study may span several sessions.
# Per run: WORK/<run>.pt (with its optimiser state until the run finishes, then exported without it),
# WORK/<run>.pt.jsonl (log), WORK/<run>.out.
set -euo pipefail
cd "$(dirname "$0")/.."
kitti=${1:-../shared/data/kitti}
[[ -d $kitti ]] || { echo "train_comparison: $kitti is not a folder of KITTI scans" >&2; exit 2; }
pcdist=${PCDIST:-build/cli/pcdist}
work=${WORK:-results/training/comparison}
epochs=${EPOCHS:-24}
[[ $epochs =~ ^[1-9][0-9]*$ ]] || { echo "train_comparison: EPOCHS must be a positive integer, got '$epochs'" >&2; exit 2; }
data="kitti:$kitti+sim:7"
splits=${SPLITS:-data/splits.json}
mkdir -p "$work"
export OMP_WAIT_POLICY=passive
export OPENBLAS_NUM_THREADS=1  # each run is one thread (--threads 1); OpenBLAS would otherwise start its own
export MALLOC_MMAP_MAX_=0  # glibc: every freed block stays in the heap for reuse, as keep_freed_memory (runtime.hpp) sets
networks=("ours|--loss swd" "punet|--model punet" "3pu|--model 3pu" "pugan|--model pugan")
cells=("duplicate-xyz|--base duplicate --sensor-features false" "duplicate-sensor|--base duplicate --sensor-features true"
  "interp-xyz|--base interp --sensor-features false" "interp-sensor|--base interp --sensor-features true")
runs=()  # "name|train arguments", in the order they start
if [[ -n ${RUNS:-} ]]; then
  mapfile -t runs < "$RUNS"
  ((${#runs[@]} > 0)) || { echo "train_comparison: $RUNS lists no runs" >&2; exit 2; }
fi
for seed in $([[ -n ${RUNS:-} ]] || echo "${SEEDS:-0 1 2}"); do
  for net in "${networks[@]}"; do
    for cell in "${cells[@]}"; do runs+=("${net%%|*}-${cell%%|*}-s$seed|${net#*|} ${cell#*|} --seed $seed"); done
  done
  for loss in cd emd swd; do runs+=("fcae-$loss-s$seed|--model fcae --loss $loss --seed $seed"); done
done

printf '%s\n' "${runs[@]}" | { if [[ -n ${ONLY:-} ]]; then grep -E "^(${ONLY})\|" || true; else cat; fi; } |
  xargs -P "${JOBS:-2}" -I{} bash -c '
    name=${1%%|*}; args=${1#*|}; out=$4/$name.pt
    if [[ -f $out.jsonl ]] && /usr/bin/python3 scripts/table_support.py finished "$out.jsonl"; then echo "== $name: done" >&2; exit 0; fi
    echo "== $name: $args" >&2
    # shellcheck disable=SC2086
    if "$2" upsample train --config reference --epochs "$6" --data "$3" --splits "$5" --train-split train --val-split validation \
        --resume --out "$out" $args --threads 1 > "$4/$name.out" 2>&1; then
      tail -1 "$4/$name.out" >&2
      # finished: the model without its optimiser state (a third of the size; nothing resumes a finished run)
      "$2" upsample export --model "$out" --out "$out.tmp" > /dev/null && mv "$out.tmp" "$out"
    else
      echo "== $name FAILED (see $4/$name.out)" >&2
    fi' _ {} "$pcdist" "$data" "$work" "$splits" "$epochs"
echo "== train_comparison: runs in $work"
