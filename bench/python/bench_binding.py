#!/usr/bin/env python3
"""The Python binding's cost: per-call overhead beyond the C++ metric's own time, and pcdist.torch against
plain PyTorch. Writes results/bench/python.md and results/bench/python.json (README "Python package").

Run with the venv that has pcdist installed (scripts/test_python.sh makes build/venv):
    build/venv/bin/python bench/python/bench_binding.py [--quick] [--threads T]

1. Overhead, N = 1024 uniform points: for every metric, pcdist.evaluate(name, x, y) timed around the call
   minus the C++-measured compute time it reports (Result.seconds, MetricSpec::evaluate alone), per call,
   median over many calls; the same for float64 input (rounded to float32 on the way in). For the plain
   functions (pcdist.chamfer(x, y), which return a float and report no time) and for pcdist.torch's
   forward + backward: median wall time minus the median C++ time of the same work through evaluate (with
   the gradient for torch). And the same overhead with hot caches (N = 16, microseconds of C++), and right
   after a cache-evicting NumPy sort: a metric that runs for milliseconds evicts the interpreter's working
   set, and refilling it is part of what the call costs after it (the N = 1024 rows of the slow metrics).
2. pcdist.torch vs plain PyTorch, forward + backward w.r.t. x (float32, y fixed), N = 1024 ... 16384:
   chamfer vs a torch.cdist Chamfer (squared distances, min over both directions); swd vs a sort-based
   SWD on the same 100 directions (pcdist.random_directions(100, 0)): project, sort both, mean |difference|.
   Medians of repeated calls; ratio = plain / pcdist (> 1: pcdist faster). The values are compared too.
"""
import os

# As scripts/bench.sh: OpenMP threads sleep instead of spinning between parallel regions (set before NumPy,
# torch and pcdist load libgomp). Spinning workers of one region steal the core from the next call's
# Python code on a shared 2-core machine (measured: SWD at N = 1024 7x slower under load).
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import argparse
import json
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import torch

import pcdist
import pcdist.torch as pt

ROOT = Path(__file__).resolve().parents[2]


def revision():
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], cwd=ROOT, check=True, capture_output=True,
                              text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def repeat(function, min_seconds, min_calls, max_calls):
    """Wall times of function() (s), called until min_seconds and min_calls are both reached, at most max_calls."""
    times, total = [], 0.0
    function()  # warm-up
    while len(times) < max_calls and (total < min_seconds or len(times) < min_calls):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
        total += times[-1]
    return times


def overhead(name, x, y, calls, options):
    """Per-call binding time of pcdist.evaluate: wall minus the C++ seconds of the same call."""
    pcdist.evaluate(name, x, y, **options)
    walls, extra, cxx = [], [], []
    for _ in range(calls):
        start = time.perf_counter()
        r = pcdist.evaluate(name, x, y, **options)
        wall = time.perf_counter() - start
        walls.append(wall), cxx.append(r.seconds), extra.append(wall - r.seconds)
    return statistics.median(extra), statistics.median(cxx), statistics.median(walls)


def plain_chamfer(x, y):
    d = torch.cdist(x, y).pow(2)
    return d.min(1).values.mean() + d.min(0).values.mean()


def plain_swd(x, y, theta):
    px, _ = torch.sort(x @ theta.T, dim=0)
    py, _ = torch.sort(y @ theta.T, dim=0)
    return (px - py).abs().mean()  # mean over points and directions: (1/L) sum_l W_1 for #x == #y


def forward_backward(loss, x):
    def run():
        x.grad = None
        value = loss()
        value.backward()
        return value
    return run


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls, N <= 4096 (a smoke run; results not written)")
    parser.add_argument("--threads", type=int, default=os.cpu_count(), help="threads for pcdist and torch (default: all)")
    parser.add_argument("--out", default=str(ROOT / "results" / "bench" / "python"), help="output stem (.md, .json)")
    args = parser.parse_args(argv)
    torch.set_num_threads(args.threads)
    pcdist.set_num_threads(args.threads)
    load_start = os.getloadavg()[0]
    rng = np.random.default_rng(0)
    calls = 200 if args.quick else 2000
    slow_calls = 20 if args.quick else 100

    # 1. overhead at N = 1024
    n = 1024
    x64, y64 = rng.uniform(0, 1, (n, 3)), rng.uniform(0, 1, (n, 3))
    x, y = x64.astype(np.float32), y64.astype(np.float32)
    overhead_rows = []
    for name in pcdist.metric_names():
        options = {"epsilon": 0.01} if name == "sinkhorn" else {}
        k = slow_calls if name in ("sinkhorn", "emd_exact") else calls
        o32, cxx, wall = overhead(name, x, y, k, options)
        o64, _, _ = overhead(name, x64, y64, k, options)
        overhead_rows.append({"metric": name, "calls": k, "cxx_seconds": cxx, "wall_seconds": wall,
                              "overhead_float32": o32, "overhead_float64": o64})
    # the plain functions and the torch path: wall medians against the C++ medians of the same work
    cd_cxx = statistics.median(pcdist.evaluate("cd", x, y).seconds for _ in range(calls))
    cd_wall = statistics.median(repeat(lambda: pcdist.chamfer(x, y), 0.0, calls, calls))
    cd_grad_cxx = statistics.median(pcdist.evaluate("cd", x, y, gradient_x=True).seconds for _ in range(calls))
    tx, ty = torch.from_numpy(x).requires_grad_(), torch.from_numpy(y)
    torch_wall = statistics.median(repeat(forward_backward(lambda: pt.chamfer(tx, ty), tx), 0.0, calls, calls))
    tiny_x, tiny_y = x[:16], y[:16]
    hot, _, _ = overhead("cd", tiny_x, tiny_y, calls, {})
    scratch = rng.uniform(size=1_000_000)
    evicted = []
    for _ in range(slow_calls):
        np.sort(scratch)
        start = time.perf_counter()
        r = pcdist.evaluate("cd", tiny_x, tiny_y)
        evicted.append(time.perf_counter() - start - r.seconds)
    function_rows = [
        {"call": "pcdist.evaluate('cd', x, y), N = 16, hot caches", "wall_seconds": hot, "cxx_seconds": 0.0,
         "overhead": hot, "note": "overhead only"},
        {"call": "the same, right after numpy.sort of 10^6 doubles", "wall_seconds": statistics.median(evicted),
         "cxx_seconds": 0.0, "overhead": statistics.median(evicted), "note": "overhead only"},
        {"call": "pcdist.chamfer(x, y)", "wall_seconds": cd_wall, "cxx_seconds": cd_cxx, "overhead": cd_wall - cd_cxx},
        {"call": "pcdist.torch.chamfer(x, y).backward()", "wall_seconds": torch_wall, "cxx_seconds": cd_grad_cxx,
         "overhead": torch_wall - cd_grad_cxx},
    ]

    # 2. pcdist.torch vs plain PyTorch
    sizes = [1024, 2048, 4096] if args.quick else [1024, 2048, 4096, 8192, 16384]
    theta64 = pcdist.random_directions(100, 0)
    comparison_rows = []
    for n in sizes:
        x = torch.from_numpy(rng.uniform(0, 1, (n, 3)).astype(np.float32)).requires_grad_()
        y = torch.from_numpy(rng.uniform(0, 1, (n, 3)).astype(np.float32))
        theta = torch.from_numpy(theta64.astype(np.float32))
        budget = 0.5 if args.quick else 2.0
        for metric, ours, plain in (
                ("cd", lambda: pt.chamfer(x, y), lambda: plain_chamfer(x, y)),
                ("swd", lambda: pt.swd(x, y, projections=100, seed=0), lambda: plain_swd(x, y, theta))):
            t_ours = repeat(forward_backward(ours, x), budget, 5, 200)
            t_plain = repeat(forward_backward(plain, x), budget, 3, 200)
            v_ours, v_plain = ours().item(), plain().item()
            comparison_rows.append({
                "metric": metric, "n": n, "pcdist_seconds": statistics.median(t_ours),
                "torch_seconds": statistics.median(t_plain), "pcdist_calls": len(t_ours), "torch_calls": len(t_plain),
                "ratio": statistics.median(t_plain) / statistics.median(t_ours), "pcdist_value": v_ours,
                "torch_value": v_plain, "relative_difference": (v_ours - v_plain) / v_plain})
            print(f"{metric} N={n}: pcdist {comparison_rows[-1]['pcdist_seconds']:.4g} s, torch "
                  f"{comparison_rows[-1]['torch_seconds']:.4g} s", file=sys.stderr)

    context = {"revision": revision(), "date": time.strftime("%Y-%m-%d"), "cpu": cpu_model(), "cores": os.cpu_count(),
               "threads": args.threads, "pcdist_threads": pcdist.get_num_threads(),
               "torch_threads": torch.get_num_threads(), "torch": torch.__version__, "numpy": np.__version__,
               "python": platform.python_version(), "omp_wait_policy": os.environ.get("OMP_WAIT_POLICY"),
               "load_average_start": load_start, "load_average_end": os.getloadavg()[0], "quick": args.quick}
    result = {"context": context, "overhead": overhead_rows, "functions": function_rows, "comparison": comparison_rows}
    md = markdown(result)
    print(md)
    if args.quick:
        return 0
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out + ".json").write_text(json.dumps(result, indent=2) + "\n")
    Path(args.out + ".md").write_text(md)
    print(f"wrote {args.out}.md, {args.out}.json", file=sys.stderr)
    return 0


def us(seconds):
    return f"{seconds * 1e6:.1f}"


def markdown(r):
    c = r["context"]
    lines = [
        f"Made by `build/venv/bin/python bench/python/bench_binding.py` at revision `{c['revision']}` ({c['date']}; "
        f"{c['cpu']}, {c['cores']} cores; pcdist and torch {c['threads']} threads each; torch {c['torch']}, "
        f"NumPy {c['numpy']}, Python {c['python']}; OMP_WAIT_POLICY={c['omp_wait_policy']}; load average "
        f"{c['load_average_start']:.1f} at the start, {c['load_average_end']:.1f} at the end).",
        "",
        "Per-call overhead at N = 1024 (uniform points, float32 unless stated): wall time of the Python call "
        "minus the C++ metric's own time (`Result.seconds`), median over the calls (target: <= 20 us).",
        "",
        "| metric | calls | C++ time, us | overhead float32, us | overhead float64, us |",
        "|---|---|---|---|---|",
    ]
    for row in r["overhead"]:
        lines.append(f"| {row['metric']} | {row['calls']} | {us(row['cxx_seconds'])} | {us(row['overhead_float32'])} | "
                     f"{us(row['overhead_float64'])} |")
    lines += ["", "| call (cd, N = 1024) | wall, us | C++ time of the same work, us | overhead, us |", "|---|---|---|---|"]
    for row in r["functions"]:
        if row.get("note"):  # overhead alone (wall minus C++ per call)
            lines.append(f"| {row['call']} | | | {us(row['overhead'])} |")
        else:
            lines.append(f"| `{row['call']}` | {us(row['wall_seconds'])} | {us(row['cxx_seconds'])} | {us(row['overhead'])} |")
    lines += ["", "pcdist.torch against plain PyTorch, forward + backward w.r.t. x (float32, #x = #y = N, uniform "
              "points; cd: `torch.cdist` squared, min both ways; swd: the same 100 directions, sort-based, p = 1), "
              "medians; ratio = PyTorch time / pcdist time:", "",
              "| metric | N | pcdist.torch, s | PyTorch, s | ratio | value rel. diff |", "|---|---|---|---|---|---|"]
    for row in r["comparison"]:
        lines.append(f"| {row['metric']} | {row['n']} | {row['pcdist_seconds']:.4g} | {row['torch_seconds']:.4g} | "
                     f"{row['ratio']:.1f}x | {row['relative_difference']:+.1e} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
