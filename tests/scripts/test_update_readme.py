#!/usr/bin/python3
"""Tests for scripts/update_readme.py on a scratch README (run by ctest: scripts.update_readme).
Oracle: the expected README text written out by hand for each case."""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "update_readme.py")


def run(root):
    return subprocess.run([sys.executable, SCRIPT, "--root", root], capture_output=True, text=True)


class UpdateReadme(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        os.makedirs(os.path.join(self.root, "results"))

    def tearDown(self):
        self.dir.cleanup()

    def write(self, rel, text):
        with open(os.path.join(self.root, rel), "w") as f:
            f.write(text)

    def readme(self):
        return open(os.path.join(self.root, "README.md")).read()

    def test_fills_blocks_and_is_idempotent(self):
        self.write("results/t.md", "| a | b |\n|---|---|\n| 1 | 2 |")  # no final newline: one is added
        self.write("README.md", "intro\n<!-- BEGIN include results/t.md -->\nstale\n<!-- END include -->\nend\n")
        r = run(self.root)
        self.assertEqual(r.returncode, 0, r.stderr)
        expected = "intro\n<!-- BEGIN include results/t.md -->\n| a | b |\n|---|---|\n| 1 | 2 |\n<!-- END include -->\nend\n"
        self.assertEqual(self.readme(), expected)
        self.assertIn("updated", r.stdout)
        again = run(self.root)
        self.assertEqual(again.returncode, 0)
        self.assertEqual(again.stdout, "")
        self.assertEqual(self.readme(), expected)

    def test_missing_file_exits_2_naming_it_and_leaves_readme(self):
        original = ("<!-- BEGIN include results/here.md -->\nold\n<!-- END include -->\n"
                    "<!-- BEGIN include results/gone.md -->\nold\n<!-- END include -->\n")
        self.write("results/here.md", "new\n")
        self.write("README.md", original)
        r = run(self.root)
        self.assertEqual(r.returncode, 2)
        self.assertIn("results/gone.md", r.stderr)
        self.assertEqual(self.readme(), original)

    def test_fills_bench_readme_too(self):
        os.makedirs(os.path.join(self.root, "bench"))
        self.write("results/m.md", "| x |\n")
        self.write("README.md", "top\n")
        self.write("bench/README.md", "<!-- BEGIN include results/m.md -->\n<!-- END include -->\n")
        r = run(self.root)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.root, "bench", "README.md")) as f:
            self.assertEqual(f.read(), "<!-- BEGIN include results/m.md -->\n| x |\n<!-- END include -->\n")
        self.assertEqual(self.readme(), "top\n")

    def test_fills_the_docs_pages_too(self):
        os.makedirs(os.path.join(self.root, "docs"))
        self.write("results/m.md", "| y |\n")
        self.write("README.md", "top\n")
        self.write("docs/metrics.md", "# Metrics\n<!-- BEGIN include results/m.md -->\nold\n<!-- END include -->\n")
        self.write("docs/notes.txt", "<!-- BEGIN include results/m.md -->\nold\n<!-- END include -->\n")  # not a page
        r = run(self.root)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.root, "docs", "metrics.md")) as f:
            self.assertEqual(f.read(), "# Metrics\n<!-- BEGIN include results/m.md -->\n| y |\n<!-- END include -->\n")
        with open(os.path.join(self.root, "docs", "notes.txt")) as f:
            self.assertIn("old", f.read())

    def test_bad_arguments_exit_2(self):
        r = subprocess.run([sys.executable, SCRIPT, "--nope"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("usage", r.stderr)


if __name__ == "__main__":
    unittest.main()
