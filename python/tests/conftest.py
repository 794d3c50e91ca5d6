"""Shared helpers for the pcdist Python tests: clouds, float32 rounding, general-position pairs."""
import numpy as np
import pytest


def as_f32(a):
    """The coordinates the C++ actually reads (float32), back in float64 for the oracles."""
    return np.asarray(a, dtype=np.float32).astype(np.float64)


@pytest.fixture
def rng():
    return np.random.default_rng(20240611)


def cloud(rng, n, scale=1.0):
    return rng.uniform(-scale, scale, size=(n, 3))


def _sorted_gaps(values):
    v = np.sort(values)
    return np.min(np.diff(v)) if len(v) > 1 else np.inf


def nearest_margin(x, y):
    """Smallest gap, over all points of x and of y, between the nearest and second-nearest squared
    distance to the other cloud (how far a point may move before its nearest neighbour changes)."""
    d = ((x[:, None, :] - y[None, :, :]) ** 2).sum(-1)
    margins = []
    for m in (d, d.T):
        s = np.sort(m, axis=1)
        margins.append(np.min(s[:, 1] - s[:, 0]) if m.shape[1] > 1 else np.inf)
    return min(margins)


def hausdorff_margin(x, y):
    """nearest_margin, and the gap between the largest and second-largest nearest distance over x u y."""
    d = np.sqrt(((x[:, None, :] - y[None, :, :]) ** 2).sum(-1))
    nearest = np.sort(np.concatenate([d.min(1), d.min(0)]))
    return min(nearest_margin(x, y), nearest[-1] - nearest[-2])


def projection_margin(x, y, directions):
    """Smallest gap between projections of the points of x u y on any direction (sorting orders and the
    signs of x_(i) - y_(j) stay fixed while every point moves less than half of it)."""
    both = np.concatenate([x, y])
    return min(_sorted_gaps(both @ t) for t in directions)


def general_position_pair(rng, n, m, margin_of, minimum, scale=1.0, tries=200):
    """The first (x, y) drawn from rng with margin_of(x, y) >= minimum: the pair gradcheck may perturb by
    +-eps without crossing a kink of a piecewise-smooth metric (deterministic: rng has a fixed seed)."""
    for _ in range(tries):
        x, y = as_f32(cloud(rng, n, scale)), as_f32(cloud(rng, m, scale))
        if margin_of(x, y) >= minimum:
            return x, y
    raise AssertionError(f"no pair in general position (margin >= {minimum}) in {tries} draws")
