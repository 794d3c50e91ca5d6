#!/usr/bin/env bash
# The loss ablation at scale: trains the reference upsampler (config `reference`: 1024 -> 2048-point
# patches, residual on the interp baseline, KITTI + simulated scans, augmentation, cosine LR) with every loss
# and seed, plus the SWD study, the paper's network (base duplicate) and the ring refiner (--model ring), JOBS runs
# at a time on one thread each.
#   scripts/train_ablation.sh [KITTI_DIR]      (default ../shared/data/kitti; needs the scans SPLITS lists)
# Environment: JOBS (default 2), SEEDS (default "0 1 2"), WORK (default build/ablation-reference),
#   PCDIST (the binary; default build/cli/pcdist), ONLY (a regex: run only the matching run names),
#   SPLITS (the splits file; default data/splits.json).
# Every run resumes where it stopped (pcdist upsample train --resume: refused if the provenance differs);
# a finished run is not trained again. Per run: WORK/<run>.pt, WORK/<run>.pt.jsonl (log), WORK/<run>.out.
# Scans by name from SPLITS: trained on its train split (KITTI 000000-000004 and the first 7 simulated streets,
# 1-7: 12 scans), validated on its validation split (KITTI 000005, streets 25-31); the test split (KITTI
# 000006-000007) is left for scripts/evaluate_ablation.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
kitti=${1:-../shared/data/kitti}
[[ -d $kitti ]] || { echo "train_ablation: $kitti is not a folder of KITTI scans" >&2; exit 2; }
pcdist=${PCDIST:-build/cli/pcdist}
work=${WORK:-build/ablation-reference}
jobs=${JOBS:-2}
seeds=${SEEDS:-0 1 2}
data="kitti:$kitti+sim:7"
splits=${SPLITS:-data/splits.json}
mkdir -p "$work"
export OMP_WAIT_POLICY=passive
runs=()  # "name|train arguments"
for seed in $seeds; do
  for loss in cd emd swd; do runs+=("$loss-s$seed|--loss $loss --seed $seed"); done
done
# the SWD study (seed 0; the default SWD setting is swd-s0: p = 1, L = 100, new directions per step, cosine LR)
runs+=("swd-L1000-s0|--loss swd --seed 0 --loss-option projections=1000")
runs+=("swd-p2-s0|--loss swd --seed 0 --loss-option p=2")
runs+=("swd-fixed-s0|--loss swd --seed 0 --fixed-directions")
runs+=("swd-constlr-s0|--loss swd --seed 0 --lr-schedule constant")
runs+=("emd-loose-s0|--loss emd --seed 0 --loss-option relative_gap=0.05")
# the paper's network: offsets on the duplicated input instead of the interp baseline
for loss in cd emd swd; do runs+=("paper-$loss-s0|--loss $loss --seed 0 --base duplicate"); done
# the ring refiner (interp + a learned per-point correction; ring_refiner.hpp): every seed, and KITTI alone
for seed in $seeds; do runs+=("ring-s$seed|--model ring --seed $seed"); done
runs+=("ring-kitti-s0|--model ring --seed 0 --data kitti:$kitti")

printf '%s\n' "${runs[@]}" | { if [[ -n ${ONLY:-} ]]; then grep -E "^(${ONLY})\|" || true; else cat; fi; } |
  xargs -P "$jobs" -I{} bash -c '
    name=${1%%|*}; args=${1#*|}
    case $args in
      *"--model ring"*)  # trains in minutes and does not resume: skipped once finished
        if grep -q "^train: ring refiner" "$4/$name.out" 2>/dev/null; then echo "== $name: done" >&2; exit 0; fi
        [[ $args == *--data* ]] || args="$args --data $3"
        common="$5" ;;
      *) common="--config reference --data $3 $5 --resume" ;;
    esac
    echo "== $name: $args" >&2
    # shellcheck disable=SC2086
    if "$2" upsample train $common --out "$4/$name.pt" $args --threads 1 > "$4/$name.out" 2>&1; then
      tail -1 "$4/$name.out" >&2
    else
      echo "== $name FAILED (see $4/$name.out)" >&2
    fi' _ {} "$pcdist" "$data" "$work" "--splits $splits --train-split train --val-split validation"
echo "== train_ablation: runs in $work"
