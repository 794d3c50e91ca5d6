#!/usr/bin/env bash
# Configures and builds pcdist (Release, with the Python extension) into build/ with all cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_BUILD_DIR:-build}
# the Python extension too (python/; scripts/setup.sh installs pybind11 and python3-dev), for Debian's python3
# PCDIST_WERROR=ON (CI sets it): warnings are errors
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DPCDIST_BUILD_PYTHON=ON -DPCDIST_WERROR="${PCDIST_WERROR:-OFF}" \
  -DPython_EXECUTABLE="$(realpath /usr/bin/python3)" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
