#!/usr/bin/python3
"""Reference values for `pcdist evaluate` on real KITTI pairs, computed only with numpy / scipy.

    /usr/bin/python3 tests/reference/generate_evaluate_fixtures.py [KITTI_DIR]

KITTI_DIR defaults to ../shared/data/kitti (relative to the repository root). Writes
tests/reference/evaluate/evaluate_kitti.json, which tests/evaluate/test_evaluate_fixtures.cpp reads (it needs
the KITTI scans themselves, not Python). The scans are not copied: the fixture stores file names and values.

Independent of pcdist's C++: ring ids are recomputed here from the firing-order rule of
../shared/data/kitti/README.md (azimuth atan2(y, x) taken in [0, 360) deg from +x; a drop of more than
1 deg starts the next ring), nearest neighbours come from scipy.spatial.cKDTree, voxels from numpy.

Pairs (prediction, ground truth), kept rings = even ring ids of the ground truth:
  000007_vs_000006   the next frame as a "prediction" of 000006 (a real, imperfect pair)
  shifted_000006     000006 with every odd-ring point moved +0.07 m in x (float32), even rings unchanged
  even_000006        000006's even-ring points only (the decimated input itself)
Values: cd (squared, sum of the two means), hd, fscore {tau: precision, recall, f} with d < tau,
dropped_rings / kept_rings recall {tau: r}, voxel {iou, precision, recall, f1} at 0.1 m (cells floor(p/0.1)).
"""
import json
import os
import sys

import numpy as np
import scipy
from scipy.spatial import cKDTree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TAUS = [0.05, 0.1, 0.2]
VOXEL = 0.1


def read_kitti(path):
    return np.fromfile(path, dtype="<f4").reshape(-1, 4)[:, :3]


def firing_order_rings(p):
    az = np.degrees(np.arctan2(p[:, 1].astype(np.float64), p[:, 0].astype(np.float64))) % 360.0
    starts = np.concatenate([[False], az[1:] < az[:-1] - 1.0])
    return np.cumsum(starts)


def scores(pred, gt, dropped):
    p2t = cKDTree(gt.astype(np.float64)).query(pred.astype(np.float64))[0]
    t2p = cKDTree(pred.astype(np.float64)).query(gt.astype(np.float64))[0]
    out = {"cd": float(np.mean(p2t ** 2) + np.mean(t2p ** 2)), "hd": float(max(p2t.max(), t2p.max())),
           "fscore": {}, "dropped_rings": {}, "kept_rings": {}}
    for tau in TAUS:
        precision = float(np.mean(p2t < tau))
        recall = float(np.mean(t2p < tau))
        f = 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0
        key = repr(tau)
        out["fscore"][key] = {"precision": precision, "recall": recall, "f": f}
        out["dropped_rings"][key] = float(np.mean(t2p[dropped] < tau)) if dropped.any() else None
        out["kept_rings"][key] = float(np.mean(t2p[~dropped] < tau)) if (~dropped).any() else None
    vp = {tuple(c) for c in np.floor(pred.astype(np.float64) / VOXEL).astype(np.int64)}
    vt = {tuple(c) for c in np.floor(gt.astype(np.float64) / VOXEL).astype(np.int64)}
    common = len(vp & vt)
    precision, recall = common / len(vp), common / len(vt)
    out["voxel"] = {"iou": common / len(vp | vt), "precision": precision, "recall": recall,
                    "f1": 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0}
    return out


def main():
    kitti = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "data", "kitti")
    gt = read_kitti(os.path.join(kitti, "000006.bin"))
    ring = firing_order_rings(gt)
    dropped = ring % 2 == 1
    shifted = gt.copy()
    shifted[dropped, 0] = (shifted[dropped, 0].astype(np.float64) + 0.07).astype(np.float32)
    pairs = {
        "000007_vs_000006": ("000007.bin", read_kitti(os.path.join(kitti, "000007.bin"))),
        "shifted_000006": ("000006.bin, odd rings + 0.07 m in x", shifted),
        "even_000006": ("000006.bin, even rings only", gt[~dropped]),
    }
    fixture = {"schema": "pcdist-evaluate-fixture/1", "generator": "tests/reference/generate_evaluate_fixtures.py",
               "versions": {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__},
               "truth": "000006.bin", "rings": int(ring.max() + 1), "truth_points": int(len(gt)),
               "dropped_points": int(dropped.sum()), "taus": TAUS, "voxel_m": VOXEL, "pairs": {}}
    for name, (description, pred) in pairs.items():
        fixture["pairs"][name] = {"prediction": description, "points": int(len(pred)), **scores(pred, gt, dropped)}
    path = os.path.join(ROOT, "tests", "reference", "evaluate", "evaluate_kitti.json")
    with open(path, "w") as f:
        json.dump(fixture, f, indent=1)
        f.write("\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
