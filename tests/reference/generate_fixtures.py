#!/usr/bin/python3
"""Reference fixtures for pcdist's metrics, computed only with POT / scipy / numpy.

Run with Debian's interpreter (python3-pot 0.8.2, python3-scipy, python3-numpy):

    /usr/bin/python3 tests/reference/generate_fixtures.py

It rewrites tests/reference/fixtures/<pair>.json, one file per cloud pair. The C++ test
tests/metrics/test_reference_fixtures.cpp reads them; it needs no Python. Deterministic:
a fixed numpy RandomState seed per pair (legacy stream, stable across numpy versions).

Schema ("pcdist-reference-fixture/1"), one JSON object per file:

  schema        "pcdist-reference-fixture/1"
  generator     "tests/reference/generate_fixtures.py"
  versions      {python, numpy, scipy, pot}
  pair          the pair name (= file stem); description: how X and Y were made
  n, m          #X, #Y
  x, y          n by 3 and m by 3 lists; each coordinate is the exact double value of a
                float32, so C++ (double)json -> (float) gives the identical float
  cd            {"squared": {value, forward, backward}, "plain": {value, forward, backward}}
                forward = mean_x min_y d^q, backward = mean_y min_x d^q, value = sum (q = 2 / 1);
                scipy cKDTree neighbours, d^2 recomputed in double from the coordinates
  hd            {value, forward, backward}: max of the two scipy directed_hausdorff values
                (asserted equal to the cKDTree maxima)
  emd_exact     (n == m only) {"euclidean": v, "squared_euclidean": v}: (1/n) sum of the
                optimal assignment's cost; scipy linear_sum_assignment, asserted equal to
                ot.emd2(a, b, M, numItermax=10**7)
  sinkhorn      list of {epsilon, value, pot_iterations, pot_marginal_error_l1,
                pot_marginal_error_l2}: value = ot.sinkhorn2(a, b, M2, epsilon,
                method='sinkhorn_log') = <P_eps, M2>, M2 squared Euclidean, epsilon absolute
                (squared-distance units); the marginal errors are of POT's final plan
  directions    L by 3 unit directions (normalised Gaussians, double)
  swd           {"p1": v, "p2": v} on exactly `directions`: p1 = mean_l W_1,
                p2 = sqrt(mean_l W_2^2), W_p^p from ot.lp.wasserstein_1d (which returns W_p^p);
                asserted equal to ot.sliced_wasserstein_distance(projections=...) after undoing
                POT 0.8.2's divide-by-50 bug
  sgw           (n == m only) mean over `directions` of min(C(sort u, sort v), C(sort u,
                reversed sort v)), C(u, v) = (1/n^2) sum_{i,k} ((u_i-u_k)^2 - (v_i-v_k)^2)^2,
                brute-force O(n^2) NumPy
  swd_monte_carlo  (some pairs only) {projections, seed, "p1": {value, standard_error},
                "p2": {value, standard_error}}: ot.sliced_wasserstein_distance with
                n_projections random directions (POT's own generator); standard errors from
                the per-direction W_p^p (p2 through the delta method)
"""

import json
import os
import sys
import time

import numpy as np
import ot
import scipy
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist, directed_hausdorff

HERE = os.path.dirname(os.path.abspath(__file__))
OUT_DIR = os.path.join(HERE, "fixtures")
SCHEMA = "pcdist-reference-fixture/1"
L_DIRECTIONS = 64
MC_PROJECTIONS = 4000
VERSIONS = {
    "python": sys.version.split()[0],
    "numpy": np.__version__,
    "scipy": scipy.__version__,
    "pot": ot.__version__,
}


# ----------------------------------------------------------------------------- clouds

def as_f32(points):
    """float32 cloud, returned as the exact float64 values of those float32s."""
    return np.asarray(points, dtype=np.float32).astype(np.float64)


def uniform(rng, n, lo=0.0, hi=1.0):
    return as_f32(rng.uniform(lo, hi, size=(n, 3)))


def clustered(rng, n, centres, std=0.05):
    k = len(centres)
    labels = np.arange(n) % k
    return as_f32(centres[labels] + rng.normal(0.0, std, size=(n, 3)))


def scanlines(rng, n, rings, ring_offset=0.0, noise=0.02, tilt=0.02):
    """Lidar-like ground patch in metres: `rings` horizontal scan lines at ranges
    5 m + 0.4 m * ring (+ offset), y uniform in [-2, 2] m, on the ground plane
    z = -1.73 + tilt * x, with `noise` (2 cm) Gaussian noise on range and height."""
    ring = np.asarray(rings)[np.arange(n) % len(rings)].astype(np.float64)
    x = 5.0 + 0.4 * ring + ring_offset + rng.normal(0.0, noise, n)
    y = rng.uniform(-2.0, 2.0, n)
    z = -1.73 + tilt * x + rng.normal(0.0, noise, n)
    return as_f32(np.stack([x, y, z], axis=1))


def unit_directions(rng, count):
    d = rng.normal(size=(count, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


# ----------------------------------------------------------------------------- metrics

def chamfer(X, Y):
    _, ix = cKDTree(Y).query(X, k=1)
    _, iy = cKDTree(X).query(Y, k=1)
    dx2 = np.sum((X - Y[ix]) ** 2, axis=1)
    dy2 = np.sum((Y - X[iy]) ** 2, axis=1)
    # brute-force cross-check of the neighbour distances
    D2 = cdist(X, Y, "sqeuclidean")
    assert np.allclose(dx2, D2.min(axis=1), rtol=1e-12, atol=0)
    assert np.allclose(dy2, D2.min(axis=0), rtol=1e-12, atol=0)
    out = {}
    for key, fx, fy in (("squared", dx2, dy2), ("plain", np.sqrt(dx2), np.sqrt(dy2))):
        out[key] = {"value": float(fx.mean() + fy.mean()),
                    "forward": float(fx.mean()), "backward": float(fy.mean())}
    return out


def hausdorff(X, Y):
    fwd = directed_hausdorff(X, Y)[0]
    bwd = directed_hausdorff(Y, X)[0]
    dx, _ = cKDTree(Y).query(X, k=1)
    dy, _ = cKDTree(X).query(Y, k=1)
    assert abs(fwd - dx.max()) <= 1e-12 * fwd and abs(bwd - dy.max()) <= 1e-12 * bwd
    return {"value": float(max(fwd, bwd)), "forward": float(fwd), "backward": float(bwd)}


def emd_exact(X, Y):
    n = len(X)
    assert n == len(Y)
    a = np.full(n, 1.0 / n)
    out = {}
    for key, metric in (("euclidean", "euclidean"), ("squared_euclidean", "sqeuclidean")):
        M = cdist(X, Y, metric)
        r, c = linear_sum_assignment(M)
        lsa = M[r, c].sum() / n
        pot = ot.emd2(a, a, M, numItermax=10**7)
        assert abs(lsa - pot) <= 1e-10 * lsa, (key, lsa, pot)
        out[key] = float(lsa)
    return out


def sinkhorn(X, Y, eps):
    n, m = len(X), len(Y)
    a, b = np.full(n, 1.0 / n), np.full(m, 1.0 / m)
    M2 = cdist(X, Y, "sqeuclidean")
    value, log = ot.sinkhorn2(a, b, M2, eps, method="sinkhorn_log", numItermax=200000,
                              stopThr=1e-13, log=True)
    P = np.exp(-M2 / eps + log["log_u"][:, None] + log["log_v"][None, :])
    err_l1 = float(np.abs(P.sum(axis=0) - b).sum() + np.abs(P.sum(axis=1) - a).sum())
    err_l2 = float(np.linalg.norm(P.sum(axis=0) - b))
    assert log["niter"] < 200000 - 1, ("POT sinkhorn did not converge", eps, log["niter"])
    assert err_l1 < 1e-11, ("POT sinkhorn marginal error", eps, err_l1)
    assert abs(float(value) - float(np.sum(P * M2))) <= 1e-12 * float(value)
    return {"epsilon": eps, "value": float(value), "pot_iterations": int(log["niter"]) + 1,
            "pot_marginal_error_l1": err_l1, "pot_marginal_error_l2": err_l2}


def wasserstein_1d_pp(X, Y, D, p):
    """Per-direction W_p^p (POT's wasserstein_1d returns the p-th power)."""
    return ot.lp.wasserstein_1d(X @ D.T, Y @ D.T, p=p)


def sliced(X, Y, D):
    L = len(D)
    w1 = wasserstein_1d_pp(X, Y, D, 1)
    w2 = wasserstein_1d_pp(X, Y, D, 2)
    # For n == m the quantile integral is the sorted-projection formula: check POT against it.
    if len(X) == len(Y):
        u, v = np.sort(X @ D.T, axis=0), np.sort(Y @ D.T, axis=0)
        assert np.allclose(w1, np.abs(u - v).mean(axis=0), rtol=1e-12, atol=0)
        assert np.allclose(w2, ((u - v) ** 2).mean(axis=0), rtol=1e-12, atol=0)
    p1, p2 = float(w1.mean()), float(np.sqrt(w2.mean()))
    # POT 0.8.2 with projections= divides the sum by the default n_projections = 50.
    for p, val in ((1, p1), (2, p2)):
        buggy = ot.sliced_wasserstein_distance(X, Y, p=p, projections=D.T)
        fixed = (buggy ** p * 50.0 / L) ** (1.0 / p)
        assert abs(fixed - val) <= 1e-12 * val, (p, fixed, val)
    return {"p1": p1, "p2": p2}


def sliced_monte_carlo(X, Y, projections, seed):
    out = {"projections": projections, "seed": seed}
    for p in (1, 2):
        val, log = ot.sliced_wasserstein_distance(X, Y, n_projections=projections, p=p,
                                                  seed=seed, log=True)
        w = np.asarray(log["projected_emds"])  # W_p^p per direction
        se_mean = w.std(ddof=1) / np.sqrt(projections)
        se = se_mean if p == 1 else se_mean / (2.0 * np.sqrt(w.mean()))
        assert abs(val - w.mean() ** (1.0 / p)) <= 1e-12 * val
        out["p%d" % p] = {"value": float(val), "standard_error": float(se)}
    return out


def sgw_cost(u, v):
    du = (u[:, None] - u[None, :]) ** 2
    dv = (v[:, None] - v[None, :]) ** 2
    return ((du - dv) ** 2).mean()


def sliced_gromov_wasserstein(X, Y, D):
    assert len(X) == len(Y)
    total = 0.0
    for theta in D:
        u, v = np.sort(X @ theta), np.sort(Y @ theta)
        total += min(sgw_cost(u, v), sgw_cost(u, v[::-1]))
    return float(total / len(D))


# ----------------------------------------------------------------------------- pairs

def make_pairs():
    pairs = []

    rng = np.random.RandomState(1001)
    pairs.append(("uniform_256", "X, Y: 256 points each, uniform in the unit cube, independent",
                  uniform(rng, 256), uniform(rng, 256), "unit"))

    rng = np.random.RandomState(1002)
    centres = rng.uniform(0.1, 0.9, size=(4, 3))
    shift = rng.normal(0.0, 0.05, size=(4, 3))
    pairs.append(("clustered_128",
                  "X: 128 points in 4 Gaussian blobs (std 0.05), centres uniform in [0.1, 0.9]^3; "
                  "Y: 128 points, same blobs with centres shifted by N(0, 0.05^2)",
                  clustered(rng, 128, centres), clustered(rng, 128, centres + shift), "unit"))

    rng = np.random.RandomState(1003)
    rings = np.arange(8)
    pairs.append(("lidar_400",
                  "X, Y: 400 points each on 8 scan lines (ranges 5 + 0.4 k m, y in [-2, 2] m) on "
                  "ground z = -1.73 + 0.02 x, 2 cm noise, metres; Y's rings 3 cm further out",
                  scanlines(rng, 400, rings), scanlines(rng, 400, rings, ring_offset=0.03),
                  "metre"))

    rng = np.random.RandomState(1004)
    pairs.append(("uniform_300_170",
                  "X: 300 points uniform in the unit cube; Y: 170 points uniform in "
                  "[0.1, 1.1]^3 (n != m, shifted)",
                  uniform(rng, 300), uniform(rng, 170, 0.1, 1.1), "unit"))

    rng = np.random.RandomState(1005)
    pairs.append(("lidar_384_192",
                  "2x upsampling geometry: X 384 points on 16 scan lines (ranges 5 + 0.4 k m); "
                  "Y 192 points on the even lines only (every second ring dropped); ground "
                  "z = -1.73 + 0.02 x, 2 cm noise, metres",
                  scanlines(rng, 384, np.arange(16)), scanlines(rng, 192, np.arange(0, 16, 2)),
                  "metre"))

    rng = np.random.RandomState(1006)
    centres = rng.uniform(0.2, 0.8, size=(3, 3))
    pairs.append(("mixed_64",
                  "X: 64 points uniform in the unit cube; Y: 64 points in 3 Gaussian blobs "
                  "(std 0.05)",
                  uniform(rng, 64), clustered(rng, 64, centres), "unit"))
    return pairs


# Absolute Sinkhorn regularisers (squared-distance units): 0.05 and 0.01 for the unit-cube
# pairs; for the metre-scale lidar patches (bounding-box diagonal ~4x the unit cube's) 0.5 and
# 0.1 m^2, roughly the same eps relative to extent^2.
SINKHORN_EPS = {"unit": (0.05, 0.01), "metre": (0.5, 0.1)}
MONTE_CARLO_PAIRS = {"uniform_256": 7, "lidar_384_192": 11}


def fixture_text(obj):
    """JSON with one point / direction per line (small diffs, readable), floats as repr."""
    lines = ["{"]
    items = list(obj.items())
    for k, (key, val) in enumerate(items):
        sep = "," if k + 1 < len(items) else ""
        if key in ("x", "y", "directions"):
            rows = [json.dumps([float(c) for c in row], separators=(",", ":")) for row in val]
            lines.append("  %s: [\n    %s\n  ]%s" % (json.dumps(key), ",\n    ".join(rows), sep))
        else:
            lines.append("  %s: %s%s" % (json.dumps(key), json.dumps(val), sep))
    lines.append("}")
    return "\n".join(lines) + "\n"


def main():
    os.makedirs(OUT_DIR, exist_ok=True)
    for k, (name, description, X, Y, scale) in enumerate(make_pairs()):
        t0 = time.time()
        n, m = len(X), len(Y)
        # directions: their own fixed stream per pair, so each file stands alone
        D = unit_directions(np.random.RandomState(2001 + k), L_DIRECTIONS)
        fx = {"schema": SCHEMA, "generator": "tests/reference/generate_fixtures.py",
              "versions": VERSIONS, "pair": name, "description": description,
              "n": n, "m": m, "x": X.tolist(), "y": Y.tolist()}
        fx["cd"] = chamfer(X, Y)
        fx["hd"] = hausdorff(X, Y)
        if n == m:
            fx["emd_exact"] = emd_exact(X, Y)
        fx["sinkhorn"] = [sinkhorn(X, Y, eps) for eps in SINKHORN_EPS[scale]]
        fx["directions"] = D.tolist()
        fx["swd"] = sliced(X, Y, D)
        if n == m:
            fx["sgw"] = sliced_gromov_wasserstein(X, Y, D)
        if name in MONTE_CARLO_PAIRS:
            fx["swd_monte_carlo"] = sliced_monte_carlo(X, Y, MC_PROJECTIONS,
                                                       MONTE_CARLO_PAIRS[name])
        # The float32 round trip the C++ test relies on.
        assert np.array_equal(np.asarray(fx["x"], np.float64).astype(np.float32).astype(np.float64), X)
        path = os.path.join(OUT_DIR, name + ".json")
        with open(path, "w") as f:
            f.write(fixture_text(fx))
        its = ", ".join("eps %g: %d it" % (s["epsilon"], s["pot_iterations"]) for s in fx["sinkhorn"])
        print("%-16s n=%d m=%d  %.1f s  (sinkhorn %s)" % (name, n, m, time.time() - t0, its))


if __name__ == "__main__":
    main()
