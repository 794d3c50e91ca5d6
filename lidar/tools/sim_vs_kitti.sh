#!/usr/bin/env bash
# Simulated vs real KITTI scans: statistics, plot and the README's scan pictures.
# Usage (from the repository root, after building): lidar/tools/sim_vs_kitti.sh [build/cli/pcdist] [../shared/data/kitti]
# Writes results/lidar/sim_vs_kitti.{json,md} (+ _rings.csv, _range.csv), plots/sim_vs_kitti.png,
# plots/scan_sim_hdl64.png, plots/scan_sim_hdl64_front.png, plots/scan_kitti_000000.png.
set -euo pipefail
pcdist=${1:-build/cli/pcdist}
kitti=${2:-../shared/data/kitti}
"$pcdist" scanstats --kitti "$kitti" --sensor hdl64 --seeds 8 --first-seed 1 --results results/lidar
gnuplot plots/sim_vs_kitti.gp
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pcdist" simulate --sensor hdl64 --seed 1 --out "$tmp/sim.ply"
"$pcdist" simulate --sensor hdl64 --seed 1 --crop-kitti --out "$tmp/sim_front.ply"
"$pcdist" render "$tmp/sim.ply" --out plots/scan_sim_hdl64.png --view both --color height --width 1024
"$pcdist" render "$tmp/sim_front.ply" --out plots/scan_sim_hdl64_front.png --view both --color height --width 1024
"$pcdist" render "$kitti/000000.bin" --out plots/scan_kitti_000000.png --view both --color height --width 1024
