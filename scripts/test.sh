#!/usr/bin/env bash
# README command 2: set up, build, and run every test (C++ with ctest, then the Python package with pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir "${PCDIST_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
# the Python package: the README's install command in a venv, then its pytest suite
bash scripts/test_python.sh
