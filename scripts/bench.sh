#!/usr/bin/env bash
# Runtime benchmarks (bench/README.md).
#   bash scripts/bench.sh              full suite, 5 repetitions: results/bench/benchmarks.json,
#                                      results/bench/runtime.csv, plots/runtime.png (several minutes)
#   bash scripts/bench.sh --quick      N <= 4096, random inputs, 1 repetition (~1 minute):
#                                      results/bench/benchmarks_quick.json, runtime_quick.csv, plots/runtime_quick.png
#   bash scripts/bench.sh compare OLD.json NEW.json
#                                      Google Benchmark's compare.py (libbenchmark-tools): per-benchmark
#                                      time change and, with repetitions, a Mann-Whitney U test
#   bash scripts/bench.sh plot JSON    CSV + PNG from an existing run
# Extra arguments after the mode go to pcdist_bench (e.g. --benchmark_filter='BM_(cd|swd)/').
# Environment: PCDIST_BUILD_DIR (build), PCDIST_JOBS (build jobs), BENCH_REPETITIONS (5).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PCDIST_BUILD_DIR:-build}
py=/usr/bin/python3

csv_and_plot() {  # JSON CSV PNG: median real/CPU time per (metric, input, threads, N) -> CSV -> gnuplot
  local json=$1 csv=$2 png=$3
  "$py" - "$json" "$csv" <<'PY'
import csv, json, re, sys
doc = json.load(open(sys.argv[1]))
rows = {}
for b in doc["benchmarks"]:
    m = re.fullmatch(r"BM_(\w+)/(\w+)/threads:(\d+)/N:(\d+)(?:/repeats:\d+)?(?:/process_time)?(?:/real_time)?(?:_(\w+))?", b["name"])
    if not m or b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
        continue
    metric, inp, threads, n, agg = m.groups()
    key = (metric, inp, int(threads), int(n))
    if agg == "median" or key not in rows:  # the median when repeated, else the single run
        rows[key] = (b["real_time"], b["cpu_time"], b["time_unit"], b.get("repetitions", 1))
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
with open(sys.argv[2], "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["metric", "input", "threads", "N", "real_s", "cpu_s", "repetitions"])
    for (metric, inp, threads, n), (real, cpu, unit, reps) in sorted(rows.items()):
        w.writerow([metric, inp, threads, n, f"{real * scale[unit]:.6g}", f"{cpu * scale[unit]:.6g}", reps])
print(f"bench: {len(rows)} rows -> {sys.argv[2]}", file=sys.stderr)
PY
  local rev
  rev=$("$py" -c 'import json,sys; c=json.load(open(sys.argv[1]))["context"]; print(c.get("pcdist_git_revision","?"), c.get("date","")[:10])' "$json")
  gnuplot -e "csv='$csv'; png='$png'; subtitle='$rev'" plots/runtime.gp
  echo "bench: plot -> $png" >&2
}

mode=full
case "${1:-}" in
  --quick) mode=quick; shift ;;
  --full) shift ;;
  compare)
    [[ $# -ge 3 ]] || { echo "usage: scripts/bench.sh compare OLD.json NEW.json [compare.py options]" >&2; exit 2; }
    old=$2 new=$3; shift 3
    exec "$py" /usr/share/benchmark/compare.py "$@" benchmarks "$old" "$new" ;;
  plot)
    [[ $# -ge 2 ]] || { echo "usage: scripts/bench.sh plot RUN.json" >&2; exit 2; }
    base=${2%.json}; csv_and_plot "$2" "${base/benchmarks/runtime}.csv" "plots/$(basename "${base/benchmarks/runtime}").png"; exit 0 ;;
esac

# Configure again so the recorded git revision and flags are current, then build the suite only.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "${PCDIST_JOBS:-$(nproc)}" --target pcdist_bench >/dev/null
mkdir -p results/bench
export OMP_WAIT_POLICY=passive  # idle OpenMP threads sleep instead of spinning on a shared machine
if [[ $mode == quick ]]; then
  json=results/bench/benchmarks_quick.json csv=results/bench/runtime_quick.csv png=plots/runtime_quick.png
  args=(--benchmark_filter='^BM_(cd|hd|emd|swd|sgw)(_gradient)?/random/threads:1/N:(256|1024|4096)/|^BM_(emd_exact|sinkhorn)/random/threads:1/N:(256|1024)/' --benchmark_repetitions=1
        --benchmark_min_time=0.05)
else
  json=results/bench/benchmarks.json csv=results/bench/runtime.csv png=plots/runtime.png
  # the whole-scan families (input scan, seconds each) are scripts/bench_scan.py's
  args=(--benchmark_filter=-/scan/ --benchmark_repetitions="${BENCH_REPETITIONS:-5}" --benchmark_min_time=0.1)
fi
"$build_dir/bench/pcdist_bench" "${args[@]}" --benchmark_display_aggregates_only=true \
  --benchmark_out="$json" --benchmark_out_format=json "$@"
echo "bench: wrote $json" >&2
csv_and_plot "$json" "$csv" "$png"
