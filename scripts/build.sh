#!/usr/bin/env bash
# Configures and builds pcdist (Release) into build/ with all cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
