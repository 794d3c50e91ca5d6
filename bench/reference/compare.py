#!/usr/bin/python3
"""Side-by-side timing and value check of pcdist against POT 0.8.2 / scipy on the same inputs.

Run with the Python of the installed pcdist package (scripts/test_python.sh's venv: Debian's python3 with
its python3-pot and python3-scipy, and pcdist):
    build/venv/bin/python bench/reference/compare.py --pcdist build/cli/pcdist --out results/reference

For every input (uniform unit-cube clouds; real KITTI patches when ../shared/data/kitti exists,
else the synthetic scan-line patch) and size N, both sides get the identical float32 clouds.
Both are timed alike: time.perf_counter around the call in this process, medians over --repeats runs
(the references with their matrix building, pcdist.distance with its NumPy conversion, as a user would
call them; a call that takes more than 20 s is run once). The speed-up is their ratio. For comparison
the table also gives the CLI's own figure: the `seconds` field of `pcdist distance --format json` in a
fresh process per run (the metric's compute time, file reading excluded, but every run a first call:
cold caches and page faults, which cost a sub-millisecond metric up to half its time).
pcdist runs on PCDIST_THREADS threads (default 1); the references on their own defaults.

Weighted cases (--cases weighted or all): the same inputs with per-point weights drawn from a fixed seed
(uniform in [0, 2), a few exactly 0), against POT with its marginals a, b (ot.sinkhorn2, and
ot.sliced_wasserstein_distance on pcdist's own directions, so the values agree to rounding) and scipy's
cKDTree with weighted means for Chamfer; timed the same way. The assignment EMDs take equal weights only;
general marginals are POT's ot.emd2 alone, listed without a pcdist column.

Writes OUT/comparison.json and OUT/comparison.md (unweighted cases), OUT/comparison_weighted.json and
OUT/comparison_weighted.md (weighted cases).
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import ot
import pcdist
import scipy
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist, directed_hausdorff

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from table_support import provenance  # noqa: E402  (scripts/, not a package)

SINKHORN_EPS = 0.01      # absolute, squared-distance units, for unit-cube clouds;
                         # other inputs get the same eps relative to their squared bbox diagonal (unit cube: 3)
SINKHORN_TOL = 1e-5      # pcdist: L1 column-marginal error; POT: L2 (stopThr) -- POT's is the looser one
PROJECTIONS = 100


def uniform_pair(n, seed):
    rng = np.random.default_rng(seed)
    return rng.random((n, 3), dtype=np.float32), rng.random((n, 3), dtype=np.float32)


def kitti_patch(path, n, centre):
    """The n points of a scan nearest to `centre` (a metric ball: a real-scan patch)."""
    pts = np.fromfile(path, dtype=np.float32).reshape(-1, 4)[:, :3]
    d = np.linalg.norm(pts - np.asarray(centre, dtype=np.float32), axis=1)
    return pts[np.argsort(d, kind="stable")[:n]].copy()


def scanline_patch(n, seed):
    """Synthetic lidar-like patch: 16 scan lines on a tilted ground plane, 2 cm noise."""
    rng = np.random.default_rng(seed)
    ring = np.arange(n) % 16
    x = 5.0 + 0.4 * ring + rng.normal(0, 0.02, n)
    y = rng.uniform(-2, 2, n)
    z = -1.73 + 0.02 * x + rng.normal(0, 0.02, n)
    return np.stack([x, y, z], 1).astype(np.float32)


def inputs(n, kitti_dir):
    yield "uniform", *uniform_pair(n, 7)
    if kitti_dir and os.path.isdir(kitti_dir):
        centre = (12.0, 2.0, -1.0)
        yield "kitti_patch", kitti_patch(os.path.join(kitti_dir, "000000.bin"), n, centre), \
            kitti_patch(os.path.join(kitti_dir, "000001.bin"), n, centre)
    else:
        yield "scanline_patch", scanline_patch(n, 1), scanline_patch(n, 2)


def timed(fn, repeats):
    times, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - t0)
        if times[-1] > 20.0:
            break
    return statistics.median(times), float(value), len(times)


def write_bin(path, cloud):
    rec = np.zeros((cloud.shape[0], 4), dtype=np.float32)
    rec[:, :3] = cloud
    rec.tofile(path)


def pcdist_call(x, y, metric, repeats, options):
    """pcdist.distance timed as the references are: (median seconds, value)."""
    seconds, value, _ = timed(lambda: pcdist.distance(metric, x, y, **options), repeats)
    return seconds, value


def pcdist_run(exe, a, b, metric, repeats, options):
    """The CLI in a fresh process per run: (median of its `seconds` fields, value, status, params)."""
    extra = [arg for name, v in options.items() for arg in (f"--{name}", repr(v))]
    times, value, status, params = [], None, None, None
    for _ in range(repeats):
        out = subprocess.run([exe, "distance", a, b, "--metric", metric, "--format", "json", *extra],
                             check=True, capture_output=True, text=True).stdout
        m = json.loads(out)["metrics"][metric]
        times.append(m["seconds"])
        value, status, params = m["value"], m["status"], m["params"]
    return statistics.median(times), value, status, params


def sinkhorn_epsilon(x, y):
    """SINKHORN_EPS for unit-cube clouds, scaled by the squared bbox diagonal otherwise (a fixed
    0.01 m^2 on metre-scale patches makes POT run for hours)."""
    both = np.vstack([x, y]).astype(np.float64)
    diag2 = float(np.sum((both.max(0) - both.min(0)) ** 2))
    return SINKHORN_EPS * diag2 / 3.0


def ckdtree_cd(xd, yd):
    """Chamfer (squared, sum of the two means) by scipy cKDTree queries both ways, every core."""
    dx, _ = cKDTree(yd).query(xd, workers=-1)
    dy, _ = cKDTree(xd).query(yd, workers=-1)
    return np.mean(dx**2) + np.mean(dy**2)


def ckdtree_hd(xd, yd):
    """Hausdorff by scipy cKDTree queries both ways, every core."""
    dx, _ = cKDTree(yd).query(xd, workers=-1)
    dy, _ = cKDTree(xd).query(yd, workers=-1)
    return max(dx.max(), dy.max())


def references(x, y, repeats, uniform):
    """-> (pcdist metric, reference label, seconds, value, runs, pcdist options)"""
    xd, yd = x.astype(np.float64), y.astype(np.float64)
    eps = SINKHORN_EPS if uniform else sinkhorn_epsilon(x, y)
    n, m = len(xd), len(yd)
    a, b = np.full(n, 1.0 / n), np.full(m, 1.0 / m)

    def emd2():
        return ot.emd2(a, b, ot.dist(xd, yd, metric="euclidean"), numItermax=10**7)

    def lsa():
        c = cdist(xd, yd)
        r, col = linear_sum_assignment(c)
        return c[r, col].mean()

    def sinkhorn():
        return ot.sinkhorn2(a, b, ot.dist(xd, yd), eps, method="sinkhorn_log",
                            numItermax=100000, stopThr=SINKHORN_TOL)

    def swd():
        return ot.sliced_wasserstein_distance(xd, yd, a, b, n_projections=PROJECTIONS, p=1, seed=0)

    def scipy_hd():
        return max(directed_hausdorff(xd, yd)[0], directed_hausdorff(yd, xd)[0])

    def sgw_numpy():
        # Vayer et al. 2019 closed form on sorted projections (identity or anti-identity), O(n) by power sums
        rng = np.random.default_rng(0)
        theta = rng.normal(size=(PROJECTIONS, 3))
        theta /= np.linalg.norm(theta, axis=1, keepdims=True)
        u = np.sort(xd @ theta.T, axis=0)
        v = np.sort(yd @ theta.T, axis=0)
        u -= u.mean(0)
        v -= v.mean(0)

        def cost(u, v):
            def cross(p, q):
                return (2 * n * (p**2 * q**2).sum(0) - 4 * (p**2 * q).sum(0) * q.sum(0)
                        - 4 * (p * q**2).sum(0) * p.sum(0) + 2 * (p**2).sum(0) * (q**2).sum(0)
                        + 4 * (p * q).sum(0) ** 2)
            return (cross(u, u) + cross(v, v) - 2 * cross(u, v)) / n**2

        return np.minimum(cost(u, v), cost(u, v[::-1])).mean()

    rows = [("cd", "scipy cKDTree both ways (workers=-1)", lambda: ckdtree_cd(xd, yd), {}),
            ("hd", "scipy cKDTree both ways (workers=-1)", lambda: ckdtree_hd(xd, yd), {}),
            ("hd", "scipy directed_hausdorff both ways", scipy_hd, {}),
            ("swd", f"ot.sliced_wasserstein_distance (L={PROJECTIONS}, p=1)", swd, {}),
            ("sinkhorn", f"ot.sinkhorn2 sinkhorn_log (reg={eps:.4g})", sinkhorn, {"epsilon": eps})]
    if n == m:
        rows += [("emd", "ot.emd2 exact (numItermax=1e7)", emd2, {}),
                 ("emd", "scipy linear_sum_assignment", lsa, {}),
                 ("emd_exact", "ot.emd2 exact (numItermax=1e7)", emd2, {}),
                 ("sgw", "NumPy closed form (Vayer 2019)", sgw_numpy, {})]
    for metric, label, fn, options in rows:
        seconds, value, runs = timed(fn, repeats)
        yield metric, label, seconds, value, runs, options


def point_weights(n, seed):
    """Per-point weights in [0, 2), every 17th exactly 0 (points that carry no mass)."""
    w = np.random.default_rng(seed).uniform(0.0, 2.0, n)
    w[::17] = 0.0
    return w


def weighted_references(x, y, repeats, uniform):
    """-> (pcdist metric or None, reference label, seconds, value, runs, pcdist options, (x_weights, y_weights))"""
    xd, yd = x.astype(np.float64), y.astype(np.float64)
    eps = SINKHORN_EPS if uniform else sinkhorn_epsilon(x, y)
    wx, wy = point_weights(len(xd), 1), point_weights(len(yd), 2)
    a, b = wx / wx.sum(), wy / wy.sum()
    theta = pcdist.random_directions(PROJECTIONS, 0)

    def ckdtree_cd():
        dx, _ = cKDTree(yd).query(xd, workers=-1)
        dy, _ = cKDTree(xd).query(yd, workers=-1)
        return a @ dx**2 + b @ dy**2

    def sinkhorn():
        return ot.sinkhorn2(a, b, ot.dist(xd, yd), eps, method="sinkhorn_log", numItermax=100000, stopThr=SINKHORN_TOL)

    def swd():
        return ot.sliced_wasserstein_distance(xd, yd, a, b, n_projections=PROJECTIONS, p=1, projections=theta.T)

    def emd2():
        return ot.emd2(a, b, ot.dist(xd, yd, metric="euclidean"), numItermax=10**7)

    rows = [("cd", "scipy cKDTree both ways, weighted means (workers=-1)", ckdtree_cd, {}),
            ("swd", f"ot.sliced_wasserstein_distance a, b (L={PROJECTIONS}, p=1, same directions)", swd,
             {"projections": PROJECTIONS, "seed": 0}),
            ("sinkhorn", f"ot.sinkhorn2 a, b sinkhorn_log (reg={eps:.4g})", sinkhorn, {"epsilon": eps}),
            (None, "ot.emd2 a, b exact (general marginals; pcdist's EMDs take equal weights only)", emd2, {})]
    for metric, label, fn, options in rows:
        seconds, value, runs = timed(fn, repeats)
        yield metric, label, seconds, value, runs, options, (wx, wy)


def write_weighted(rows, out, context, prov, repeats, threads):
    with open(os.path.join(out, "comparison_weighted.json"), "w") as f:
        json.dump(dict(context=context, provenance=prov, rows=rows), f, indent=1)
    with open(os.path.join(out, "comparison_weighted.md"), "w") as f:
        f.write(f"Made by `bench/reference/compare.py --cases weighted` at revision `{prov['revision']}` "
                f"(POT {ot.__version__}, scipy {scipy.__version__}, {os.cpu_count()} cores, pcdist on {threads} "
                f"thread(s); medians of {repeats} runs). Per-point weights uniform in [0, 2) from a fixed seed, every "
                "17th 0; both sides timed by the same timer in one Python process (pcdist through "
                "`pcdist.distance(..., x_weights=, y_weights=)`).\n\n")
        f.write("| input | N | metric | reference | reference s | pcdist s | speed-up | reference value | pcdist value "
                "| rel. diff |\n|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            if r["metric"] is None:
                f.write(f"| {r['input']} | {r['n']} | - | {r['reference']} | {r['reference_seconds']:.4g} | - | - | "
                        f"{r['reference_value']:.6g} | - | - |\n")
                continue
            f.write(f"| {r['input']} | {r['n']} | {r['metric']} | {r['reference']} | {r['reference_seconds']:.4g} | "
                    f"{r['pcdist_seconds']:.4g} | {r['speedup']:.1f}x | {r['reference_value']:.6g} | "
                    f"{r['pcdist_value']:.6g} | {r['relative_difference']:+.2e} |\n")
        f.write("\nNotes: swd uses pcdist's directions on both sides (equal values up to rounding); sinkhorn stops at "
                "the same tolerance number, L1 in pcdist and L2 in POT; pcdist's weighted Sinkhorn runs its automatic "
                "solver (dense below 4096 points, multiscale from there).\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pcdist", default=os.path.join(root, "build/cli/pcdist"))
    ap.add_argument("--sizes", type=int, nargs="+", default=[1024, 4096])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--kitti", default=os.environ.get("PCDIST_KITTI_DIR", os.path.join(root, "../shared/data/kitti")))
    ap.add_argument("--out", default=os.path.join(root, "results/reference"))
    ap.add_argument("--cases", choices=["all", "unweighted", "weighted"], default="all",
                    help="which table(s) to make: unweighted (comparison.*), weighted (comparison_weighted.*) or both")
    args = ap.parse_args()
    threads = int(os.environ.get("PCDIST_THREADS", "1"))
    pcdist.set_num_threads(threads)
    os.environ["OMP_NUM_THREADS"] = str(threads)  # the CLI runs below

    rows, weighted_rows = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            for kind, x, y in inputs(n, args.kitti):
                if args.cases != "unweighted":
                    for metric, label, ref_s, ref_v, runs, options, (wx, wy) in weighted_references(
                            x, y, args.repeats, kind == "uniform"):
                        row = dict(input=kind, n=n, metric=metric, reference=label, reference_seconds=ref_s,
                                   reference_value=ref_v, reference_runs=runs)
                        if metric is not None:
                            ours_s, ours_v = pcdist_call(x, y, metric, args.repeats,
                                                         dict(options, x_weights=wx, y_weights=wy))
                            row.update(pcdist_seconds=ours_s, pcdist_value=ours_v, speedup=ref_s / ours_s,
                                       relative_difference=(ours_v - ref_v) / abs(ref_v) if ref_v else 0.0)
                        weighted_rows.append(row)
                        ours = (f"pcdist {row['pcdist_seconds']:9.4f}s rel.diff {row['relative_difference']:+.2e}"
                                if metric is not None else "pcdist -")
                        print(f"{kind:>14} N={n:<5} weighted {metric or '-':<9} {label:<45} ref {ref_s:9.4f}s {ours}",
                              file=sys.stderr, flush=True)
                if args.cases == "weighted":
                    continue
                a, b = os.path.join(tmp, "a.bin"), os.path.join(tmp, "b.bin")
                write_bin(a, x)
                write_bin(b, y)
                for metric, label, ref_s, ref_v, runs, options in references(x, y, args.repeats, kind == "uniform"):
                    ours_s, ours_v = pcdist_call(x, y, metric, args.repeats, options)
                    cli_s, cli_v, status, params = pcdist_run(args.pcdist, a, b, metric, args.repeats, options)
                    row = dict(input=kind, n=n, metric=metric, reference=label, reference_seconds=ref_s,
                               reference_value=ref_v, reference_runs=runs, pcdist_seconds=ours_s, pcdist_value=ours_v,
                               pcdist_cli_seconds=cli_s, pcdist_cli_value=cli_v, pcdist_status=status,
                               pcdist_params=params, speedup=ref_s / ours_s, cli_speedup=ref_s / cli_s,
                               relative_difference=(ours_v - ref_v) / abs(ref_v) if ref_v else 0.0)
                    rows.append(row)
                    print(f"{kind:>14} N={n:<5} {metric:<9} {label:<45} ref {ref_s:9.4f}s  pcdist {ours_s:9.4f}s "
                          f"x{row['speedup']:7.1f} (CLI x{row['cli_speedup']:6.1f})  "
                          f"rel.diff {row['relative_difference']:+.2e}", file=sys.stderr, flush=True)

    os.makedirs(args.out, exist_ok=True)
    context = dict(command=" ".join([os.path.relpath(sys.argv[0], root)] + sys.argv[1:]), python=platform.python_version(),
                   pot=ot.__version__, scipy=scipy.__version__, numpy=np.__version__, machine=platform.machine(),
                   cpus=os.cpu_count(), sinkhorn_epsilon=SINKHORN_EPS, sinkhorn_tolerance=SINKHORN_TOL,
                   repeats=args.repeats, pcdist_threads=threads)
    if weighted_rows:
        write_weighted(weighted_rows, args.out, context, provenance(args.pcdist), args.repeats, threads)
    if args.cases == "weighted":
        return
    # a metric of pcdist's list without a reference here is named, never dropped in silence
    unreferenced = [m for m in pcdist.metric_names() if m not in {r["metric"] for r in rows}]
    if unreferenced:
        print(f"compare.py: no reference for {', '.join(unreferenced)}", file=sys.stderr)
    with open(os.path.join(args.out, "comparison.json"), "w") as f:
        json.dump(dict(context=context, provenance=provenance(args.pcdist), rows=rows), f, indent=1)
    with open(os.path.join(args.out, "comparison.md"), "w") as f:
        f.write(f"Made by `bench/reference/compare.py` at revision `{provenance(args.pcdist)['revision']}` "
                f"(POT {ot.__version__}, scipy {scipy.__version__}, {os.cpu_count()} cores, pcdist on {threads} thread(s); "
                f"medians of {args.repeats} runs, one run where a call exceeds 20 s). Both sides are timed in one "
                "Python process by the same timer (pcdist through its Python package); the CLI columns are the "
                "`seconds` field of `pcdist distance` in a fresh process per run (every run a first call).\n\n")
        f.write("| input | N | metric | reference | reference s | pcdist s | speed-up | pcdist CLI s | CLI speed-up "
                "| reference value | pcdist value | rel. diff |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['input']} | {r['n']} | {r['metric']} | {r['reference']} | {r['reference_seconds']:.4g} | "
                    f"{r['pcdist_seconds']:.4g} | {r['speedup']:.1f}x | {r['pcdist_cli_seconds']:.4g} | "
                    f"{r['cli_speedup']:.1f}x | {r['reference_value']:.6g} | "
                    f"{r['pcdist_value']:.6g} | {r['relative_difference']:+.2e} |\n")
        f.write("\nNotes: swd and sgw values differ by Monte Carlo error (different random directions, L = 100); "
                "sinkhorn stops at the same tolerance number, measured in L1 by pcdist and in L2 by POT; "
                "emd (auction) is within its reported gap bound of the exact value.\n")
        if unreferenced:
            f.write(f"\nNo reference for: {', '.join(unreferenced)}.\n")


if __name__ == "__main__":
    main()
