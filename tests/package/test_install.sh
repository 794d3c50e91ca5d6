#!/usr/bin/env bash
# Installs a pcdist build tree into a scratch prefix and builds and runs examples/cpp (with the checks of
# consumer_checks.cpp) against it:
#   bash tests/package/test_install.sh BUILD_DIR [SCRATCH_DIR]
# (ctest: package.install_and_consume). SCRATCH_DIR (default: a mktemp folder) is emptied first; it
# holds prefix/ (the install) and consumer-build/. The consumer is configured by a fresh CMake process
# with only CMAKE_PREFIX_PATH=prefix, no -march and no CXXFLAGS from the environment, so it sees only
# what the installed package exports. Exit 0 when the install, the consumer's build and its checks pass.
set -euo pipefail
build=$(cd "${1:?usage: test_install.sh BUILD_DIR [SCRATCH_DIR]}" && pwd)
here="$(cd "$(dirname "$0")" && pwd)"
if [[ -n "${2:-}" ]]; then
  scratch=$2
  rm -rf "$scratch"
  mkdir -p "$scratch"
else
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
fi
fail() { echo "test_install: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$scratch/prefix" >"$scratch/install.log" || { cat "$scratch/install.log"; fail "cmake --install $build"; }
config=$(find "$scratch/prefix" -name pcdistConfig.cmake -path "*/cmake/pcdist/*")
[[ -n "$config" ]] || fail "no lib/cmake/pcdist/pcdistConfig.cmake under the prefix"
# the exported interface must not pass the build's instruction set on
if grep -n -- "-march=" "$(dirname "$config")"/*.cmake; then fail "the installed config carries -march"; fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
unset CXXFLAGS CPPFLAGS LDFLAGS CMAKE_PREFIX_PATH
# the consumer asks for this tree's version (the file VERSION), as a downstream project pins its own
version=$(head -n1 "$here/../../VERSION")
# one downstream project: examples/cpp, with this test's checks program (consumer_checks.cpp) added
cmake -S "$here/../../examples/cpp" -B "$scratch/consumer-build" -DCMAKE_PREFIX_PATH="$scratch/prefix" \
  -DPCDIST_REQUIRED_VERSION="${version%.*}" -DPCDIST_CONSUMER_CHECKS="$here/consumer_checks.cpp" \
  -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_FLAGS= "${launcher[@]}" >"$scratch/configure.log" \
  || { cat "$scratch/configure.log"; fail "configuring the consumer (examples/cpp)"; }
cmake --build "$scratch/consumer-build" -j2 || fail "building the consumer (examples/cpp)"
"$scratch/consumer-build/pcdist_consumer" "$scratch" || fail "the consumer's checks"
# the example itself, on the ply the checks wrote
example_out=$("$scratch/consumer-build/pcdist_example" "$scratch/consumer_cloud.ply" "$scratch/consumer_cloud.ply") \
  || fail "examples/cpp on two files"
for metric in cd hd emd sinkhorn swd sgw; do
  grep -q "^$metric " <<<"$example_out" || fail "examples/cpp printed no $metric: $example_out"
done
grep -q "^cd *0 " <<<"$example_out" || fail "examples/cpp: the Chamfer distance of a cloud to itself is not 0: $example_out"
# the installed command, and its LibTorch half found beside it when this build has one
"$scratch/prefix/bin/pcdist" version >/dev/null || fail "the installed pcdist"
if [[ -x "$scratch/prefix/bin/pcdist-upsample" ]]; then
  "$scratch/prefix/bin/pcdist" upsample --help | grep -q "train" || fail "the installed pcdist does not reach pcdist-upsample"
fi
echo "test_install: ok (installed to $scratch/prefix, consumer and examples/cpp built without -march and passed)"
