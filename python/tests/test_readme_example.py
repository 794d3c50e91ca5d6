"""The README's Python example (between its marker comments) runs and does what it says: the SWD loss
moves the points onto the target, and every metric is reported."""
import contextlib
import io
import re
from pathlib import Path

import numpy as np

import pcdist

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_example():
    text = README.read_text()
    block = re.search(r"<!-- BEGIN python example -->\n(.*?)<!-- END python example -->", text, re.S)
    assert block, "README.md has no <!-- BEGIN python example --> ... <!-- END python example --> block"
    code = re.search(r"```python\n(.*?)```", block.group(1), re.S)
    assert code, "the example block holds no ```python fence"
    return code.group(1)


def test_readme_example_runs_and_fits_the_target():
    namespace = {"__name__": "readme_example"}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(readme_example(), str(README), "exec"), namespace)
    fitted, target = namespace["fitted"], namespace["target"].numpy()
    assert pcdist.swd(fitted, target, projections=500) < namespace["before"] / 20
    lines = out.getvalue().splitlines()
    assert [line.split()[0] for line in lines[1:]] == pcdist.metric_names()
    assert all(np.isfinite(float(line.split()[1])) for line in lines[1:])


def test_readme_states_the_install_command_that_scripts_install_python_runs():
    assert "python3 -m venv --system-site-packages V && V/bin/pip install --no-build-isolation --no-deps .\n" in \
        README.read_text()
    script = (README.parent / "scripts" / "install_python.sh").read_text()
    assert '/usr/bin/python3 -m venv --system-site-packages "$venv"' in script
    assert '"$venv/bin/pip" install --no-build-isolation --no-deps .' in script
    assert "bash scripts/install_python.sh" in (README.parent / "scripts" / "test_python.sh").read_text()
