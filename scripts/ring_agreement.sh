#!/usr/bin/env bash
# Ring agreement on the eight KITTI sample scans: firing-order rings vs calibrated elevation binning,
# both matched to the HDL-64E table. Writes results/lidar/ring_agreement.json.
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist
kitti=${PCDIST_KITTI_DIR:-../shared/data/kitti}
mkdir -p results/lidar
"$pcdist" info "$kitti"/00000[0-7].bin --beams hdl64 --format json > results/lidar/ring_agreement.json
echo "wrote results/lidar/ring_agreement.json"
