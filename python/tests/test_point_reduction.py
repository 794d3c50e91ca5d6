"""point_reduction and batch_reduction (PyTorch3D's names) on the pcdist.torch losses, against the
PyTorch3D semantics written out in NumPy (scipy's cKDTree for nearest neighbours, linear_sum_assignment for
the optimal assignment), gradients by gradcheck, and the reductions a metric does not have."""
import numpy as np
import pytest
import torch
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree

import pcdist.torch as pt
from conftest import as_f32, cloud, general_position_pair, nearest_margin


@pytest.fixture
def padded(rng):
    """A padded batch of two pairs with lengths, and the pairs themselves."""
    pairs = [(as_f32(cloud(rng, n)), as_f32(cloud(rng, m))) for n, m in ((9, 6), (5, 8))]
    x = np.zeros((2, 9, 3)); y = np.zeros((2, 8, 3))
    for b, (p, q) in enumerate(pairs):
        x[b, :len(p)], y[b, :len(q)] = p, q
    return torch.tensor(x), torch.tensor(y), [9, 5], [6, 8], pairs


def nearest(p, q):
    return cKDTree(q).query(p)[0]


def pytorch3d_chamfer(pairs, point_reduction, batch_reduction):
    """PyTorch3D: per point squared distances; point 'mean' / 'sum' per direction, added; batch 'mean' / 'sum'."""
    values = []
    for p, q in pairs:
        v, u = nearest(p, q) ** 2, nearest(q, p) ** 2
        values.append(v.mean() + u.mean() if point_reduction == "mean" else v.sum() + u.sum())
    values = np.array(values)
    return {"mean": values.mean(), "sum": values.sum(), None: values}[batch_reduction]


@pytest.mark.parametrize("point_reduction", ["mean", "sum"])
@pytest.mark.parametrize("batch_reduction", ["mean", "sum", None])
def test_chamfer_reductions(padded, point_reduction, batch_reduction):
    x, y, nx, ny, pairs = padded
    got = pt.chamfer(x, y, x_lengths=nx, y_lengths=ny, point_reduction=point_reduction, batch_reduction=batch_reduction)
    np.testing.assert_allclose(got.numpy(), pytorch3d_chamfer(pairs, point_reduction, batch_reduction), rtol=1e-12)
    # the same as pcdist.torch.chamfer_distance, PyTorch3D's own function
    ref, _ = pt.chamfer_distance(x, y, x_lengths=nx, y_lengths=ny, point_reduction=point_reduction,
                                 batch_reduction=batch_reduction)
    torch.testing.assert_close(got, ref, rtol=1e-12, atol=0)


def test_chamfer_per_point_values_are_padded(padded):
    x, y, nx, ny, pairs = padded
    v, u = pt.chamfer(x, y, x_lengths=nx, y_lengths=ny, point_reduction=None, batch_reduction=None)
    assert v.shape == (2, 9) and u.shape == (2, 8)
    for b, (p, q) in enumerate(pairs):
        np.testing.assert_allclose(v[b, :len(p)].numpy(), nearest(p, q) ** 2, rtol=1e-12)
        np.testing.assert_allclose(u[b, :len(q)].numpy(), nearest(q, p) ** 2, rtol=1e-12)
    assert (v[1, 5:] == 0).all() and (u[0, 6:] == 0).all()
    # a ragged list gives lists; squared=False plain distances
    vl, ul = pt.chamfer([torch.tensor(p) for p, _ in pairs],
                        [torch.tensor(q) for _, q in pairs], point_reduction=None, batch_reduction=None, squared=False)
    np.testing.assert_allclose(vl[1].numpy(), nearest(*pairs[1]), rtol=1e-12)
    np.testing.assert_allclose(ul[0].numpy(), nearest(pairs[0][1], pairs[0][0]), rtol=1e-12)


def test_hausdorff_per_point_values_and_their_max(padded):
    x, y, nx, ny, pairs = padded
    v, u = pt.hausdorff(x, y, x_lengths=nx, y_lengths=ny, point_reduction=None, batch_reduction=None)
    for b, (p, q) in enumerate(pairs):
        np.testing.assert_allclose(v[b, :len(p)].numpy(), nearest(p, q), rtol=1e-12)
        np.testing.assert_allclose(u[b, :len(q)].numpy(), nearest(q, p), rtol=1e-12)
    hd = pt.hausdorff(x, y, x_lengths=nx, y_lengths=ny, point_reduction="max", batch_reduction="sum")
    assert float(hd) == pytest.approx(sum(max(nearest(p, q).max(), nearest(q, p).max()) for p, q in pairs), rel=1e-6)


@pytest.mark.parametrize("point_reduction", ["mean", "sum", None])
def test_emd_per_point_assignment_costs(rng, point_reduction):
    pairs = [(as_f32(cloud(rng, 12)), as_f32(cloud(rng, 12))) for _ in range(2)]
    x = torch.tensor(np.stack([p for p, _ in pairs])); y = torch.tensor(np.stack([q for _, q in pairs]))
    costs = []
    for p, q in pairs:
        d = np.linalg.norm(p[:, None] - q[None], axis=-1)
        rows, cols = linear_sum_assignment(d)
        costs.append(d[rows, cols])
    costs = np.array(costs)
    got = pt.emd(x, y, exact=True, point_reduction=point_reduction,
                 batch_reduction=None if point_reduction is None else "sum")
    expected = {"mean": costs.mean(1).sum(), "sum": costs.sum(), None: costs}[point_reduction]
    np.testing.assert_allclose(got.numpy(), expected, rtol=1e-6)


def test_per_point_gradients(rng):
    x, y = general_position_pair(rng, 7, 5, nearest_margin, 1e-2)
    inputs = tuple(torch.tensor(v, requires_grad=True) for v in (x, y))
    assert torch.autograd.gradcheck(lambda p, q: pt.chamfer(p, q, point_reduction="sum"), inputs, eps=1e-3, atol=1e-6,
                                    rtol=1e-3)
    assert torch.autograd.gradcheck(lambda p, q: pt.chamfer(p, q, point_reduction=None, batch_reduction=None, squared=False)[1], inputs,
                                    eps=1e-3, atol=1e-6, rtol=1e-3)


@pytest.mark.parametrize("name", ["sinkhorn", "swd", "sgw"])
@pytest.mark.parametrize("point_reduction", ["sum", None])
def test_metrics_without_per_point_values_refuse_other_point_reductions(rng, name, point_reduction):
    x = torch.tensor(as_f32(cloud(rng, 8)))
    with pytest.raises(ValueError, match=rf"pcdist\.torch\.distance\('{name}'\): point_reduction must be 'mean' "
                                         r"\(the metric itself\): the .* has no per-point values"):
        pt.distance(name, x, x, point_reduction=point_reduction, batch_reduction=None, debiased=True)


def test_reduction_errors(rng):
    x = torch.tensor(as_f32(cloud(rng, 8)))[None]
    with pytest.raises(ValueError, match=r"pcdist\.torch\.chamfer: point_reduction=None gives per-point values"):
        pt.chamfer(x, x, point_reduction=None)
    with pytest.raises(ValueError, match=r"pcdist\.torch\.hausdorff: point_reduction must be one of 'max', None"):
        pt.hausdorff(x, x, point_reduction="mean")
    with pytest.raises(ValueError, match=r"pcdist\.torch\.chamfer: batch_reduction must be 'mean', 'sum' or None"):
        pt.chamfer(x, x, batch_reduction="none")
    with pytest.raises(ValueError, match=r"reduction and batch_reduction both reduce over the pairs"):
        pt.chamfer(x, x, reduction="sum", batch_reduction="sum")
    with pytest.raises(ValueError, match=r"per-point weights go with point_reduction='mean'"):
        pt.chamfer(x, x, x_weights=torch.ones(1, 8), point_reduction="sum")
