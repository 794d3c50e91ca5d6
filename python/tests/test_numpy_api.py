"""pcdist's NumPy API: inputs it accepts, errors it raises (ValueError with the reason), options, details,
threads."""
import threading

import numpy as np
import pytest

import pcdist
from conftest import as_f32, cloud


def test_array_likes_and_dtypes_read_as_float32(rng):
    x, y = cloud(rng, 20), cloud(rng, 25)
    reference = pcdist.chamfer(x.astype(np.float32), y.astype(np.float32))
    assert pcdist.chamfer(x, y) == reference  # float64 is rounded to float32, as the C++ reads it
    assert pcdist.chamfer(x.tolist(), y.tolist()) == reference
    assert pcdist.chamfer(np.asfortranarray(x), y[::1]) == reference
    strided = np.zeros((20, 6))
    strided[:, ::2] = x
    assert pcdist.chamfer(strided[:, ::2], y) == reference  # a non-contiguous view
    ints = np.arange(30).reshape(10, 3)
    assert pcdist.chamfer(ints, ints + 1) == pytest.approx(6.0)  # every nearest at distance sqrt(3)


@pytest.mark.parametrize("bad, reason", [
    (np.zeros((4, 2)), r"x must have shape \(N, 3\), got shape \(4, 2\)"),
    (np.zeros(3), r"x must have shape \(N, 3\), got shape \(3,\)"),
    (np.zeros((2, 4, 3)), r"x must have shape \(N, 3\), got shape \(2, 4, 3\)"),
    (np.zeros((0, 3)), r"x is empty"),
    (np.array([["a", "b", "c"]]), r"x must hold real numbers, got dtype <U1"),
    (np.ones((2, 3), dtype=bool), r"x must hold real numbers, got dtype bool"),
    ([[1, 2], [3]], r"x could not be read as an array"),
])
def test_bad_clouds_raise_value_error_with_the_reason(bad, reason):
    with pytest.raises(ValueError, match=reason):
        pcdist.chamfer(bad, np.ones((3, 3)))


@pytest.mark.parametrize("name", pcdist.metric_names())
@pytest.mark.parametrize("bad_value, shown", [(np.nan, "nan"), (np.inf, "inf")])
def test_non_finite_coordinates_name_the_point(rng, name, bad_value, shown):
    x, y = cloud(rng, 6), cloud(rng, 6)
    y[4, 1] = bad_value
    with pytest.raises(ValueError, match=rf"cloud Y has a non-finite coordinate \({shown}\) in point 4"):
        pcdist.distance(name, x, y)


@pytest.mark.parametrize("name", ["emd", "emd_exact", "sgw"])
def test_metrics_of_a_bijection_need_equal_sizes(rng, name):
    with pytest.raises(ValueError, match="equal size.*5 and 6 points"):
        pcdist.distance(name, cloud(rng, 5), cloud(rng, 6))


@pytest.mark.parametrize("name, options, reason", [
    ("swd", {"p": 3}, "option 'p' must be one of 1, 2, got 3"),
    ("swd", {"projections": 0}, "option 'projections' must be >= 1"),
    ("swd", {"projections": 2.5}, "option 'projections' must be an integer"),
    ("swd", {"projections": True}, "option 'projections' must be an integer, got true"),
    ("cd", {"squared": 1}, "option 'squared' must be a boolean"),
    ("cd", {"square": True}, r"unknown option 'square' \(options: squared\)"),
    ("hd", {"squared": True}, r"unknown option 'squared' \(options: none\)"),
    ("sinkhorn", {"epsilon": -1.0}, "option 'epsilon' must be >= 0"),
    ("sinkhorn", {"tolerance": float("nan")}, "option 'tolerance' must be finite"),
    ("emd", {"relative_gap": 0}, "option 'relative_gap' must be > 0"),
    ("emd", {"warm_start": True}, "unknown option 'warm_start'"),
    ("cd", {"squared": [True]}, "option 'squared' must be a bool, int, float or str, got list"),
    ("swd", {"seed": 2**64}, "option 'seed' = 18446744073709551616 does not fit in a signed 64-bit integer"),
])
def test_options_are_checked_by_the_spec(rng, name, options, reason):
    with pytest.raises(ValueError, match=reason):
        pcdist.distance(name, cloud(rng, 8), cloud(rng, 8), **options)


def test_option_values_of_numpy_types_and_none(rng):
    x, y = cloud(rng, 200), cloud(rng, 200)  # Sinkhorn's defaults converge at this size (see sinkhorn.hpp)
    swd = pcdist.swd(x, y, projections=20, seed=3, p=2)
    assert pcdist.swd(x, y, projections=np.int64(20), seed=np.uint8(3), p=np.int32(2)) == swd
    assert pcdist.sinkhorn(x, y, epsilon=np.float32(0.5)) == pcdist.sinkhorn(x, y, epsilon=float(np.float32(0.5)))
    assert pcdist.chamfer(x, y, squared=np.bool_(False)) == pcdist.chamfer(x, y, squared=False)
    assert pcdist.sinkhorn(x, y, epsilon=1) == pcdist.sinkhorn(x, y, epsilon=1.0)  # an int for a real option


@pytest.mark.parametrize("name, options", [
    ("sinkhorn", {"epsilon": None}), ("cd", {"squared": None}), ("cd", {"point_reduction": None}),
    ("swd", {"projections": None}),
])
def test_a_keyword_given_as_none_is_refused(rng, name, options):
    x, y = cloud(rng, 20), cloud(rng, 20)
    key = next(iter(options))
    with pytest.raises(ValueError, match=f"option '{key}' = None is not a value"):
        pcdist.distance(name, x, y, **options)
    with pytest.raises(ValueError, match=f"option '{key}' = None is not a value"):
        pcdist.distance(name, x, y, details=True, **options)


@pytest.mark.parametrize("name", pcdist.metric_names())
def test_details_run_what_the_plain_call_runs(rng, name):
    """Every option of every metric, at a value other than its default where it has one, gives the same
    value with and without details=True, and details reports the option as used."""
    x, y = cloud(rng, 64), cloud(rng, 64)
    for key, info in pcdist.metric_info(name)["options"].items():
        default = info["default"]
        if isinstance(default, bool):
            value = not default
        elif key == "solver":
            value = "dense"
        elif key == "p":
            value = 2
        elif key in ("max_bids", "bidders"):
            value = 4 if key == "bidders" else 100000
        elif isinstance(default, int):
            value = default + 3
        elif key == "epsilon":
            value = 0.05
        else:
            value = default * 2
        plain = pcdist.distance(name, x, y, **{key: value})
        value_d, d = pcdist.distance(name, x, y, details=True, **{key: value})
        # asynchronous bidders may find another assignment, within the gap guarantee of the optimum
        rel = 2 * d["params"]["relative_gap"] if key == "bidders" else 1e-12
        assert value_d == pytest.approx(plain, rel=rel, abs=1e-15), (name, key)
        assert d["params"][key] == value, (name, key)
    if name == "sinkhorn":
        for solver in ("dense", "multiscale"):
            _, d = pcdist.sinkhorn(x, y, solver=solver, details=True)
            assert d["solver_used"] == solver


def test_options_change_the_value(rng):
    x, y = cloud(rng, 50), cloud(rng, 50)
    assert pcdist.chamfer(x, y, squared=False) != pcdist.chamfer(x, y)
    assert pcdist.swd(x, y, seed=1) != pcdist.swd(x, y, seed=2)
    plain = pcdist.sinkhorn(x, y, epsilon=0.05)
    regularized = pcdist.sinkhorn(x, y, epsilon=0.05, regularized=True)
    debiased = pcdist.sinkhorn(x, y, epsilon=0.05, debiased=True)
    assert len({plain, regularized, debiased}) == 3
    assert abs(pcdist.sinkhorn(x, x, epsilon=0.05, debiased=True)) < 1e-6 * plain  # 0 up to the tolerance


@pytest.mark.parametrize("name", pcdist.metric_names())
def test_details_agree_with_the_plain_value(rng, name):
    x, y = cloud(rng, 200), cloud(rng, 200)
    value, details = pcdist.distance(name, x, y, details=True)
    assert value == details["value"] == pytest.approx(pcdist.distance(name, x, y), rel=1e-12)
    assert details["status"] == "converged" and details["metric"] == name
    defaults = {k: o["default"] for k, o in pcdist.metric_info(name)["options"].items()}
    assert details["params"] == defaults


def test_chamfer_and_hausdorff_details(rng):
    x, y = as_f32(cloud(rng, 40)), as_f32(cloud(rng, 30))
    d = ((x[:, None] - y[None]) ** 2).sum(-1)
    value, cd = pcdist.chamfer(x, y, details=True)
    np.testing.assert_array_equal(cd["nearest_in_y"], d.argmin(1))
    np.testing.assert_array_equal(cd["nearest_in_x"], d.argmin(0))
    np.testing.assert_allclose(cd["distances_x_to_y"], np.sqrt(d.min(1)), rtol=1e-12)
    np.testing.assert_allclose(cd["distances_y_to_x"], np.sqrt(d.min(0)), rtol=1e-12)
    assert cd["forward"] == pytest.approx(d.min(1).mean(), rel=1e-12)
    assert value == pytest.approx(cd["forward"] + cd["backward"], rel=1e-15)
    value, hd = pcdist.hausdorff(x, y, details=True)
    i, j = hd["x_index"], hd["y_index"]
    assert value == pytest.approx(np.linalg.norm(x[i] - y[j]), rel=1e-12)
    assert value == max(hd["distances_x_to_y"].max(), hd["distances_y_to_x"].max())


def test_emd_details(rng):
    x, y = as_f32(cloud(rng, 50)), as_f32(cloud(rng, 50))
    for exact in (False, True):
        value, d = pcdist.emd(x, y, exact=exact, details=True)
        phi = d["assignment"]
        assert sorted(phi.tolist()) == list(range(50))  # a bijection
        assert value == pytest.approx(np.linalg.norm(x - y[phi], axis=1).mean(), rel=1e-12)
    exact_value = pcdist.emd(x, y, exact=True)
    value, d = pcdist.emd(x, y, details=True)
    assert d["gap_bound"] > 0 and d["bids"] > 0 and d["phases"] > 0 and d["prices"].shape == (50,)
    assert value - d["gap_bound"] - 1e-12 <= exact_value <= value + 1e-12


def test_sinkhorn_details_are_the_dual_potentials(rng):
    x, y = as_f32(cloud(rng, 30)), as_f32(cloud(rng, 20))
    value, d = pcdist.sinkhorn(x, y, epsilon=0.1, tolerance=1e-12, details=True)
    f, g, eps = d["f"], d["g"], d["epsilon"]
    assert eps == 0.1 and d["iterations"] > 0 and d["marginal_error"] <= 1e-12
    cost = ((x[:, None] - y[None]) ** 2).sum(-1)
    plan = np.exp((f[:, None] + g[None, :] - cost) / eps) / (30 * 20)
    np.testing.assert_allclose(plan.sum(1), 1 / 30, rtol=1e-9)
    np.testing.assert_allclose(plan.sum(0), 1 / 20, rtol=1e-9)
    assert value == d["transport_value"] == pytest.approx((plan * cost).sum(), rel=1e-9)
    assert d["regularized_value"] == pytest.approx(f.mean() + g.mean(), rel=1e-12)


def test_sliced_details_are_the_directions(rng):
    _, d = pcdist.swd(cloud(rng, 10), cloud(rng, 12), projections=7, seed=5, details=True)
    np.testing.assert_array_equal(d["directions"], pcdist.random_directions(7, 5))
    np.testing.assert_allclose(np.linalg.norm(d["directions"], axis=1), 1.0, rtol=1e-15)


def test_a_metric_that_runs_out_of_budget_warns(rng):
    x, y = cloud(rng, 200), cloud(rng, 200)
    with pytest.warns(RuntimeWarning, match="pcdist.emd: stopped with status 'max_bids'"):
        pcdist.emd(x, y, max_bids=10)
    with pytest.warns(RuntimeWarning, match="pcdist.sinkhorn: stopped"):
        pcdist.sinkhorn(x, y, max_iterations=1)


def test_thread_count_is_set_restored_and_does_not_change_values(rng):
    x, y = cloud(rng, 3000), cloud(rng, 3000)
    before = pcdist.get_num_threads()
    try:
        values = []
        for n in (1, 2, 3):
            pcdist.set_num_threads(n)
            assert pcdist.get_num_threads() == n
            values.append([pcdist.distance(m, x, y) for m in ("cd", "hd", "swd")])
        assert values[0] == values[1] == values[2]
        with pytest.raises(ValueError, match="n must be >= 0, got -1"):
            pcdist.set_num_threads(-1)
    finally:
        pcdist.set_num_threads(0)
    assert pcdist.get_num_threads() == before


def test_the_gil_is_released_while_the_metric_runs(rng):
    # A Python thread counts while the main thread is inside one slow C++ call: were the GIL held, the
    # counter could not move during the call (the interpreter only switches threads between bytecodes).
    x, y = cloud(rng, 1200), cloud(rng, 1200)
    count, stop = [0], threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=counter)
    thread.start()
    try:
        before = count[0]
        value, d = pcdist.emd(x, y, exact=True, warm_start=False, details=True)  # O(n^3): ~0.2 s
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
    assert d["seconds"] > 0.05, "the call was too short to tell"
    assert during > 1000, f"the counter moved {during} times during a {d['seconds']:.2f} s call: GIL held?"


@pytest.mark.parametrize("name", pcdist.metric_names())
def test_a_map_frame_cloud_gives_the_distances_of_the_same_cloud_at_the_origin(rng, name):
    """Coordinates are centred in double before the float32 cast: at 1e6 m float32 would round them to
    6 cm, but the pair shifted there keeps every distance of the pair at the origin."""
    x, y = cloud(rng, 300) * 50.0, cloud(rng, 300) * 50.0  # a 50 m patch, in metres
    shift = np.array([1.0e6, -2.0e6, 350.0])
    at_origin = pcdist.distance(name, x, y)
    far = pcdist.distance(name, x + shift, y + shift)
    assert far == pytest.approx(at_origin, rel=1e-6, abs=1e-9)
    # the torch path (padded batch and list) centres each pair alike
    import torch
    import pcdist.torch as pt
    tx, ty = torch.tensor(x + shift), torch.tensor(y + shift)
    assert pt.distance(name, tx[None], ty[None]).item() == pytest.approx(at_origin, rel=1e-6, abs=1e-9)
    assert pt.distance(name, [tx], [ty]).item() == pytest.approx(at_origin, rel=1e-6, abs=1e-9)
