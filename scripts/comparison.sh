#!/usr/bin/env bash
# The comparison table with every seed: scores the baselines trained by scripts/train_comparison.sh in their
# published input (punet, 3pu, pugan: build/comparison/<model>-duplicate-xyz-s<seed>.pt) and ours from the ablation (scripts/train_ablation.sh:
# build/ablation-reference/{cd,swd,ring}-s<seed>.pt) on the held-out KITTI scans with scripts/evaluate_ablation.sh,
# then writes the table (scripts/comparison_table.py).
#   scripts/comparison.sh [KITTI_DIR]     (default ../shared/data/kitti)
# Writes results/comparison_seeds.{md,json} and results/comparison_seeds/{eval,logs}/. (The main job writes
# results/comparison.{md,json} and plots/comparison.png from the committed seed-0 models in results/models.)
# Environment: PCDIST_BUILD_DIR, ABLATION (default build/ablation-reference), COMPARISON (default build/comparison).
set -euo pipefail
cd "$(dirname "$0")/.."
kitti=${1:-../shared/data/kitti}
build=${PCDIST_BUILD_DIR:-build}
ablation=${ABLATION:-build/ablation-reference}
comparison=${COMPARISON:-build/comparison}
models=build/comparison-models
rm -rf "$models" && mkdir -p "$models"
link() {  # link RUN.pt and its log into the models folder as NAME.pt (a run stopped early is scored at its last
  local src=$1 name=$2  # epoch; the table shows its steps)
  [[ -f $src && -f $src.jsonl ]] || return 0
  [[ $src == */ring-* ]] || /usr/bin/python3 -c 'import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
planned = next(l for l in lines if l.get("event") == "start")["config"]["epochs"]
sys.exit(0 if max(l.get("epoch", 0) for l in lines) >= planned else 1)' "$src.jsonl" || echo "comparison: $src stopped before its last epoch" >&2
  ln -s "$(realpath "$src")" "$models/$name.pt"
  ln -s "$(realpath "$src.jsonl")" "$models/$name.pt.jsonl"
}
for f in "$ablation"/{cd,swd,ring}-s[0-9].pt; do link "$f" "$(basename "$f" .pt)"; done
for f in "$comparison"/{punet,3pu,pugan}-duplicate-xyz-s[0-9].pt; do link "$f" "$(basename "$f" .pt | sed 's/-duplicate-xyz//')"; done
TABLE=0 bash scripts/evaluate_ablation.sh "$kitti" "$models" results/comparison_seeds.md
/usr/bin/python3 scripts/comparison_table.py --evals results/comparison_seeds/eval --logs results/comparison_seeds/logs \
  --pcdist "$build/cli/pcdist" --command "bash scripts/comparison.sh $kitti" \
  --out results/comparison_seeds.md --json results/comparison_seeds.json
