#!/usr/bin/python3
"""scripts/publish_models.py on hand-made training state (run by ctest: scripts.publish_models).
Oracles: the cell with the higher mean validation F over its seeds is published (not the best single seed), the
loss study's winners come from which_loss.json and need no comparison, an unfinished run or a second code revision
is refused."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "publish_models.py")


def run_log(path, val_f, revision="abc", epochs=2, done=2, model="points", base="interp"):
    """A patch network's model file (any bytes) and its log: start line with provenance, one line per epoch."""
    with open(path[:-len(".jsonl")], "w") as f:
        f.write("model")
    start = {"event": "start", "revision": revision, "loss": "cd", "seed": 0,
             "config": {"epochs": epochs, "model": model, "base": base, "sensor_features": True, "learning_rate": 0.001,
                        "batch": 4},
             "provenance": {"command": ["/somewhere/pcdist", "upsample", "train", "--out", path[:-len(".jsonl")]]}}
    with open(path, "w") as f:
        f.write(json.dumps(start) + "\n")
        for epoch in range(done + 1):
            f.write(json.dumps({"epoch": epoch, "step": 72 * epoch, "val": {"f_0.1": val_f}}) + "\n")


class PublishModels(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.d = self.tmp.name
        for sub in ("results/training/network-losses/final", "results/training/comparison"):
            os.makedirs(os.path.join(d, sub))
        with open(os.path.join(d, "results/which_loss.json"), "w") as f:
            json.dump({"best_on_validation": {"ring": "emd", "paper": "paper-emd", "reference": "reference-cd"}}, f)
        run_log(os.path.join(d, "results/training/network-losses/final/paper-emd-s0.pt.jsonl"), 0.88, base="duplicate")
        run_log(os.path.join(d, "results/training/network-losses/final/reference-cd-s0.pt.jsonl"), 0.93)
        comparison = os.path.join(d, "results/training/comparison")
        for net in ("ours", "punet", "3pu", "pugan"):
            # duplicate-xyz: one seed at 0.95 but a mean of 0.85; interp-sensor: a mean of 0.90
            run_log(os.path.join(comparison, f"{net}-duplicate-xyz-s0.pt.jsonl"), 0.95)
            run_log(os.path.join(comparison, f"{net}-duplicate-xyz-s1.pt.jsonl"), 0.75)
            run_log(os.path.join(comparison, f"{net}-interp-sensor-s0.pt.jsonl"), 0.90)
            run_log(os.path.join(comparison, f"{net}-interp-sensor-s1.pt.jsonl"), 0.90)
        for loss in ("cd", "emd", "swd"):
            run_log(os.path.join(comparison, f"fcae-{loss}-s0.pt.jsonl"), 0.5, model="fcae")
        # `pcdist upsample export --model SRC --out DST`, as a copy
        self.pcdist = os.path.join(d, "fake_pcdist")
        with open(self.pcdist, "w") as f:
            f.write('#!/bin/sh\ncp "$4" "$6"\n')
        os.chmod(self.pcdist, 0o755)

    def tearDown(self):
        self.tmp.cleanup()

    def publish(self, study):
        return subprocess.run([sys.executable, SCRIPT, study], cwd=self.d, capture_output=True, text=True,
                              env=dict(os.environ, PCDIST=self.pcdist))

    def test_the_comparison_publishes_the_best_cell_by_the_mean_over_seeds(self):
        r = self.publish("comparison")
        self.assertEqual(r.returncode, 0, r.stderr)
        models = os.path.join(self.d, "results/models")
        for name in ("ours", "punet", "3pu", "pugan", "autoencoder/fcae-swd"):
            self.assertTrue(os.path.exists(os.path.join(models, name + ".pt")), name)
            self.assertTrue(os.path.exists(os.path.join(models, name + ".pt.jsonl")), name)
        self.assertFalse(os.path.exists(os.path.join(models, "loss-study")))  # one study at a time
        with open(os.path.join(models, "README.md")) as f:
            text = f.read()
        self.assertIn("| `punet.pt` |", text)
        self.assertIn("its best cell on validation (mean F@0.1 over seeds: duplicate-xyz 0.8500, interp-sensor 0.9000)", text)
        self.assertIn("`pcdist upsample train --out punet.pt`", text)  # the log's command, as typed
        with open(os.path.join(models, "punet.pt.jsonl")) as f:
            self.assertIn("interp-sensor-s0", f.readline())  # the log of the chosen cell's seed 0
        self.assertIn("All come from code revision `abc`", text)

    def test_the_loss_study_publishes_the_winners_of_which_loss_json_without_the_comparison(self):
        for f in os.listdir(os.path.join(self.d, "results/training/comparison")):
            os.remove(os.path.join(self.d, "results/training/comparison", f))
        r = self.publish("losses")
        self.assertEqual(r.returncode, 0, r.stderr)
        models = os.path.join(self.d, "results/models/loss-study")
        self.assertEqual(sorted(os.listdir(models)), ["README.md", "paper-emd.pt", "paper-emd.pt.jsonl",
                                                      "reference-cd.pt", "reference-cd.pt.jsonl"])
        with open(os.path.join(models, "README.md")) as f:
            text = f.read()
        self.assertIn("| `paper-emd.pt` | reference architecture, base duplicate,", text)
        self.assertIn("its best loss on validation", text)
        self.assertEqual(self.publish("neither").returncode, 1)

    def test_an_unfinished_run_or_a_second_revision_is_refused(self):
        comparison = os.path.join(self.d, "results/training/comparison")
        run_log(os.path.join(comparison, "3pu-interp-xyz-s0.pt.jsonl"), 0.99, epochs=3, done=2)
        r = self.publish("comparison")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("3pu-interp-xyz-s0.pt.jsonl has not reached its planned epochs", r.stderr)
        os.remove(os.path.join(comparison, "3pu-interp-xyz-s0.pt.jsonl"))
        run_log(os.path.join(comparison, "fcae-emd-s0.pt.jsonl"), 0.5, model="fcae", revision="def")
        r = self.publish("comparison")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("several code revisions (abc, def)", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.d, "results/models")))  # refused before writing anything


if __name__ == "__main__":
    unittest.main()
