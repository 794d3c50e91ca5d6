"""Scoring upsampled scans from Python, as `pcdist evaluate` and `pcdist merge` do (pcdist::evaluate).

    report = pcdist.evaluate_scan("pred.bin", "gt.bin", low="low.bin")          # = pcdist evaluate --format json
    report = pcdist.evaluate_dataset("pred/", "gt/", low_dir="low/")             # a data set, mean and interval
    parts = [pcdist.evaluate_dataset("pred/", "gt/", shard=(i, 4)) for i in range(1, 5)]   # e.g. mapped by Dask/Ray
    report = pcdist.merge_shards(parts)                                          # = the unsharded report

Every function returns the dict `pcdist evaluate --format json` writes (shards: the shard JSON that
`pcdist merge` reads). The keywords are the CLI's flags: tau (metres), voxel, patches, patch_points, margin,
emd_points, projections, seed, bootstrap, rings ("auto", "column", "order", "elevation"), keep ("even",
"odd"), method (the report's label). Bad files or options raise ValueError naming them.
"""
import json

from . import _pcdist

__all__ = ["evaluate_dataset", "evaluate_scan", "merge_shards"]


def _settings(tau, voxel, patches, patch_points, margin, emd_points, projections, seed, bootstrap, rings, keep, method):
    return (list(tau), float(voxel), int(patches), int(patch_points), None if margin is None else float(margin),
            int(emd_points), int(projections), int(seed), int(bootstrap), rings, keep, method or "")


def evaluate_scan(pred, gt, low=None, *, tau=(0.05, 0.1, 0.2), voxel=0.1, patches=0, patch_points=8192, margin=None,
                  emd_points=0, projections=100, seed=0, bootstrap=2000, rings="auto", keep="even", method=None):
    """One upsampled scan `pred` against its ground truth `gt` (paths of point files); `low` the
    low-resolution input, which decides the kept and dropped rings (else the ring-id parity `keep`)."""
    return json.loads(_pcdist.evaluate_scan_files(
        str(pred), str(gt), "" if low is None else str(low),
        *_settings(tau, voxel, patches, patch_points, margin, emd_points, projections, seed, bootstrap, rings, keep, method)))


def evaluate_dataset(pred_dir, gt_dir, low_dir=None, *, shard=None, tau=(0.05, 0.1, 0.2), voxel=0.1, patches=0,
                     patch_points=8192, margin=None, emd_points=0, projections=100, seed=0, bootstrap=2000,
                     rings="auto", keep="even", method=None):
    """The scans of `pred_dir` paired with `gt_dir` (and `low_dir`) by file-name stem: every scan and the
    mean with its 95 % bootstrap interval over scans; shard=(i, n) scores every n-th scan from the i-th
    (1-based) and returns that shard's JSON, for merge_shards."""
    return json.loads(_pcdist.evaluate_dataset(
        str(pred_dir), str(gt_dir), "" if low_dir is None else str(low_dir),
        None if shard is None else (int(shard[0]), int(shard[1])),
        *_settings(tau, voxel, patches, patch_points, margin, emd_points, projections, seed, bootstrap, rings, keep, method)))


def merge_shards(shards, names=None):
    """The report of a sharded run from its shard dicts (the n parts of one run, in any order): the same
    scans, mean and interval as the unsharded run."""
    shards = list(shards)
    names = names or [f"shard {k + 1}" for k in range(len(shards))]
    return json.loads(_pcdist.merge_evaluation_shards([json.dumps(s) for s in shards], list(names)))
