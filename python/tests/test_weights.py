"""Per-point weights (x_weights, y_weights) against independent oracles: brute-force NumPy for Chamfer,
POT's ot.sinkhorn2 / ot.emd2 with marginals a, b for Sinkhorn, POT's ot.sliced_wasserstein_distance with
a, b on the same directions for SWD; gradients by torch.autograd.gradcheck (float64, tolerances as in
test_torch_gradients.py); and the error paths (bad weights, metrics that refuse them)."""
import numpy as np
import ot
import pytest
import torch

import pcdist
import pcdist.torch as pt
from conftest import as_f32, cloud, general_position_pair, nearest_margin, projection_margin

EPS, ATOL, RTOL = 1e-3, 1e-6, 1e-3


@pytest.fixture
def pair(rng):
    return as_f32(cloud(rng, 60)), as_f32(cloud(rng, 45, scale=1.2) + 0.1)


@pytest.fixture
def weights(rng):
    a, b = rng.uniform(0.0, 2.0, 60), rng.uniform(0.0, 2.0, 45)
    a[[3, 17]] = 0.0  # zero weights: points that carry no mass
    return a, b


def brute_chamfer(x, y, a, b, squared=True):
    d2 = ((x[:, None] - y[None]) ** 2).sum(-1)
    q = (lambda t: t) if squared else np.sqrt
    return (a * q(d2.min(1))).sum() / a.sum() + (b * q(d2.min(0))).sum() / b.sum()


@pytest.mark.parametrize("squared", [True, False])
def test_chamfer_is_the_weighted_mean_of_nearest_distances(pair, weights, squared):
    (x, y), (a, b) = pair, weights
    assert pcdist.chamfer(x, y, x_weights=a, y_weights=b, squared=squared) == pytest.approx(
        brute_chamfer(x, y, a, b, squared), rel=1e-12)
    # one side weighted, the other uniform
    assert pcdist.chamfer(x, y, y_weights=b, squared=squared) == pytest.approx(
        brute_chamfer(x, y, np.ones(len(x)), b, squared), rel=1e-12)


@pytest.mark.parametrize("solver", ["dense", "multiscale"])
@pytest.mark.parametrize("debiased", [False, True])
def test_sinkhorn_matches_pot_with_marginals(pair, weights, debiased, solver):
    (x, y), (a, b) = pair, weights
    eps = 0.05
    an, bn = a / a.sum(), b / b.sum()
    C = ((x[:, None] - y[None]) ** 2).sum(-1)
    options = dict(epsilon=eps, tolerance=1e-10, solver=solver)
    # <P_eps, C>: POT's sinkhorn2 with the same marginals (the zero-weight rows carry no mass there either)
    expected = ot.sinkhorn2(an, bn, C, eps, method="sinkhorn_log", numItermax=100000, stopThr=1e-13)
    if not debiased:
        assert pcdist.sinkhorn(x, y, x_weights=a, y_weights=b, **options) == pytest.approx(float(expected), rel=1e-6)
        return
    # the debiased divergence from three POT problems: OT_eps = <P, C> + eps KL(P | a b^T)
    def ot_eps(p, q, u, v):
        M = ((p[:, None] - q[None]) ** 2).sum(-1)
        P = ot.sinkhorn(u, v, M, eps, method="sinkhorn_log", numItermax=100000, stopThr=1e-9)
        ref = np.outer(u, v)
        mask = P > 0
        return (P * M).sum() + eps * (P[mask] * np.log(P[mask] / ref[mask])).sum()
    keep = an > 0
    s = ot_eps(x[keep], y, an[keep], bn) - 0.5 * ot_eps(x[keep], x[keep], an[keep], an[keep]) - 0.5 * ot_eps(y, y, bn, bn)
    assert pcdist.sinkhorn(x, y, x_weights=a, y_weights=b, debiased=True, **options) == pytest.approx(s, rel=1e-5, abs=1e-9)


@pytest.mark.parametrize("p", [1, 2])
def test_swd_matches_pot_on_the_same_directions(pair, weights, p):
    (x, y), (a, b) = pair, weights
    theta = pcdist.random_directions(40, 5)
    expected = ot.sliced_wasserstein_distance(x, y, a / a.sum(), b / b.sum(), n_projections=40, p=p,
                                              projections=theta.T)
    assert pcdist.swd(x, y, x_weights=a, y_weights=b, projections=40, seed=5, p=p) == pytest.approx(
        float(expected), rel=1e-10)


def test_emd_takes_equal_weights_only(rng):
    x, y = as_f32(cloud(rng, 30)), as_f32(cloud(rng, 30))
    assert pcdist.emd(x, y, exact=True, x_weights=np.full(30, 2.0), y_weights=np.ones(30)) == pcdist.emd(x, y, exact=True)
    # the value it refuses to approximate is POT's exact transport with those marginals
    with pytest.raises(ValueError, match=r"pcdist\.emd: .*weights must all be equal"):
        pcdist.emd(x, y, x_weights=np.arange(1.0, 31.0))
    with pytest.raises(ValueError, match=r"pcdist\.emd\(exact=True\): .*weights must all be equal"):
        pcdist.emd(x, y, exact=True, y_weights=np.arange(1.0, 31.0))


def test_exact_emd_with_uniform_weights_is_pots_emd2(rng):
    x, y = as_f32(cloud(rng, 25)), as_f32(cloud(rng, 25))
    M = np.linalg.norm(x[:, None] - y[None], axis=-1)
    u = np.full(25, 1 / 25)
    assert pcdist.emd(x, y, exact=True, x_weights=np.ones(25)) == pytest.approx(ot.emd2(u, u, M), rel=1e-9)


@pytest.mark.parametrize("name,function", [("hd", pcdist.hausdorff), ("sgw", pcdist.sgw)])
def test_metrics_without_weights_refuse_them(rng, name, function):
    x = as_f32(cloud(rng, 10))
    with pytest.raises(ValueError, match=rf"pcdist\.{function.__name__}: .*per-point weights are not defined"):
        function(x, x, x_weights=np.ones(10))
    with pytest.raises(ValueError, match="per-point weights are not defined"):
        pt.distance(name, torch.tensor(x), torch.tensor(x), y_weights=torch.ones(10))


@pytest.mark.parametrize("bad,reason", [
    (np.ones(9), r"x_weights has 9 entries, one per point needed \(10 points\)"),
    (np.r_[np.ones(9), -1.0], r"x_weights must be finite and >= 0, got -1 at index 9"),
    (np.r_[np.ones(9), np.nan], r"x_weights must be finite and >= 0, got nan at index 9"),
    (np.zeros(10), r"x_weights must have a positive finite sum, got 0"),
    (np.ones((10, 1)), r"x_weights must have 1 dimension, got 2"),
    (np.array(["a"] * 10), r"x_weights must hold real numbers"),
])
def test_bad_weights_are_refused_naming_the_function(rng, bad, reason):
    x = as_f32(cloud(rng, 10))
    with pytest.raises(ValueError, match=rf"pcdist\.chamfer: {reason}"):
        pcdist.chamfer(x, x, x_weights=bad)


def test_details_report_the_weighted_terms(pair, weights):
    (x, y), (a, b) = pair, weights
    value, d = pcdist.chamfer(x, y, x_weights=a, y_weights=b, details=True)
    d2 = ((x[:, None] - y[None]) ** 2).sum(-1)
    assert d["forward"] == pytest.approx((a * d2.min(1)).sum() / a.sum(), rel=1e-12)
    assert value == pytest.approx(d["forward"] + d["backward"], rel=1e-15)
    _, s = pcdist.sinkhorn(x, y, x_weights=a, epsilon=0.05, details=True)
    assert np.isnan(s["f"][3]) and np.isnan(s["f"][17]) and np.isfinite(np.delete(s["f"], [3, 17])).all()


def gradcheck(function, x, y):
    inputs = tuple(torch.tensor(v, dtype=torch.float64, requires_grad=True) for v in (x, y))
    assert torch.autograd.gradcheck(function, inputs, eps=EPS, atol=ATOL, rtol=RTOL)


def test_weighted_chamfer_gradient(rng):
    x, y = general_position_pair(rng, 7, 5, nearest_margin, 1e-2)
    a, b = torch.tensor([1.0, 2.0, 0.5, 0.0, 3.0, 1.0, 1.0]), torch.tensor([0.2, 1.0, 2.0, 1.0, 4.0])
    gradcheck(lambda p, q: pt.chamfer(p, q, x_weights=a, y_weights=b), x, y)


@pytest.mark.parametrize("debiased", [False, True])
def test_weighted_sinkhorn_gradient(rng, debiased):
    x, y = general_position_pair(rng, 6, 5, lambda p, q: 1.0, 0.0)
    a, b = torch.tensor([1.0, 2.0, 0.5, 1.5, 3.0, 1.0]), torch.tensor([0.2, 1.0, 2.0, 1.0, 4.0])
    gradcheck(lambda p, q: pt.sinkhorn(p, q, x_weights=a, y_weights=b, epsilon=0.1, tolerance=1e-12,
                                       regularized=not debiased, debiased=debiased), x, y)


@pytest.mark.parametrize("p", [1, 2])
def test_weighted_swd_gradient(rng, p):
    theta = pcdist.random_directions(4, 11)
    x, y = general_position_pair(rng, 7, 5, lambda u, v: projection_margin(u, v, theta), 1e-2)
    a, b = torch.tensor([1.0, 2.0, 0.5, 1.5, 3.0, 1.0, 0.7]), torch.tensor([0.2, 1.0, 2.0, 1.0, 4.0])
    gradcheck(lambda u, v: pt.swd(u, v, x_weights=a, y_weights=b, projections=4, seed=11, p=p), x, y)


def test_batches_take_weights_per_cloud(rng):
    # a padded batch with (B, N) weights (the padding's weights ignored) and a ragged list give each pair's value
    x1, x2 = as_f32(cloud(rng, 8)), as_f32(cloud(rng, 5))
    y1, y2 = as_f32(cloud(rng, 6)), as_f32(cloud(rng, 7))
    a1, a2 = rng.uniform(0.1, 1, 8), rng.uniform(0.1, 1, 5)
    x = np.zeros((2, 8, 3)); x[0], x[1, :5] = x1, x2
    y = np.zeros((2, 7, 3)); y[0, :6], y[1] = y1, y2
    w = np.full((2, 8), -5.0); w[0], w[1, :5] = a1, a2
    expected = [brute_chamfer(x1, y1, a1, np.ones(6)), brute_chamfer(x2, y2, a2, np.ones(7))]
    padded = pt.chamfer(torch.tensor(x), torch.tensor(y), x_lengths=[8, 5], y_lengths=[6, 7], x_weights=torch.tensor(w),
                        reduction="none")
    ragged = pt.chamfer([torch.tensor(x1), torch.tensor(x2)], [torch.tensor(y1), torch.tensor(y2)],
                        x_weights=[a1, a2], reduction="none")
    np.testing.assert_allclose(padded.numpy(), expected, rtol=1e-12)
    np.testing.assert_allclose(ragged.numpy(), expected, rtol=1e-12)
    with pytest.raises(ValueError, match=r"x_weights\[1\] must be finite and >= 0"):
        pt.chamfer([torch.tensor(x1), torch.tensor(x2)], [torch.tensor(y1), torch.tensor(y2)], x_weights=[a1, -a2])


def test_loss_modules_take_weights(pair, weights):
    (x, y), (a, b) = pair, weights
    loss = pt.nn.SWDLoss(projections=20, seed=3)(torch.tensor(x), torch.tensor(y), x_weights=torch.tensor(a),
                                                 y_weights=torch.tensor(b))
    assert float(loss) == pytest.approx(pcdist.swd(x, y, x_weights=a, y_weights=b, projections=20, seed=3), rel=1e-12)
