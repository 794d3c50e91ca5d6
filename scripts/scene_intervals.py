"""Intervals over scenes: the percentile bootstrap every results table uses for its 95 % intervals.

The unit resampled is the scan (the scene). A scan's patches are nested in it: they move together, and
each scan enters the mean once, through the mean of its units, so a scan cut into many patches does not
count as many independent samples. Training seeds, when there are several, are resampled too,
independently of the scans (a two-way bootstrap).

Values are arrays of shape (scans,), (seeds, scans) or (seeds, scans, units per scan); NaN marks a missing
value (a scan with fewer patches, a metric a run did not report). The statistic is the mean over seeds and
scans of each scan's mean over its units.
"""
import warnings

import numpy as np

RESAMPLES = 10000
SEED = 0
LEVEL = 95


def as_cube(values):
    """`values` as a float array of shape (seeds, scans, units). Raises ValueError for other shapes."""
    v = np.asarray(values, dtype=float)
    if v.ndim == 1:
        v = v[None, :, None]
    elif v.ndim == 2:
        v = v[:, :, None]
    if v.ndim != 3 or v.shape[1] == 0:
        raise ValueError(f"scene_intervals: expected (scans,), (seeds, scans) or (seeds, scans, units) values with at "
                         f"least one scan, got shape {np.shape(values)}")
    return v


def _nanmean(a, axis=None):
    with warnings.catch_warnings():  # an all-NaN slice is NaN, which is what is meant
        warnings.simplefilter("ignore", category=RuntimeWarning)
        return np.nanmean(a, axis=axis)


def scan_means(values):
    """(seeds, scans): each scan's mean over its units, per seed (NaN where it has none)."""
    return _nanmean(as_cube(values), axis=2)


def bootstrap_means(values, resamples=RESAMPLES, seed=SEED):
    """The `resamples` bootstrap replicates of the mean: scans drawn with replacement (each with all its units),
    and seeds too when there are several; deterministic in (values, resamples, seed)."""
    m = scan_means(values)
    seeds, scans = m.shape
    rng = np.random.default_rng(seed)
    cols = rng.integers(0, scans, (resamples, scans))
    if seeds > 1:
        rows = rng.integers(0, seeds, (resamples, seeds))
        drawn = m[rows[:, :, None], cols[:, None, :]]
    else:
        drawn = m[0][cols][:, None, :]
    return _nanmean(drawn, axis=(1, 2))


def interval(values, resamples=RESAMPLES, seed=SEED):
    """{"mean", "ci95": [low, high], "seeds", "scans"}: the mean over scans and its 95 % percentile interval."""
    m = scan_means(values)
    means = bootstrap_means(values, resamples, seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=RuntimeWarning)
        low, high = np.nanpercentile(means, [(100 - LEVEL) / 2, 100 - (100 - LEVEL) / 2])
    return {"mean": float(_nanmean(m)), "ci95": [float(low), float(high)], "seeds": int(m.shape[0]),
            "scans": int(m.shape[1])}


def paired_interval(a, b, resamples=RESAMPLES, seed=SEED):
    """interval() of a - b: the difference on the same unit (same scan, patch and seed row; a one-row b is
    broadcast over a's seeds), then the scans bootstrapped, so the between-scan spread cancels."""
    return interval(as_cube(a) - as_cube(b), resamples, seed)


def per_scan_rows(values, scans):
    """One row per scan for a table's JSON: {"scan", "mean" (over seeds and units), "units" (finite values)}."""
    v = as_cube(values)
    if len(scans) != v.shape[1]:
        raise ValueError(f"scene_intervals.per_scan_rows: {len(scans)} scan names for {v.shape[1]} scans")
    m = _nanmean(scan_means(v), axis=0)
    return [{"scan": name, "mean": None if np.isnan(m[i]) else float(m[i]),
             "units": int(np.count_nonzero(np.isfinite(v[:, i, :])))} for i, name in enumerate(scans)]
