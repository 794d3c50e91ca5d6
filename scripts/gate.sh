#!/usr/bin/env bash
# Instruction-count regression gate (bench/gate/README.md): builds the probe, counts each metric's
# instructions under callgrind on fixed inputs (one thread) and compares them with
# results/bench/instruction_baseline.json. Prints a table; exit 1 on a regression beyond the tolerance.
#   bash scripts/gate.sh                  # check (what .ci/run runs)
#   bash scripts/gate.sh --update         # re-measure and rewrite the baseline, on purpose; commit it
#   bash scripts/gate.sh --only cd,swd    # any other bench/gate/gate.py option passes through
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_BUILD_DIR:-build}
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build_dir" -j "${PCDIST_JOBS:-$(nproc)}" --target pcdist_gate_probe >/dev/null
exec /usr/bin/python3 bench/gate/gate.py --probe "$build_dir/bench/gate/pcdist_gate_probe" "$@"
