"""The hand-over from the reduced to the geometric stage (``fit_stages.to_geometric``).

A reduced solution may carry k < 0: the mirror form (−k, −s0, −ℓ, −a) of the
curve with k > 0 (``fit_reduced.signed_zeta_partials``), which the straight-line
chart lets the solver reach.  The geometric stage must start from that same
curve, re-cut to the end samples — measured here against a dense sampling of
the reduced problem's own Elastica, independently of the parametrization.
"""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from freecad_elastica.engine.continuous.fit import make_problem, ranked_starts
from freecad_elastica.engine.continuous.fit_foot import signed_curve
from freecad_elastica.engine.continuous.fit_stages import to_geometric
from freecad_elastica.engine.examples import bezier_points
from freecad_elastica.engine.guard import entered


@pytest.mark.parametrize("name", ["S-symmetric", "C-shallow", "two-inflections"])
def test_a_mirrored_reduced_solution_starts_the_same_curve(name):
    with entered():
        problem, guess = make_problem(bezier_points(name, 200), "free")
        starts, red = ranked_starts(problem, guess, 1)
        q = starts[0]
        mirrored = np.array([-q[0], -q[1], -q[2]])
        assert red.value(mirrored) == pytest.approx(red.value(q), rel=1e-12)
        red.fun(mirrored)
        reference = red.elastica(mirrored)
        _, p = to_geometric(problem, red, mirrored)
        start, _ = signed_curve(p)
        dense = cKDTree(reference.points(np.linspace(-0.5, 1.5, 200001)))
        gap = dense.query(start.points(np.linspace(0.0, 1.0, 101)))[0].max()
    assert p[0] >= 0.0
    assert gap <= 1e-5 * reference.length       # the dense sampling's own resolution
