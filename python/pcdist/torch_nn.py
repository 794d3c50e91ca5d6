"""pcdist.torch.nn: the pcdist losses as torch.nn.Module objects that hold their options.

    loss_fn = pcdist.torch.nn.SWDLoss(projections=200, p=1)
    loss = loss_fn(pred, target)                    # (N, 3) pairs, (B, N, 3) batches with lengths, or lists
    loss = loss_fn(pred, target, x_lengths=lengths)
    per_point = pcdist.torch.nn.ChamferLoss(point_reduction=None, batch_reduction=None)(pred, target)  # (v, u)

Each module's forward(x, y, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None) is the matching
pcdist.torch function with the options given at construction (checked then, by the C++ spec), and
`reduction` over the pairs ("mean", "sum", "none"), or PyTorch3D's point_reduction and batch_reduction as the
functions take them (pcdist.torch_reductions; checked at construction too, with the functions' messages).
Options are the metric's (pcdist.metric_info(name)["options"]); extra_repr() shows them.
"""
import torch as _torch

from . import torch as _pt
from .specs import _spec

__all__ = ["ChamferLoss", "EMDLoss", "HausdorffLoss", "MetricLoss", "SGWLoss", "SWDLoss", "SinkhornLoss"]


class MetricLoss(_torch.nn.Module):
    """The pcdist metric `name` as a loss module: forward(x, y, x_lengths=None, y_lengths=None, x_weights=None,
    y_weights=None)."""

    def __init__(self, name, *, reduction="mean", batch_reduction=_pt._DEFAULT, point_reduction=_pt._DEFAULT, **options):
        super().__init__()
        _spec(name)  # an unknown name raises here
        # batch_reduction is reduction under PyTorch3D's name; both are kept resolved (the metric's default filled in)
        self._given = {k: v for k, v in (("batch_reduction", batch_reduction), ("point_reduction", point_reduction))
                       if v is not _pt._DEFAULT}
        self.batch_reduction, self.point_reduction = _pt._reductions(
            name, reduction, batch_reduction, point_reduction, f"pcdist.torch.nn.{type(self).__name__}")
        self.name, self.reduction, self.options = name, reduction, dict(options)
        self._check_options()

    def _check_options(self):
        # the spec checks names, types and ranges once, on a tiny pair, so that a bad option fails at construction
        import numpy as np
        from . import _pcdist
        probe = np.zeros((2, 3))
        probe[1, 0] = 1.0
        _pcdist.evaluate(self.name, probe, probe, self.options, False, False, f"pcdist.torch.nn.{type(self).__name__}")

    def forward(self, x, y, x_lengths=None, y_lengths=None, x_weights=None, y_weights=None):
        return _pt.distance(self.name, x, y, x_lengths=x_lengths, y_lengths=y_lengths, x_weights=x_weights,
                            y_weights=y_weights, batch_reduction=self.batch_reduction,
                            point_reduction=self.point_reduction, **self.options)

    def extra_repr(self):
        return ", ".join([f"reduction={self.reduction!r}"] + [f"{k}={v!r}" for k, v in self._given.items()] +
                         [f"{k}={v!r}" for k, v in self.options.items()])


class ChamferLoss(MetricLoss):
    """pcdist.torch.chamfer as a module (squared distances by default, as PyTorch3D)."""

    def __init__(self, *, reduction="mean", **options):
        super().__init__("cd", reduction=reduction, **options)


class HausdorffLoss(MetricLoss):
    """pcdist.torch.hausdorff as a module (a subgradient at the attaining pair)."""

    def __init__(self, *, reduction="mean", **options):
        super().__init__("hd", reduction=reduction, **options)


class EMDLoss(MetricLoss):
    """pcdist.torch.emd as a module (the auction; exact=True: the optimal assignment), #x == #y per pair."""

    def __init__(self, *, exact=False, reduction="mean", **options):
        super().__init__("emd_exact" if exact else "emd", reduction=reduction, **options)


class SinkhornLoss(MetricLoss):
    """pcdist.torch.sinkhorn as a module. A loss needs a value whose gradient is returned: the debiased
    divergence S_eps by default (0 for x = y, as GeomLoss's SamplesLoss), or regularized=True for OT_eps."""

    def __init__(self, *, reduction="mean", **options):
        if not options.get("regularized"):
            options.setdefault("debiased", True)
        if not (options.get("regularized") or options.get("debiased")):
            raise ValueError("pcdist.torch.nn.SinkhornLoss: a loss needs debiased=True (the default) or "
                             "regularized=True; <P_eps, C> has no gradient here")
        super().__init__("sinkhorn", reduction=reduction, **options)


class SWDLoss(MetricLoss):
    """pcdist.torch.swd as a module (p = 1 by default: the paper's loss)."""

    def __init__(self, *, reduction="mean", **options):
        super().__init__("swd", reduction=reduction, **options)


class SGWLoss(MetricLoss):
    """pcdist.torch.sgw as a module, #x == #y per pair."""

    def __init__(self, *, reduction="mean", **options):
        super().__init__("sgw", reduction=reduction, **options)
