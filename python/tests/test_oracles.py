"""Values against independent oracles: scipy (cKDTree, linear_sum_assignment), NumPy implementations of
SWD / SGW on the same directions and a dense log-domain Sinkhorn, and the `pcdist distance` CLI when it is
built. Oracles see the float32-rounded coordinates the C++ reads, in float64 (as_f32)."""
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree
from scipy.special import logsumexp

import pcdist
from conftest import as_f32, cloud

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def pair(rng):
    return as_f32(cloud(rng, 300)), as_f32(cloud(rng, 220, scale=1.3) + 0.2)


@pytest.fixture
def equal_pair(rng):
    return as_f32(cloud(rng, 200)), as_f32(cloud(rng, 200, scale=1.3) + 0.2)


def test_chamfer_and_hausdorff_against_ckdtree(pair):
    x, y = pair
    dxy, _ = cKDTree(y).query(x)
    dyx, _ = cKDTree(x).query(y)
    assert pcdist.chamfer(x, y) == pytest.approx((dxy ** 2).mean() + (dyx ** 2).mean(), rel=1e-12)
    assert pcdist.chamfer(x, y, squared=False) == pytest.approx(dxy.mean() + dyx.mean(), rel=1e-12)
    assert pcdist.hausdorff(x, y) == pytest.approx(max(dxy.max(), dyx.max()), rel=1e-12)


def test_emd_against_linear_sum_assignment(equal_pair):
    x, y = equal_pair
    cost = np.linalg.norm(x[:, None] - y[None], axis=-1)
    rows, cols = linear_sum_assignment(cost)
    exact = cost[rows, cols].mean()
    assert pcdist.emd(x, y, exact=True) == pytest.approx(exact, rel=1e-12)
    value, d = pcdist.emd(x, y, details=True)
    assert exact - 1e-12 <= value <= exact + d["gap_bound"] + 1e-12
    assert d["gap_bound"] <= 1e-3 * value  # the default relative_gap


def quantile_wp(u, v, p):
    """W_p^p between uniform measures on the points u, v of a line: the integral over t in [0, 1] of
    |F_u^-1(t) - F_v^-1(t)|^p, exactly, on the union of both quantile functions' breakpoints."""
    u, v = np.sort(u), np.sort(v)
    t = np.union1d(np.arange(len(u) + 1) / len(u), np.arange(len(v) + 1) / len(v))
    mid = (t[:-1] + t[1:]) / 2
    qu = u[np.minimum((mid * len(u)).astype(int), len(u) - 1)]
    qv = v[np.minimum((mid * len(v)).astype(int), len(v) - 1)]
    return (np.abs(qu - qv) ** p * np.diff(t)).sum()


@pytest.mark.parametrize("p", [1, 2])
def test_swd_against_numpy_on_the_same_directions(pair, p):
    x, y = pair  # 300 and 220 points: quantile functions with different breakpoints
    theta = pcdist.random_directions(50, 9)
    per_direction = [quantile_wp(x @ t, y @ t, p) for t in theta]
    expected = np.mean(per_direction) if p == 1 else np.sqrt(np.mean(per_direction))
    assert pcdist.swd(x, y, projections=50, seed=9, p=p) == pytest.approx(expected, rel=1e-10)


def test_sgw_against_its_literal_definition(equal_pair):
    x, y = equal_pair[0][:80], equal_pair[1][:80]
    theta = pcdist.random_directions(20, 4)

    def gw_cost(u, v):  # (1/n^2) sum_{i,k} ((u_i - u_k)^2 - (v_i - v_k)^2)^2, O(n^2)
        return (((u[:, None] - u[None]) ** 2 - (v[:, None] - v[None]) ** 2) ** 2).mean()

    expected = np.mean([min(gw_cost(np.sort(x @ t), np.sort(y @ t)), gw_cost(np.sort(x @ t), np.sort(y @ t)[::-1]))
                        for t in theta])
    assert pcdist.sgw(x, y, projections=20, seed=4) == pytest.approx(expected, rel=1e-9)


def dense_sinkhorn(x, y, eps, iterations=20000):
    """Log-domain Sinkhorn on the full cost matrix, run to the fixed point: (<P, C>, OT_eps)."""
    cost = ((x[:, None] - y[None]) ** 2).sum(-1)
    log_a, log_b = -np.log(len(x)), -np.log(len(y))
    f, g = np.zeros(len(x)), np.zeros(len(y))
    for _ in range(iterations):
        f_old = f
        f = -eps * logsumexp(log_b + (g[None, :] - cost) / eps, axis=1)
        g = -eps * logsumexp(log_a + (f[:, None] - cost) / eps, axis=0)
        if np.max(np.abs(f - f_old)) < 1e-14:
            break
    plan = np.exp(log_a + log_b + (f[:, None] + g[None, :] - cost) / eps)
    return (plan * cost).sum(), f.mean() + g.mean()


def test_sinkhorn_against_a_dense_log_domain_solver(rng):
    x, y = as_f32(cloud(rng, 60)), as_f32(cloud(rng, 45))
    eps = 0.05
    transport, regularized = dense_sinkhorn(x, y, eps)
    options = {"epsilon": eps, "tolerance": 1e-12}
    assert pcdist.sinkhorn(x, y, **options) == pytest.approx(transport, rel=1e-9)
    assert pcdist.sinkhorn(x, y, regularized=True, **options) == pytest.approx(regularized, rel=1e-9)
    divergence = regularized - (dense_sinkhorn(x, x, eps)[1] + dense_sinkhorn(y, y, eps)[1]) / 2
    assert pcdist.sinkhorn(x, y, debiased=True, **options) == pytest.approx(divergence, rel=1e-8)


def test_sinkhorn_blur_is_epsilon_twice_its_square(rng):
    x, y = as_f32(cloud(rng, 60)), as_f32(cloud(rng, 45))
    for blur in (0.1, 0.2, 0.35):
        eps = 2 * blur * blur
        for variant in ({}, {"regularized": True}, {"debiased": True}):
            by_blur, d = pcdist.sinkhorn(x, y, blur=blur, tolerance=1e-12, details=True, **variant)
            assert d["epsilon"] == eps and d["epsilon_source"] == "2 blur^2"
            assert by_blur == pcdist.sinkhorn(x, y, epsilon=eps, tolerance=1e-12, **variant)  # the same eps: bit for bit
        transport, _ = dense_sinkhorn(x, y, eps)  # and the independent dense solver at 2 blur^2
        assert pcdist.sinkhorn(x, y, blur=blur, tolerance=1e-12) == pytest.approx(transport, rel=1e-9)


def test_sinkhorn_default_is_blur_one_tenth(pair):
    x, y = pair
    value, d = pcdist.sinkhorn(x, y, details=True)
    assert d["params"]["blur"] == 0.1 and d["epsilon"] == 2 * 0.1 * 0.1
    assert pcdist.metric_info("sinkhorn")["options"]["blur"]["default"] == 0.1
    assert value == pytest.approx(pcdist.sinkhorn(x, y, epsilon=0.02), rel=1e-9)  # 0.02 to within one ulp
    # an absolute length: the same clouds x10 keep eps = 0.02 (no bounding box in it)
    _, d10 = pcdist.sinkhorn(10 * x, 10 * y, details=True, max_iterations=1)
    assert d10["epsilon"] == d["epsilon"]


def test_sinkhorn_in_decimetres_with_ten_times_the_blur_is_a_hundred_times_the_value(rng):
    x, y = as_f32(cloud(rng, 70)), as_f32(cloud(rng, 50, scale=1.3) + 0.2)
    for variant in ({}, {"debiased": True}):
        metres = pcdist.sinkhorn(x, y, blur=0.1, tolerance=1e-10, **variant)
        decimetres = pcdist.sinkhorn(10 * x, 10 * y, blur=1.0, tolerance=1e-10, **variant)
        assert decimetres == pytest.approx(100 * metres, rel=1e-6)


@pytest.mark.parametrize("options, message", [
    ({"relative_epsilon": 1e-3}, r"pcdist::metrics::sinkhorn: unknown option 'relative_epsilon'"),
    ({"blur": 0.0}, r"option 'blur' must be > 0, got 0"),
    ({"blur": -0.1}, r"option 'blur' must be > 0"),
    ({"blur": float("nan")}, r"option 'blur' must be finite"),
    ({"blur": float("inf")}, r"option 'blur' must be finite"),
    ({"blur": 0.1, "epsilon": 0.05}, r"sinkhorn: option 'epsilon' cannot be given together with 'blur'"),
    ({"blur": 0.3, "epsilon": 0.05}, r"option 'epsilon' cannot be given together with 'blur'"),
])
def test_sinkhorn_refuses_relative_epsilon_bad_blur_and_both(pair, options, message):
    torch = pytest.importorskip("torch")
    import pcdist.torch as pt
    x, y = pair
    with pytest.raises(ValueError, match=message):
        pcdist.sinkhorn(x, y, **options)
    with pytest.raises(ValueError, match=message):
        pcdist.sinkhorn(x, y, details=True, **options)
    with pytest.raises(ValueError, match=message):
        pt.sinkhorn(torch.from_numpy(x), torch.from_numpy(y), **options)


def test_sinkhorn_epsilon_zero_is_use_blur(pair):
    x, y = pair
    assert pcdist.sinkhorn(x, y, blur=0.2, epsilon=0) == pcdist.sinkhorn(x, y, blur=0.2)


def cli_path():
    path = os.environ.get("PCDIST_CLI", str(ROOT / "build" / "cli" / "pcdist"))
    return path if shutil.which(path) else None


@pytest.mark.skipif(cli_path() is None, reason="no pcdist CLI built (build/cli/pcdist or $PCDIST_CLI)")
def test_values_equal_the_cli(tmp_path, equal_pair):
    x, y = (a.astype(np.float32) for a in equal_pair)
    np.save(tmp_path / "x.npy", x)
    np.save(tmp_path / "y.npy", y)
    out = subprocess.run([cli_path(), "distance", str(tmp_path / "x.npy"), str(tmp_path / "y.npy"), "--metric",
                          ",".join(pcdist.metric_names()), "--format", "json"], check=True, capture_output=True, text=True)
    metrics = json.loads(out.stdout)["metrics"]
    assert sorted(metrics) == sorted(pcdist.metric_names())
    for name in pcdist.metric_names():
        r = pcdist.evaluate(name, x, y)
        assert r.value == pytest.approx(metrics[name]["value"], rel=1e-12), name
        assert r.params == pytest.approx(metrics[name]["params"], rel=1e-12), name
