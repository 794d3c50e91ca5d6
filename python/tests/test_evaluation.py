"""pcdist.evaluate_scan / evaluate_dataset / merge_shards: the dict `pcdist evaluate --format json` writes
(the CLI run on the same files is the oracle), shards that merge into the unsharded report, and errors."""
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import pcdist
import pcdist.io

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli():
    path = os.environ.get("PCDIST_CLI", str(ROOT / "build" / "cli" / "pcdist"))
    return path if shutil.which(path) else None


needs_cli = pytest.mark.skipif(cli() is None, reason="no pcdist CLI built (build/cli/pcdist or $PCDIST_CLI)")


def without_provenance(d):
    return {k: v for k, v in d.items() if k != "provenance"}


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    """Three simulated scans, their even-ring inputs and the interp baseline's upsampling, by the CLI."""
    root = tmp_path_factory.mktemp("dataset")
    for d in ("gt", "low", "pred"):
        (root / d).mkdir()
    for seed in (1, 2, 3):
        name = f"s{seed}.ply"
        subprocess.run([cli(), "simulate", "--sensor", "hdl64", "--seed", str(seed), "--out", str(root / "gt" / name)],
                       check=True, capture_output=True)
        subprocess.run([cli(), "decimate", str(root / "gt" / name), str(root / "low" / name)], check=True, capture_output=True)
        subprocess.run([cli(), "upsample", "baseline", "--method", "interp", str(root / "low" / name),
                        str(root / "pred" / name)], check=True, capture_output=True)
    return root


OPTIONS = {"bootstrap": 200, "emd_points": 1024, "projections": 20}
FLAGS = ["--bootstrap", "200", "--emd-points", "1024", "--projections", "20"]


@needs_cli
def test_one_scan_is_the_cli_json(dataset):
    d = dataset
    ours = pcdist.evaluate_scan(d / "pred" / "s1.ply", d / "gt" / "s1.ply", low=d / "low" / "s1.ply", **OPTIONS)
    theirs = json.loads(subprocess.run([cli(), "evaluate", str(d / "pred" / "s1.ply"), str(d / "gt" / "s1.ply"), "--low",
                                        str(d / "low" / "s1.ply"), "--format", "json", *FLAGS],
                                       check=True, capture_output=True, text=True).stdout)
    assert without_provenance(ours) == without_provenance(theirs)
    assert 0.0 < ours["dropped_rings"]["recall"]["0.1"] <= 1.0


@needs_cli
def test_a_data_set_and_its_shards_are_the_cli_report(dataset):
    d = dataset
    ours = pcdist.evaluate_dataset(d / "pred", d / "gt", low_dir=d / "low", **OPTIONS)
    theirs = json.loads(subprocess.run([cli(), "evaluate", "--pred-dir", str(d / "pred"), "--gt-dir", str(d / "gt"),
                                        "--low-dir", str(d / "low"), "--format", "json", *FLAGS],
                                       check=True, capture_output=True, text=True).stdout)
    assert without_provenance(ours) == without_provenance(theirs)
    assert [s["name"] for s in ours["scans"]] == ["s1", "s2", "s3"]
    shards = [pcdist.evaluate_dataset(d / "pred", d / "gt", low_dir=d / "low", shard=(i, 2), **OPTIONS) for i in (2, 1)]
    assert without_provenance(pcdist.merge_shards(shards)) == without_provenance(ours)
    with pytest.raises(ValueError, match="shard"):
        pcdist.merge_shards(shards[:1])  # one of two parts


@needs_cli
def test_the_defaults_are_the_cli_defaults(tmp_path):
    """No keywords: the same report as `pcdist evaluate` without flags (EMD at full size: n = the smaller side)."""
    rng = np.random.default_rng(1)
    gt = rng.uniform(-10, 10, size=(700, 3)).astype(np.float32)
    pred = (gt[:650] + rng.normal(0, 0.05, size=(650, 3))).astype(np.float32)
    rings = {"ring": np.arange(700, dtype=np.float32) % 8}
    pcdist.io.write(tmp_path / "gt.ply", gt, rings)
    pcdist.io.write(tmp_path / "pred.ply", pred, {"ring": rings["ring"][:650]})
    ours = pcdist.evaluate_scan(tmp_path / "pred.ply", tmp_path / "gt.ply")
    theirs = json.loads(subprocess.run([cli(), "evaluate", str(tmp_path / "pred.ply"), str(tmp_path / "gt.ply"),
                                        "--format", "json"], check=True, capture_output=True, text=True).stdout)
    assert without_provenance(ours) == without_provenance(theirs)
    assert ours["emd_points"] == 650


def test_bad_input_raises_value_error_naming_it(tmp_path):
    points = np.random.default_rng(0).uniform(-10, 10, size=(100, 3)).astype(np.float32)
    pcdist.io.write(tmp_path / "a.ply", points, {"ring": np.arange(100, dtype=np.float32) % 8})
    with pytest.raises(ValueError, match="missing.ply"):
        pcdist.evaluate_scan(tmp_path / "missing.ply", tmp_path / "a.ply")
    with pytest.raises(ValueError, match="bootstrap"):
        pcdist.evaluate_scan(tmp_path / "a.ply", tmp_path / "a.ply", bootstrap=0)
    with pytest.raises(ValueError, match="validate_shard"):
        pcdist.evaluate_dataset(tmp_path, tmp_path, shard=(3, 2))
