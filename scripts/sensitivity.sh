#!/usr/bin/env bash
# Sensitivity curves (the paper's jitter and rotation figures, and further perturbations).
# Writes results/sensitivity/*.{json,csv}, results/sensitivity/summary.md and plots/sensitivity_*.{png,svg}.
#   bash scripts/sensitivity.sh            # everything (~5 min on 2 idle cores)
#   bash scripts/sensitivity.sh --default  # only the default sweep: jitter + rotation on the simulated patch
#   bash scripts/sensitivity.sh --plots    # only the figures, from the CSVs in results/sensitivity (no sweep)
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist
kitti=${PCDIST_KITTI_DIR:-../shared/data/kitti}
out=results/sensitivity
mkdir -p "$out" plots
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

plots_only=0
[[ ${1:-} == --plots ]] && plots_only=1
run() {  # name xlabel args...: the sweep (unless --plots), then its figure, PNG and SVG
  local name=$1 xlabel=$2
  shift 2
  if (( plots_only )); then
    [[ -f $out/$name.csv ]] || { echo "sensitivity: no $out/$name.csv: figure skipped" >&2; return 0; }
  else
    "$pcdist" sensitivity "$@" --out "$out/$name.json" --csv "$out/$name.csv"
  fi
  gnuplot -e "csv='$out/$name.csv'; out='plots/sensitivity_$name.png'; xlabel='$xlabel'" plots/sensitivity.gp
}

# the default sweep: six metrics, 21 levels, 3 repeats, 2048 points, on the built-in simulated scan
run sim_jitter "jitter sigma [m]" --perturbation jitter --simulate
run sim_rotation "rotation about the vertical axis [deg]" --perturbation rotation --simulate --max 360
[[ ${1:-} == --default ]] && exit 0

if [[ -f $kitti/000000.bin ]] || (( plots_only )); then
  run kitti_jitter "jitter sigma [m]" --perturbation jitter --input "$kitti/000000.bin"
  run kitti_rotation "rotation about the vertical axis [deg]" --perturbation rotation --input "$kitti/000000.bin" --max 360
else
  echo "sensitivity: no KITTI scan in $kitti (set PCDIST_KITTI_DIR): real-patch curves skipped" >&2
fi

# beyond the paper, on the simulated patch
run sim_translation "translation distance [m]" --perturbation translation --simulate
run sim_scaling "scale change: factor - 1 (unitless; uniform scaling about the centroid)" --perturbation scaling --simulate
run sim_dropout "fraction of points dropped (unitless; resampled to N)" --perturbation dropout --simulate
run sim_outliers "outlier fraction (unitless; of the N points)" --perturbation outliers --simulate
run sim_ring_dropout "fraction of rings dropped (unitless; resampled to N)" --perturbation ring_dropout --simulate
run sim_range_noise "range noise sigma [m]" --perturbation range_noise --simulate
if (( plots_only )); then echo "sensitivity: wrote plots/sensitivity_*.{png,svg} from $out/*.csv"; exit 0; fi

# does "SWD reacts first to jitter" depend on patch size, seed or the number of projections?
for points in 1024 2048; do
  for seed in 1 2; do
    "$pcdist" sensitivity --perturbation jitter --simulate --points "$points" --seed "$seed" \
      --out "$out/check_jitter_n${points}_seed${seed}.json"
  done
done
"$pcdist" sensitivity --perturbation jitter --simulate --projections 10 --out "$out/check_jitter_L10.json"
# ... or on the normalisation (each curve is divided by its value at the largest level, --max)?
"$pcdist" sensitivity --perturbation jitter --simulate --max 0.05 --out "$out/check_jitter_max0.05.json"
if [[ -f $kitti/000000.bin ]]; then
  "$pcdist" sensitivity --perturbation jitter --input "$kitti/000000.bin" --points 1024 --seed 1 \
    --out "$out/check_kitti_jitter_n1024_seed1.json"
fi

/usr/bin/python3 sensitivity/summarize.py "$out" > "$out/summary.md"
echo "sensitivity: wrote $out/*.json, $out/*.csv, $out/summary.md, plots/sensitivity_*.png"
