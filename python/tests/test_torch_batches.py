"""pcdist.torch: batches (padded + lengths, lists) equal the loop over pairs, reductions, dtypes, which
gradients are computed, and the errors (ValueError with the reason)."""
import numpy as np
import pytest
import torch

import pcdist
import pcdist.torch as pt
from conftest import cloud

# sizes of a ragged batch; equal within each pair for the metrics of a bijection
RAGGED = [(30, 40), (50, 20), (10, 10), (45, 45)]
EQUAL = [(30, 30), (50, 50), (10, 10), (45, 45)]
# options that keep Sinkhorn fast and converged on these small clouds
OPTIONS = {"sinkhorn": {"epsilon": 0.1, "regularized": True}, "swd": {"projections": 30, "seed": 1}, "sgw": {"projections": 30}}


def batch(rng, sizes, dtype=torch.float64):
    xs = [torch.tensor(cloud(rng, n), dtype=dtype, requires_grad=True) for n, _ in sizes]
    ys = [torch.tensor(cloud(rng, m), dtype=dtype, requires_grad=True) for _, m in sizes]
    return xs, ys


def padded(clouds):
    """Zero-padded (B, N, 3) leaf tensor and the lengths."""
    n = max(len(c) for c in clouds)
    out = torch.zeros(len(clouds), n, 3, dtype=clouds[0].dtype)
    for b, c in enumerate(clouds):
        out[b, :len(c)] = c.detach()
    return out.requires_grad_(), torch.tensor([len(c) for c in clouds])


def sizes_for(name):
    return EQUAL if pcdist.metric_info(name)["equal_sizes"] else RAGGED


def loop(name, xs, ys, options):
    """Values and gradients pair by pair, through the one-pair path (the metric's own threads)."""
    values, gx, gy = [], [], []
    for x, y in zip(xs, ys):
        x1, y1 = x.detach().clone().requires_grad_(), y.detach().clone().requires_grad_()
        v = pt.distance(name, x1, y1, **options)
        v.backward()
        values.append(v.item()), gx.append(x1.grad), gy.append(y1.grad)
    return np.array(values), gx, gy


@pytest.mark.parametrize("name", pcdist.metric_names())
def test_list_and_padded_batches_equal_the_loop(rng, name):
    options = OPTIONS.get(name, {})
    xs, ys = batch(rng, sizes_for(name))
    values, gx, gy = loop(name, xs, ys, options)
    # the one-pair path equals the NumPy API (same C++ call)
    for b in range(len(xs)):
        assert values[b] == pytest.approx(pcdist.distance(name, xs[b].detach().numpy(), ys[b].detach().numpy(),
                                                          **options), rel=1e-12)
    listed = pt.distance(name, xs, ys, reduction="none", **options)
    np.testing.assert_allclose(listed.detach().numpy(), values, rtol=1e-12)
    listed.sum().backward()
    for b in range(len(xs)):
        torch.testing.assert_close(xs[b].grad, gx[b], rtol=1e-6, atol=1e-9)
        torch.testing.assert_close(ys[b].grad, gy[b], rtol=1e-6, atol=1e-9)
    x, x_lengths = padded(xs)
    y, y_lengths = padded(ys)
    padded_values = pt.distance(name, x, y, x_lengths=x_lengths, y_lengths=y_lengths, reduction="none", **options)
    np.testing.assert_allclose(padded_values.detach().numpy(), values, rtol=1e-12)
    padded_values.sum().backward()
    for b, (n, m) in enumerate(zip(x_lengths.tolist(), y_lengths.tolist())):
        torch.testing.assert_close(x.grad[b, :n], gx[b], rtol=1e-6, atol=1e-9)
        torch.testing.assert_close(y.grad[b, :m], gy[b], rtol=1e-6, atol=1e-9)
        assert not x.grad[b, n:].any() and not y.grad[b, m:].any()  # padding: zero gradient


def test_padded_without_lengths_and_mixed_forms(rng):
    x = torch.tensor(np.stack([cloud(rng, 20) for _ in range(3)]))
    y = torch.tensor(np.stack([cloud(rng, 25) for _ in range(3)]))
    full = pt.chamfer(x, y, reduction="none")
    np.testing.assert_allclose(full.numpy(), [pcdist.chamfer(a.numpy(), b.numpy()) for a, b in zip(x, y)], rtol=1e-12)
    torch.testing.assert_close(pt.chamfer(x, list(y), reduction="none"), full, rtol=1e-12, atol=0)
    torch.testing.assert_close(pt.chamfer(list(x), y, reduction="none"), full, rtol=1e-12, atol=0)
    cut = pt.chamfer(list(x), y, y_lengths=[25, 10, 5], reduction="none")  # padded y converted to a list
    assert cut[1].item() == pytest.approx(pcdist.chamfer(x[1].numpy(), y[1, :10].numpy()), rel=1e-12)


def test_reductions(rng):
    xs, ys = batch(rng, RAGGED)
    none = pt.swd(xs, ys, reduction="none")
    assert none.shape == (4,)
    assert pt.swd(xs, ys, reduction="sum").item() == pytest.approx(none.sum().item(), rel=1e-15)
    mean = pt.swd(xs, ys)  # the default
    assert mean.shape == () and mean.item() == pytest.approx(none.mean().item(), rel=1e-15)
    mean.backward()
    grads_mean = [x.grad.clone() for x in xs]
    for x in xs:
        x.grad = None
    pt.swd(xs, ys, reduction="sum").backward()
    for g_mean, x in zip(grads_mean, xs):
        torch.testing.assert_close(g_mean * 4, x.grad)
    one = pt.swd(xs[0], ys[0], reduction="none")
    assert one.shape == () and one.item() == pytest.approx(none[0].item(), rel=1e-15)


def test_backward_scales_by_the_upstream_gradient(rng):
    xs, ys = batch(rng, RAGGED)
    weights = torch.tensor([1.0, -2.0, 0.5, 3.0], dtype=torch.float64)
    (pt.chamfer(xs, ys, reduction="none") * weights).sum().backward()
    for b, (x, y) in enumerate(zip(xs, ys)):
        x1 = x.detach().clone().requires_grad_()
        pt.chamfer(x1, y.detach()).backward()
        torch.testing.assert_close(x.grad, weights[b] * x1.grad)


@pytest.mark.parametrize("dtype", [torch.float32, torch.float64])
def test_result_and_gradients_in_the_input_dtype(rng, dtype):
    x = torch.tensor(cloud(rng, 20), dtype=dtype, requires_grad=True)
    y = torch.tensor(cloud(rng, 20), dtype=dtype, requires_grad=True)
    value = pt.emd(x, y)
    assert value.dtype == dtype
    value.backward()
    assert x.grad.dtype == dtype and y.grad.dtype == dtype
    assert value.item() == pytest.approx(pcdist.emd(x.detach().numpy(), y.detach().numpy()), rel=1e-6 if dtype == torch.float32 else 1e-15)


def test_mixed_dtypes_promote_the_value_not_the_gradients(rng):
    x = torch.tensor(cloud(rng, 20), dtype=torch.float32, requires_grad=True)
    y = torch.tensor(cloud(rng, 25), dtype=torch.float64, requires_grad=True)
    value = pt.chamfer(x, y)
    assert value.dtype == torch.float64
    value.backward()
    assert x.grad.dtype == torch.float32 and y.grad.dtype == torch.float64


def test_only_the_inputs_that_require_grad_get_one(rng):
    x = torch.tensor(cloud(rng, 20), requires_grad=True)
    y = torch.tensor(cloud(rng, 20))
    pt.sgw(x, y).backward()
    assert x.grad is not None and y.grad is None
    xs, ys = batch(rng, RAGGED)
    ys[1] = ys[1].detach()
    pt.chamfer(xs, ys).backward()
    assert ys[1].grad is None and ys[0].grad is not None
    assert pt.chamfer(x.detach(), y).requires_grad is False


def test_sinkhorn_is_one_quantity_in_numpy_and_torch(rng):
    """The same options give the same value in pcdist.sinkhorn and pcdist.torch.sinkhorn; the loss (the value
    whose gradient is returned) is asked for explicitly, and a gradient of the default <P_eps, C> is refused."""
    x, y = (torch.tensor(cloud(rng, 30)) for _ in range(2))
    options = {"epsilon": 0.1, "tolerance": 1e-10}
    for extra in ({}, {"regularized": True}, {"debiased": True}):
        assert pt.sinkhorn(x, y, **options, **extra).item() == pytest.approx(
            pcdist.sinkhorn(x.numpy(), y.numpy(), **options, **extra), rel=1e-12), extra
        assert pt.distance("sinkhorn", x, y, **options, **extra).item() == pytest.approx(
            pcdist.distance("sinkhorn", x.numpy(), y.numpy(), **options, **extra), rel=1e-12), extra
    xg = x.clone().requires_grad_()
    for call in (lambda: pt.sinkhorn(xg, y), lambda: pt.distance("sinkhorn", xg, y),
                 lambda: pt.sinkhorn([xg], [y]), lambda: pt.sinkhorn(xg, y, regularized=False)):
        with pytest.raises(ValueError, match=r"<P_eps, C> \(as pcdist.sinkhorn\) has no gradient here"):
            call()
    loss = pt.sinkhorn(xg, y, regularized=True, **options)
    loss.backward()
    assert xg.grad is not None and torch.isfinite(xg.grad).all()
    with torch.no_grad():  # no gradient asked: the default value is fine
        assert pt.sinkhorn(xg, y, **options).item() == pytest.approx(pcdist.sinkhorn(x.numpy(), y.numpy(), **options), rel=1e-12)


def test_not_converged_warns_per_batch(rng):
    xs, ys = batch(rng, EQUAL)
    with pytest.warns(RuntimeWarning, match=r"pcdist.torch.emd: 3 of 4 pairs stopped before converging"):
        pt.emd(xs, ys, max_bids=60)  # the 10-point pair needs fewer bids


@pytest.mark.parametrize("call, reason", [
    (lambda x, y: pt.chamfer(x.to("meta"), y), r"x is on device meta, but pcdist runs on the CPU: pass x.cpu\(\)"),
    (lambda x, y: pt.chamfer([x], [y.to("meta")]), r"y\[0\] is on device meta"),
    (lambda x, y: pt.chamfer(x, [y]), r"x must be a \(B, N, 3\) padded batch or a list of clouds when the other"),
    (lambda x, y: pt.chamfer(x.long(), y), r"x must be a floating-point tensor \(float16, bfloat16, float32 or float64\), got torch.int64"),
    (lambda x, y: pt.chamfer(x.numpy(), y), "x must be a torch.Tensor, got ndarray"),
    (lambda x, y: pt.chamfer(x[:, :2], y), r"x must have shape \(N, 3\), got \(10, 2\)"),
    (lambda x, y: pt.chamfer(x, y[None]), r"must both be \(N, 3\) clouds, both \(B, N, 3\) padded batches or lists"),
    (lambda x, y: pt.chamfer(x[None].expand(2, -1, -1), y[None]), "x has 2 clouds, y has 1"),
    (lambda x, y: pt.chamfer([x, x], [y]), "x has 2 clouds, y has 1"),
    (lambda x, y: pt.chamfer([], []), "empty batch"),
    (lambda x, y: pt.chamfer(x[None], y[None], x_lengths=[11]), r"x_lengths\[0\] = 11 is outside \[1, 10\]"),
    (lambda x, y: pt.chamfer(x[None], y[None], x_lengths=[0]), r"x_lengths\[0\] = 0 is outside \[1, 10\]"),
    (lambda x, y: pt.chamfer(x[None], y[None], y_lengths=[3, 4]), r"y_lengths must have shape \(1,\)"),
    (lambda x, y: pt.chamfer(x[None], y[None], x_lengths=torch.tensor([2.0])), "x_lengths must hold integers"),
    (lambda x, y: pt.chamfer([x], y[None], y_lengths=[12]), r"y_lengths\[0\] = 12 is outside \[1, 10\]"),
    (lambda x, y: pt.chamfer([x], [y], x_lengths=[3]), "x_lengths is for padded"),
    (lambda x, y: pt.chamfer(x, y, x_lengths=[3]), "x_lengths is for padded"),
    (lambda x, y: pt.chamfer(x, y, reduction="max"), "reduction must be one of mean, sum, none, got 'max'"),
    (lambda x, y: pt.chamfer(x, y, square=True), "unknown option 'square'"),
    (lambda x, y: pt.chamfer(x, y, squared=None), "option 'squared' = None is not a value"),
    (lambda x, y: pt.chamfer(x, y, point_reduction=None), "point_reduction=None gives per-point values: pass batch_reduction=None"),
    (lambda x, y: pt.distance("nope", x, y), "unknown metric 'nope'"),
    (lambda x, y: pt.emd([x, x], [y, y[:5]]), r"pair 1: .*equal size.*10 and 5 points"),
    (lambda x, y: pt.chamfer([x, x, x], [y, y, torch.full_like(y, float("nan"))]), r"pair 2: .*cloud Y has a non-finite"),
    (lambda x, y: pt.chamfer(x[None], torch.full_like(y, float("inf"))[None]), r"cloud Y has a non-finite coordinate \(inf\)"),
    (lambda x, y: pt.chamfer([x[:0]], [y]), r"x\[0\] is empty"),
])
def test_errors_say_what_is_wrong(rng, call, reason):
    x, y = torch.tensor(cloud(rng, 10)), torch.tensor(cloud(rng, 10))
    with pytest.raises(ValueError, match=reason):
        call(x, y)


def test_batch_values_do_not_depend_on_the_thread_count(rng):
    xs, ys = batch(rng, RAGGED * 3)
    results = []
    try:
        for n in (1, 2, 4):
            pcdist.set_num_threads(n)
            results.append(pt.sinkhorn(xs, ys, epsilon=0.1, regularized=True, reduction="none").detach().numpy())
    finally:
        pcdist.set_num_threads(0)
    np.testing.assert_array_equal(results[0], results[1])
    np.testing.assert_array_equal(results[0], results[2])


def test_the_callers_openmp_setting_is_restored(rng):
    before = torch.get_num_threads()
    try:
        pcdist.set_num_threads(before + 1)
        pt.chamfer(torch.tensor(cloud(rng, 10)), torch.tensor(cloud(rng, 10)))
        assert torch.get_num_threads() == before  # torch shares the OpenMP runtime
    finally:
        pcdist.set_num_threads(0)
