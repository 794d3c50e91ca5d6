"""pcdist.torch: the pcdist metrics as torch.autograd Functions, with the C++ analytic gradients with
respect to both inputs (each computed only when that input requires grad).

Every function takes x and y as
  * one pair: (N, 3) and (M, 3) tensors -> a 0-dim tensor;
  * a padded batch: (B, N, 3) and (B, M, 3) tensors with optional x_lengths / y_lengths (B,) (cloud b is
    rows [0, length_b); the PyTorch3D convention; padding rows get zero gradient);
  * a ragged batch: lists of (n_b, 3) and (m_b, 3) tensors;
and reduction = "mean" (default) | "sum" | "none" (the (B,) values) over the pairs. Per-point weights
x_weights / y_weights where the metric takes them (chamfer, sinkhorn, swd; emd only equal ones): (N,) / (M,)
tensors for a pair, (B, N) / (B, M) for a padded batch (the padding is ignored), lists for a ragged one;
normalised to sum 1 per cloud and not differentiated (no gradient flows to them).
point_reduction and batch_reduction are PyTorch3D's (pcdist.torch_reductions): batch_reduction "mean" | "sum" |
None is reduction under PyTorch3D's name; point_reduction other than the metric's default (cd "sum" or None,
hd None, emd "sum" or None: per-point values with their gradients) goes through the per-point values;
sinkhorn, swd and sgw have none and accept only their default. A batch is evaluated
in one C++ call, pairs in parallel (OpenMP; pcdist.set_num_threads), each metric single-threaded.
Floating-point tensors: float32 and float64, and float16 / bfloat16 read as float32 (the result has the
promoted dtype; the C++ reads float32 coordinates and accumulates in double; gradients come back in each
input's dtype). CPU only: tensors on another device
raise ValueError (move them with .cpu(): autograd carries the gradient back). No double backward.

pcdist.torch.chamfer_distance is PyTorch3D's chamfer_distance (same arguments and return value:
point_reduction, batch_reduction, weights, single_directional, per-point values), on pcdist's exact
neighbours. pcdist.torch.nn holds the losses as modules.

Gradients are those of the value returned: subgradients where the metric is not differentiable (CD, HD
at ties of nearest neighbours, SWD/SGW at ties of projections, HD away from its attaining pair); EMD
through the assignment found (the auction's is within gap_bound of optimal; exact=True: the optimal one).
"""
import warnings

import torch as _torch
from torch.autograd.function import once_differentiable as _once_differentiable

from . import _pcdist
from . import torch_reductions as _red
from .specs import _spec, options_doc, with_option_signature

_REDUCTIONS = ("mean", "sum", "none")


class _Default:
    """The default of batch_reduction (reduction's) and point_reduction (the metric's own)."""

    def __repr__(self):
        return "<default>"


_DEFAULT = _Default()


class _Call:
    """One metric call: name, options, label for messages, and the padded lengths."""

    def __init__(self, name, options, label, dtype, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None):
        self.name, self.options, self.label, self.dtype = name, options, label, dtype
        self.x_lengths, self.y_lengths = x_lengths, y_lengths
        self.x_weights, self.y_weights = x_weights, y_weights

    def check(self, statuses):
        stopped = sum(s != "converged" for s in statuses)
        if stopped:
            warnings.warn(f"{self.label}: {stopped} of {len(statuses)} pairs stopped before converging "
                          "(status max_iterations or max_bids); value and gradient are the last iterate's", RuntimeWarning,
                          stacklevel=5)


class _OnePair(_torch.autograd.Function):
    """metric(x, y) for one (N, 3), (M, 3) pair, as a 0-dim tensor."""

    @staticmethod
    def forward(ctx, call, x, y):
        want_x, want_y = ctx.needs_input_grad[1], ctx.needs_input_grad[2]
        r = _pcdist.evaluate(call.name, _as_numpy(x), _as_numpy(y), call.options, want_x, want_y, call.label,
                             call.x_weights, call.y_weights)
        call.check([r.status])
        ctx.gradient_x = _torch.from_numpy(r.gradient_x).to(x.dtype) if want_x else None
        ctx.gradient_y = _torch.from_numpy(r.gradient_y).to(y.dtype) if want_y else None
        return _torch.tensor(r.value, dtype=call.dtype)

    @staticmethod
    @_once_differentiable
    def backward(ctx, grad_value):
        def scaled(g):
            return None if g is None else g * grad_value.to(g.dtype)
        return None, scaled(ctx.gradient_x), scaled(ctx.gradient_y)


class _PaddedPairs(_torch.autograd.Function):
    """values[b] = metric(x[b, :x_lengths[b]], y[b, :y_lengths[b]]) for padded (B, N, 3), (B, M, 3)."""

    @staticmethod
    def forward(ctx, call, x, y):
        want_x, want_y = ctx.needs_input_grad[1], ctx.needs_input_grad[2]
        r = _pcdist.evaluate_padded(call.name, _as_numpy(x), call.x_lengths, _as_numpy(y), call.y_lengths,
                                    call.options, want_x, want_y, call.label, call.x_weights, call.y_weights)
        call.check(r.statuses)
        ctx.gradient_x = _torch.from_numpy(r.padded_gradient_x).to(x.dtype) if want_x else None
        ctx.gradient_y = _torch.from_numpy(r.padded_gradient_y).to(y.dtype) if want_y else None
        return _torch.from_numpy(r.values).to(call.dtype)

    @staticmethod
    @_once_differentiable
    def backward(ctx, grad_values):
        def scaled(g):
            return None if g is None else g * grad_values.to(g.dtype).view(-1, 1, 1)
        return None, scaled(ctx.gradient_x), scaled(ctx.gradient_y)


class _ListPairs(_torch.autograd.Function):
    """values[b] = metric(xs[b], ys[b]); forward(call, *xs, *ys)."""

    @staticmethod
    def forward(ctx, call, *clouds):
        batch = len(clouds) // 2
        needs = ctx.needs_input_grad[1:]
        want_x, want_y = any(needs[:batch]), any(needs[batch:])
        r = _pcdist.evaluate_pairs(call.name, [_as_numpy(t) for t in clouds[:batch]],
                                   [_as_numpy(t) for t in clouds[batch:]], call.options, want_x, want_y, call.label,
                                   call.x_weights, call.y_weights)
        call.check(r.statuses)
        gradients = list(r.gradients_x) + list(r.gradients_y)
        ctx.batch = batch
        ctx.gradients = [_torch.from_numpy(g).to(t.dtype) if need else None
                         for g, t, need in zip(gradients, clouds, needs)]
        return _torch.from_numpy(r.values).to(call.dtype)

    @staticmethod
    @_once_differentiable
    def backward(ctx, grad_values):
        out = [None if g is None else g * grad_values[k % ctx.batch].to(g.dtype) for k, g in enumerate(ctx.gradients)]
        return (None, *out)


def _check_tensor(t, label, name):
    if not isinstance(t, _torch.Tensor):
        raise ValueError(f"{label}: {name} must be a torch.Tensor, got {type(t).__name__}")
    if t.device.type != "cpu":
        raise ValueError(f"{label}: {name} is on device {t.device}, but pcdist runs on the CPU: pass {name}.cpu() "
                         "(autograd carries the gradient back to the device)")
    if t.dtype not in _FLOAT_DTYPES:
        raise ValueError(f"{label}: {name} must be a floating-point tensor (float16, bfloat16, float32 or float64), "
                         f"got {t.dtype}")
    return t


# float16 and bfloat16 are read as float32 (what the C++ computes in anyway); values and gradients come back
# in the inputs' dtypes
_FLOAT_DTYPES = (_torch.float16, _torch.bfloat16, _torch.float32, _torch.float64)


def _as_numpy(t):
    t = t.detach()
    return (t if t.dtype in (_torch.float32, _torch.float64) else t.to(_torch.float32)).numpy()


def _as_list(t, lengths, label, name):
    """A padded (B, N, 3) tensor and its lengths as a list of (n_b, 3) views (autograd-tracked)."""
    if lengths is None:
        return list(t.unbind(0))
    n = _lengths(lengths, label, name)
    if n.ndim != 1 or len(n) != t.shape[0]:
        raise ValueError(f"{label}: {name}_lengths must have shape ({t.shape[0]},), got {tuple(n.shape)}")
    for b, k in enumerate(n.tolist()):
        if not 1 <= k <= t.shape[1]:
            raise ValueError(f"{label}: {name}_lengths[{b}] = {k} is outside [1, {t.shape[1]}] (the padded size of {name})")
    return [t[b, :k] for b, k in enumerate(n.tolist())]


def _lengths(lengths, label, name):
    if isinstance(lengths, _torch.Tensor):
        if lengths.is_floating_point() or lengths.is_complex():
            raise ValueError(f"{label}: {name}_lengths must hold integers, got {lengths.dtype}")
        return lengths.detach().cpu().numpy()
    import numpy as np
    return np.asarray(lengths)


def _weights(w, label, name):
    """Weights as NumPy (detached: they get no gradient): a tensor or array-like, or a list of them."""
    if w is None:
        return None
    if isinstance(w, (list, tuple)):
        return [_weights(v, label, f"{name}[{b}]") for b, v in enumerate(w)]
    if isinstance(w, _torch.Tensor):
        if w.is_complex():
            raise ValueError(f"{label}: {name} must hold real numbers, got {w.dtype}")
        return w.detach().cpu().to(_torch.float64).numpy()
    return w


def _reductions(name, reduction, batch_reduction, point_reduction, label, weighted=False):
    """(batch_reduction, point_reduction) of a call's reduction arguments, defaults resolved.
    @raises ValueError naming `label` for a reduction the metric does not have or two that contradict."""
    if reduction not in _REDUCTIONS:
        raise ValueError(f"{label}: reduction must be one of {', '.join(_REDUCTIONS)}, got {reduction!r}")
    if batch_reduction is _DEFAULT:
        batch_reduction = None if reduction == "none" else reduction
    elif reduction != "mean":
        raise ValueError(f"{label}: reduction and batch_reduction both reduce over the pairs: pass one of them")
    if point_reduction is _DEFAULT:
        point_reduction = _red.default_point_reduction(name)
    _red.check(name, _spec(name)["title"], point_reduction, batch_reduction, label, weighted)
    return batch_reduction, point_reduction


def _evaluate(name, x, y, x_lengths, y_lengths, reduction, options, label, x_weights=None, y_weights=None,
              batch_reduction=_DEFAULT, point_reduction=_DEFAULT):
    spec = _spec(name)
    weighted = x_weights is not None or y_weights is not None
    batch_reduction, point_reduction = _reductions(name, reduction, batch_reduction, point_reduction, label, weighted)
    reduction = "none" if batch_reduction is None else batch_reduction
    if weighted and spec["weights"] == "none":
        raise ValueError(f"{label}: per-point weights are not defined for the {spec['title']}")
    if point_reduction != _red.default_point_reduction(name):
        return _per_point(name, x, y, x_lengths, y_lengths, point_reduction, batch_reduction, options, label)
    xw, yw = _weights(x_weights, label, "x_weights"), _weights(y_weights, label, "y_weights")
    if isinstance(x, (list, tuple)) or isinstance(y, (list, tuple)):
        xs = _batch_as_list(x, x_lengths, label, "x")
        ys = _batch_as_list(y, y_lengths, label, "y")
        if len(xs) != len(ys):
            raise ValueError(f"{label}: x has {len(xs)} clouds, y has {len(ys)}")
        if not xs:
            raise ValueError(f"{label}: empty batch")
        dtype = _promoted(xs + ys)
        values = _ListPairs.apply(_Call(name, options, label, dtype, x_weights=xw, y_weights=yw), *xs, *ys)
        return _red.reduce_batch(values, reduction)
    _check_tensor(x, label, "x")
    _check_tensor(y, label, "y")
    if x.dim() == 2 and y.dim() == 2:
        for t, lengths, n in ((x, x_lengths, "x"), (y, y_lengths, "y")):
            if t.shape[1] != 3:
                raise ValueError(f"{label}: {n} must have shape (N, 3), got {tuple(t.shape)}")
            if lengths is not None:
                raise ValueError(f"{label}: {n}_lengths is for padded (B, N, 3) batches; {n} is one cloud {tuple(t.shape)}")
        return _OnePair.apply(_Call(name, options, label, _promoted([x, y]), x_weights=xw, y_weights=yw), x, y)
    if x.dim() == 3 and y.dim() == 3:
        if x.shape[0] != y.shape[0]:
            raise ValueError(f"{label}: x has {x.shape[0]} clouds, y has {y.shape[0]}")
        xl = None if x_lengths is None else _lengths(x_lengths, label, "x")
        yl = None if y_lengths is None else _lengths(y_lengths, label, "y")
        values = _PaddedPairs.apply(_Call(name, options, label, _promoted([x, y]), xl, yl, xw, yw), x, y)
        return _red.reduce_batch(values, reduction)
    raise ValueError(f"{label}: x and y must both be (N, 3) clouds, both (B, N, 3) padded batches or lists of "
                     f"(n_b, 3) clouds, got shapes {tuple(x.shape)} and {tuple(y.shape)}")


def _per_point(name, x, y, x_lengths, y_lengths, point_reduction, batch_reduction, options, label):
    """The metric through its per-point values (torch_reductions), for a non-default point_reduction."""
    one_pair = isinstance(x, _torch.Tensor) and isinstance(y, _torch.Tensor) and x.dim() == 2 and y.dim() == 2
    if one_pair:
        for t, n in ((x, "x"), (y, "y")):
            _check_tensor(t, label, n)
        xs, ys = [x], [y]
    else:
        xs, ys = _batch_as_list(x, x_lengths, label, "x"), _batch_as_list(y, y_lengths, label, "y")
        if len(xs) != len(ys):
            raise ValueError(f"{label}: x has {len(xs)} clouds, y has {len(ys)}")
        if not xs:
            raise ValueError(f"{label}: empty batch")
    values = [_red.pair_values(name, xb, yb, options, label) for xb, yb in zip(xs, ys)]
    if point_reduction is not None:
        reduced = _torch.stack([_red.reduce_pair(v, point_reduction) for v in values])
        return reduced[0] if one_pair else _red.reduce_batch(reduced, batch_reduction)
    per_x, per_y = [v for v, _ in values], [u for _, u in values]
    if one_pair:
        per_x, per_y = per_x[0], per_y[0]
    elif isinstance(x, _torch.Tensor) and not isinstance(y, (list, tuple)):  # padded: (B, P) tensors
        dtype = _promoted([x, y])
        per_x = _red.padded(per_x, x.shape[1], dtype)
        per_y = None if per_y[0] is None else _red.padded(per_y, y.shape[1], dtype)
    return per_x if name in ("emd", "emd_exact") else (per_x, per_y)


def _batch_as_list(t, lengths, label, name):
    if isinstance(t, (list, tuple)):
        if lengths is not None:
            raise ValueError(f"{label}: {name}_lengths is for padded (B, N, 3) batches; {name} is a list")
        return [_check_tensor(c, label, f"{name}[{b}]") for b, c in enumerate(t)]
    _check_tensor(t, label, name)
    if t.dim() != 3:
        raise ValueError(f"{label}: {name} must be a (B, N, 3) padded batch or a list of clouds when the other "
                         f"input is a list, got shape {tuple(t.shape)}")
    return _as_list(t, lengths, label, name)


def _promoted(tensors):
    dtype = tensors[0].dtype
    for t in tensors[1:]:
        if t.dtype != dtype:
            dtype = _torch.promote_types(dtype, t.dtype)
    return dtype



def chamfer(x, y, *, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
            batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """Chamfer distance (pcdist.chamfer) as a loss; gradients through the nearest neighbours."""
    return _evaluate("cd", x, y, x_lengths, y_lengths, reduction, options, "pcdist.torch.chamfer", x_weights,
                     y_weights, batch_reduction, point_reduction)


def chamfer_distance(x, y, x_lengths=None, y_lengths=None, weights=None, batch_reduction="mean",
                     point_reduction="mean", norm=2, single_directional=False):
    """PyTorch3D's `pytorch3d.loss.chamfer_distance`, same arguments, semantics and return value
    (loss, None), on pcdist's exact nearest neighbours. x (B, P1, 3), y (B, P2, 3) padded batches (or (P, 3)
    clouds) with optional lengths (B,); weights (B,) per cloud; point_reduction "mean" | "sum" | None
    (None: the per-point squared distances (B, P1) and (B, P2), zero in the padding, as a tuple, with
    batch_reduction None); batch_reduction "mean" (over the clouds, or divided by weights.sum()) | "sum" |
    None; single_directional: only the x -> y term. norm 2 (squared Euclidean) only: pcdist's neighbours are
    Euclidean. The neighbours come from C++; the distances and their gradients are computed here by
    autograd, so every reduction has its exact gradient."""
    label = "pcdist.torch.chamfer_distance"
    if norm != 2:
        raise ValueError(f"{label}: norm must be 2 (squared Euclidean distances), got {norm!r}")
    if point_reduction not in ("mean", "sum", None):
        raise ValueError(f"{label}: point_reduction must be 'mean', 'sum' or None, got {point_reduction!r}")
    if batch_reduction not in ("mean", "sum", None):
        raise ValueError(f"{label}: batch_reduction must be 'mean', 'sum' or None, got {batch_reduction!r}")
    if point_reduction is None and batch_reduction is not None:
        raise ValueError(f"{label}: point_reduction=None gives per-point values: pass batch_reduction=None too")
    _check_tensor(x, label, "x")
    _check_tensor(y, label, "y")
    if x.dim() == 2 and y.dim() == 2:
        x, y = x[None], y[None]
    if x.dim() != 3 or y.dim() != 3 or x.shape[2] != 3 or y.shape[2] != 3 or x.shape[0] != y.shape[0]:
        raise ValueError(f"{label}: x and y must be (B, P, 3) batches of one size B, got {tuple(x.shape)} and "
                         f"{tuple(y.shape)}")
    batch = x.shape[0]
    nx = [c.shape[0] for c in _as_list(x, x_lengths, label, "x")]
    ny = [c.shape[0] for c in _as_list(y, y_lengths, label, "y")]
    if weights is not None:
        weights = _torch.as_tensor(weights, dtype=x.dtype)
        if weights.shape != (batch,) or (weights < 0).any():
            raise ValueError(f"{label}: weights must be ({batch},) and >= 0")
    dtype = _promoted([x, y])
    cham_x = _torch.zeros(batch, x.shape[1], dtype=dtype)
    cham_y = _torch.zeros(batch, y.shape[1], dtype=dtype)
    for b in range(batch):
        xb, yb = x[b, :nx[b]], y[b, :ny[b]]
        d = _pcdist.details("cd", _as_numpy(xb), _as_numpy(yb), {}, label)
        near_y = _torch.from_numpy(d["nearest_in_y"].astype("int64"))
        near_x = _torch.from_numpy(d["nearest_in_x"].astype("int64"))
        cham_x[b, :nx[b]] = ((xb - yb[near_y]) ** 2).sum(-1).to(dtype)
        cham_y[b, :ny[b]] = ((yb - xb[near_x]) ** 2).sum(-1).to(dtype)
    if weights is not None:
        cham_x = cham_x * weights.view(batch, 1)
        cham_y = cham_y * weights.view(batch, 1)
    if point_reduction is None:
        return (cham_x, None if single_directional else cham_y), None
    cham_x, cham_y = cham_x.sum(1), cham_y.sum(1)
    if point_reduction == "mean":
        cham_x = cham_x / _torch.tensor(nx, dtype=dtype)
        cham_y = cham_y / _torch.tensor(ny, dtype=dtype)
    cham = cham_x if single_directional else cham_x + cham_y
    if batch_reduction == "sum":
        cham = cham.sum()
    elif batch_reduction == "mean":
        divisor = weights.sum() if weights is not None else batch
        cham = cham.sum() / divisor if float(divisor) > 0 else cham.sum() * 0.0
    return cham, None


def hausdorff(x, y, *, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
              batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """Hausdorff distance (pcdist.hausdorff); a subgradient, nonzero only at the attaining pair."""
    return _evaluate("hd", x, y, x_lengths, y_lengths, reduction, options, "pcdist.torch.hausdorff", x_weights,
                     y_weights, batch_reduction, point_reduction)


def emd(x, y, *, exact=False, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
        batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """Earth mover's distance (pcdist.emd), #x == #y per pair; gradient through the assignment (the
    auction's, within gap_bound of optimal, or with exact=True the optimal one)."""
    name, label = ("emd_exact", "pcdist.torch.emd(exact=True)") if exact else ("emd", "pcdist.torch.emd")
    return _evaluate(name, x, y, x_lengths, y_lengths, reduction, options, label, x_weights, y_weights, batch_reduction,
                     point_reduction)


def _sinkhorn_options(options, label, x, y):
    """pcdist.sinkhorn's quantity for pcdist.sinkhorn's options; refuses a gradient of <P_eps, C>."""
    if options.get("regularized") or options.get("debiased"):
        return options
    tensors = [t for t in (list(x) if isinstance(x, (list, tuple)) else [x]) +
               (list(y) if isinstance(y, (list, tuple)) else [y]) if isinstance(t, _torch.Tensor)]
    if _torch.is_grad_enabled() and any(t.requires_grad for t in tensors):
        raise ValueError(f"{label}: the default value <P_eps, C> (as pcdist.sinkhorn) has no gradient here; as a loss "
                         "pass regularized=True (OT_eps = <P, C> + eps KL, whose gradient is returned) or debiased=True "
                         "(the divergence S_eps)")
    return options


def sinkhorn(x, y, *, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
             batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """Entropic OT, the same quantity as pcdist.sinkhorn for the same options: by default the transport
    cost <P_eps, C> (POT's sinkhorn2), without a gradient. As a loss pass regularized=True, OT_eps(x, y) =
    <P, C> + eps KL(P | a b^T), or debiased=True, S_eps = OT_eps(x, y) - (OT_eps(x, x) + OT_eps(y, y)) / 2:
    the value returned is then the one whose gradient is returned (the gradient of <P, C> would also need
    the plan's derivative). eps = 2 blur^2 (blur default 0.1, in the clouds' units) or the given epsilon:
    a constant, so the gradient is exact."""
    label = "pcdist.torch.sinkhorn"
    return _evaluate("sinkhorn", x, y, x_lengths, y_lengths, reduction, _sinkhorn_options(options, label, x, y), label,
                     x_weights, y_weights, batch_reduction, point_reduction)


def swd(x, y, *, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
        batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """Sliced Wasserstein distance (pcdist.swd), the SWD loss; gradient through the sorting permutations.
    Directions: pcdist.random_directions(projections, seed) (pass a new seed per step for fresh ones)."""
    return _evaluate("swd", x, y, x_lengths, y_lengths, reduction, options, "pcdist.torch.swd", x_weights,
                     y_weights, batch_reduction, point_reduction)


def sgw(x, y, *, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
        batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """Sliced Gromov-Wasserstein (pcdist.sgw), #x == #y per pair; gradient through the sorting permutations
    and the matching (identity or anti-identity) chosen per direction."""
    return _evaluate("sgw", x, y, x_lengths, y_lengths, reduction, options, "pcdist.torch.sgw", x_weights,
                     y_weights, batch_reduction, point_reduction)


def distance(name, x, y, *, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None, reduction="mean",
             batch_reduction=_DEFAULT, point_reduction=_DEFAULT, **options):
    """The metric `name` (pcdist.metric_names()) as a loss; for sinkhorn as pcdist.torch.sinkhorn."""
    label = f"pcdist.torch.distance({name!r})"
    if name == "sinkhorn":
        options = _sinkhorn_options(options, label, x, y)
    return _evaluate(name, x, y, x_lengths, y_lengths, reduction, options, label, x_weights, y_weights, batch_reduction,
                     point_reduction)


for _function, _names in ((chamfer, ["cd"]), (hausdorff, ["hd"]), (emd, ["emd", "emd_exact"]),
                          (sinkhorn, ["sinkhorn"]), (swd, ["swd"]), (sgw, ["sgw"])):
    _function.__doc__ += "".join(f"\n\n    Options of {n}:\n{options_doc(n)}" for n in _names)
    with_option_signature(_function, _names)


from . import torch_nn as nn  # noqa: E402  (the loss modules; they call the functions above)
