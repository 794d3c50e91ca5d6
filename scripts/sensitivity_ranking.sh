#!/usr/bin/env bash
# Which metric responds first to jitter, against the sweep range (--max 0.01 ... 0.5 m, and 0.01 ... 0.5 x the
# patch radius), on simulated and held-out KITTI patches of 1024 points (scripts/sensitivity_ranking.py).
# Writes results/sensitivity/ranking_vs_range.{md,json} and plots/sensitivity_ranking_vs_range.{png,svg}; the
# sweeps' JSON go to build/sensitivity-ranking/ (scratch).
#   bash scripts/sensitivity_ranking.sh            # KITTI from ${PCDIST_KITTI_DIR:-../shared/data/kitti}
#   bash scripts/sensitivity_ranking.sh --from-json results/sensitivity/ranking_vs_range.json
#                                                  # the table and figure again from the committed values, no sweep
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
exec /usr/bin/python3 scripts/sensitivity_ranking.py \
  --pcdist "${PCDIST_BUILD_DIR:-build}/cli/pcdist" --kitti "${PCDIST_KITTI_DIR:-../shared/data/kitti}" "$@"
