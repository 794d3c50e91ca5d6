#!/usr/bin/python3
"""pcdist against the best peer on whole-scan sizes: two simulated HDL-64E street scans (seeds 3 and 4, as
scripts/bench_scan.py), seeded random subsets of N = 8192 .. 131072 points (131072: the whole scans
equalised to the smaller), every metric that has a peer in Debian's scipy and POT:
- cd, hd: scipy cKDTree both ways (workers=-1, every core);
- emd: POT ot.emd2 (network simplex, numItermax=1e7) on the Euclidean cost, to --emd-max points (its
  N x N float64 matrix: 0.5 GB at 8192); pcdist's auction is within its gap bound of that optimum.
Sinkhorn at the default blur 0.1 m has no entry: on these subsets pcdist itself stops at max_iterations
from 8192 points (results/bench/scan.md), and POT's sinkhorn2, without epsilon scaling, needs far more
iterations (22030 on 512 uniform points, bench/reference/sinkhorn_multiscale.py).

Both sides get the same float32 arrays and the same timer (time.perf_counter around the call in this
process, medians of --repeats; a call over 20 s is run once); pcdist on PCDIST_THREADS threads (default 2).
Run with the Python of the installed package:
    build/venv/bin/python bench/reference/scan_peers.py --pcdist build/cli/pcdist --out results/bench/scan_peers
Writes OUT.json and OUT.md.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import ot
import pcdist
import scipy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from compare import ckdtree_cd, ckdtree_hd, timed  # noqa: E402
from table_support import provenance  # noqa: E402  (scripts/, not a package)

SIZES = [8192, 16384, 32768, 65536, 131072]


def simulated_scans(exe):
    with tempfile.TemporaryDirectory() as tmp:
        scans = []
        for seed in (3, 4):
            path = os.path.join(tmp, f"s{seed}.bin")
            subprocess.run([exe, "simulate", "--seed", str(seed), "--out", path], check=True, capture_output=True)
            scans.append(np.fromfile(path, dtype=np.float32).reshape(-1, 4)[:, :3].copy())
    return scans


def subsets(scans, n):
    rng = np.random.default_rng(n)
    n = min(n, *(len(s) for s in scans))
    return [s[rng.choice(len(s), n, replace=False)] for s in scans]


def peers(x, y, emd_max):
    """-> [(metric, label, function)] of the peers for this pair."""
    xd, yd = x.astype(np.float64), y.astype(np.float64)

    def emd2():
        a = np.full(len(xd), 1.0 / len(xd))
        return ot.emd2(a, a, ot.dist(xd, yd, metric="euclidean"), numItermax=10**7)

    rows = [("cd", "scipy cKDTree both ways", lambda: ckdtree_cd(xd, yd)),
            ("hd", "scipy cKDTree both ways", lambda: ckdtree_hd(xd, yd))]
    if len(x) <= emd_max:
        rows.append(("emd", "POT ot.emd2 (exact)", emd2))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pcdist", default="build/cli/pcdist", help="the binary that simulates the scans")
    ap.add_argument("--sizes", type=int, nargs="+", default=SIZES)
    ap.add_argument("--emd-max", type=int, default=8192)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="results/bench/scan_peers")
    args = ap.parse_args()
    threads = int(os.environ.get("PCDIST_THREADS", "2"))
    pcdist.set_num_threads(threads)
    prov = provenance(args.pcdist)
    scans = simulated_scans(args.pcdist)
    rows = []
    for n in args.sizes:
        x, y = subsets(scans, n)
        for metric, label, fn in peers(x, y, args.emd_max):
            ref_s, ref_value, ref_runs = timed(fn, args.repeats)
            ours_s, ours_value, _ = timed(lambda: pcdist.distance(metric, x, y), args.repeats)
            rows.append({"n": len(x), "metric": metric, "peer": label, "peer_s": ref_s, "peer_value": ref_value,
                         "peer_runs": ref_runs, "pcdist_s": ours_s, "pcdist_value": ours_value,
                         "speedup": ref_s / ours_s, "relative_difference": (ours_value - ref_value) / ref_value})
            print(f"{metric} N={len(x)}: {label} {ref_s:.3g} s, pcdist {ours_s:.3g} s ({ref_s / ours_s:.1f}x)",
                  flush=True)
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out + ".json", "w") as f:
        json.dump({"rows": rows, "pcdist_threads": threads, "repeats": args.repeats, "cpus": os.cpu_count(),
                   "pot": ot.__version__, "scipy": scipy.__version__, "provenance": prov}, f, indent=2)
    with open(args.out + ".md", "w") as f:
        f.write(f"Made by `build/venv/bin/python bench/reference/scan_peers.py` at revision `{prov['revision']}` "
                f"({os.cpu_count()} cores, pcdist on {threads} threads, cKDTree on every core; POT {ot.__version__}, "
                f"scipy {scipy.__version__}): two simulated HDL-64E street scans (seeds 3 and 4), seeded random "
                f"subsets of N points; seconds are medians of {args.repeats} calls in one process, same timer.\n\n")
        f.write("| metric | N | peer | peer (s) | pcdist (s) | speed-up | relative difference of the values |\n")
        f.write("|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['metric']} | {r['n']} | {r['peer']} | {r['peer_s']:.3g} | {r['pcdist_s']:.3g} | "
                    f"{r['speedup']:.1f}x | {r['relative_difference']:+.1e} |\n")
        f.write("\nemd: pcdist's auction (default 0.1 % gap) against the exact optimum, so its value is above it by at "
                "most its gap bound. Sinkhorn has no row: see the module's note.\n")


if __name__ == "__main__":
    main()
