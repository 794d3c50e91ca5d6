#!/usr/bin/env bash
# The second configuration CI builds and tests (.ci/run): portable -march=x86-64-v3 (AVX2, no AVX-512;
# on other CPU families the compiler's default) with AddressSanitizer + UndefinedBehaviorSanitizer,
# without LibTorch, the Python extension and the benchmarks. Runs every C++ test of that build
# except the three that cannot run under ASan (listed below). On 2 shared cores: ~20 min to build,
# ~16 min of tests (2026-12-18).
#   bash scripts/test_checked.sh          (build dir: $PCDIST_CHECKED_BUILD_DIR, default build-checked)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_CHECKED_BUILD_DIR:-build-checked}
march=x86-64-v3
[[ $(uname -m) == x86_64 ]] || march=""
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DPCDIST_MARCH="$march" -DPCDIST_SANITIZE=address,undefined \
  -DPCDIST_WITH_TORCH=OFF -DPCDIST_BUILD_PYTHON=OFF -DPCDIST_BUILD_BENCH=OFF >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
# Not under ASan: the out-of-memory and memory-bound tests set `ulimit -v` (ASan reserves terabytes of
# address space for its shadow memory, so any such limit stops it at start-up), and the installed-package
# test builds a consumer without the sanitizer runtime.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" \
  -E '^(ExitCodes\.(OutOfMemoryIsAnInternalErrorThatSaysSo|HugeProjectionCountsRunInBoundedMemoryWithProgress)|package\.install_and_consume)$'
echo "test_checked: ok (-march=${march:-default}, address,undefined sanitizers)"
