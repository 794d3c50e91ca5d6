"""The Python examples of README.md and docs/python.md (each between its marker comments) run and do what
they say: the README's padded batch gives, per cloud, the values of the NumPy functions on the trimmed
clouds, and a gradient that is finite and zero on the padding rows; the docs page's SWD fit moves the
points onto the target and reports every metric."""
import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

import pcdist

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
PYTHON_PAGE = ROOT / "docs" / "python.md"


def example(page):
    text = page.read_text()
    block = re.search(r"<!-- BEGIN python example -->\n(.*?)<!-- END python example -->", text, re.S)
    assert block, f"{page.name} has no <!-- BEGIN python example --> ... <!-- END python example --> block"
    code = re.search(r"```python\n(.*?)```", block.group(1), re.S)
    assert code, f"the example block of {page.name} holds no ```python fence"
    return code.group(1)


def run(page):
    namespace = {"__name__": "readme_example"}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(example(page), str(page), "exec"), namespace)
    return namespace, out.getvalue()


def test_readme_example_matches_the_numpy_functions_per_cloud_and_its_gradient_skips_the_padding():
    ns, out = run(README)
    x, y, n = ns["x"].detach().numpy(), ns["y"].numpy(), ns["n"].tolist()
    cd, emd = ns["cd"].detach().numpy(), ns["emd"].detach().numpy()
    assert x.shape == y.shape == (3, 1024, 3) and cd.shape == emd.shape == (3,)
    assert len(set(n)) == 3 and max(n) == 1024  # one full cloud and two padded ones
    for b, k in enumerate(n):
        assert cd[b] == pytest.approx(pcdist.chamfer(x[b, :k], y[b, :k]), rel=1e-5)
        assert emd[b] == pytest.approx(pcdist.emd(x[b, :k], y[b, :k]), rel=1e-5)
    assert ns["loss"].item() == pytest.approx(float(np.mean(cd + emd)), rel=1e-6)
    grad = ns["x"].grad.numpy()
    assert grad.shape == x.shape and np.isfinite(grad).all()
    for b, k in enumerate(n):
        assert np.abs(grad[b, :k]).sum() > 0
        assert not grad[b, k:].any()
    assert "cd per cloud" in out and "emd per cloud" in out


def test_the_readme_example_is_short():
    assert len(example(README).strip().splitlines()) <= 14
    assert len(README.read_text().splitlines()) <= 150


def test_python_page_example_fits_the_target_with_the_swd_loss():
    ns, out = run(PYTHON_PAGE)
    fitted, target = ns["fitted"], ns["target"].numpy()
    assert pcdist.swd(fitted, target, projections=500) < ns["before"] / 20
    lines = out.splitlines()
    assert [line.split()[0] for line in lines[1:]] == pcdist.metric_names()
    assert all(np.isfinite(float(line.split()[1])) for line in lines[1:])


def test_readme_states_the_install_command_that_scripts_install_python_runs():
    assert "python3 -m venv --system-site-packages V && V/bin/pip install --no-build-isolation --no-deps .\n" in \
        README.read_text()
    script = (ROOT / "scripts" / "install_python.sh").read_text()
    assert '/usr/bin/python3 -m venv --system-site-packages "$venv"' in script
    assert '"$venv/bin/pip" install --no-build-isolation --no-deps .' in script
    assert "bash scripts/install_python.sh" in (ROOT / "scripts" / "test_python.sh").read_text()
