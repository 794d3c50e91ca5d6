#!/usr/bin/env bash
# The test sets of the upsampling studies, by name from SPLITS (default data/splits.json), never used for a choice:
#   kitti    the KITTI test split (000006, 000007: front-camera crops), rings from the firing order
#   hdl64    simulated HDL-64E streets of the simulated test split (seeds 1001-1060)
#   waymo64  simulated Waymo-like 64-beam streets (2001-2020), a sensor the learners never trained on
#   hdl32    simulated 32-beam HDL-32E-like streets (3001-3020), another one
# The simulated scans are cropped like the KITTI samples (`pcdist simulate --crop-kitti`), ring ids in a ring
# column (.ply). Each scan is decimated to one ring in FACTOR (default 2: its even rings).
#   scripts/test_sets.sh KITTI_DIR DATA_DIR [SET ...]     (default: every set SPLITS lists)
# Writes DATA_DIR/<set>/gt/<scan> (KITTI: a link to KITTI_DIR/<scan>.bin) and DATA_DIR/<set>/low/<scan>; files
# already there are kept, scans outside the selection removed. Prints the names of the sets it prepared, one per line. With NATIVE_PATCHES=P > 0 also DATA_DIR/<set>/{gt,low}_native/<scan>_<k>.ply: both cut
# along the non-overlapping patches of P low points (`pcdist partition`), the native patch protocol's pairs
# (DATA_DIR/<set>/native_points records P: cuts for another P are made again).
# Environment: PCDIST_BUILD_DIR (default build), SPLITS, FACTOR, NATIVE_PATCHES, SCANS_PER_SET (N > 0: the first N
#   scans of each set only).
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: scripts/test_sets.sh KITTI_DIR DATA_DIR [SET ...]"
kitti=${1:?$usage}
data=${2:?$usage}
shift 2
wanted=" $* "
pcdist=$(realpath "${PCDIST_BUILD_DIR:-build}/cli/pcdist")
splits=${SPLITS:-data/splits.json}
native=${NATIVE_PATCHES:-0}
# the test scans: name<TAB>set<TAB>how (kitti NAME | sensor SEED)
mapfile -t scans < <(/usr/bin/python3 - "$splits" "${SCANS_PER_SET:-0}" <<'PY'
import json, sys
s, limit = json.load(open(sys.argv[1])), int(sys.argv[2])
rows = {"kitti": [f"{name}\tkitti\tkitti {name}" for name in s["kitti"]["test"]]}
for sensor, parts in s["simulated"].items():
    t = parts.get("test")
    if t:
        rows[sensor] = [f"{sensor}-{seed}\t{sensor}\t{sensor} {seed}" for seed in range(t["first_seed"], t["first_seed"] + t["count"])]
for r in rows.values():
    print("\n".join(r[:limit] if limit > 0 else r))
PY
)
((${#scans[@]} > 0)) || { echo "test_sets: $splits lists no test scans" >&2; exit 2; }
prepared=()
declare -A selected  # "<set>/<scan>" -> 1
for row in "${scans[@]}"; do
  IFS=$'\t' read -r name set how <<<"$row"
  [[ $wanted == "  " || $wanted == *" $set "* ]] || continue
  if [[ " ${prepared[*]} " != *" $set "* ]]; then
    prepared+=("$set")
    # native patches cut for another P are no use: cut again
    if ((native > 0)) && [[ $(cat "$data/$set/native_points" 2>/dev/null) != "$native" ]]; then
      rm -rf "$data/$set/gt_native" "$data/$set/low_native"
      mkdir -p "$data/$set"
      echo "$native" > "$data/$set/native_points"
    fi
  fi
  selected[$set/$name]=1
  mkdir -p "$data/$set/gt" "$data/$set/low"
  read -r kind arg <<<"$how"
  if [[ $kind == kitti ]]; then
    gt=$data/$set/gt/$name.bin low=$data/$set/low/$name.bin
    [[ -f $kitti/$name.bin ]] || { echo "test_sets: $kitti/$name.bin not found" >&2; exit 2; }
    ln -sf "$(realpath "$kitti/$name.bin")" "$gt"
  else
    gt=$data/$set/gt/$name.ply low=$data/$set/low/$name.ply
    [[ -f $gt ]] || "$pcdist" simulate --sensor "$kind" --seed "$arg" --crop-kitti --out "$gt" >/dev/null
  fi
  [[ -f $low ]] || "$pcdist" decimate "$gt" "$low" --keep even --factor "${FACTOR:-2}" >/dev/null
  if ((native > 0)) && [[ ! -f $data/$set/low_native/${name}_0.ply ]]; then
    # cut into a scratch folder and move: a cut stopped half-way leaves no low_native/<scan>_0 to be taken as done
    cut=$(mktemp -d)
    "$pcdist" partition "$low" "$gt" --points "$native" --rings auto --out "$cut/gt" >/dev/null
    "$pcdist" partition "$low" "$low" --points "$native" --out "$cut/low" >/dev/null
    mkdir -p "$data/$set/gt_native" "$data/$set/low_native"
    rm -f "$data/$set/gt_native/${name}"_*.ply
    mv "$cut"/gt/* "$data/$set/gt_native/" && mv "$cut"/low/* "$data/$set/low_native/"
    rm -rf "$cut"
  fi
done
# a scan left there by an earlier selection (another SCANS_PER_SET) is removed, so DATA_DIR holds the selection only
for set in "${prepared[@]}"; do
  for f in "$data/$set"/{gt,low,gt_native,low_native}/*; do
    [[ -e $f || -L $f ]] || continue
    name=$(basename "$f"); name=${name%.*}
    [[ $f == *_native/* ]] && name=${name%_*}
    [[ -n ${selected[$set/$name]:-} ]] || rm -f "$f"
  done
done
printf '%s\n' "${prepared[@]}"
