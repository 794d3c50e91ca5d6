#!/usr/bin/env bash
# Scores the ablation's models (scripts/ablation.sh) and the baselines with `pcdist evaluate` on held-out
# KITTI whole scans and with the patch protocol (part of the README's main job):
#   decimate 000006/000007 (keep even rings) -> each method -> pcdist evaluate --pred-dir/--gt-dir/--low-dir
# Methods: the baselines duplicate, midpoint, interp (pcdist upsample baseline) and the models cd, emd, swd
# (pcdist upsample run, whole-scan tiling). Writes results/upsampling_eval/<method>[_patches].json and the
# tables results/upsampling_eval.md (whole scans) and results/upsampling_eval_patches.md.
#   scripts/rescore_ablation.sh KITTI_DIR [MODELS_DIR]    (MODELS_DIR default build/ablation-kitti-seed0)
# Environment: PCDIST_BUILD_DIR, PATCHES (default 8 per scan), PATCH_POINTS (default 8192).
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist
kitti=${1:?usage: scripts/rescore_ablation.sh KITTI_DIR [MODELS_DIR]}
models=${2:-build/ablation-kitti-seed0}
patches=${PATCHES:-8}
patch_points=${PATCH_POINTS:-8192}
held_out=(000006 000007)
work=build/upsampling_eval
results=results/upsampling_eval
export OMP_WAIT_POLICY=passive
rm -rf "$work" && mkdir -p "$work/gt" "$work/low" "$results"
start=$(date +%s)
for s in "${held_out[@]}"; do
  [[ -f $kitti/$s.bin ]] || { echo "rescore_ablation: $kitti/$s.bin not found" >&2; exit 2; }
  ln -s "$(realpath "$kitti/$s.bin")" "$work/gt/$s.bin"
  "$pcdist" decimate "$kitti/$s.bin" "$work/low/$s.bin" --keep even
done
methods=(duplicate midpoint interp)
for m in "${methods[@]}"; do
  mkdir -p "$work/$m"
  for s in "${held_out[@]}"; do "$pcdist" upsample baseline --method "$m" "$work/low/$s.bin" "$work/$m/$s.bin"; done
done
for loss in cd emd swd; do
  if [[ ! -f $models/$loss.pt ]]; then echo "rescore_ablation: no $models/$loss.pt, skipping" >&2; continue; fi
  mkdir -p "$work/$loss"
  for s in "${held_out[@]}"; do "$pcdist" upsample run --model "$models/$loss.pt" "$work/low/$s.bin" "$work/$loss/$s.bin"; done
  methods+=("$loss")
done
whole=() patched=()
for m in "${methods[@]}"; do
  label=$m
  case $m in cd|emd|swd) label="$m-trained (quick)";; *) label="baseline: $m";; esac
  "$pcdist" evaluate --pred-dir "$work/$m" --gt-dir "$work/gt" --low-dir "$work/low" --label "$label" \
    --format json --out "$results/$m.json"
  "$pcdist" evaluate --pred-dir "$work/$m" --gt-dir "$work/gt" --low-dir "$work/low" --label "$label" \
    --patches "$patches" --patch-points "$patch_points" --format json --out "$results/${m}_patches.json"
  whole+=("$results/$m.json") patched+=("$results/${m}_patches.json")
done
/usr/bin/python3 scripts/upsampling_table.py --title "Upsampling on held-out KITTI whole scans" \
  --command "bash scripts/rescore_ablation.sh $kitti $models" --out results/upsampling_eval.md "${whole[@]}"
/usr/bin/python3 scripts/upsampling_table.py --title "Upsampling on held-out KITTI scans, patch protocol ($patches x $patch_points points per scan)" \
  --command "bash scripts/rescore_ablation.sh $kitti $models" --out results/upsampling_eval_patches.md "${patched[@]}"
echo "== rescore took $(( $(date +%s) - start )) s; wrote results/upsampling_eval.md results/upsampling_eval_patches.md"
