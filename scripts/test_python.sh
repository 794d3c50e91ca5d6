#!/usr/bin/env bash
# The Python package's install contract and tests (README "Python package"): a venv on Debian's
# interpreter that sees the Debian packages (numpy, scipy, torch, pytest), the README's exact pip command
# from the repository root, then pytest on python/tests with the venv's python. Exits non-zero on failure.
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
# from python/tests, so that the imported pcdist is the installed one (python/pcdist has no extension)
cd python/tests
exec "$venv/bin/python" -m pytest -q "$@"
