"""A data set of upsampled scans scored in shards by a process pool, then merged: what a Dask or Ray user
does with pcdist.evaluate_dataset(shard=...) and pcdist.merge_shards.

    python examples/python/evaluate_dataset_with_shards.py PRED_DIR GT_DIR [LOW_DIR] [--shards 4]

Prints the mean dropped-ring recall and F-score at 0.1 m with their 95 % intervals over scans.
"""
import argparse
from concurrent.futures import ProcessPoolExecutor

import pcdist


def score_shard(task):
    pred, gt, low, index, count = task
    return pcdist.evaluate_dataset(pred, gt, low, shard=(index, count), bootstrap=500)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pred")
    ap.add_argument("gt")
    ap.add_argument("low", nargs="?")
    ap.add_argument("--shards", type=int, default=4)
    args = ap.parse_args()
    tasks = [(args.pred, args.gt, args.low, i, args.shards) for i in range(1, args.shards + 1)]
    with ProcessPoolExecutor(max_workers=2) as pool:
        shards = list(pool.map(score_shard, tasks))
    report = pcdist.merge_shards(shards)
    mean, ci = report["mean"], report["ci95"]
    print(f"{len(report['scans'])} scans")
    for label, path in (("dropped-ring recall@0.1", ("dropped_rings", "recall", "0.1")), ("F@0.1", ("fscore", "0.1", "f"))):
        m, c = mean, ci
        for key in path:
            m, c = m[key], c[key]
        print(f"{label}: {m:.3f} [{c[0]:.3f}, {c[1]:.3f}]")


if __name__ == "__main__":
    main()
