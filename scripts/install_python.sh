#!/usr/bin/env bash
# The Python package's install contract (README "Python package"): a venv on Debian's interpreter that
# sees the Debian packages (numpy, scipy, POT, torch, pytest), then the README's exact pip command from the
# repository root. The venv's python is then $PCDIST_VENV/bin/python (default build/venv).
# The CMake build of the extension is kept in build/python-ext (incremental; ccache when installed).
set -euo pipefail
cd "$(dirname "$0")/.."
venv="$(realpath -m "${PCDIST_VENV:-build/venv}")"
if [[ ! -x "$venv/bin/python" ]]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
# scripts/build.sh's folder already holds the extension: the install reuses it instead of compiling again
main_build="${PCDIST_BUILD_DIR:-build}"
if [[ -z ${PCDIST_PYTHON_BUILD_DIR:-} && -f $main_build/CMakeCache.txt ]]; then
  export PCDIST_PYTHON_BUILD_DIR="$(realpath "$main_build")"
fi
"$venv/bin/pip" install --no-build-isolation --no-deps .
