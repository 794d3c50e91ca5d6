#!/usr/bin/env bash
# Builds the libFuzzer targets for the point-file readers, outside the main CMake build.
#   fuzz/build.sh [out-dir]        (default: build-fuzz/)  -> <out-dir>/fuzz_{bin,ply,pcd,xyz,npy}
# Needs clang++-14 (or $CXX) with libFuzzer, and fmt, Eigen and liblzf headers.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
out="${1:-$root/build-fuzz}"
cxx="${CXX:-clang++-14}"
mkdir -p "$out/obj"
flags=(-std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=all -I"$root/lidar/include" -I"$root/metrics/include" -I/usr/include/eigen3 -I/usr/include/liblzf)
objs=()
for src in "$root"/lidar/src/point_file.cpp "$root"/lidar/src/format_*.cpp; do
  obj="$out/obj/$(basename "${src%.cpp}").o"
  "$cxx" "${flags[@]}" -c "$src" -o "$obj"
  objs+=("$obj")
done
for fmt in bin ply pcd xyz npy; do
  "$cxx" "${flags[@]}" -fsanitize=fuzzer -DPCDIST_FUZZ_FORMAT="$fmt" "$here/fuzz_reader.cpp" "${objs[@]}" \
    -lfmt -llzf -o "$out/fuzz_$fmt"
  echo "built $out/fuzz_$fmt"
done
