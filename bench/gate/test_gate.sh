#!/usr/bin/env bash
# ctest: proves the instruction-count gate bites. Uses one cheap probe and a scratch baseline measured
# from this very build (so the test does not depend on the committed baseline, which CI checks
# separately with scripts/gate.sh):
#   1. --update writes a baseline; 2. the unchanged build passes (exit 0);
#   3. an injected slowdown (--probe-args "--repeat-work 2": the work done twice) fails with exit 1;
#   4. a usage error (unknown probe) exits 2, not 1.
# Exit 77 (ctest SKIP) when valgrind is missing.
set -uo pipefail
probe=$1
gate="$(dirname "$0")/gate.py"
name=${2:-hd}
command -v valgrind >/dev/null || { echo "valgrind not installed: skipped"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
base="$tmp/baseline.json"
fail() { echo "test_gate: FAIL: $*"; exit 1; }

/usr/bin/python3 "$gate" --probe "$probe" --baseline "$base" --only "$name" --update || fail "--update exited $?"
/usr/bin/python3 "$gate" --probe "$probe" --baseline "$base" --only "$name"; rc=$?
[[ $rc == 0 ]] || fail "unchanged build: expected exit 0, got $rc"
/usr/bin/python3 "$gate" --probe "$probe" --baseline "$base" --only "$name" --probe-args "--repeat-work 2"; rc=$?
[[ $rc == 1 ]] || fail "injected 2x slowdown: expected exit 1, got $rc"
/usr/bin/python3 "$gate" --probe "$probe" --baseline "$base" --only no_such_probe 2>/dev/null; rc=$?
[[ $rc == 2 ]] || fail "unknown probe: expected exit 2, got $rc"
echo "test_gate: ok (unchanged passes, --repeat-work 2 fails with 1, usage error gives 2)"
