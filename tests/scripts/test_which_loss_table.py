#!/usr/bin/python3
"""scripts/which_loss_table.py on hand-made evaluations and logs (run by ctest: scripts.which_loss_table).
Oracles: means and paired differences computed by hand; the best set loss is the one with the higher
validation F in the logs even when it is worse on test (choices are made on validation only)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "which_loss_table.py")


def scan(name, f, recall, cd):
    return {"name": name, "fscore": {"0.1": {"f": f}}, "dropped_rings": {"recall": {"0.1": recall}}, "cd": cd,
            "emd": 0.5, "emd_points": 100, "points": {"prediction": 100, "truth": 120}, "range_mae_all_pixels": 0.2, "range_mae": 0.1, "voxel": {"iou": f / 2},
            "scanline_fidelity": {"all": {"mean": 0.05, "off_line": 0.0}, "dropped_rings": {"mean": 0.1, "off_line": 0.0}}}


def write(path, obj):
    with open(path, "w") as f:
        f.write(json.dumps(obj) + "\n")


def log(path, loss, seed, val_f):
    with open(path, "w") as f:
        f.write(json.dumps({"event": "start", "loss": loss, "seed": seed, "options": {"learning_rate": 0.001}}) + "\n")
        f.write(json.dumps({"epoch": 0, "val_f": 0.9}) + "\n")
        f.write(json.dumps({"epoch": 1, "val_f": val_f, "loss": 0.1}) + "\n")
        f.write(json.dumps({"event": "stop", "best_epoch": 1, "epochs": 1, "val_f": val_f, "val_f_interp": 0.9}) + "\n")


def network_log(path, loss, seed, val_f, epochs=2, done=2):
    """A patch network's log (scripts/train_network_losses.sh): config epochs, val["f_0.1"] per epoch, no stop line."""
    with open(path, "w") as f:
        f.write(json.dumps({"event": "start", "loss": loss, "seed": seed,
                            "config": {"epochs": epochs, "learning_rate": 0.003}}) + "\n")
        for epoch in range(done + 1):
            f.write(json.dumps({"epoch": epoch, "loss": 0.1, "val": {"f_0.1": 0.5 if epoch == 0 else val_f}}) + "\n")


def write_baselines(evals):
    """interp and duplicate on scans a, b."""
    write(os.path.join(evals, "interp.json"), {"scans": [scan("a", 0.80, 0.6, 0.1), scan("b", 0.70, 0.5, 0.2)]})
    write(os.path.join(evals, "duplicate.json"), {"scans": [scan("a", 0.60, 0.1, 0.3), scan("b", 0.50, 0.1, 0.4)]})


def setup_folders(d, test_set):
    """d/eval/<test_set> with interp and duplicate written, and d/logs; returns both paths."""
    evals, logs = os.path.join(d, "eval", test_set), os.path.join(d, "logs")
    os.makedirs(evals)
    os.makedirs(logs)
    write_baselines(evals)
    return evals, logs


def table_command(d, *extra):
    return [sys.executable, SCRIPT, "--evals", os.path.join(d, "eval"), "--logs", os.path.join(d, "logs"), "--command",
            "test", *extra, "--out", os.path.join(d, "t.md"), "--json", os.path.join(d, "t.json")]


def run_table(d, *extra):
    """Runs the script on d/eval and d/logs; returns (the JSON report, the markdown text)."""
    subprocess.run(table_command(d, *extra), check=True, capture_output=True, cwd=ROOT)
    with open(os.path.join(d, "t.json")) as f, open(os.path.join(d, "t.md")) as g:
        return json.load(f), g.read()


def refused(d):
    """Runs the script on d/eval and d/logs expecting it to fail; returns its stderr."""
    run = subprocess.run(table_command(d), capture_output=True, text=True, cwd=ROOT)
    assert run.returncode != 0, "the script accepted what it should refuse"
    return run.stderr


class WhichLossTable(unittest.TestCase):
    def test_means_paired_differences_and_the_validation_choice(self):
        with tempfile.TemporaryDirectory() as d:
            evals, logs = setup_folders(d, "hdl64")
            # two scans a, b; F per method and seed
            write(os.path.join(evals, "cd-s0.json"), {"scans": [scan("b", 0.74, 0.55, 0.2), scan("a", 0.82, 0.62, 0.1)]})
            write(os.path.join(evals, "cd-s1.json"), {"scans": [scan("a", 0.84, 0.64, 0.1), scan("b", 0.76, 0.57, 0.2)]})
            write(os.path.join(evals, "emd-s0.json"), {"scans": [scan("a", 0.90, 0.70, 0.1), scan("b", 0.80, 0.60, 0.2)]})
            write(os.path.join(evals, "emd-s1.json"), {"scans": [scan("a", 0.88, 0.70, 0.1), scan("b", 0.78, 0.60, 0.2)]})
            log(os.path.join(logs, "cd-s0.pt.jsonl"), "cd", 0, 0.95)
            log(os.path.join(logs, "cd-s1.pt.jsonl"), "cd", 1, 0.93)
            log(os.path.join(logs, "emd-s0.pt.jsonl"), "emd", 0, 0.92)  # better on test, worse on validation
            log(os.path.join(logs, "emd-s1.pt.jsonl"), "emd", 1, 0.92)
            r, text = run_table(d)
            self.assertEqual(r["best_set_loss_on_validation"], "cd")
            self.assertAlmostEqual(r["validation"]["cd"]["val_f"], 0.94)
            m = r["sets"]["hdl64"]["methods"]
            self.assertEqual(r["sets"]["hdl64"]["scans"], ["a", "b"])
            self.assertAlmostEqual(m["cd"]["f01"]["mean"], (0.82 + 0.74 + 0.84 + 0.76) / 4)
            self.assertEqual(m["cd"]["f01"]["seeds"], 2)
            self.assertAlmostEqual(m["cd"]["f01"]["minus_interp"]["mean"], (0.02 + 0.04 + 0.04 + 0.06) / 4)
            # paired by seed and scan: emd s0 - cd s0, emd s1 - cd s1
            self.assertAlmostEqual(m["emd"]["f01"]["minus_best_set_loss"]["mean"], (0.08 + 0.06 + 0.04 + 0.02) / 4)
            self.assertNotIn("minus_best_set_loss", m["cd"]["f01"])
            self.assertAlmostEqual(m["interp"]["dropped_r01"]["mean"], 0.55)
            self.assertAlmostEqual(m["cd"]["fidelity_new"]["mean"], 0.1)
            self.assertEqual([row["scan"] for row in m["cd"]["cd"]["per_scan"]], ["a", "b"])
            self.assertAlmostEqual(m["interp"]["voxel_iou"]["mean"], (0.40 + 0.35) / 2)
            self.assertEqual(r["factor"], 2)
            self.assertIn("Chamfer (CD)", text)
            self.assertIn("the 2x task", text)
            self.assertIn("EMD at full size (n = the smaller side)", text)  # from the evaluations' settings
            # the 4x task's table says so
            _, text = run_table(d, "--factor", "4", "--range-images", "sensor")
            self.assertIn("the 4x task", text)
            self.assertIn("TULIP's 64 x 1024", text)
            # a loss with other seeds than the rest of its learner is refused (the pairs are by seed)
            os.remove(os.path.join(logs, "emd-s1.pt.jsonl"))
            self.assertIn("have different seeds (cd: 0 1; emd: 0)", refused(d))

    def test_each_learner_has_its_own_best_loss_and_differences(self):
        with tempfile.TemporaryDirectory() as d:
            evals, logs = setup_folders(d, "kitti")
            write(os.path.join(evals, "emd-s0.json"), {"scans": [scan("a", 0.90, 0.70, 0.1), scan("b", 0.80, 0.60, 0.2)]})
            write(os.path.join(evals, "paper-cd-s0.json"), {"scans": [scan("a", 0.70, 0.40, 0.1), scan("b", 0.60, 0.30, 0.2)]})
            write(os.path.join(evals, "paper-swd-s0.json"), {"scans": [scan("a", 0.75, 0.45, 0.1), scan("b", 0.68, 0.35, 0.2)]})
            log(os.path.join(logs, "emd-s0.pt.jsonl"), "emd", 0, 0.97)
            network_log(os.path.join(logs, "paper-cd-s0.pt.jsonl"), "cd", 0, 0.88)
            network_log(os.path.join(logs, "paper-swd-s0.pt.jsonl"), "swd", 0, 0.86)
            subprocess.run(table_command(d, "--check"), check=True, capture_output=True, cwd=ROOT)  # the logs alone
            self.assertFalse(os.path.exists(os.path.join(d, "t.json")))
            r, text = run_table(d)
            self.assertEqual(r["best_set_loss_on_validation"], "emd")  # the ring refiner's, as before
            self.assertEqual(r["best_on_validation"], {"ring": "emd", "paper": "paper-cd"})
            v = r["validation"]["paper-swd"]
            self.assertEqual((v["learner"], v["loss"], v["epochs_scored"], v["learning_rate"]), ("paper", "swd", [2], 0.003))
            self.assertAlmostEqual(v["val_f"], 0.86)
            self.assertAlmostEqual(v["val_f_initial"], 0.5)
            m = r["sets"]["kitti"]["methods"]
            # paper-swd against the paper network's best (paper-cd), never against the ring refiner's
            self.assertAlmostEqual(m["paper-swd"]["f01"]["minus_best_set_loss"]["mean"], (0.05 + 0.08) / 2)
            self.assertAlmostEqual(m["paper-cd"]["f01"]["minus_interp"]["mean"], -0.10)
            self.assertNotIn("minus_best_set_loss", m["paper-cd"]["f01"])
            self.assertNotIn("minus_best_set_loss", m["emd"]["f01"])
            self.assertIn("| the paper's network: SWD p = 1 (the paper's) |", text)
            self.assertIn("the paper's network: **Chamfer (CD)**", text)
            # a patch network short of its planned epochs is refused
            network_log(os.path.join(logs, "paper-cd-s1.pt.jsonl"), "cd", 1, 0.88, epochs=3, done=2)
            self.assertIn("paper-cd has not reached its planned epochs", refused(d))

    def test_an_unfinished_run_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "eval", "kitti"))
            os.makedirs(os.path.join(d, "logs"))
            with open(os.path.join(d, "logs", "cd-s0.pt.jsonl"), "w") as f:
                f.write(json.dumps({"event": "start", "options": {"learning_rate": 0.001}}) + "\n")
            self.assertIn("no stop line", refused(d))


class EmdScopeOf(unittest.TestCase):
    """table_support.emd_scope_of: what a report's scans scored (oracle: the counts written by hand)."""

    def test_full_size_and_capped(self):
        sys.path.insert(0, os.path.join(ROOT, "scripts"))
        import table_support
        full = {"scans": [{"emd_points": 90, "points": {"prediction": 90, "truth": 100}},
                          {"emd_points": 70, "points": {"prediction": 80, "truth": 70}}]}
        self.assertEqual(table_support.emd_scope_of(full), "EMD at full size (n = the smaller side)")
        capped = {"scans": [{"emd_points": 64, "points": {"prediction": 90, "truth": 100}},
                            {"emd_points": 64, "points": {"prediction": 64, "truth": 70}}]}
        self.assertEqual(table_support.emd_scope_of(capped), "EMD on equal-size subsamples of at most 64 points")


if __name__ == "__main__":
    unittest.main()
