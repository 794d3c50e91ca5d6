#!/usr/bin/env bash
# Scores trained upsamplers and the baselines on held-out KITTI scans with `pcdist evaluate` (whole scans and
# the patch protocol) and writes the ablation tables (scripts/ablation_table.py):
#   decimate the KITTI test split's scans (SPLITS: 000006/000007; keep even rings) -> duplicate, interp
#   (pcdist upsample baseline) and every MODELS_DIR/<run>.pt (pcdist upsample run, whole-scan tiling)
#   -> pcdist evaluate --pred-dir/--gt-dir/--low-dir
#   scripts/evaluate_ablation.sh KITTI_DIR MODELS_DIR OUT_MD
# MODELS_DIR: build/ablation-reference (the full ablation, scripts/train_ablation.sh) or results/models (the
# committed seed-0 models cd.pt, emd.pt, swd.pt, ring.pt); each MODEL.pt's training log is MODEL.pt.jsonl.
# Writes OUT_MD, OUT_MD with .json, and under OUT_MD without .md: eval/<method>[_patches].json (the evaluations)
# and logs/<run>.pt.jsonl (the training logs of the models scored, copied: the tables read them from there).
# Environment: PCDIST_BUILD_DIR, SPLITS (the splits file whose KITTI test split is scored; default
#   data/splits.json), JOBS (default 2), PATCHES (default 8 per scan), PATCH_POINTS (default 8192),
#   REUSE=1: keep the evaluations already in eval/ that are newer than their model (and the baselines'), score the rest;
#   TABLE=0: score only (write eval/ and logs/, not the ablation tables: scripts/comparison.sh makes its own).
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=$(realpath "${PCDIST_BUILD_DIR:-build}/cli/pcdist")
usage="usage: scripts/evaluate_ablation.sh KITTI_DIR MODELS_DIR OUT_MD"
kitti=${1:?$usage}
models=${2:?$usage}
out_md=${3:?$usage}
[[ $out_md == *.md ]] || { echo "evaluate_ablation: OUT_MD must end in .md, got $out_md" >&2; exit 2; }
evals=${out_md%.md}/eval
logs=${out_md%.md}/logs
jobs=${JOBS:-2}
patches=${PATCHES:-8}
patch_points=${PATCH_POINTS:-8192}
splits=${SPLITS:-data/splits.json}
mapfile -t held_out < <(/usr/bin/python3 -c 'import json, sys; print("\n".join(json.load(open(sys.argv[1]))["kitti"]["test"]))' "$splits")
((${#held_out[@]} > 0)) || { echo "evaluate_ablation: $splits lists no KITTI test scans" >&2; exit 2; }
work=build/evaluate-ablation
export OMP_WAIT_POLICY=passive
[[ ${REUSE:-0} == 1 ]] || rm -rf "$evals"
rm -rf "$work" "$logs" && mkdir -p "$work/gt" "$work/low" "$evals" "$logs"
start=$(date +%s)
for s in "${held_out[@]}"; do
  [[ -f $kitti/$s.bin ]] || { echo "evaluate_ablation: $kitti/$s.bin not found" >&2; exit 2; }
  ln -s "$(realpath "$kitti/$s.bin")" "$work/gt/$s.bin"
  "$pcdist" decimate "$kitti/$s.bin" "$work/low/$s.bin" --keep even >/dev/null
done
methods=(duplicate interp)
for f in "$models"/*.pt; do
  [[ -f $f ]] || continue
  methods+=("$(basename "$f" .pt)")
  [[ -f $f.jsonl ]] && cp "$f.jsonl" "$logs/"
done
((${#methods[@]} > 2)) || { echo "evaluate_ablation: no models (*.pt) in $models" >&2; exit 2; }
printf '%s\n' "${methods[@]}" | xargs -P "$jobs" -I{} bash -c '
  set -euo pipefail
  m=$1 pcdist=$2 work=$3 models=$4 evals=$5 patches=$6 patch_points=$7
  if [[ ${REUSE:-0} == 1 && -f $evals/${m}_patches.json && -f $evals/$m.json ]] &&
     [[ ! -f $models/$m.pt || $evals/$m.json -nt $models/$m.pt ]]; then
    echo "evaluate_ablation: $m kept (REUSE=1)" >&2; exit 0
  fi
  mkdir -p "$work/$m"
  for low in "$work"/low/*.bin; do
    s=$(basename "$low")
    case $m in
      duplicate|interp) "$pcdist" upsample baseline --method "$m" "$low" "$work/$m/$s" >/dev/null ;;
      *) "$pcdist" upsample run --model "$models/$m.pt" "$low" "$work/$m/$s" >/dev/null ;;
    esac
  done
  "$pcdist" evaluate --pred-dir "$work/$m" --gt-dir "$work/gt" --low-dir "$work/low" --label "$m" \
    --format json --out "$evals/$m.json"
  "$pcdist" evaluate --pred-dir "$work/$m" --gt-dir "$work/gt" --low-dir "$work/low" --label "$m" \
    --patches "$patches" --patch-points "$patch_points" --format json --out "$evals/${m}_patches.json"
  echo "evaluate_ablation: $m scored" >&2' _ {} "$pcdist" "$work" "$models" "$evals" "$patches" "$patch_points"
for f in "$evals"/*.json; do  # REUSE=1 may have kept the evaluation of a model no longer in MODELS_DIR
  m=$(basename "$f" .json); m=${m%_patches}
  printf '%s\n' "${methods[@]}" | grep -qx -- "$m" || rm -f "$f"
done
[[ ${TABLE:-1} == 1 ]] && /usr/bin/python3 scripts/ablation_table.py --evals "$evals" --logs "$logs" \
  --command "bash scripts/evaluate_ablation.sh $kitti $models $out_md" --out "$out_md" --json "${out_md%.md}.json"
echo "== evaluate_ablation took $(( $(date +%s) - start )) s; wrote ${out_md%.md}/eval"
