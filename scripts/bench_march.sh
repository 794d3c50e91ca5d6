#!/usr/bin/env bash
# The auction at N = 4096 on the -march=native build and on a portable x86-64-v3 build (AVX2, no
# AVX-512), same run, interleaved: results/bench/march.json (both Google Benchmark runs) and
# results/bench/march.md (medians and the ratio; bench/README.md includes it). ~3 minutes, most of it
# building build-v3/ (pcdist_bench only, without LibTorch).
#   bash scripts/bench_march.sh [REPETITIONS]      (default 5)
# Environment: PCDIST_BUILD_DIR (the native build, default build), PCDIST_V3_BUILD_DIR (build-v3).
set -euo pipefail
cd "$(dirname "$0")/.."
native=${PCDIST_BUILD_DIR:-build}
v3=${PCDIST_V3_BUILD_DIR:-build-v3}
reps=${1:-5}
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "bench_march.sh: REPETITIONS must be a positive integer, got '$reps'" >&2; exit 2; }
cmake -S . -B "$native" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake -S . -B "$v3" -DCMAKE_BUILD_TYPE=Release -DPCDIST_MARCH=x86-64-v3 -DPCDIST_WITH_TORCH=OFF \
  -DPCDIST_BUILD_TESTS=OFF -DPCDIST_BUILD_PYTHON=OFF >/dev/null
for b in "$native" "$v3"; do cmake --build "$b" -j "$(nproc)" --target pcdist_bench >/dev/null; done
export OMP_WAIT_POLICY=passive
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
filter='^BM_emd/(random|patch)/threads:1/N:4096/'
for ((r = 0; r < reps; ++r)); do  # interleaved, so both builds see the same machine load
  for b in native v3; do
    dir=$native; [[ $b == v3 ]] && dir=$v3
    "$dir/bench/pcdist_bench" --benchmark_filter="$filter" --benchmark_min_time=0.5 \
      --benchmark_out="$tmp/$b.$r.json" --benchmark_out_format=json >/dev/null
  done
done
mkdir -p results/bench
/usr/bin/python3 - "$tmp" "$reps" <<'PY'
import glob, json, os, statistics, subprocess, sys
tmp, reps = sys.argv[1], int(sys.argv[2])
runs = {"native": [], "v3": []}
for build in runs:
    for r in range(reps):
        runs[build].append(json.load(open(os.path.join(tmp, f"{build}.{r}.json"))))
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
def times(build, name):
    return [b["real_time"] * scale[b["time_unit"]] for doc in runs[build] for b in doc["benchmarks"] if b["name"] == name]
names = [b["name"] for b in runs["native"][0]["benchmarks"]]
rev = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip() or "unknown"
ctx = {b: runs[b][0]["context"] for b in runs}
rows = []
for name in names:
    tn, tv = times("native", name), times("v3", name)
    rows.append({"benchmark": name, "native_s": tn, "v3_s": tv, "native_median_s": statistics.median(tn),
                 "v3_median_s": statistics.median(tv), "ratio_v3_over_native": statistics.median(tv) / statistics.median(tn)})
json.dump({"provenance": {"revision": rev, "command": "bash scripts/bench_march.sh " + str(reps),
                          "native": {k: ctx["native"].get(k) for k in ("pcdist_git_revision", "pcdist_cxx_flags", "pcdist_march", "mhz_per_cpu")},
                          "v3": {k: ctx["v3"].get(k) for k in ("pcdist_git_revision", "pcdist_cxx_flags", "pcdist_march")}},
           "rows": rows}, open("results/bench/march.json", "w"), indent=1)
lines = [f"Made by `bash scripts/bench_march.sh {reps}` at revision `{rev}`: auction EMD (default gap 1e-3, one thread), "
         f"median of {reps} interleaved runs per build on this machine ({ctx['native'].get('num_cpus')} CPUs); the same bids on both builds.", "",
         "| benchmark | -march=native | -march=x86-64-v3 | v3 / native |", "|---|---|---|---|"]
for r in rows:
    lines.append(f"| `{r['benchmark'].split('/process_time')[0]}` | {r['native_median_s'] * 1e3:.0f} ms | {r['v3_median_s'] * 1e3:.0f} ms | "
                 f"{r['ratio_v3_over_native']:.2f} |")
open("results/bench/march.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
