"""The metrics on NumPy arrays: pcdist.chamfer, hausdorff, emd, sinkhorn, swd, sgw, distance, evaluate.

Each takes x (N, 3) and y (M, 3) array-likes of real numbers (read as float32, as the C++ does) and the
metric's options as keywords (pcdist.metric_info(name)["options"]; checked by the C++ spec). It returns
the value (a float) or, with details=True, (value, details): a dict with value, status, seconds (C++
compute time), params (the options used) and what the metric's own C++ function keeps (listed per
function). A metric that stops on its budget (status "max_iterations", the auction's "max_bids") warns (RuntimeWarning).
Per-point weights x_weights (N,) and y_weights (M,) (None: uniform) weigh the two clouds where the metric
is defined for them (pcdist.metric_info(name)["weights"]): chamfer (weighted means), sinkhorn (the marginals
a, b) and swd (weighted 1-D measures), each normalised to sum 1; emd only equal weights (an assignment);
hausdorff and sgw none. Weights must be finite, >= 0, with a positive sum.
Bad input raises ValueError with the reason: shape, dtype, empty, NaN/Inf (naming the point), #x != #y
for emd/emd_exact/sgw, unknown or out-of-range options, bad or refused weights.
"""
import warnings

from . import _pcdist
from .specs import _spec, options_doc, with_option_signature


def _warn_status(label, status, stacklevel=4):
    if status != "converged":
        warnings.warn(f"{label}: stopped with status {status!r}; the value is the last iterate's", RuntimeWarning,
                      stacklevel=stacklevel)


def _run(name, x, y, options, details, label, x_weights=None, y_weights=None):
    if details:
        d = _pcdist.details(name, x, y, options, label, x_weights, y_weights)
        _warn_status(label, d["status"])
        return d["value"], d
    r = _pcdist.evaluate(name, x, y, options, False, False, label, x_weights, y_weights)
    _warn_status(label, r.status)
    return r.value


def chamfer(x, y, *, x_weights=None, y_weights=None, details=False, **options):
    """Chamfer distance mean_x min_y d^q + mean_y min_x d^q (q = 2 when squared, the default).

    details: forward, backward (the two means), nearest_in_y (N,), nearest_in_x (M,) int32 indices,
    distances_x_to_y (N,), distances_y_to_x (M,) (plain Euclidean distances to those neighbours).
    x_weights (N,), y_weights (M,): sum_i a_i min_y d(x_i, y)^q + sum_j b_j min_x d(x, y_j)^q with
    a = x_weights / sum(x_weights), b = y_weights / sum(y_weights).
    """
    return _run("cd", x, y, options, details, "pcdist.chamfer", x_weights, y_weights)


def hausdorff(x, y, *, x_weights=None, y_weights=None, details=False, **options):
    """Symmetric Hausdorff distance max(max_x min_y d, max_y min_x d), not squared.

    details: forward, backward (the two directed distances), x_index, y_index (the attaining pair),
    nearest_in_y, nearest_in_x, distances_x_to_y, distances_y_to_x as for chamfer.
    """
    return _run("hd", x, y, options, details, "pcdist.hausdorff", x_weights, y_weights)


def emd(x, y, *, exact=False, x_weights=None, y_weights=None, details=False, **options):
    """Earth mover's distance (1/n) sum_i ||x_i - y_phi(i)||, #x == #y: Bertsekas' auction (default;
    value - gap_bound <= exact EMD <= value), or with exact=True the optimal assignment (emd_exact,
    Jonker-Volgenant, O(n^3), for validation). Options differ: see below.

    details: assignment (N,) int32, phi as x index -> y index; gap_bound; auction: epsilon, bids, phases,
    prices (N,); exact: augmentations.
    x_weights, y_weights: accepted only when all equal (an assignment carries 1/n per point); other marginals
    raise ValueError (use sinkhorn with weights).
    """
    if exact:
        return _run("emd_exact", x, y, options, details, "pcdist.emd(exact=True)", x_weights, y_weights)
    return _run("emd", x, y, options, details, "pcdist.emd", x_weights, y_weights)


def sinkhorn(x, y, *, x_weights=None, y_weights=None, details=False, **options):
    """Entropic optimal transport, squared Euclidean cost, uniform weights: by default <P_eps, C> (POT's
    ot.sinkhorn2); regularized=True: OT_eps = <P, C> + eps KL(P | a b^T); debiased=True: the divergence
    S_eps = OT_eps(x, y) - (OT_eps(x, x) + OT_eps(y, y)) / 2. blur: a length in the clouds' units (default 0.1,
    metres for lidar); the regulariser is eps = 2 blur^2 (GeomLoss's blur s gives the same plan, every value
    2x GeomLoss's: its cost is |x - y|^2 / 2). epsilon: the absolute eps (squared units) instead of blur; giving
    both (epsilon > 0) raises ValueError. solver: "dense" (every
    kernel entry), "multiscale" (cell blocks; a row loses at most e^-20 of its mass; the same value to ~1e-6), or
    "automatic" (the default: multiscale from 4096 points).

    details: epsilon (the absolute one used), iterations, marginal_error, transport_value,
    regularized_value, divergence (debiased), f (N,), g (M,): dual potentials with
    P_ij = exp((f_i + g_j - C_ij) / eps) / (N M) and regularized_value = mean(f) + mean(g).
    x_weights (N,), y_weights (M,): the marginals a, b (POT's a, b), each normalised to sum 1; weighted
    problems run either solver (automatic picks by size, as for uniform weights). Points of weight 0 carry no mass: their
    potentials are NaN.
    """
    return _run("sinkhorn", x, y, options, details, "pcdist.sinkhorn", x_weights, y_weights)


def swd(x, y, *, x_weights=None, y_weights=None, details=False, **options):
    """Sliced Wasserstein distance: p = 1, (1/L) sum_l W_1(theta_l # x, theta_l # y); p = 2, the root of the
    mean W_2^2. The directions are pcdist.random_directions(projections, seed).

    details: directions (L, 3) float64.
    x_weights (N,), y_weights (M,): W_p between sum_i a_i delta(theta . x_i) and sum_j b_j delta(theta . y_j) on
    each direction (POT's ot.sliced_wasserstein_distance(x, y, a, b) on the same directions), each normalised.
    """
    return _run("swd", x, y, options, details, "pcdist.swd", x_weights, y_weights)


def sgw(x, y, *, x_weights=None, y_weights=None, details=False, **options):
    """Sliced Gromov-Wasserstein discrepancy (Vayer et al. 2019), #x == #y; no root is taken (scales as s^4).
    The directions are pcdist.random_directions(projections, seed).

    details: directions (L, 3) float64.
    """
    return _run("sgw", x, y, options, details, "pcdist.sgw", x_weights, y_weights)


def distance(name, x, y, *, x_weights=None, y_weights=None, details=False, **options):
    """The metric `name` (pcdist.metric_names()) between x and y; options, weights and details as for its
    function (cd: chamfer, hd: hausdorff, emd / emd_exact: emd, sinkhorn, swd, sgw)."""
    _spec(name)
    return _run(name, x, y, options, details, f"pcdist.distance({name!r})", x_weights, y_weights)


def evaluate(name, x, y, *, gradient_x=False, gradient_y=False, x_weights=None, y_weights=None, **options):
    """The metric `name` through its C++ spec -> pcdist.Result: value, status, seconds (C++ compute time),
    params (the options used and the metric's diagnostics, as `pcdist distance --format json` reports
    them), gradient_x (N, 3) / gradient_y (M, 3) float32 arrays of d value / d x, d value / d y when asked
    for (else None). Sinkhorn's gradient is that of regularized_value (or of the divergence when
    debiased), whichever value is reported. x_weights, y_weights: as for the metric's function."""
    _spec(name)
    r = _pcdist.evaluate(name, x, y, options, gradient_x, gradient_y, f"pcdist.evaluate({name!r})", x_weights,
                         y_weights)
    _warn_status(f"pcdist.evaluate({name!r})", r.status, stacklevel=3)
    return r


for _function, _names in ((chamfer, ["cd"]), (hausdorff, ["hd"]), (emd, ["emd", "emd_exact"]),
                          (sinkhorn, ["sinkhorn"]), (swd, ["swd"]), (sgw, ["sgw"])):
    _function.__doc__ += "".join(f"\n    Options of {n}:\n{options_doc(n)}\n" for n in _names)
    with_option_signature(_function, _names)
