#!/usr/bin/python3
"""scripts/scene_intervals.py, the scene bootstrap of the results tables (run by ctest: scripts.scene_intervals).
Oracles: exact enumeration of every equally likely resample (n^n for n scans, times s^s for s seeds), the
set of values a scan-level resample can take (patches resampled alone would leave it), and identities (a
paired interval of a method with itself is [0, 0]; a fixed seed repeats the interval bit for bit)."""
import itertools
import os
import sys
import unittest
from collections import Counter

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import scene_intervals as si  # noqa: E402

B = 10000


def exact(scan_means, seeds=1):
    """{mean: probability} over every resample of the scans (and of the seed rows), by enumeration."""
    m = np.asarray(scan_means, dtype=float).reshape(seeds, -1)
    n = m.shape[1]
    out = Counter()
    rows_all = list(itertools.product(range(seeds), repeat=seeds))
    cols_all = list(itertools.product(range(n), repeat=n))
    for rows in rows_all:
        for cols in cols_all:
            out[round(float(np.mean([m[r, c] for r in rows for c in cols])), 9)] += 1
    total = len(rows_all) * len(cols_all)
    return {k: v / total for k, v in out.items()}


def observed(means):
    counts = Counter(round(float(x), 9) for x in means)
    return {k: v / len(means) for k, v in counts.items()}


class SceneIntervals(unittest.TestCase):
    def assert_matches_exact(self, replicates, probabilities):
        seen = observed(replicates)
        self.assertLessEqual(set(seen), set(probabilities), "a replicate no resample of the scans gives")
        for value, p in probabilities.items():
            tolerance = 5 * np.sqrt(p * (1 - p) / len(replicates)) + 1e-12  # 5 Monte Carlo standard errors
            self.assertAlmostEqual(seen.get(value, 0.0), p, delta=tolerance, msg=f"P(mean = {value})")

    def test_three_scans_match_the_27_resamples(self):
        values = [0.0, 1.0, 5.0]
        replicates = si.bootstrap_means(values, B, seed=0)
        self.assertEqual(len(replicates), B)
        probabilities = exact(values)
        self.assert_matches_exact(replicates, probabilities)
        # the interval's ends are the distribution's 2.5 % and 97.5 % points, up to its atoms' spacing
        c = si.interval(values, B, seed=0)
        self.assertAlmostEqual(c["mean"], 2.0)
        ordered = sorted(probabilities.items())
        cumulative = np.cumsum([p for _, p in ordered])
        low = ordered[int(np.searchsorted(cumulative, 0.025))][0]
        high = ordered[int(np.searchsorted(cumulative, 0.975))][0]
        self.assertAlmostEqual(c["ci95"][0], low, delta=1 / 3 + 1e-9)
        self.assertAlmostEqual(c["ci95"][1], high, delta=1 / 3 + 1e-9)
        self.assertLessEqual(c["ci95"][0], c["mean"])
        self.assertGreaterEqual(c["ci95"][1], c["mean"])

    def test_patches_move_with_their_scan(self):
        # scan a: patches 0 and 10 (mean 5); b: 5; c: 2 and 2 (mean 2). A patch-level bootstrap would give
        # means such as 0 (patch 0 drawn alone), which no resample of the scans gives.
        nan = np.nan
        values = [[[0.0, 10.0], [5.0, nan], [2.0, 2.0]]]
        replicates = si.bootstrap_means(values, B, seed=3)
        self.assert_matches_exact(replicates, exact([5.0, 5.0, 2.0]))
        self.assertAlmostEqual(si.interval(values, B)["mean"], 4.0)
        rows = si.per_scan_rows(values, ["a", "b", "c"])
        self.assertEqual(rows, [{"scan": "a", "mean": 5.0, "units": 2}, {"scan": "b", "mean": 5.0, "units": 1},
                                {"scan": "c", "mean": 2.0, "units": 2}])

    def test_seeds_and_scans_resampled_independently(self):
        values = [[0.0, 1.0], [3.0, 7.0]]  # 2 seeds x 2 scans: 4 x 4 equally likely resamples
        self.assert_matches_exact(si.bootstrap_means(values, B, seed=1), exact(values, seeds=2))

    def test_a_fixed_seed_repeats_the_interval(self):
        values = np.random.default_rng(7).normal(size=(3, 12, 4))
        a, b = si.interval(values, 2000, seed=5), si.interval(values, 2000, seed=5)
        self.assertEqual(a, b)
        self.assertNotEqual(a["ci95"], si.interval(values, 2000, seed=6)["ci95"])

    def test_paired_interval(self):
        rng = np.random.default_rng(2)
        a = rng.normal(size=(2, 5, 3))
        self.assertEqual(si.paired_interval(a, a)["ci95"], [0.0, 0.0])
        self.assertEqual(si.paired_interval(a, a)["mean"], 0.0)
        # a constant shift on every unit: the difference is that shift, whatever the scans drawn
        shifted = si.paired_interval(a + 0.25, a)
        self.assertAlmostEqual(shifted["ci95"][0], 0.25)
        self.assertAlmostEqual(shifted["ci95"][1], 0.25)
        # the difference per scan, then the scans resampled: the same as bootstrapping the per-scan differences
        b = np.array([[0.5, -1.25, 3.0]])  # sums with d exact in binary, so (b + d) - b is d bit for bit
        d = np.array([[1.0, 2.0, 4.0]])
        self.assertEqual(si.paired_interval(b + d, b, B, seed=4), si.interval(d, B, seed=4))
        self.assert_matches_exact(si.bootstrap_means((b + d) - b, B, seed=4), exact([1.0, 2.0, 4.0]))

    def test_bad_shapes_say_what_is_wrong(self):
        with self.assertRaisesRegex(ValueError, "scene_intervals: expected"):
            si.interval(np.zeros((1, 2, 3, 4)))
        with self.assertRaisesRegex(ValueError, "at least one scan"):
            si.interval([])
        with self.assertRaisesRegex(ValueError, "per_scan_rows: 1 scan names for 2 scans"):
            si.per_scan_rows([1.0, 2.0], ["a"])


if __name__ == "__main__":
    unittest.main()
