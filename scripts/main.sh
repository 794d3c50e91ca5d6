#!/usr/bin/env bash
# README command 1: set up, build, and run the main job on the built-in default data.
# Each step says where its output went. KITTI steps run only when ../shared/data/kitti exists.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
build=${PCDIST_BUILD_DIR:-build}
pcdist=$build/cli/pcdist
kitti=${PCDIST_KITTI_DIR:-../shared/data/kitti}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
outputs=()
step() { echo; echo "== $*"; }

step "distance: the six metrics on the built-in example pair (synthetic lidar patch vs its 2 cm jittered copy)"
"$pcdist" distance --example
"$pcdist" distance --example --format json > results/distance_example.json
outputs+=("results/distance_example.json")

step "simulate + render: one HDL-64E-like scan of a procedural street (seed 1)"
mkdir -p out
"$pcdist" simulate --sensor hdl64 --seed 1 --out out/sim_hdl64_seed1.ply
"$pcdist" render out/sim_hdl64_seed1.ply --out out/sim_hdl64_seed1.png --view both --color height
outputs+=("out/sim_hdl64_seed1.{ply,png} (scratch, not committed)")

if [[ -d "$kitti" ]]; then
  step "rings: firing order vs elevation binning on the KITTI samples in $kitti"
  PCDIST_KITTI_DIR="$kitti" bash scripts/ring_agreement.sh
  step "simulated vs real scans"
  lidar/tools/sim_vs_kitti.sh "$pcdist" "$kitti"
  outputs+=("results/lidar/ring_agreement.{json,md}" "results/lidar/sim_vs_kitti.{json,md}" "plots/sim_vs_kitti.png")
else
  step "KITTI samples not found in $kitti (set PCDIST_KITTI_DIR): skipping the ring agreement and sim-vs-real steps"
fi

/usr/bin/python3 scripts/update_readme.py
echo
echo "== done; outputs:"
printf '   %s\n' "${outputs[@]}"
