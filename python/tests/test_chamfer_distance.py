"""pcdist.torch.chamfer_distance against PyTorch3D's chamfer_distance semantics, written out by hand here
with brute-force neighbours (torch.cdist): reductions, lengths, weights, one-sided, and the gradients."""
import pytest
import torch

import pcdist.torch as pt
from conftest import cloud


def oracle(x, y, x_lengths, y_lengths, weights, batch_reduction, point_reduction, single_directional):
    """PyTorch3D's definition: per-point squared distance to the nearest point of the other cloud, zero in
    the padding; mean or sum over points; weights per cloud; mean (over clouds, or / weights.sum()) or sum."""
    batch = x.shape[0]
    cham_x = torch.zeros(batch, x.shape[1], dtype=x.dtype)
    cham_y = torch.zeros(batch, y.shape[1], dtype=x.dtype)
    for b in range(batch):
        d = torch.cdist(x[b, :x_lengths[b]], y[b, :y_lengths[b]]) ** 2
        cham_x[b, :x_lengths[b]] = d.min(1).values
        cham_y[b, :y_lengths[b]] = d.min(0).values
    if weights is not None:
        cham_x, cham_y = cham_x * weights[:, None], cham_y * weights[:, None]
    if point_reduction is None:
        return cham_x, cham_y
    cham_x, cham_y = cham_x.sum(1), cham_y.sum(1)
    if point_reduction == "mean":
        cham_x, cham_y = cham_x / x_lengths, cham_y / y_lengths
    cham = cham_x if single_directional else cham_x + cham_y
    if batch_reduction == "sum":
        return cham.sum()
    if batch_reduction == "mean":
        return cham.sum() / (weights.sum() if weights is not None else batch)
    return cham


@pytest.mark.parametrize("point_reduction", ["mean", "sum"])
@pytest.mark.parametrize("batch_reduction", ["mean", "sum", None])
@pytest.mark.parametrize("single_directional", [False, True])
@pytest.mark.parametrize("weighted", [False, True])
def test_reductions_lengths_weights_and_gradients(rng, point_reduction, batch_reduction, single_directional, weighted):
    x = torch.tensor(cloud(rng, 3 * 40).reshape(3, 40, 3), requires_grad=True)
    y = torch.tensor(cloud(rng, 3 * 30).reshape(3, 30, 3), requires_grad=True)
    x_lengths, y_lengths = torch.tensor([40, 25, 7]), torch.tensor([30, 30, 12])
    weights = torch.tensor([1.0, 0.5, 2.0], dtype=torch.float64) if weighted else None
    ours, normals = pt.chamfer_distance(x, y, x_lengths, y_lengths, weights, batch_reduction, point_reduction,
                                        single_directional=single_directional)
    assert normals is None
    expected = oracle(x, y, x_lengths, y_lengths, weights, batch_reduction, point_reduction, single_directional)
    torch.testing.assert_close(ours, expected, rtol=1e-12, atol=1e-15)
    gx, gy = torch.autograd.grad(ours.sum(), (x, y))
    ex, ey = torch.autograd.grad(expected.sum(), (x, y))
    torch.testing.assert_close(gx, ex, rtol=1e-10, atol=1e-12)
    torch.testing.assert_close(gy, ey, rtol=1e-10, atol=1e-12)
    assert (gx[1, 25:] == 0).all() and (gx[2, 7:] == 0).all()  # nothing flows into the padding


def test_per_point_values_and_the_default_call(rng):
    x = torch.tensor(cloud(rng, 2 * 20).reshape(2, 20, 3), requires_grad=True)
    y = torch.tensor(cloud(rng, 2 * 15).reshape(2, 15, 3))
    lengths_x, lengths_y = torch.tensor([20, 20]), torch.tensor([15, 15])
    (cham_x, cham_y), _ = pt.chamfer_distance(x, y, batch_reduction=None, point_reduction=None)
    ex, ey = oracle(x, y, lengths_x, lengths_y, None, None, None, False)
    torch.testing.assert_close(cham_x, ex)
    torch.testing.assert_close(cham_y, ey)
    cham_x.sum().backward()
    assert x.grad is not None
    # the default call equals pcdist.torch.chamfer (the sum of the two means, batch mean)
    loss, _ = pt.chamfer_distance(x.detach(), y)
    assert loss.item() == pytest.approx(pt.chamfer(x.detach(), y).item(), rel=1e-6)  # pcdist.torch.chamfer reads float32


def test_unsupported_arguments_say_so(rng):
    x, y = torch.tensor(cloud(rng, 10))[None], torch.tensor(cloud(rng, 10))[None]
    with pytest.raises(ValueError, match="norm must be 2"):
        pt.chamfer_distance(x, y, norm=1)
    with pytest.raises(ValueError, match="point_reduction=None gives per-point values"):
        pt.chamfer_distance(x, y, point_reduction=None)
    with pytest.raises(ValueError, match="point_reduction must be 'mean', 'sum' or None"):
        pt.chamfer_distance(x, y, point_reduction="max")
    with pytest.raises(ValueError, match=r"x_lengths\[0\] = 11 is outside"):
        pt.chamfer_distance(x, y, x_lengths=torch.tensor([11]))
