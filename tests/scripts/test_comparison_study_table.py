#!/usr/bin/python3
"""scripts/comparison_study_table.py on hand-made evaluations (run by ctest: scripts.comparison_study_table).
Oracles: means over seeds and scans with each scan's patches averaged first, paired differences computed by hand,
and the ranking verdicts of orderings built to hold, to be reversed and to be undecided."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "comparison_study_table.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import table_support  # noqa: E402


def row(name, f, cd):
    return {"name": name, "fscore": {"0.1": {"f": f}}, "dropped_rings": {"recall": {"0.1": f - 0.1}}, "cd": cd, "hd": 10 * cd,
            "emd": cd + 0.1, "swd": cd / 2, "scanline_fidelity": {"dropped_rings": {"mean": 0.1}}}


def write(path, rows):
    with open(path, "w") as f:
        json.dump({"scans": rows}, f)


class ComparisonStudyTable(unittest.TestCase):
    def test_means_pairs_and_ranking(self):
        with tempfile.TemporaryDirectory() as d:
            ev = os.path.join(d, "eval", "kitti")
            os.makedirs(ev)
            logs = os.path.join(d, "logs")
            os.makedirs(logs)
            # whole scans a, b; native: a has patches 0 and 1, b has patch 0
            for m, f, cd in (("interp", 0.80, 0.10), ("duplicate", 0.60, 0.30), ("ours-duplicate-xyz-s0", 0.82, 0.08),
                             ("ours-duplicate-xyz-s1", 0.84, 0.06), ("punet-duplicate-xyz-s0", 0.70, 0.20),
                             ("ring-emd-s0", 0.90, 0.05), ("3pu-duplicate-xyz-s2", 0.75, 0.1),
                             ("paper-cd-s0", 0.86, 0.07), ("paper-swd-s0", 0.85, 0.08)):
                write(os.path.join(ev, f"{m}.json"), [row("a", f, cd), row("b", f - 0.1, cd)])
                write(os.path.join(ev, f"{m}_native.json"), [row("a_0", f, cd), row("a_1", f + 0.02, cd), row("b_0", f - 0.1, cd)])
            # punet's SWD is made lower than ours on every unit: the paper's "ours lower" is reversed there
            with open(os.path.join(ev, "punet-duplicate-xyz-s0_native.json")) as fh:
                rep = json.load(fh)
            for r in rep["scans"]:
                r["swd"] = 0.001
                r["hd"] = {"a_0": 0.5, "a_1": 1.1, "b_0": 0.8}[r["name"]]  # around ours' HD: undecided
            write(os.path.join(ev, "punet-duplicate-xyz-s0_native.json"), rep["scans"])
            with open(os.path.join(logs, "ours-duplicate-xyz-s0.pt.jsonl"), "w") as fh:
                fh.write(json.dumps({"event": "start", "config": {"epochs": 2}}) + "\n")
                fh.write(json.dumps({"epoch": 0, "val": {"f_0.1": 0.80}}) + "\n")
                fh.write(json.dumps({"epoch": 1, "step": 72, "seconds": 36.0, "val": {"f_0.1": 0.85}}) + "\n")
                fh.write(json.dumps({"epoch": 2, "step": 144, "seconds": 72.0, "val": {"f_0.1": 0.84}}) + "\n")
            out_md, out_json = os.path.join(d, "t.md"), os.path.join(d, "t.json")
            subprocess.run([sys.executable, SCRIPT, "--evals", os.path.join(d, "eval"), "--logs", logs, "--patch", "4096",
                            "--command", "test", "--out", out_md, "--json", out_json], check=True, capture_output=True, cwd=ROOT)
            with open(out_json) as fh:
                r = json.load(fh)
            s = r["sets"]["kitti"]["settings"]
            ours = s["ours-duplicate-xyz"]
            self.assertEqual(ours["seeds"], [0, 1])
            # whole: mean over 2 seeds x 2 scans
            self.assertAlmostEqual(ours["whole"]["metrics"]["f01"]["mean"], (0.82 + 0.72 + 0.84 + 0.74) / 4)
            # native: scan a = mean of its two patches (f, f + 0.02), scan b one patch, then over scans and seeds
            per_seed = [((f + f + 0.02) / 2 + (f - 0.1)) / 2 for f in (0.82, 0.84)]
            self.assertAlmostEqual(ours["native"]["metrics"]["f01"]["mean"], sum(per_seed) / 2)
            self.assertAlmostEqual(ours["native"]["vs_interp"]["f01"]["mean"], (0.02 + 0.04) / 2)
            self.assertEqual(s["interp"]["native"]["vs_interp"], {})
            pair = r["sets"]["kitti"]["pairs"]["native"]["punet-duplicate-xyz - ours-duplicate-xyz"]
            # punet has seed 0 only: paired with ours' seed 0, not with both of ours' seeds
            self.assertAlmostEqual(pair["f01"]["mean"], 0.70 - 0.82)
            self.assertEqual(pair["f01"]["seeds"], 1)
            self.assertIn("ring-emd", s)
            # the loss study: losses compared on one network
            self.assertAlmostEqual(r["sets"]["kitti"]["pairs"]["whole"]["paper-cd - paper-swd"]["f01"]["mean"], 0.01)
            self.assertIn("the paper's network (base duplicate, xyz) trained with CD", s["paper-cd"]["label"])
            # 3PU has seed 2 only, ours seeds 0 and 1: no seed to pair, no difference claimed
            self.assertIsNone(r["sets"]["kitti"]["pairs"]["native"]["3pu-duplicate-xyz - ours-duplicate-xyz"]["f01"])
            self.assertNotIn(("3pu", "ours", "cd"), {(x["a"], x["b"], x["metric"]) for x in r["sets"]["kitti"]["ranking"]})
            ranking = {(x["a"], x["b"], x["metric"]): x["verdict"] for x in r["sets"]["kitti"]["ranking"]}
            self.assertEqual(ranking[("punet", "ours", "cd")], "holds")       # the paper: PU-Net's CD higher; here too
            self.assertEqual(ranking[("punet", "ours", "swd")], "reversed")   # here PU-Net's SWD is lower
            self.assertEqual(ranking[("punet", "ours", "hd")], "undecided")
            self.assertEqual(r["training"]["ours-duplicate-xyz-s0"], {"steps": 144, "seconds": 72.0, "val_f_best": 0.85,
                                                                      "best_epoch": 1, "val_f_last": 0.84, "last_epoch": 2})
            with open(out_md) as fh:
                text = fh.read()
            self.assertIn("native patches (3 patches of 4096 low points in 2 scans)", text)
            self.assertIn("beyond the paper: ring refiner", text)
            self.assertIn("| ours-duplicate-xyz-s0 | 144 | 0.02 | 2.000 | 0.850 (1) | 0.840 (2) |", text)

    def test_training_progress(self):
        with tempfile.TemporaryDirectory() as d:
            log = os.path.join(d, "r.pt.jsonl")
            with open(log, "w") as fh:
                fh.write(json.dumps({"event": "start", "config": {"epochs": 3}}) + "\n")
                fh.write(json.dumps({"epoch": 2}) + "\n")
                fh.write(json.dumps({"event": "resume", "config": {"epochs": 4}}) + "\n")  # resumed with a longer plan
                fh.write(json.dumps({"epoch": 3}) + "\n")
            self.assertEqual(table_support.training_progress(log), (3, 4, False))
            done = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "table_support.py"), "finished", log])
            self.assertEqual(done.returncode, 1)
            with open(log, "a") as fh:  # the ring refiner stops early (--patience): over, before its planned epochs
                fh.write(json.dumps({"event": "stop", "reason": "patience"}) + "\n")
            self.assertTrue(table_support.finished(log))
            ring = os.path.join(d, "ring.pt.jsonl")
            with open(ring, "w") as fh:
                fh.write(json.dumps({"event": "start", "options": {"epochs": 40}}) + "\n")
                fh.write(json.dumps({"epoch": 40}) + "\n")
            self.assertEqual(table_support.training_progress(ring), (40, 40, False))


if __name__ == "__main__":
    unittest.main()
