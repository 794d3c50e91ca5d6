"""PyTorch3D's point_reduction and batch_reduction for the pcdist.torch losses.

Per-point values, where a metric has them (from the C++ indices; distances and their gradients by autograd):
  cd   v_i = min_j d(x_i, y_j)^q and u_j = min_i d(x_i, y_j)^q (q = 2 when squared, the default, else 1);
       point_reduction "mean": mean_i v_i + mean_j u_j (the metric; with weights the weighted means),
       "sum": sum_i v_i + sum_j u_j, None: the per-point values (v, u);
  hd   v_i = min_j d(x_i, y_j), u_j = min_i d(x_i, y_j) (plain distances); "max": max(max_i v_i, max_j u_j)
       (the metric), None: (v, u);
  emd  c_i = d(x_i, y_phi(i)) through the assignment phi; "mean": mean_i c_i (the metric), "sum": sum_i c_i,
       None: c.
sinkhorn, swd and sgw have no per-point values: only their default point_reduction (the metric) is accepted.
batch_reduction over the pairs: "mean", "sum" or None (the (B,) values); per-point values (point_reduction
None) come per pair, so batch_reduction must be None with them, as in PyTorch3D. Padded batches give
per-point values as (B, P) tensors, zero in the padding; lists give lists; one pair gives (P,) tensors.
"""
import torch as _torch

from . import _pcdist

# the point reductions each metric has; the first is its default (the metric itself)
POINT_REDUCTIONS = {"cd": ("mean", "sum", None), "hd": ("max", None), "emd": ("mean", "sum", None),
                    "emd_exact": ("mean", "sum", None), "sinkhorn": ("mean",), "swd": ("mean",), "sgw": ("mean",)}
BATCH_REDUCTIONS = ("mean", "sum", None)


def default_point_reduction(name):
    return POINT_REDUCTIONS[name][0]


def check(name, title, point_reduction, batch_reduction, label, weighted):
    """Raises ValueError naming `label` for a reduction the metric does not have."""
    allowed = POINT_REDUCTIONS[name]
    if point_reduction not in allowed:
        if len(allowed) == 1:
            raise ValueError(f"{label}: point_reduction must be {allowed[0]!r} (the metric itself): the {title} "
                             f"has no per-point values, got {point_reduction!r}")
        raise ValueError(f"{label}: point_reduction must be one of {', '.join(map(repr, allowed))} for the {title}, "
                         f"got {point_reduction!r}")
    if batch_reduction not in BATCH_REDUCTIONS:
        raise ValueError(f"{label}: batch_reduction must be 'mean', 'sum' or None, got {batch_reduction!r}")
    if point_reduction is None and batch_reduction is not None:
        raise ValueError(f"{label}: point_reduction=None gives per-point values: pass batch_reduction=None too")
    if weighted and point_reduction != allowed[0]:
        raise ValueError(f"{label}: per-point weights go with point_reduction={allowed[0]!r} (the weighted metric), "
                         f"got {point_reduction!r}")


def _distances(p, q, squared):
    d2 = ((p - q) ** 2).sum(-1)
    if squared:
        return d2
    # the subgradient 0 where the distance is 0 (sqrt's derivative is infinite there)
    safe = _torch.where(d2 > 0, d2, _torch.ones_like(d2))
    return _torch.where(d2 > 0, safe.sqrt(), _torch.zeros_like(d2))


def _numpy(t):
    t = t.detach()
    return (t if t.dtype in (_torch.float32, _torch.float64) else t.to(_torch.float32)).numpy()


def pair_values(name, xb, yb, options, label):
    """Per-point values of one pair: (v, u) for cd / hd, (c, None) for emd."""
    d = _pcdist.details(name, _numpy(xb), _numpy(yb), options, label)
    if name in ("emd", "emd_exact"):
        phi = _torch.from_numpy(d["assignment"].astype("int64"))
        return _distances(xb, yb[phi], False), None
    squared = name == "cd" and d["params"].get("squared", True)
    near_y = _torch.from_numpy(d["nearest_in_y"].astype("int64"))
    near_x = _torch.from_numpy(d["nearest_in_x"].astype("int64"))
    return _distances(xb, yb[near_y], squared), _distances(yb, xb[near_x], squared)


def reduce_pair(values, point_reduction):
    """The pair's point-reduced value from pair_values."""
    v, u = values
    if point_reduction == "max":
        return _torch.maximum(v.max(), u.max())
    if point_reduction == "sum":
        return v.sum() + (0 if u is None else u.sum())
    return v.mean() + (0 if u is None else u.mean())


def reduce_batch(values, batch_reduction):
    if batch_reduction == "mean":
        return values.mean()
    if batch_reduction == "sum":
        return values.sum()
    return values


def padded(per_pair, rows, dtype):
    """Per-point tensors of B pairs as one (B, rows) tensor, zero in the padding."""
    out = _torch.zeros(len(per_pair), rows, dtype=dtype)
    for b, v in enumerate(per_pair):
        out[b, :v.shape[0]] = v.to(dtype)
    return out
