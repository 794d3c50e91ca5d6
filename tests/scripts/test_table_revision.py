#!/usr/bin/python3
"""scripts/table_support.revision(), the revision a generated table names (run by ctest:
scripts.table_revision), in a scratch git repository. Oracle: `git rev-parse --short` of the commit and the
rule written out by hand: "-dirty" for uncommitted code, never for results/ and plots/ alone."""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import table_support  # noqa: E402


def git(repo, *args):
    return subprocess.run(["git", "-C", repo, *args], capture_output=True, text=True, check=True).stdout.strip()


class TableRevision(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.repo = self.dir.name
        git(self.repo, "init", "-q")
        for rel in ("code.cpp", "results/table.md", "plots/figure.svg"):
            self.write(rel, "first\n")
        git(self.repo, "add", ".")
        git(self.repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "first")
        self.head = git(self.repo, "rev-parse", "--short=7", "HEAD")
        self.cwd = os.getcwd()
        os.chdir(self.repo)

    def tearDown(self):
        os.chdir(self.cwd)
        self.dir.cleanup()

    def write(self, rel, text):
        os.makedirs(os.path.dirname(os.path.join(self.repo, rel)) or self.repo, exist_ok=True)
        with open(os.path.join(self.repo, rel), "w") as f:
            f.write(text)

    def test_a_clean_tree_names_its_commit(self):
        self.assertTrue(table_support.revision().startswith(self.head))
        self.assertFalse(table_support.revision().endswith("-dirty"))

    def test_rewritten_results_and_plots_leave_the_stamp_clean(self):
        self.write("results/table.md", "regenerated\n")
        self.write("plots/figure.svg", "regenerated\n")
        self.write("results/new.json", "{}\n")
        self.assertFalse(table_support.revision().endswith("-dirty"))

    def test_uncommitted_code_makes_it_dirty(self):
        self.write("code.cpp", "changed\n")
        self.assertTrue(table_support.revision().endswith("-dirty"))

    def test_an_untracked_source_makes_it_dirty(self):
        self.write("new.cpp", "new\n")
        self.assertTrue(table_support.revision().endswith("-dirty"))


if __name__ == "__main__":
    unittest.main()
