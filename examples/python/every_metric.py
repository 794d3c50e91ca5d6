"""Every pcdist metric between two point files (any format pcdist reads).

    python examples/python/every_metric.py A.bin B.ply [--points N]

Both clouds are subsampled to the same N points (default 4096, seed 0) so that the metrics of a
bijection (emd, sgw) apply; each line is the metric, its value and its status.
"""
import argparse

import numpy as np

import pcdist
import pcdist.io


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--points", type=int, default=4096)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    clouds = []
    for path in (args.a, args.b):
        points, _ = pcdist.io.read(path)
        keep = rng.choice(len(points), size=min(args.points, len(points)), replace=False)
        clouds.append(points[np.sort(keep)])
    n = min(len(c) for c in clouds)
    x, y = (c[:n] for c in clouds)
    for name in pcdist.metric_names():
        value, details = pcdist.distance(name, x, y, details=True)
        print(f"{name:10s} {value:.6g}  ({details['status']}, {details['seconds'] * 1e3:.1f} ms)")


if __name__ == "__main__":
    main()
