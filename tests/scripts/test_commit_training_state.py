#!/usr/bin/python3
"""scripts/commit_training_state.sh in a scratch git repository (run by ctest: scripts.commit_training_state).
Oracles: `git show --name-only` of the commits it makes: a finished run's three files and the folders' choices
in one commit, a patch network in progress only with --in-progress and in a commit of its own, never an
unfinished ring refiner, never a file outside the training folder."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def git(repo, *args):
    return subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, check=True).stdout


def run_files(folder, name, planned, done, refiner=False):
    """NAME.pt, NAME.out and a NAME.pt.jsonl that planned PLANNED epochs and logged DONE."""
    start = {"event": "start", "model": "ring_refiner", "options": {"epochs": planned}} if refiner else \
        {"event": "start", "config": {"epochs": planned, "model": "punet"}}
    with open(os.path.join(folder, name + ".pt.jsonl"), "w") as f:
        f.write("".join(json.dumps(r, separators=(",", ":"), sort_keys=True) + "\n"
                        for r in [start] + [{"epoch": e} for e in range(done + 1)]))
    for ext in (".pt", ".out"):
        with open(os.path.join(folder, name + ext), "w") as f:
            f.write(f"{name} {done}")


class CommitTrainingState(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        r = self.repo = self.tmp.name
        os.makedirs(os.path.join(r, "scripts"))
        for script in ("commit_training_state.sh", "table_support.py"):
            shutil.copy(os.path.join(ROOT, "scripts", script), os.path.join(r, "scripts"))
        git(r, "init", "-q")
        git(r, "config", "user.email", "test@example.org")
        git(r, "config", "user.name", "test")
        with open(os.path.join(r, "notes.txt"), "w") as f:
            f.write("first\n")
        git(r, "add", ".")
        git(r, "commit", "-q", "-m", "start")
        self.comparison = os.path.join(r, "results/training/comparison")
        self.final = os.path.join(r, "results/training/network-losses/final")
        os.makedirs(self.comparison)
        os.makedirs(os.path.join(r, "results/training/network-losses/sweep"))
        os.makedirs(self.final)
        run_files(self.comparison, "punet-interp-xyz-s0", planned=2, done=2)     # finished
        run_files(self.comparison, "pugan-interp-xyz-s0", planned=2, done=1)     # in progress
        run_files(self.final, "ring-like-s0", planned=5, done=1, refiner=True)   # an unfinished refiner
        with open(os.path.join(r, "results/training/network-losses/lr_choice.json"), "w") as f:
            f.write("{}")
        os.symlink("../sweep/x.pt.jsonl", os.path.join(self.final, "x-s0.pt.jsonl"))
        with open(os.path.join(r, "notes.txt"), "a") as f:  # a change outside the training state, staged
            f.write("second\n")
        git(r, "add", "notes.txt")

    def tearDown(self):
        self.tmp.cleanup()

    def commit_state(self, *args):
        return subprocess.run(["bash", "scripts/commit_training_state.sh", *args], cwd=self.repo,
                              capture_output=True, text=True)

    def committed(self, rev="HEAD"):
        return sorted(git(self.repo, "show", "--name-only", "--format=", rev).split())

    def test_finished_runs_and_choices_then_runs_in_progress(self):
        r = self.commit_state()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("Training state: punet-interp-xyz-s0 (finished)", r.stdout)
        self.assertEqual(self.committed(), [
            "results/training/comparison/punet-interp-xyz-s0.out", "results/training/comparison/punet-interp-xyz-s0.pt",
            "results/training/comparison/punet-interp-xyz-s0.pt.jsonl", "results/training/network-losses/final/x-s0.pt.jsonl",
            "results/training/network-losses/lr_choice.json"])
        self.assertEqual(self.commit_state().stdout.strip(),
                         "commit_training_state: nothing to commit in results/training")
        r = self.commit_state("--in-progress")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("Training state: pugan-interp-xyz-s0 (in progress)", r.stdout)
        self.assertEqual(self.committed(), ["results/training/comparison/pugan-interp-xyz-s0.out",
                                            "results/training/comparison/pugan-interp-xyz-s0.pt",
                                            "results/training/comparison/pugan-interp-xyz-s0.pt.jsonl"])
        # the run goes on and finishes: its changed files are committed as finished
        run_files(self.comparison, "pugan-interp-xyz-s0", planned=2, done=2)
        self.assertIn("pugan-interp-xyz-s0 (finished)", self.commit_state().stdout)
        status = git(self.repo, "status", "--porcelain", "--untracked-files=all")
        self.assertIn("M  notes.txt", status)  # still staged, never committed
        self.assertIn("?? results/training/network-losses/final/ring-like-s0.pt.jsonl", status)

    def test_a_missing_folder_is_an_error(self):
        r = self.commit_state("results/none")
        self.assertEqual(r.returncode, 2)
        self.assertIn("commit_training_state: results/none is not a folder", r.stderr)


if __name__ == "__main__":
    unittest.main()
