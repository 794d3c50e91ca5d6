"""bench/reference/sinkhorn_multiscale.py on a tiny case: the contract it checks (dense vs multiscale within
1e-6, POT's ot.sinkhorn2 as the reference) and its error for a malformed --pot entry."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "bench", "reference", "sinkhorn_multiscale.py")


def run(tmp_path, *args):
    return subprocess.run([sys.executable, SCRIPT, "--kitti", str(tmp_path / "none"), "--out", str(tmp_path / "v"), *args],
                          capture_output=True, text=True, cwd=ROOT)


def test_tiny_validation_meets_the_contract_against_dense_and_pot(tmp_path):
    r = run(tmp_path, "--sizes", "300", "--pot", "lidar:120")
    assert r.returncode == 0, r.stderr
    doc = json.load(open(tmp_path / "v.json"))
    assert doc["settings"]["lidar"] == "synthetic scan-line patch"  # no KITTI folder
    (row,), (pot,) = [r for r in doc["dense_vs_multiscale"] if r["input"] == "lidar"], doc["pot"]
    assert row["multiscale"]["solver"] == "multiscale" and row["dense"]["solver"] == "dense"
    assert row["value_difference"] <= 1e-6
    assert pot["dense_difference"] <= 1e-6 and pot["multiscale_difference"] <= 1e-6
    assert (tmp_path / "v.md").read_text().count("| lidar |") == 2


def test_a_malformed_pot_entry_is_refused_naming_it(tmp_path):
    r = run(tmp_path, "--sizes", "64", "--pot", "cube:100")
    assert r.returncode != 0
    assert "--pot takes lidar:N or uniform:N, got 'cube:100'" in r.stderr
