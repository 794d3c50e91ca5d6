"""The metrics on NumPy arrays: pcdist.chamfer, hausdorff, emd, sinkhorn, swd, sgw, distance, evaluate.

Each takes x (N, 3) and y (M, 3) array-likes of real numbers (read as float32, as the C++ does) and the
metric's options as keywords (pcdist.metric_info(name)["options"]; checked by the C++ spec). It returns
the value (a float) or, with details=True, (value, details): a dict with value, status, seconds (C++
compute time), params (the options used) and what the metric's own C++ function keeps (listed per
function). A metric that stops on its budget (status "max_iterations", the auction's "max_bids") warns (RuntimeWarning).
Bad input raises ValueError with the reason: shape, dtype, empty, NaN/Inf (naming the point), #x != #y
for emd/emd_exact/sgw, unknown or out-of-range options.
"""
import warnings

from . import _pcdist
from .specs import _spec, options_doc, with_option_signature


def _warn_status(label, status, stacklevel=4):
    if status != "converged":
        warnings.warn(f"{label}: stopped with status {status!r}; the value is the last iterate's", RuntimeWarning,
                      stacklevel=stacklevel)


def _run(name, x, y, options, details, label):
    if details:
        d = _pcdist.details(name, x, y, options, label)
        _warn_status(label, d["status"])
        return d["value"], d
    r = _pcdist.evaluate(name, x, y, options, False, False, label)
    _warn_status(label, r.status)
    return r.value


def chamfer(x, y, *, details=False, **options):
    """Chamfer distance mean_x min_y d^q + mean_y min_x d^q (q = 2 when squared, the default).

    details: forward, backward (the two means), nearest_in_y (N,), nearest_in_x (M,) int32 indices,
    distances_x_to_y (N,), distances_y_to_x (M,) (plain Euclidean distances to those neighbours).
    """
    return _run("cd", x, y, options, details, "pcdist.chamfer")


def hausdorff(x, y, *, details=False, **options):
    """Symmetric Hausdorff distance max(max_x min_y d, max_y min_x d), not squared.

    details: forward, backward (the two directed distances), x_index, y_index (the attaining pair),
    nearest_in_y, nearest_in_x, distances_x_to_y, distances_y_to_x as for chamfer.
    """
    return _run("hd", x, y, options, details, "pcdist.hausdorff")


def emd(x, y, *, exact=False, details=False, **options):
    """Earth mover's distance (1/n) sum_i ||x_i - y_phi(i)||, #x == #y: Bertsekas' auction (default;
    value - gap_bound <= exact EMD <= value), or with exact=True the optimal assignment (emd_exact,
    Jonker-Volgenant, O(n^3), for validation). Options differ: see below.

    details: assignment (N,) int32, phi as x index -> y index; gap_bound; auction: epsilon, bids, phases,
    prices (N,); exact: augmentations.
    """
    if exact:
        return _run("emd_exact", x, y, options, details, "pcdist.emd(exact=True)")
    return _run("emd", x, y, options, details, "pcdist.emd")


def sinkhorn(x, y, *, details=False, **options):
    """Entropic optimal transport, squared Euclidean cost, uniform weights: by default <P_eps, C> (POT's
    ot.sinkhorn2); regularized=True: OT_eps = <P, C> + eps KL(P | a b^T); debiased=True: the divergence
    S_eps = OT_eps(x, y) - (OT_eps(x, x) + OT_eps(y, y)) / 2. epsilon: absolute, in squared distance units
    (0, the default: relative_epsilon x the squared bounding-box diagonal of x and y). solver: "dense" (every
    kernel entry), "multiscale" (cell blocks; a row loses at most e^-20 of its mass; the same value to ~1e-6), or
    "automatic" (the default: multiscale from 4096 points).

    details: epsilon (the absolute one used), iterations, marginal_error, transport_value,
    regularized_value, divergence (debiased), f (N,), g (M,): dual potentials with
    P_ij = exp((f_i + g_j - C_ij) / eps) / (N M) and regularized_value = mean(f) + mean(g).
    """
    return _run("sinkhorn", x, y, options, details, "pcdist.sinkhorn")


def swd(x, y, *, details=False, **options):
    """Sliced Wasserstein distance: p = 1, (1/L) sum_l W_1(theta_l # x, theta_l # y); p = 2, the root of the
    mean W_2^2. The directions are pcdist.random_directions(projections, seed).

    details: directions (L, 3) float64.
    """
    return _run("swd", x, y, options, details, "pcdist.swd")


def sgw(x, y, *, details=False, **options):
    """Sliced Gromov-Wasserstein discrepancy (Vayer et al. 2019), #x == #y; no root is taken (scales as s^4).
    The directions are pcdist.random_directions(projections, seed).

    details: directions (L, 3) float64.
    """
    return _run("sgw", x, y, options, details, "pcdist.sgw")


def distance(name, x, y, *, details=False, **options):
    """The metric `name` (pcdist.metric_names()) between x and y; options and details as for its function
    (cd: chamfer, hd: hausdorff, emd / emd_exact: emd, sinkhorn, swd, sgw)."""
    _spec(name)
    return _run(name, x, y, options, details, f"pcdist.distance({name!r})")


def evaluate(name, x, y, *, gradient_x=False, gradient_y=False, **options):
    """The metric `name` through its C++ spec -> pcdist.Result: value, status, seconds (C++ compute time),
    params (the options used and the metric's diagnostics, as `pcdist distance --format json` reports
    them), gradient_x (N, 3) / gradient_y (M, 3) float32 arrays of d value / d x, d value / d y when asked
    for (else None). Sinkhorn's gradient is that of regularized_value (or of the divergence when
    debiased), whichever value is reported."""
    _spec(name)
    r = _pcdist.evaluate(name, x, y, options, gradient_x, gradient_y, f"pcdist.evaluate({name!r})")
    _warn_status(f"pcdist.evaluate({name!r})", r.status, stacklevel=3)
    return r


for _function, _names in ((chamfer, ["cd"]), (hausdorff, ["hd"]), (emd, ["emd", "emd_exact"]),
                          (sinkhorn, ["sinkhorn"]), (swd, ["swd"]), (sgw, ["sgw"])):
    _function.__doc__ += "".join(f"\n    Options of {n}:\n{options_doc(n)}\n" for n in _names)
    with_option_signature(_function, _names)
