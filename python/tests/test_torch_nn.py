"""pcdist.torch.nn: the loss modules equal the functions with the same options, check their options when
they are made, and train like any torch loss."""
import numpy as np
import pytest
import torch

import pcdist
import pcdist.torch as pt
from conftest import as_f32, cloud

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


def _flat(values):
    """A module's or function's output as a list of tensors (a tuple (v, u) for chamfer's per-point values)."""
    return list(values) if isinstance(values, (tuple, list)) else [values]


@pytest.mark.parametrize("module, function, options", [
    (pt.nn.ChamferLoss, pt.chamfer, {}),
    (pt.nn.ChamferLoss, pt.chamfer, {"squared": False}),
    (pt.nn.EMDLoss, pt.emd, {"exact": True}),
    (pt.nn.EMDLoss, pt.emd, {"relative_gap": 1e-6}),
])
@pytest.mark.parametrize("padded", [False, True])
def test_a_module_passes_point_reduction_none_on_as_its_function(rng, module, function, options, padded):
    """Per-point values and their gradients: the module made with point_reduction=None, batch_reduction=None
    against the function called with them, on one pair and on a padded batch with lengths; the gradients of
    the same random weighting of the per-point values."""
    n = 12
    shape = (2, n) if padded else (n,)
    x0, y0 = torch.tensor(rng.uniform(-1, 1, size=shape + (3,))), torch.tensor(rng.uniform(-1, 1, size=shape + (3,)))
    lengths = {"x_lengths": torch.tensor([n, n - 3]), "y_lengths": torch.tensor([n, n - 3])} if padded else {}
    reductions = {"point_reduction": None, "batch_reduction": None}
    parts = 2 if module is pt.nn.ChamferLoss else 1  # chamfer: (v, u); emd: c
    weights = [torch.tensor(rng.uniform(0.5, 1.5, size=shape)) for _ in range(parts)]
    results = []
    for call in (lambda x, y: module(**reductions, **options)(x, y, **lengths),
                 lambda x, y: function(x, y, **reductions, **lengths, **options)):
        x, y = x0.clone().requires_grad_(), y0.clone().requires_grad_()
        values = _flat(call(x, y))
        assert len(values) == parts and all(v.shape == shape for v in values)
        sum((w * v).sum() for w, v in zip(weights, values)).backward()
        results.append(([v.detach() for v in values], x.grad, y.grad))
    (module_values, gx, gy), (function_values, fx, fy) = results
    for a, b in zip(module_values, function_values):
        torch.testing.assert_close(a, b, rtol=0, atol=0)
    torch.testing.assert_close(gx, fx, rtol=0, atol=0)
    torch.testing.assert_close(gy, fy, rtol=0, atol=0)
    assert gx.abs().sum() > 0 and gy.abs().sum() > 0
    if padded:  # zero in the padding, values and gradients
        assert all((v[1, n - 3:] == 0).all() for v in module_values) and (gx[1, n - 3:] == 0).all()


@pytest.mark.parametrize("module, function", [(pt.nn.ChamferLoss, pt.chamfer), (pt.nn.EMDLoss, pt.emd)])
def test_a_module_with_point_reduction_sum_is_its_function(rng, module, function):
    x0, y0 = torch.tensor(as_f32(cloud(rng, 16))), torch.tensor(as_f32(cloud(rng, 16)))
    xm, xf = x0.clone().requires_grad_(), x0.clone().requires_grad_()
    value = module(point_reduction="sum")(xm, y0)
    expected = function(xf, y0, point_reduction="sum")
    value.backward()
    expected.backward()
    assert value.item() == expected.item()
    torch.testing.assert_close(xm.grad, xf.grad, rtol=0, atol=0)
    # the sum over points is 16 times the mean (equal sizes: both directions of chamfer, emd's one)
    assert value.item() == pytest.approx(16 * module()(x0, y0).item(), rel=1e-6)


UNSUPPORTED = [
    (pt.nn.ChamferLoss, pt.chamfer, {"point_reduction": None}),  # per-point values need batch_reduction=None
    (pt.nn.ChamferLoss, pt.chamfer, {"point_reduction": "max"}),
    (pt.nn.ChamferLoss, pt.chamfer, {"batch_reduction": "max"}),
    (pt.nn.ChamferLoss, pt.chamfer, {"reduction": "sum", "batch_reduction": "sum"}),
    (pt.nn.HausdorffLoss, pt.hausdorff, {"point_reduction": "mean"}),
    (pt.nn.EMDLoss, pt.emd, {"point_reduction": "max"}),
    (pt.nn.EMDLoss, pt.emd, {"point_reduction": None, "batch_reduction": "mean"}),
    (pt.nn.SWDLoss, pt.swd, {"point_reduction": "sum"}),
    (pt.nn.SGWLoss, pt.sgw, {"point_reduction": None, "batch_reduction": None}),
    (pt.nn.SinkhornLoss, pt.sinkhorn, {"point_reduction": None, "batch_reduction": None}),
]


@pytest.mark.parametrize("module, function, reductions", UNSUPPORTED)
def test_an_unsupported_reduction_fails_when_the_module_is_made_with_the_functions_message(rng, module, function, reductions):
    x, y = torch.tensor(cloud(rng, 8)), torch.tensor(cloud(rng, 8))
    with pytest.raises(ValueError) as from_function:
        function(x, y, debiased=True, **reductions) if function is pt.sinkhorn else function(x, y, **reductions)
    with pytest.raises(ValueError) as from_module:
        module(**reductions)
    label, reason = str(from_function.value).split(": ", 1)
    assert label.startswith("pcdist.torch.")
    assert str(from_module.value) == f"pcdist.torch.nn.{module.__name__}: {reason}"


def test_a_modules_repr_shows_the_reductions_it_was_given():
    assert repr(pt.nn.ChamferLoss()) == "ChamferLoss(reduction='mean')"
    assert repr(pt.nn.ChamferLoss(point_reduction=None, batch_reduction=None)) == \
        "ChamferLoss(reduction='mean', batch_reduction=None, point_reduction=None)"
    loss = pt.nn.EMDLoss(point_reduction="sum")
    assert (loss.point_reduction, loss.batch_reduction) == ("sum", "mean")
    assert (pt.nn.HausdorffLoss(reduction="none").batch_reduction, pt.nn.HausdorffLoss().point_reduction) == (None, "max")
