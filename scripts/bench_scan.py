"""Whole-scan benchmarks: every metric that scales to full lidar scans (cd, hd, swd, sgw; emd on one thread
and with two asynchronous bidders on two, benchmark family emd_bidders2, tabulated as emd with 2 threads;
sinkhorn at 8192 only) on two simulated HDL-64E scans subsampled to N = 8192 .. 131072 (131072: the whole
scans), the median of each family's repetitions (5; sinkhorn 1) of `BM_<metric>/scan/threads:T/N:<N>` of
pcdist_bench, the growth per doubling of N, then each metric's peak memory at its largest N
(`/usr/bin/time -v`, one process per metric). Writes results/bench/scan.{json,csv,md} and
plots/runtime_scale.{png,svg}.
    /usr/bin/python3 scripts/bench_scan.py [--bench build/bench/pcdist_bench]
    /usr/bin/python3 scripts/bench_scan.py --plot-only   # only the figures, from the committed scan.{json,csv}"""
import argparse
import json
import os
import math
import re
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
import table_support  # noqa: E402

# benchmark families shown as another metric's row: the auction with two bidders is "emd, 2 threads"
ALIASES = {"emd_bidders2": "emd"}
NOTES = {("emd", 2): " (bidders = 2)"}
NAME = re.compile(r"^BM_(\w+)/scan/threads:(\d+)/N:(\d+)")


def peak_rss_mb(bench, benchmark_filter):
    run = subprocess.run(["/usr/bin/time", "-v", bench, f"--benchmark_filter={benchmark_filter}", "--benchmark_min_time=0.01"],
                         capture_output=True, text=True, env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    if run.returncode != 0:
        sys.exit(f"bench_scan.py: {bench} --benchmark_filter={benchmark_filter} failed:\n{run.stderr}")
    return int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", run.stderr).group(1)) / 1024


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default="build/bench/pcdist_bench")
    ap.add_argument("--pcdist", default="build/cli/pcdist", help="the binary that lists the metrics")
    ap.add_argument("--out", default="results/bench/scan")
    ap.add_argument("--png", default="plots/runtime_scale.png")
    ap.add_argument("--plot-only", action="store_true", help="draw the figures from --out.{json,csv}; run nothing")
    args = ap.parse_args()
    if args.plot_only:
        plot(args, json.load(open(args.out + ".json"))["provenance"]["revision"])
        return
    rev, prov = table_support.revision(), table_support.provenance()  # the revision that runs
    raw = args.out + "_benchmark.json"
    subprocess.run([args.bench, "--benchmark_filter=/scan/", "--benchmark_min_time=0.01", f"--benchmark_out={raw}",
                    "--benchmark_out_format=json"], check=True, env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    doc = json.load(open(raw))
    runs = {}  # (metric, threads, n) -> its repetitions
    for b in doc["benchmarks"]:
        m = NAME.match(b["name"])
        if not m or b.get("run_type") == "aggregate" or b["name"].endswith(("_BigO", "_RMS")):
            continue
        key = (ALIASES.get(m.group(1), m.group(1)), int(m.group(2)), int(m.group(3)))
        runs.setdefault(key, []).append(b)
    rows = []
    for (metric, threads, n), reps in runs.items():
        last = reps[-1]
        rows.append({"metric": metric, "threads": threads, "n": n, "repetitions": len(reps),
                     "real_s": statistics.median(b["real_time"] for b in reps) / 1e3,
                     "cpu_s": statistics.median(b["cpu_time"] for b in reps) / 1e3, "value": last.get("value"),
                     "converged": all(b.get("converged", 1) == 1 for b in reps),
                     "marginal_error": last.get("marginal_error"), "iterations": last.get(f"{metric}_iterations")})
    # every metric pcdist lists that has whole-scan benchmarks, in report order
    metrics = [m for m in table_support.metric_names(args.pcdist, every=True) if any(r["metric"] == m for r in rows)]
    unknown = sorted({r["metric"] for r in rows} - set(metrics))
    if unknown:
        sys.exit(f"bench_scan.py: benchmarks of {', '.join(unknown)}, which `{args.pcdist} metrics` does not list")
    memory, largest = {}, {}
    baseline = peak_rss_mb(args.bench, "^BM_cd/scan/threads:1/N:8192/")
    for metric in metrics:
        largest[metric] = max(r["n"] for r in rows if r["metric"] == metric)
        threads = min(r["threads"] for r in rows if r["metric"] == metric and r["n"] == largest[metric])
        memory[metric] = peak_rss_mb(args.bench, f"^BM_{metric}/scan/threads:{threads}/N:{largest[metric]}/")
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out + ".csv", "w") as f:
        f.write("metric,threads,n,real_s,cpu_s\n")
        for r in rows:
            f.write(f"{r['metric']},{r['threads']},{r['n']},{r['real_s']:.6g},{r['cpu_s']:.6g}\n")
    with open(args.out + ".json", "w") as f:
        json.dump({"runs": rows, "peak_rss_mb": memory, "peak_rss_at_n": largest, "peak_rss_mb_baseline": baseline,
                   "context": doc.get("context"), "provenance": prov}, f, indent=2)
    sizes = sorted({r["n"] for r in rows})
    with open(args.out + ".md", "w") as f:
        f.write(f"Made by `/usr/bin/python3 scripts/bench_scan.py` at revision `{rev}` (2-core shared machine): "
                f"two simulated HDL-64E street scans (seeds 3 and 4), each a seeded random subset of N points; "
                f"N = 131072 is the whole scans equalised to the smaller (127990 points). Wall seconds per call, "
                f"the median of 5 repetitions (sinkhorn: one call). Growth: (t(N_max) / t(8192))^(1 / doublings), "
                f"the time factor per doubling of N (2 is linear).\n\n")
        f.write("| metric | threads | " + " | ".join(f"N = {n}" for n in sizes) + " | growth per doubling |\n")
        f.write("|---|---|" + "---|" * len(sizes) + "---|\n")
        stopped = []
        for metric in metrics:
            for threads in (1, 2):
                cells = {r["n"]: r for r in rows if r["metric"] == metric and r["threads"] == threads}
                if not cells:
                    continue
                def cell(n):
                    if n not in cells:
                        return "-"
                    if not cells[n]["converged"]:
                        stopped.append(cells[n])
                    return f"{cells[n]['real_s']:.3g}" + ("" if cells[n]["converged"] else " (not converged)")
                lo, hi = min(cells), max(cells)
                growth = (f"{(cells[hi]['real_s'] / cells[lo]['real_s']) ** (1.0 / math.log2(hi / lo)):.2f}"
                          if hi > lo else "-")
                f.write(f"| {metric} | {threads}{NOTES.get((metric, threads), '')} | "
                        + " | ".join(cell(n) for n in sizes) + f" | {growth} |\n")
        for r in stopped:
            f.write(f"\n{r['metric']} at N = {r['n']}, {r['threads']} threads: stopped at max_iterations "
                    f"({r['iterations']:.0f} iterations, L1 marginal error {r['marginal_error']:.2g}).\n")
        f.write(f"\nPeak memory at each metric's largest N (the whole scans but for sinkhorn), one thread (sinkhorn: two) "
                f"(`/usr/bin/time -v`, the whole benchmark process: both simulated scans and their subsets included; "
                f"the same process running CD at 8192 points peaks at {baseline:.0f} MB):\n\n"
                f"| metric | N | peak RSS (MB) | above the CD-at-8192 process (MB) |\n|---|---|---|---|\n")
        for metric in metrics:
            f.write(f"| {metric} | {largest[metric]} | {memory[metric]:.0f} | {memory[metric] - baseline:+.0f} |\n")
    plot(args, rev)
    print(f"bench_scan.py: wrote {args.out}.{{json,csv,md}}, {args.png}")


def plot(args, rev):
    """plots/runtime_scale.gp on --out.csv: the PNG and the SVG beside it."""
    subprocess.run(["gnuplot", "-e", f"csv='{args.out}.csv'; png='{args.png}'; subtitle='revision {rev}'",
                    "plots/runtime_scale.gp"], check=True)


if __name__ == "__main__":
    main()
