#!/usr/bin/env bash
# Configures and builds pcdist (Release, with the Python extension) into build/ with all cores.
#   PCDIST_WERROR=ON       warnings are errors (CI sets it)
#   PCDIST_MARCH=VALUE     -march= of the build (default native; CI builds x86-64-v3, .ci/run)
#   PCDIST_BUILD_DIR=DIR   another build folder than build/
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_BUILD_DIR:-build}
# the Python extension too (python/; scripts/setup.sh installs pybind11 and python3-dev), for Debian's python3
options=(-DCMAKE_BUILD_TYPE=Release -DPCDIST_BUILD_PYTHON=ON -DPCDIST_WERROR="${PCDIST_WERROR:-OFF}"
  -DPython_EXECUTABLE="$(realpath /usr/bin/python3)")
if [[ -n ${PCDIST_MARCH+set} ]]; then options+=(-DPCDIST_MARCH="$PCDIST_MARCH"); fi
# ccache when it is installed (never required): rebuilds of unchanged sources are then nearly free
if command -v ccache >/dev/null; then options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build_dir" "${options[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
