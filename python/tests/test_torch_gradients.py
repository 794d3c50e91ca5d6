"""torch.autograd.gradcheck of every metric, with respect to both inputs, in float64.

Tolerances. The C++ reads coordinates as float32 (and accumulates in double), so a float64 perturbation
x +- eps reaches it rounded to float32: for |x| <= 1.3 each perturbed coordinate is off by at most
2^-24 * 2 = 1.2e-7, which moves a central difference with eps = 1e-3 by at most |g| * 1.2e-7 / 1e-3 =
1.2e-4 |g|, relatively. The analytic gradient comes back as float32 (relative error 6e-8). Hence
rtol = 1e-3 (about ten times that bound) and a small atol = 1e-6 for entries that are 0. The metrics are
piecewise smooth (nearest neighbours, sorting orders, assignments, the attaining pair): each pair is drawn
in general position (conftest.general_position_pair), with every kink at least 1e-2 away, far beyond eps.
Sinkhorn: epsilon 0.1 (a few iterations on these small pairs) and tolerance 1e-12, so the solve is at its
fixed point to far below the finite-difference step.
"""
import numpy as np
import pytest
import torch

import pcdist
import pcdist.torch as pt
from conftest import general_position_pair, hausdorff_margin, nearest_margin, projection_margin

EPS, ATOL, RTOL = 1e-3, 1e-6, 1e-3
MARGIN = 1e-2


def check(function, x, y):
    inputs = tuple(torch.tensor(a, dtype=torch.float64, requires_grad=True) for a in (x, y))
    assert torch.autograd.gradcheck(function, inputs, eps=EPS, atol=ATOL, rtol=RTOL)


@pytest.mark.parametrize("squared", [True, False])
def test_chamfer(rng, squared):
    x, y = general_position_pair(rng, 7, 5, nearest_margin, MARGIN)
    check(lambda a, b: pt.chamfer(a, b, squared=squared), x, y)


def test_hausdorff(rng):
    x, y = general_position_pair(rng, 7, 5, hausdorff_margin, MARGIN)
    check(pt.hausdorff, x, y)


def assignment_margin(x, y):
    """Cost gap between the optimal assignment and the best one that differs from it (brute force over
    all permutations: 6 points, 720 of them)."""
    from itertools import permutations
    cost = np.linalg.norm(x[:, None] - y[None], axis=-1)
    totals = sorted(cost[np.arange(len(x)), list(p)].sum() for p in permutations(range(len(x))))
    return totals[1] - totals[0]


@pytest.mark.parametrize("options", [{"exact": True}, {"relative_gap": 1e-9}], ids=["exact", "auction"])
def test_emd(rng, options):
    # The auction's gap bound at relative_gap 1e-9 is far below the margin: it finds the optimal assignment.
    x, y = general_position_pair(rng, 6, 6, assignment_margin, MARGIN)
    check(lambda a, b: pt.emd(a, b, **options), x, y)


@pytest.mark.parametrize("debiased", [False, True])
def test_sinkhorn(rng, debiased):
    x, y = general_position_pair(rng, 6, 5, lambda a, b: 1.0, 0.0)
    check(lambda a, b: pt.sinkhorn(a, b, epsilon=0.1, tolerance=1e-12, regularized=not debiased, debiased=debiased), x, y)


@pytest.mark.parametrize("p", [1, 2])
@pytest.mark.parametrize("sizes", [(6, 6), (7, 5)])
def test_swd(rng, p, sizes):
    theta = pcdist.random_directions(4, 11)
    x, y = general_position_pair(rng, *sizes, lambda a, b: projection_margin(a, b, theta), MARGIN)
    check(lambda a, b: pt.swd(a, b, projections=4, seed=11, p=p), x, y)


def test_sgw(rng):
    theta = pcdist.random_directions(3, 2)

    def margin(a, b):  # sorting orders fixed, and the identity / anti-identity choice clear on every direction
        gaps = []
        for t in theta:
            u, v = np.sort(a @ t), np.sort(b @ t)
            cost = [(((u[:, None] - u[None]) ** 2 - (w[:, None] - w[None]) ** 2) ** 2).mean() for w in (v, v[::-1])]
            gaps.append(abs(cost[0] - cost[1]))
        return min(projection_margin(a, b, theta), min(gaps))

    x, y = general_position_pair(rng, 6, 6, margin, MARGIN)
    check(lambda a, b: pt.sgw(a, b, projections=3, seed=2), x, y)


def test_padded_batch_with_lengths(rng):
    # Two pairs of a padded batch: the padding rows must get zero gradient, and the real ones their pair's.
    x1, y1 = general_position_pair(rng, 5, 4, nearest_margin, MARGIN)
    x2, y2 = general_position_pair(rng, 3, 6, nearest_margin, MARGIN)
    x = np.zeros((2, 5, 3)); x[0], x[1, :3] = x1, x2
    y = np.zeros((2, 6, 3)); y[0, :4], y[1] = y1, y2
    check(lambda a, b: pt.chamfer(a, b, x_lengths=[5, 3], y_lengths=[4, 6], reduction="none"), x, y)


def test_ragged_list_batch(rng):
    pairs = [general_position_pair(rng, n, m, nearest_margin, MARGIN) for n, m in ((4, 6), (5, 3))]
    tensors = [torch.tensor(a, requires_grad=True) for pair in pairs for a in pair]
    assert torch.autograd.gradcheck(lambda x0, y0, x1, y1: pt.chamfer([x0, x1], [y0, y1], reduction="sum"),
                                    tuple(tensors), eps=EPS, atol=ATOL, rtol=RTOL)
