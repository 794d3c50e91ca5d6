"""pcdist.torch.nn: the loss modules equal the functions with the same options, check their options when
they are made, and train like any torch loss."""
import numpy as np
import pytest
import torch

import pcdist
import pcdist.torch as pt
from conftest import cloud

MODULES = [
    (pt.nn.ChamferLoss, {}, "cd", {}),
    (pt.nn.ChamferLoss, {"squared": False}, "cd", {"squared": False}),
    (pt.nn.HausdorffLoss, {}, "hd", {}),
    (pt.nn.EMDLoss, {"relative_gap": 1e-4}, "emd", {"relative_gap": 1e-4}),
    (pt.nn.EMDLoss, {"exact": True}, "emd_exact", {}),
    (pt.nn.SinkhornLoss, {"epsilon": 0.1}, "sinkhorn", {"epsilon": 0.1, "debiased": True}),
    (pt.nn.SinkhornLoss, {"epsilon": 0.1, "regularized": True}, "sinkhorn", {"epsilon": 0.1, "regularized": True}),
    (pt.nn.SWDLoss, {"projections": 40, "seed": 2}, "swd", {"projections": 40, "seed": 2}),
    (pt.nn.SGWLoss, {"projections": 40}, "sgw", {"projections": 40}),
]


@pytest.mark.parametrize("module, options, name, same", MODULES)
def test_a_module_is_its_function_with_its_options(rng, module, options, name, same):
    x = torch.tensor(cloud(rng, 32), requires_grad=True)
    y = torch.tensor(cloud(rng, 32))
    loss_fn = module(**options)
    assert isinstance(loss_fn, torch.nn.Module) and not list(loss_fn.parameters())
    value = loss_fn(x, y)
    assert value.item() == pytest.approx(pcdist.distance(name, x.detach().numpy(), y.numpy(), **same), rel=1e-12)
    value.backward()
    assert x.grad is not None and torch.isfinite(x.grad).all()
    # batches, with lengths and reductions
    xb, yb = torch.stack([x.detach(), x.detach() * 0.5]), torch.stack([y, y])
    per_pair = module(reduction="none", **options)(xb, yb)
    assert per_pair.shape == (2,)
    assert module(reduction="sum", **options)(xb, yb).item() == pytest.approx(per_pair.sum().item(), rel=1e-12)
    assert repr(loss_fn).startswith(type(loss_fn).__name__ + "(reduction='mean'")


def test_a_bad_option_fails_when_the_module_is_made():
    with pytest.raises(ValueError, match="unknown option 'square'"):
        pt.nn.ChamferLoss(square=True)
    with pytest.raises(ValueError, match="option 'projections' must be >= 1"):
        pt.nn.SWDLoss(projections=0)
    with pytest.raises(ValueError, match="reduction must be one of mean, sum, none"):
        pt.nn.ChamferLoss(reduction="max")
    with pytest.raises(ValueError, match="a loss needs debiased=True"):
        pt.nn.SinkhornLoss(debiased=False)


def test_a_module_trains_a_point_set_towards_its_target(rng):
    """Adam on a free point set with the SWD module: the loss falls, as a torch loss should."""
    torch.manual_seed(0)
    target = torch.tensor(cloud(rng, 256) * np.array([2.0, 1.0, 0.5]), dtype=torch.float32)
    points = torch.nn.Parameter(torch.randn(256, 3))
    loss_fn = pt.nn.SWDLoss(projections=64)
    optimiser = torch.optim.Adam([points], lr=0.05)
    first = None
    for step in range(60):
        loss_fn_seeded = pt.nn.SWDLoss(projections=64, seed=step)  # fresh directions each step
        optimiser.zero_grad()
        loss = loss_fn_seeded(points, target)
        loss.backward()
        optimiser.step()
        first = loss.item() if first is None else first
    assert loss_fn(points, target).item() < 0.3 * first


@pytest.mark.parametrize("dtype", [torch.float16, torch.bfloat16])
def test_half_precision_inputs_are_computed_in_float32_and_returned_in_their_dtype(rng, dtype):
    x = torch.tensor(cloud(rng, 40)).to(dtype).requires_grad_()
    y = torch.tensor(cloud(rng, 40)).to(dtype)
    value = pt.chamfer(x, y)
    assert value.dtype == dtype
    expected = pcdist.chamfer(x.detach().float().numpy(), y.float().numpy())
    assert value.item() == pytest.approx(expected, rel=1e-2)  # the result rounded to the input's dtype
    value.backward()
    assert x.grad.dtype == dtype and torch.isfinite(x.grad.float()).all()
    batch = pt.chamfer(x[None].detach(), y[None], reduction="none")
    assert batch.dtype == dtype
