"""Every metric of the C++ metric_specs() is reachable from Python, and metric_info says what the spec says."""
import numpy as np
import pytest

import pcdist
from pcdist import _pcdist
from conftest import cloud

# The list docs/metrics.md names, in report order (metric_spec.hpp: metric_specs()).
EXPECTED = ["cd", "hd", "emd", "emd_exact", "sinkhorn", "swd", "sgw"]


def test_metric_names_are_the_spec_list():
    assert pcdist.metric_names() == [s["name"] for s in _pcdist.metric_specs()] == EXPECTED
    assert pcdist.default_metric_names() == [n for n in EXPECTED if n != "emd_exact"]


@pytest.mark.parametrize("name", EXPECTED)
def test_every_metric_runs_by_name_and_by_its_function(rng, name):
    x, y = cloud(rng, 40), cloud(rng, 40)
    value = pcdist.distance(name, x, y)
    assert np.isfinite(value) and value > 0
    function = {"cd": pcdist.chamfer, "hd": pcdist.hausdorff, "emd": pcdist.emd,
                "emd_exact": lambda a, b: pcdist.emd(a, b, exact=True), "sinkhorn": pcdist.sinkhorn,
                "swd": pcdist.swd, "sgw": pcdist.sgw}[name]
    assert function(x, y) == value
    r = pcdist.evaluate(name, x, y, gradient_x=True, gradient_y=True)
    assert r.value == value and r.status == "converged" and r.seconds > 0
    assert r.gradient_x.shape == (40, 3) and r.gradient_y.shape == (40, 3)
    assert r.gradient_x.dtype == np.float32


def test_a_metric_without_options_and_one_with():
    hd = pcdist.metric_info("hd")
    assert hd["options"] == {} and hd["title"] == "Hausdorff distance" and not hd["equal_sizes"]
    emd = pcdist.metric_info("emd")
    assert emd["equal_sizes"] and emd["in_default_set"]
    assert emd["options"]["relative_gap"]["type"] == "real"
    assert emd["options"]["relative_gap"]["default"] == 1e-3
    assert emd["options"]["relative_gap"]["range"] == "> 0"
    assert emd["options"]["max_bids"] == {
        "type": "integer", "default": 0, "help": "auction bid budget over all phases (0: 5000 per point); status max_bids when it runs out",
        "cli_flag": "emd-max-bids", "minimum": 0.0, "maximum": None, "minimum_exclusive": False,
        "maximum_exclusive": False, "choices": [], "range": ">= 0"}
    assert not pcdist.metric_info("emd_exact")["in_default_set"]


def test_option_types_defaults_and_choices_follow_the_spec():
    swd = pcdist.metric_info("swd")["options"]
    assert list(swd) == ["projections", "p", "seed"]
    assert swd["p"]["choices"] == [1, 2] and swd["p"]["range"] == "one of 1, 2"
    assert swd["projections"]["default"] == 100 and swd["projections"]["range"] == ">= 1 and <= 2147483647"
    sinkhorn = pcdist.metric_info("sinkhorn")["options"]
    assert list(sinkhorn) == ["blur", "epsilon", "max_iterations", "tolerance", "debiased", "regularized", "solver"]
    assert sinkhorn["blur"]["default"] == 0.1 and sinkhorn["blur"]["range"] == "> 0"
    assert sinkhorn["solver"]["choices"] == ["automatic", "dense", "multiscale"]
    assert sinkhorn["solver"]["default"] == "automatic"
    assert sinkhorn["debiased"]["type"] == "boolean" and sinkhorn["debiased"]["default"] is False
    assert pcdist.metric_info("cd")["options"]["squared"]["default"] is True


@pytest.mark.parametrize("name", EXPECTED)
def test_every_option_at_its_default_is_accepted(rng, name):
    x, y = cloud(rng, 200), cloud(rng, 200)  # Sinkhorn's defaults need up to ~10^4 iterations below ~100 points
    defaults = {k: o["default"] for k, o in pcdist.metric_info(name)["options"].items()}
    assert pcdist.distance(name, x, y, **defaults) == pcdist.distance(name, x, y)


def test_unknown_metric_lists_the_known_ones():
    with pytest.raises(ValueError, match="unknown metric 'nope'.*cd, hd, emd"):
        pcdist.metric_info("nope")
    with pytest.raises(ValueError, match="unknown metric 'nope'"):
        pcdist.distance("nope", np.zeros((2, 3)), np.ones((2, 3)))


def test_docstrings_list_the_options():
    assert "projections (integer, default 100" in pcdist.swd.__doc__
    assert "warm_start (boolean, default True)" in pcdist.emd.__doc__


def test_the_functions_show_their_options_as_typed_keywords():
    """help() and IDEs read __signature__: every option of the metric's spec is a keyword-only parameter with
    the spec's default and its Python type."""
    import inspect
    import pcdist.torch as pt
    kinds = {"boolean": bool, "integer": int, "real": float, "choice": str}
    for function, names in ((pcdist.chamfer, ["cd"]), (pcdist.sinkhorn, ["sinkhorn"]), (pcdist.emd, ["emd", "emd_exact"]),
                            (pcdist.swd, ["swd"]), (pt.chamfer, ["cd"]), (pt.sinkhorn, ["sinkhorn"]), (pt.sgw, ["sgw"])):
        parameters = inspect.signature(function).parameters
        assert list(parameters)[:2] == ["x", "y"]
        for name in names:
            for option, o in pcdist.metric_info(name)["options"].items():
                p = parameters[option]
                assert p.kind == inspect.Parameter.KEYWORD_ONLY and p.default == o["default"], (function, option)
                assert p.annotation is kinds[o["type"]], (function, option)
    assert "squared: bool = True" in str(inspect.signature(pcdist.chamfer))
