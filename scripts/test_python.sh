#!/usr/bin/env bash
# The Python package's tests: the README's install command in a venv (scripts/install_python.sh), then
# pytest on python/tests with the venv's python. Exits non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_python.sh
venv="$(realpath -m "${PCDIST_VENV:-build/venv}")"
# from python/tests, so that the imported pcdist is the installed one (python/pcdist has no extension)
cd python/tests
exec "$venv/bin/python" -m pytest -q "$@"
