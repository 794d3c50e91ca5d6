#!/usr/bin/env bash
# Simulated vs real KITTI scans: statistics, plot and the README's scan pictures.
# Usage (from the repository root, after building):
#   lidar/tools/sim_vs_kitti.sh [build/cli/pcdist] [../shared/data/kitti]           statistics, then the figures
#   lidar/tools/sim_vs_kitti.sh --plots [build/cli/pcdist] [../shared/data/kitti]   only the figures, from the
#                                        committed CSVs (the scan pictures simulate seed 1 and read KITTI 000000)
# Writes results/lidar/sim_vs_kitti.{json,md} (+ _rings.csv, _range.csv), plots/sim_vs_kitti.{png,svg},
# plots/scan_sim_hdl64.{png,svg}, plots/scan_sim_hdl64_front.{png,svg}, plots/scan_kitti_000000.{png,svg}
# (scripts/scan_figure.py: bird's-eye view coloured by height, range image coloured by range).
set -euo pipefail
plots_only=0
if [[ ${1:-} == --plots ]]; then plots_only=1; shift; fi
pcdist=${1:-build/cli/pcdist}
kitti=${2:-../shared/data/kitti}
if (( ! plots_only )); then
  "$pcdist" scanstats --kitti "$kitti" --sensor hdl64 --seeds 8 --first-seed 1 --results results/lidar
fi
gnuplot plots/sim_vs_kitti.gp
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pcdist" simulate --sensor hdl64 --seed 1 --out "$tmp/sim.ply"
"$pcdist" simulate --sensor hdl64 --seed 1 --crop-kitti --out "$tmp/sim_front.ply"
figure() { /usr/bin/python3 scripts/scan_figure.py --pcdist "$pcdist" "$@"; }
figure "$tmp/sim.ply" --out plots/scan_sim_hdl64.png --title "Simulated HDL-64E-like street scan (pcdist simulate --sensor hdl64 --seed 1)"
figure "$tmp/sim_front.ply" --out plots/scan_sim_hdl64_front.png \
  --title "The same simulated scan, cropped like the KITTI samples (--crop-kitti: front-camera frustum, <= 80 m)"
figure "$kitti/000000.bin" --out plots/scan_kitti_000000.png --title "KITTI scan 000000 (front-camera crop)"
