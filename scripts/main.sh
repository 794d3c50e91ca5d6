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

step "sensitivity curves: jitter and rotation (the default sweep), real patches, further perturbations, robustness checks"
bash scripts/sensitivity.sh
outputs+=("results/sensitivity/*.{json,csv}, results/sensitivity/summary.md" "plots/sensitivity_*.png")

step "benchmarks: a short Google Benchmark run (the full suite: bash scripts/bench.sh)"
bash scripts/bench.sh --quick
outputs+=("results/bench/benchmarks_quick.json" "plots/runtime_quick.png")

if /usr/bin/python3 -c "import ot, scipy" 2>/dev/null; then
  step "side by side with POT and scipy (same inputs, one run)"
  /usr/bin/python3 bench/reference/compare.py --pcdist "$pcdist" --out results/reference
  outputs+=("results/reference/comparison.{json,md}")
else
  step "python3-pot / python3-scipy not installed: skipping the reference comparison (bash scripts/setup.sh installs them)"
fi

step "metric calibration: every metric on known corruptions of held-out ground-truth scans"
if [[ -f "$kitti/000006.bin" ]]; then bash scripts/calibration.sh "$kitti"; else bash scripts/calibration.sh; fi
outputs+=("results/calibration{.json,.md,_whole.csv,_patches.csv}" "plots/calibration.png")

step "loss ablation: the reference upsampler trained with cd, emd and swd (quick configuration, ~5 min)"
if [[ -f "$kitti/000000.bin" ]]; then bash scripts/ablation.sh "$kitti"; else bash scripts/ablation.sh; fi
outputs+=("results/ablation.{json,md}" "results/ablation_views/" "plots/ablation.png")

if [[ -f "$kitti/000006.bin" ]]; then
  step "upsampling evaluation: the ablation's models and the baselines on held-out KITTI whole scans (pcdist evaluate)"
  bash scripts/rescore_ablation.sh "$kitti"
  outputs+=("results/upsampling_eval{,_patches}.md" "results/upsampling_eval/*.json")
else
  step "KITTI samples not found: skipping the upsampling evaluation on held-out real scans"
fi

/usr/bin/python3 scripts/update_readme.py
echo
echo "== done; outputs:"
printf '   %s\n' "${outputs[@]}"
