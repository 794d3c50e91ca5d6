"""The Python examples (examples/python/) run and do what they say, on small inputs."""
import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import pcdist
import pcdist.io

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"
ROOT = EXAMPLES.parents[1]


def run(script, *args):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_every_metric_on_two_files(tmp_path):
    rng = np.random.default_rng(3)
    a, b = rng.uniform(-5, 5, size=(500, 3)), rng.uniform(-5, 5, size=(400, 3))
    pcdist.io.write(tmp_path / "a.ply", a)
    pcdist.io.write(tmp_path / "b.xyz", b)
    out = run("every_metric.py", tmp_path / "a.ply", tmp_path / "b.xyz", "--points", 300)
    lines = dict(line.split(None, 1) for line in out.strip().splitlines())
    assert list(lines) == pcdist.metric_names()
    # the first value on each line is what pcdist.distance gives for the same subsample
    rng = np.random.default_rng(0)
    x = pcdist.io.read(tmp_path / "a.ply")[0]
    y = pcdist.io.read(tmp_path / "b.xyz")[0]
    x = x[np.sort(rng.choice(len(x), 300, replace=False))]
    y = y[np.sort(rng.choice(len(y), 300, replace=False))]
    assert float(lines["cd"].split()[0]) == pytest.approx(pcdist.chamfer(x, y), rel=1e-5)


def test_the_training_loop_brings_the_fold_to_its_target():
    out = run("train_with_pcdist_loss.py", "--steps", 60, "--points", 196)
    before, after = (float(v) for v in out.strip().splitlines()[-1].split(":")[1].split("->"))
    assert after < 0.5 * before


def test_a_data_set_in_shards_merges_to_the_whole(tmp_path):
    cli = os.environ.get("PCDIST_CLI", str(ROOT / "build" / "cli" / "pcdist"))
    if not shutil.which(cli):
        pytest.skip("no pcdist CLI built (build/cli/pcdist or $PCDIST_CLI)")
    for d in ("gt", "low", "pred"):
        (tmp_path / d).mkdir()
    for seed in (1, 2):
        name = f"s{seed}.ply"
        subprocess.run([cli, "simulate", "--sensor", "hdl32", "--seed", str(seed), "--out", str(tmp_path / "gt" / name)], check=True,
                       capture_output=True)
        subprocess.run([cli, "decimate", str(tmp_path / "gt" / name), str(tmp_path / "low" / name)], check=True,
                       capture_output=True)
        subprocess.run([cli, "upsample", "baseline", "--method", "interp", str(tmp_path / "low" / name),
                        str(tmp_path / "pred" / name)], check=True, capture_output=True)
    out = run("evaluate_dataset_with_shards.py", tmp_path / "pred", tmp_path / "gt", tmp_path / "low", "--shards", 2)
    whole = pcdist.evaluate_dataset(tmp_path / "pred", tmp_path / "gt", tmp_path / "low", bootstrap=500)
    assert out.startswith("2 scans")
    assert f"dropped-ring recall@0.1: {whole['mean']['dropped_rings']['recall']['0.1']:.3f} " in out
