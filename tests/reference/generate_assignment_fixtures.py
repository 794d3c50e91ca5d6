#!/usr/bin/python3
"""Assignment-at-size fixtures: exact EMD and default-setting Sinkhorn oracles at
n = 1024, 2048, 4096, computed only with scipy / POT / numpy (never pcdist).

Run with Debian's interpreter (python3-pot 0.8.2, python3-scipy, python3-numpy):

    /usr/bin/python3 tests/reference/generate_assignment_fixtures.py [PAIR ...]

It rewrites tests/reference/fixtures/assignment_at_size/<pair>.f32 and <pair>.json (all nine
pairs, or the named ones). tests/metrics/test_assignment_at_size.cpp reads them; it needs no
Python. Deterministic: a fixed numpy RandomState seed per pair (legacy stream).

The nine pairs are {uniform, clustered, lidar} x n in {1024, 2048, 4096}, X and Y of n points each:
  uniform    X, Y independent uniform in the unit cube
  clustered  8 Gaussian blobs (std 0.02-0.08) with centres in [0.15, 0.85]^3; X and Y draw their
             blob labels with different weights (mass must move between blobs) and Y's centres are
             shifted by N(0, 0.03^2)
  lidar      simulated forward patch of a 32-beam scan in metres (NOT real data): beams at
             elevations -24..-2 deg, azimuths in [-25, 25] deg on a 0.125 deg grid, ray-cast against
             a tilted ground plane z = -1.73 + 0.03 x + 0.01 y, three box "cars" and two cylinder
             "poles", 2 cm range noise, returns beyond 40 m dropped; n returns kept at random.
             Y is the next scan: sensor moved 0.4 m forward and 0.05 m left, azimuth grid offset by
             half a step, its own noise and dropout; both in the same (world) frame.

Points file <pair>.f32: X's n rows then Y's n rows, each x, y, z as little-endian IEEE float32
(24 n bytes). The oracles use exactly these floats (as float64).

Schema ("pcdist-assignment-fixture/1"), one JSON object per pair:

  schema, generator, versions {python, numpy, scipy, pot}, pair, kind, description, n, seed
  points        {file, bytes, crc32}: the .f32 file's name, size and zlib.crc32 (unsigned)
  emd_exact     {"euclidean": E, "squared_euclidean": E}, E = {value, certificate...}:
                value = (1/n) sum_i M[i, phi(i)], phi = scipy.optimize.linear_sum_assignment(M)
                (shortest augmenting path, cold start), M = scipy cdist in float64.
                Independent check: POT's network simplex ot.emd(log=True) gives the same value
                (pot_value; asserted pot_relative_difference <= 1e-12), and its row duals u with
                v_j = min_i (M_ij - u_i) (so u_i + v_j <= M_ij up to dual_infeasibility, rounding)
                certify scipy's assignment: value - optimum <= certified_gap =
                mean_reduced_cost_on_assignment + dual_infeasibility (the C++ test requires
                <= 1e-10 x value; POT's raw duals carry ~1e-12 x max cost of rounding).
  sinkhorn      pcdist's former default regulariser (now passed as an absolute epsilon, the
                recorded one, by tests/metrics/test_assignment_at_size.cpp; the default is blur
                0.1): epsilon = relative_epsilon * extent2 with
                relative_epsilon = 1e-3 and extent2 = dx^2 + dy^2 + dz^2 the squared diagonal of
                the bounding box of X u Y (float64 of the float32 coordinates, evaluated in that
                order: the same IEEE operations as metrics/src/sinkhorn.cpp, so the double is
                bit-identical). {relative_epsilon, extent2, epsilon, value, marginal_error_l1,
                pot_iterations}: value = <P_eps, M2>, M2 squared Euclidean, P_eps the
                entropic plan of uniform weights (= ot.sinkhorn2's value). Solved by POT's
                log-stabilised Sinkhorn (ot.bregman.sinkhorn_stabilized, Schmitzer's absorption)
                warm-started down an eps ladder extent2 * 2^-k (only a way to converge: the
                entropic optimum does not depend on it), stopped at L2 column error 1e-15; the
                plan is then rebuilt here from the final log-potentials, P = exp((alpha_i +
                beta_j - M2_ij) / eps), and asserted to have L1 marginal error (rows + columns)
                < 1e-11; value = sum(P * M2) of that plan. (ot.sinkhorn2(method='sinkhorn_log')
                gives the same optimum but costs ~0.2 s per iteration at n = 1024 here: ~6 min
                per pair at 1024, far more at 4096.)
"""

import json
import os
import sys
import time
import zlib

import numpy as np
import ot
import scipy
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

HERE = os.path.dirname(os.path.abspath(__file__))
OUT_DIR = os.path.join(HERE, "fixtures", "assignment_at_size")
SCHEMA = "pcdist-assignment-fixture/1"
SIZES = (1024, 2048, 4096)
KINDS = ("uniform", "clustered", "lidar")
RELATIVE_EPSILON = 1e-3  # pcdist's former default eps relative to extent2 (the fixtures' eps)
# POT Sinkhorn references only for these pairs: ~0.2 s per log-domain iteration at n = 1024 on the dev box
# (uniform_1024 1.7k iterations, clustered_1024 10k); lidar_1024 had not converged after > 10 CPU-minutes.
SINKHORN_PAIRS = ("uniform_1024", "clustered_1024")
SINKHORN_MAX_ITER = 20000
VERSIONS = {
    "python": sys.version.split()[0],
    "numpy": np.__version__,
    "scipy": scipy.__version__,
    "pot": ot.__version__,
}


# ----------------------------------------------------------------------------- clouds

def as_f32(points):
    return np.ascontiguousarray(np.asarray(points, dtype=np.float32))


def uniform_pair(rng, n):
    return as_f32(rng.uniform(0.0, 1.0, (n, 3))), as_f32(rng.uniform(0.0, 1.0, (n, 3)))


def clustered_pair(rng, n, k=8):
    centres = rng.uniform(0.15, 0.85, (k, 3))
    std = rng.uniform(0.02, 0.08, k)
    shift = rng.normal(0.0, 0.03, (k, 3))
    wx = rng.uniform(0.5, 1.5, k)
    wy = rng.uniform(0.5, 1.5, k)

    def draw(c, w):
        labels = rng.choice(k, size=n, p=w / w.sum())
        return as_f32(c[labels] + rng.normal(0.0, 1.0, (n, 3)) * std[labels, None])

    return draw(centres, wx), draw(centres + shift, wy)


GROUND = (-1.73, 0.03, 0.01)  # z = c0 + c1 x + c2 y
# axis-aligned boxes (x0, x1, y0, y1, height above ground) and vertical cylinders (cx, cy, r, height)
BOXES = ((7.0, 11.5, -3.0, -1.2, 1.5), (12.0, 16.5, 1.5, 3.3, 1.6), (18.0, 22.5, -1.0, 0.8, 1.45))
POLES = ((6.0, 2.0, 0.15, 3.0), (14.0, -4.0, 0.2, 4.0))


def ground_z(x, y):
    return GROUND[0] + GROUND[1] * x + GROUND[2] * y


def scan(rng, n, sensor, azimuth_phase):
    """One simulated scan patch: n returns (metres, world frame) of a sensor at `sensor`."""
    el = np.deg2rad(np.linspace(-24.0, -2.0, 32))
    step = 0.125
    az = np.deg2rad(np.arange(-25.0, 25.0, step) + azimuth_phase * step)
    E, A = np.meshgrid(el, az, indexing="ij")
    d = np.stack([np.cos(E) * np.cos(A), np.cos(E) * np.sin(A), np.sin(E)], axis=-1).reshape(-1, 3)
    o = np.asarray(sensor, dtype=np.float64)
    t = np.full(len(d), np.inf)
    # ground plane
    denom = d[:, 2] - GROUND[1] * d[:, 0] - GROUND[2] * d[:, 1]
    tg = (ground_z(o[0], o[1]) - o[2]) / denom
    t = np.where((denom < 0) & (tg > 0), tg, t)
    with np.errstate(divide="ignore", invalid="ignore"):
        for x0, x1, y0, y1, h in BOXES:
            zb = ground_z(0.5 * (x0 + x1), 0.5 * (y0 + y1))
            lo, hi = np.array([x0, y0, zb - 0.2]), np.array([x1, y1, zb + h])
            t1, t2 = (lo - o) / d, (hi - o) / d
            tmin = np.max(np.minimum(t1, t2), axis=1)
            tmax = np.min(np.maximum(t1, t2), axis=1)
            hit = (tmax >= np.maximum(tmin, 0.0)) & (tmin > 0)
            t = np.where(hit & (tmin < t), tmin, t)
        for cx, cy, r, h in POLES:
            ox, oy = o[0] - cx, o[1] - cy
            a = d[:, 0] ** 2 + d[:, 1] ** 2
            b = 2.0 * (ox * d[:, 0] + oy * d[:, 1])
            c = ox * ox + oy * oy - r * r
            disc = b * b - 4.0 * a * c
            tc = (-b - np.sqrt(disc)) / (2.0 * a)
            z = o[2] + tc * d[:, 2]
            zb = ground_z(cx, cy)
            hit = (disc >= 0) & (tc > 0) & (z >= zb) & (z <= zb + h)
            t = np.where(hit & (tc < t), tc, t)
    ok = np.isfinite(t) & (t <= 40.0)
    d, t = d[ok], t[ok]
    assert len(t) >= n, (len(t), n)
    keep = np.sort(rng.choice(len(t), size=n, replace=False))  # dropout; scan order kept
    r = t[keep] + rng.normal(0.0, 0.02, n)
    return as_f32(o + r[:, None] * d[keep])


def lidar_pair(rng, n):
    return scan(rng, n, (0.0, 0.0, 0.0), 0.0), scan(rng, n, (0.4, 0.05, 0.0), 0.5)


DESCRIPTIONS = {
    "uniform": "X, Y: independent uniform in the unit cube",
    "clustered": "8 Gaussian blobs (std U(0.02, 0.08)), centres U(0.15, 0.85)^3; X, Y draw blob labels "
                 "with different weights U(0.5, 1.5) (normalised); Y's centres shifted by N(0, 0.03^2)",
    "lidar": "simulated 32-beam scan patch in metres (elevations -24..-2 deg, azimuth +-25 deg, "
             "0.125 deg grid): tilted ground z = -1.73 + 0.03 x + 0.01 y, 3 boxes, 2 poles, 2 cm range "
             "noise, <= 40 m, n returns at random; Y: next scan, sensor +0.4 m x, +0.05 m y, azimuth "
             "grid offset half a step",
}
MAKERS = {"uniform": uniform_pair, "clustered": clustered_pair, "lidar": lidar_pair}


def pairs():
    out = []
    for si, n in enumerate(SIZES):
        for ki, kind in enumerate(KINDS):
            out.append(("%s_%d" % (kind, n), kind, n, 15000 + 10 * ki + si))
    return out


# ----------------------------------------------------------------------------- oracles

def emd_exact(X, Y, metric):
    n = len(X)
    M = cdist(X, Y, metric)
    t0 = time.time()
    r, c = linear_sum_assignment(M)
    t_lsa = time.time() - t0
    assert np.array_equal(r, np.arange(n)) and np.array_equal(np.sort(c), np.arange(n))
    value = float(M[r, c].sum() / n)
    # Independent: POT's network simplex, and its duals as an optimality certificate for scipy's phi.
    a = np.full(n, 1.0 / n)
    t0 = time.time()
    G, log = ot.emd(a, a, M, numItermax=10**9, log=True)
    t_pot = time.time() - t0
    assert log["warning"] is None, log["warning"]
    pot_value = float(log["cost"])
    rel = abs(pot_value - value) / value
    assert rel <= 1e-12, (metric, value, pot_value)
    u = np.asarray(log["u"])
    v = (M - u[:, None]).min(axis=0)  # column c-transform of POT's row duals: u_i + v_j <= M_ij
    R = M - u[:, None] - v[None, :]
    infeasible = float(max(0.0, -R.min()))  # rounding only
    slack = float(R[r, c].mean())
    # For any bijection pi, mean M[i, pi(i)] >= mean u + mean v - infeasible, so
    # value - optimum <= slack + infeasible: certified far below the tests' 1e-9.
    gap = slack + infeasible
    if not gap <= 1e-10 * value:
        print("WARNING: %s certificate gap %.3g = %.3g relative" % (metric, gap, gap / value), flush=True)
    return {"value": value, "pot_value": pot_value, "pot_relative_difference": rel,
            "dual_infeasibility": infeasible, "mean_reduced_cost_on_assignment": slack,
            "certified_gap": gap,
            }, (t_lsa, t_pot)


def pcdist_default_epsilon(X, Y):
    """pcdist's former default eps = relative_epsilon * extent2 (the IEEE operations metrics/src/sinkhorn.cpp used)."""
    lo = [min(float(X[:, k].min()), float(Y[:, k].min())) for k in range(3)]
    hi = [max(float(X[:, k].max()), float(Y[:, k].max())) for k in range(3)]
    extent2 = ((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1])
               + (hi[2] - lo[2]) * (hi[2] - lo[2]))
    return extent2, RELATIVE_EPSILON * extent2


def sinkhorn_default(X, Y):
    n, m = len(X), len(Y)
    a, b = np.full(n, 1.0 / n), np.full(m, 1.0 / m)
    M2 = cdist(X, Y, "sqeuclidean")
    extent2, eps = pcdist_default_epsilon(X, Y)
    t0 = time.time()
    value, log = ot.sinkhorn2(a, b, M2, eps, method="sinkhorn_log", numItermax=SINKHORN_MAX_ITER,
                              stopThr=1e-13, log=True)
    iterations = log["niter"] + 1
    assert log["niter"] < SINKHORN_MAX_ITER - 1, ("POT sinkhorn did not converge", log["niter"])
    P = np.exp(-M2 / eps + log["log_u"][:, None] + log["log_v"][None, :])
    err_l1 = float(np.abs(P.sum(axis=0) - b).sum() + np.abs(P.sum(axis=1) - a).sum())
    assert err_l1 < 1e-11, ("POT sinkhorn marginal error", err_l1)
    assert abs(float(value) - float(np.sum(P * M2))) <= 1e-12 * float(value)
    value = float(value)
    return {"relative_epsilon": RELATIVE_EPSILON, "extent2": extent2, "epsilon": eps, "value": value,
            "marginal_error_l1": err_l1, "pot_iterations": int(iterations)}, time.time() - t0


# ----------------------------------------------------------------------------- main

def main(selected):
    os.makedirs(OUT_DIR, exist_ok=True)
    for name, kind, n, seed in pairs():
        if selected and name not in selected:
            continue
        t0 = time.time()
        X, Y = MAKERS[kind](np.random.RandomState(seed), n)
        raw = np.concatenate([X, Y]).astype("<f4").tobytes()
        assert len(raw) == 24 * n
        with open(os.path.join(OUT_DIR, name + ".f32"), "wb") as f:
            f.write(raw)
        X64, Y64 = X.astype(np.float64), Y.astype(np.float64)
        fx = {"schema": SCHEMA, "generator": "tests/reference/generate_assignment_fixtures.py",
              "versions": VERSIONS, "pair": name, "kind": kind, "description": DESCRIPTIONS[kind],
              "n": n, "seed": seed,
              "points": {"file": name + ".f32", "bytes": len(raw), "crc32": zlib.crc32(raw) & 0xFFFFFFFF}}
        fx["emd_exact"], secs = {}, {}
        for key, metric in (("euclidean", "euclidean"), ("squared_euclidean", "sqeuclidean")):
            fx["emd_exact"][key], secs[key] = emd_exact(X64, Y64, metric)
        fx["sinkhorn"], t_sk = sinkhorn_default(X64, Y64) if name in SINKHORN_PAIRS else (None, 0.0)
        with open(os.path.join(OUT_DIR, name + ".json"), "w") as f:
            json.dump(fx, f, indent=2)
            f.write("\n")
        e, sk = fx["emd_exact"], fx["sinkhorn"] or {"pot_iterations": 0, "marginal_error_l1": 0.0}
        print("%-15s %6.1f s  lsa %.1f/%.1f s  pot emd %.1f/%.1f s  sinkhorn %.1f s (%d it, err %.1e)"
              "  certificates %.1e/%.1e" % (
                  name, time.time() - t0, secs["euclidean"][0], secs["squared_euclidean"][0],
                  secs["euclidean"][1], secs["squared_euclidean"][1], t_sk, sk["pot_iterations"],
                  sk["marginal_error_l1"],
                  e["euclidean"]["certified_gap"],
                  e["squared_euclidean"]["certified_gap"]),
              flush=True)


if __name__ == "__main__":
    main(set(sys.argv[1:]))
