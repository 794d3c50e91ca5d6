#!/usr/bin/env bash
# The comparison baselines: PU-Net, 3PU and PU-GAN (pcdist upsample train --model punet|3pu|pugan, each
# with its published objective) and the PointNet autoencoder (--model fcae with cd, emd, swd), all in config
# `reference`: the ablation's data (by name from SPLITS: the train split's KITTI 000000-000004 + simulated
# streets 1-7, validated on KITTI 000005 + streets 25-31; the test split KITTI 000006-000007 is scored later),
# patches redrawn and augmented every epoch, batch 4, Adam 1e-3 with cosine decay, 12 epochs = 864 optimisation steps, exactly the budget of the ablation's `ours` runs (scripts/train_ablation.sh: cd-s*, swd-s*),
# which the comparison reuses. JOBS runs at a time on one thread each, seed 0 of everything first.
#   scripts/train_comparison.sh [KITTI_DIR]      (default ../shared/data/kitti; needs the scans SPLITS lists)
# Environment: JOBS (default 2), SEEDS (default "0 1 2"), WORK (default build/comparison),
#   PCDIST (the binary; default build/cli/pcdist), ONLY (a regex: run only the matching run names),
#   SPLITS (the splits file; default data/splits.json).
# Every run resumes where it stopped (--resume: refused if the provenance differs); a finished run is not
# trained again. Per run: WORK/<run>.pt, WORK/<run>.pt.jsonl (log), WORK/<run>.out.
set -euo pipefail
cd "$(dirname "$0")/.."
kitti=${1:-../shared/data/kitti}
[[ -d $kitti ]] || { echo "train_comparison: $kitti is not a folder of KITTI scans" >&2; exit 2; }
pcdist=${PCDIST:-build/cli/pcdist}
work=${WORK:-build/comparison}
jobs=${JOBS:-2}
seeds=${SEEDS:-0 1 2}
data="kitti:$kitti+sim:7"
splits=${SPLITS:-data/splits.json}
mkdir -p "$work"
export OMP_WAIT_POLICY=passive
runs=()  # "name|train arguments", in the order they start
first=${seeds%% *}
for model in punet 3pu; do runs+=("$model-s$first|--model $model --seed $first"); done
for loss in cd emd swd; do runs+=("fcae-$loss-s$first|--model fcae --loss $loss --seed $first"); done
runs+=("pugan-s$first|--model pugan --seed $first")
for seed in $seeds; do
  [[ $seed == "$first" ]] && continue
  for model in punet 3pu pugan; do runs+=("$model-s$seed|--model $model --seed $seed"); done
done

printf '%s\n' "${runs[@]}" | { if [[ -n ${ONLY:-} ]]; then grep -E "^(${ONLY})\|" || true; else cat; fi; } |
  xargs -P "$jobs" -I{} bash -c '
    name=${1%%|*}; args=${1#*|}
    echo "== $name: $args" >&2
    # shellcheck disable=SC2086
    if "$2" upsample train --config reference --data "$3" --splits "$5" --train-split train --val-split validation --resume --out "$4/$name.pt" $args --threads 1 > "$4/$name.out" 2>&1; then
      tail -1 "$4/$name.out" >&2
    else
      echo "== $name FAILED (see $4/$name.out)" >&2
    fi' _ {} "$pcdist" "$data" "$work" "$splits"
echo "== train_comparison: runs in $work"
