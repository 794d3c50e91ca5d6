#!/usr/bin/python3
"""scripts/publish_refiner_models.py on hand-made refiner runs (run by ctest: scripts.publish_refiner_models).
Oracles: the set loss which_loss.json chose on validation and Huber are published with their logs and the
commands their start lines record; an unfinished run or a second code revision is refused before anything is
written."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "publish_refiner_models.py")


def refiner_run(folder, loss, revision="abc", finished=True, learning_rate=0.003):
    """A refiner's model file (any bytes) and its log: start line, epoch lines and, when finished, a stop line."""
    base = os.path.join(folder, f"{loss}-s0.pt")
    with open(base, "w") as f:
        f.write("model " + loss)
    start = {"event": "start", "revision": revision, "data": "kitti:data+sim:7", "loss": loss, "seed": 0,
             "loss_options": {"p": 2} if loss == "swd" else {},
             "options": {"learning_rate": learning_rate, "epochs": 25, "patience": 5}}
    lines = [start, {"epoch": 0, "step": 0, "val_f": 0.90}, {"epoch": 1, "step": 251, "val_f": 0.93}]
    if finished:
        lines.append({"event": "stop", "best_epoch": 1, "epochs": 6, "reason": "patience", "val_f": 0.93,
                      "val_f_interp": 0.90})
    with open(base + ".jsonl", "w") as f:
        f.write("".join(json.dumps(line) + "\n" for line in lines))


class PublishRefinerModels(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.d = self.tmp.name
        self.models = os.path.join(d, "runs")
        os.makedirs(self.models)
        os.makedirs(os.path.join(d, "results"))
        with open(os.path.join(d, "results/which_loss.json"), "w") as f:
            json.dump({"best_set_loss_on_validation": "swd"}, f)
        refiner_run(self.models, "swd")
        refiner_run(self.models, "huber", learning_rate=0.001)
        refiner_run(self.models, "cd")  # not chosen: not published

    def tearDown(self):
        self.tmp.cleanup()

    def publish(self):
        return subprocess.run([sys.executable, SCRIPT, "runs"], cwd=self.d, capture_output=True, text=True)

    def test_the_chosen_set_loss_and_huber_with_their_commands(self):
        r = self.publish()
        self.assertEqual(r.returncode, 0, r.stderr)
        out = os.path.join(self.d, "results/models/refiner")
        self.assertEqual(sorted(os.listdir(out)), ["README.md", "ring-huber.pt", "ring-huber.pt.jsonl",
                                                   "ring-swd.pt", "ring-swd.pt.jsonl"])
        with open(os.path.join(out, "ring-swd.pt")) as f:
            self.assertEqual(f.read(), "model swd")
        with open(os.path.join(out, "README.md")) as f:
            text = f.read()
        self.assertIn("best epoch 1 of 6 (validation F@0.1 0.9300, interp 0.9000)", text)
        self.assertIn("--val-split validation --loss swd --loss-option p=2 --learning-rate 0.003 --epochs 25 "
                      "--patience 5 --seed 0 --threads 1 --out ring-swd.pt", text)
        self.assertIn("--val-split validation --learning-rate 0.001 --epochs 25", text)  # Huber: no --loss

    def test_an_unfinished_run_or_a_second_revision_is_refused(self):
        refiner_run(self.models, "huber", finished=False)
        r = self.publish()
        self.assertEqual(r.returncode, 1)
        self.assertIn("huber-s0.pt.jsonl has not reached its planned epochs", r.stderr)
        refiner_run(self.models, "huber", revision="def")
        r = self.publish()
        self.assertEqual(r.returncode, 1)
        self.assertIn("several code revisions (abc, def)", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.d, "results/models")))


if __name__ == "__main__":
    unittest.main()
