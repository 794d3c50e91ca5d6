#!/usr/bin/python3
"""The multiscale Sinkhorn solver against the dense one and against POT, at the default blur (0.1 m).

Run with the Python of the installed pcdist package (scripts/test_python.sh's venv):
    build/venv/bin/python bench/reference/sinkhorn_multiscale.py --out results/reference/sinkhorn_multiscale

Inputs (float32, metres):
- lidar: the N points nearest to (12, 2, -1) m in two real KITTI scans (000000 and 000001, as
  compare.py's patches) when --kitti exists, else compare.py's synthetic scan-line patch;
- uniform: two independent uniform clouds in a 4 m cube (point spacing 0.16-0.25 m at these sizes, a
  few blurs, as on a lidar patch).
For every input and N of --sizes, both solvers run the same problem at blur 0.1 m (eps = 2 blur^2 =
0.02 m^2) to --tolerance (L1 marginal error) and the table gives each value, <P_eps, C> and OT_eps, with
their relative difference (the contract: at most 1e-6), iterations, the kept kernel entries and the
bound on the truncated mass. At the sizes of --pot (lidar 2048, uniform 512: POT needs 4790 and 22030
iterations there, 9 and 8 minutes) both are checked against POT's ot.sinkhorn2 (log domain, no epsilon
scaling, stopThr --pot-tolerance on its L2 marginal error) on the same float64 cost matrix, pcdist then
solving to --pot-check-tolerance.
Wall seconds on PCDIST_THREADS threads (default: all), for scale only.
Writes OUT.json and OUT.md.
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import ot
import pcdist

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from compare import kitti_patch, scanline_patch  # noqa: E402
from table_support import provenance  # noqa: E402  (scripts/, not a package)

BLUR = 0.1  # m: pcdist's default; eps = 2 blur^2
CENTRE = (12.0, 2.0, -1.0)
CUBE = 4.0  # m, side of the uniform clouds' cube
CONTRACT = 1e-6


def clouds(kind, n, kitti):
    if kind == "lidar":
        if kitti:
            return (kitti_patch(os.path.join(kitti, "000000.bin"), n, CENTRE),
                    kitti_patch(os.path.join(kitti, "000001.bin"), n, CENTRE))
        return scanline_patch(n, 1), scanline_patch(n, 2)
    rng = np.random.default_rng(n)
    return ((CUBE * rng.random((n, 3))).astype(np.float32), (CUBE * rng.random((n, 3))).astype(np.float32))


def solve(x, y, solver, tolerance):
    t0 = time.perf_counter()
    value, d = pcdist.sinkhorn(x, y, blur=BLUR, solver=solver, tolerance=tolerance, max_iterations=100000,
                               details=True)
    seconds = time.perf_counter() - t0
    if d["status"] != "converged":
        sys.exit(f"sinkhorn_multiscale.py: the {solver} solver did not converge ({d['status']}, "
                 f"marginal error {d['marginal_error']:.3g} after {d['iterations']} iterations)")
    return {"solver": d["solver"], "value": value, "regularized_value": d["regularized_value"],
            "iterations": d["iterations"], "marginal_error": d["marginal_error"],
            "kept_entries": d["kept_entries"], "kernel_fraction": d["kernel_fraction"],
            "truncated_mass_bound": d["truncated_mass_bound"], "seconds": seconds}


def relative(a, b):
    return abs(a - b) / abs(b)


def pot_value(x, y, tolerance):
    """ot.sinkhorn2 (log domain) on the same squared-distance cost: (value, iterations, seconds)."""
    xd, yd = x.astype(np.float64), y.astype(np.float64)
    a, b = np.full(len(x), 1.0 / len(x)), np.full(len(y), 1.0 / len(y))
    t0 = time.perf_counter()
    value, log = ot.sinkhorn2(a, b, ot.dist(xd, yd), 2.0 * BLUR * BLUR, method="sinkhorn_log", numItermax=1000000,
                              stopThr=tolerance, log=True)
    return float(value), int(log["niter"]), time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kitti", default="../shared/data/kitti")
    ap.add_argument("--sizes", type=int, nargs="+", default=[4096, 8192, 16384])
    ap.add_argument("--pot", nargs="*", default=["lidar:2048", "uniform:512"], help="INPUT:N of the POT checks")
    ap.add_argument("--tolerance", type=float, default=1e-6, help="pcdist's L1 marginal error, both solvers")
    ap.add_argument("--pot-tolerance", type=float, default=1e-9, help="POT's stopThr")
    ap.add_argument("--pot-check-tolerance", type=float, default=1e-9, help="pcdist's tolerance in the POT checks")
    ap.add_argument("--out", default="results/reference/sinkhorn_multiscale")
    args = ap.parse_args()
    kitti = args.kitti if os.path.isdir(args.kitti) else None
    pot_sizes = {}
    for item in args.pot:
        kind, _, n = item.partition(":")
        if kind not in ("lidar", "uniform") or not n.isdigit():
            sys.exit(f"sinkhorn_multiscale.py: --pot takes lidar:N or uniform:N, got '{item}'")
        pot_sizes.setdefault(kind, []).append(int(n))
    prov = provenance()  # the revision that runs, whatever is committed meanwhile
    rows, pot_rows = [], []
    for kind in ("lidar", "uniform"):
        for n in args.sizes:
            x, y = clouds(kind, n, kitti)
            dense, ms = solve(x, y, "dense", args.tolerance), solve(x, y, "multiscale", args.tolerance)
            rows.append({"input": kind, "n": n, "dense": dense, "multiscale": ms,
                         "value_difference": relative(ms["value"], dense["value"]),
                         "regularized_difference": relative(ms["regularized_value"], dense["regularized_value"])})
            print(f"{kind} {n}: value {ms['value']:.10g} vs {dense['value']:.10g} "
                  f"(rel {rows[-1]['value_difference']:.2e}), {ms['seconds']:.1f} s vs {dense['seconds']:.1f} s",
                  flush=True)
        for n in pot_sizes.get(kind, []):
            x, y = clouds(kind, n, kitti)
            dense = solve(x, y, "dense", args.pot_check_tolerance)
            ms = solve(x, y, "multiscale", args.pot_check_tolerance)
            value, iterations, seconds = pot_value(x, y, args.pot_tolerance)
            pot_rows.append({"input": kind, "n": n, "pot_value": value, "pot_iterations": iterations,
                             "pot_seconds": seconds, "dense": dense, "multiscale": ms,
                             "dense_difference": relative(dense["value"], value),
                             "multiscale_difference": relative(ms["value"], value)})
            print(f"{kind} {n} against POT: {value:.10g} ({iterations} iterations, {seconds:.0f} s)",
                  flush=True)
    lidar_source = "KITTI 000000 / 000001" if kitti else "synthetic scan-line patch"
    settings = {"blur": BLUR, "epsilon": 2.0 * BLUR * BLUR, "tolerance": args.tolerance,
                "pot_tolerance": args.pot_tolerance, "pot_check_tolerance": args.pot_check_tolerance, "lidar": lidar_source, "uniform_cube_m": CUBE,
                "threads": os.environ.get("PCDIST_THREADS", "all"), "contract": CONTRACT}
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out + ".json", "w") as f:
        json.dump({"settings": settings, "dense_vs_multiscale": rows, "pot": pot_rows, "provenance": prov}, f,
                  indent=2)
    with open(args.out + ".md", "w") as f:
        f.write(f"Made by `build/venv/bin/python bench/reference/sinkhorn_multiscale.py` at revision "
                f"`{prov['revision']}`: both pcdist solvers at blur {BLUR} m (eps {2 * BLUR * BLUR:g} m^2) to an L1 "
                f"marginal error of {args.tolerance:g}; lidar = the N points nearest to {CENTRE} m in "
                f"{lidar_source}, uniform = a {CUBE:g} m cube. Contract: relative difference at most {CONTRACT:g}.\n\n")
        f.write("| input | N | <P, C> dense | <P, C> multiscale | relative difference | OT_eps relative difference | "
                "iterations dense / multiscale | kept entries (fraction) | truncated mass bound | seconds dense / multiscale |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            d, m = r["dense"], r["multiscale"]
            f.write(f"| {r['input']} | {r['n']} | {d['value']:.10g} | {m['value']:.10g} | {r['value_difference']:.1e} | "
                    f"{r['regularized_difference']:.1e} | {d['iterations']} / {m['iterations']} | "
                    f"{m['kept_entries']:.3g} ({m['kernel_fraction']:.3f}) | {m['truncated_mass_bound']:.1e} | "
                    f"{d['seconds']:.1f} / {m['seconds']:.1f} |\n")
        if pot_rows:
            f.write(f"\nAgainst POT {ot.__version__} `ot.sinkhorn2(a, b, M, {2 * BLUR * BLUR:g}, method=\"sinkhorn_log\", "
                    f"stopThr={args.pot_tolerance:g})` on the same float64 cost matrix, pcdist to an L1 marginal error "
                    f"of {args.pot_check_tolerance:g}:\n\n")
            f.write("| input | N | POT | POT iterations (seconds) | dense | relative difference | multiscale | "
                    "relative difference |\n|---|---|---|---|---|---|---|---|\n")
            for r in pot_rows:
                f.write(f"| {r['input']} | {r['n']} | {r['pot_value']:.10g} | {r['pot_iterations']} "
                        f"({r['pot_seconds']:.0f}) | {r['dense']['value']:.10g} | {r['dense_difference']:.1e} | "
                        f"{r['multiscale']['value']:.10g} | {r['multiscale_difference']:.1e} |\n")
    worst = max([r["value_difference"] for r in rows] + [r["regularized_difference"] for r in rows] + [0.0])
    if worst > CONTRACT:
        sys.exit(f"sinkhorn_multiscale.py: the solvers differ by {worst:.2e} relative, above {CONTRACT:g}")


if __name__ == "__main__":
    main()
