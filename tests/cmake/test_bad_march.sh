#!/usr/bin/env bash
# A -DPCDIST_MARCH the compiler rejects is a configure error that names it (CMakeLists.txt), not a build
# that fails later or silently drops the flag.
#   bash tests/cmake/test_bad_march.sh SOURCE_DIR SCRATCH_DIR
set -uo pipefail
src=$1 scratch=$2
rm -rf "$scratch"
out=$(cmake -S "$src" -B "$scratch" -DPCDIST_MARCH=no-such-cpu -DPCDIST_WITH_TORCH=OFF -DPCDIST_BUILD_PYTHON=OFF \
  -DPCDIST_BUILD_BENCH=OFF -DPCDIST_BUILD_TESTS=OFF 2>&1)
rc=$?
rm -rf "$scratch"
if [[ $rc -eq 0 ]]; then echo "configure with PCDIST_MARCH=no-such-cpu succeeded; expected an error"; exit 1; fi
if ! grep -q "PCDIST_MARCH=no-such-cpu: the compiler rejects -march=no-such-cpu" <<<"$out"; then
  echo "configure failed without naming PCDIST_MARCH:"; echo "$out"; exit 1
fi
echo "ok: the configure error names PCDIST_MARCH"
