#!/usr/bin/env bash
# The second configuration CI builds and tests (.ci/run): -march=native (the machine's own kernels: AVX-512
# where it has them; the portable x86-64-v3 build is the first configuration's) at -O1, where
# AddressSanitizer and UndefinedBehaviorSanitizer report most (nothing optimised away, and the stacks are
# readable), with line tables (-g1), without LibTorch, the Python extension and the benchmarks. Runs
# every C++ test of that build but the ones listed below: every Torch-free library (metrics, lidar,
# perturb, evaluate, sensitivity) and the `pcdist` command under the sanitizers. Warnings are the first
# configuration's to fail on (-Werror there): at -O1 with AVX-512, GCC 12 warns about its own intrinsics
# headers as Eigen inlines them (-Wuninitialized on _mm512_undefined_pd).
#   bash scripts/test_checked.sh          (build dir: $PCDIST_CHECKED_BUILD_DIR, default build-checked)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_CHECKED_BUILD_DIR:-build-checked}
march=native
[[ $(uname -m) == x86_64 ]] || march=""
options=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1 -DNDEBUG" -DPCDIST_MARCH="$march"
  -DPCDIST_SANITIZE=address,undefined -DPCDIST_WITH_TORCH=OFF -DPCDIST_BUILD_PYTHON=OFF -DPCDIST_BUILD_BENCH=OFF)
if command -v ccache >/dev/null; then options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build_dir" "${options[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
# Not here:
# - the out-of-memory and memory-bound tests set `ulimit -v` (ASan reserves terabytes of address space
#   for its shadow memory, so any such limit stops it at start-up);
# - the installed-package test builds a consumer without the sanitizer runtime;
# - Large/AssignmentAtSizeCold.*: the cold-start exact EMD on the 4096-point fixtures, the same code as
#   its 1024- and 2048-point instances, which run here (the first configuration runs all sizes);
# - the clustered_1024 instance of AssignmentAtSizeSinkhorn.FloatKernelAtTheFixtureEpsilon: 1431 iterations of the
#   kernels its uniform_1024 instance runs here (69 s under the sanitizers; the first configuration runs it);
# - the 2048-point instances of SinkhornMultiscaleVsDense.MatchesDense (36 s and 23 s under the
#   sanitizers): their 1024-point instances run the same code on one thread, and the multi-threaded
#   passes run here in SinkhornMultiscale.ThreadCountDoesNotChangeTheResult (3000 x 2500 points).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" \
  -E '^(ExitCodes\.(OutOfMemoryIsAnInternalErrorThatSaysSo|HugeProjectionCountsRunInBoundedMemoryWithProgress)|package\.install_and_consume|Large/AssignmentAtSizeCold\..*|Pairs/AssignmentAtSizeSinkhorn\.FloatKernelAtTheFixtureEpsilon/clustered_1024 .*|Inputs/SinkhornMultiscaleVsDense\.MatchesDense/(uniform|scan)_2048 .*)$'
echo "test_checked: ok (-march=${march:-default} -O1, address,undefined sanitizers)"
