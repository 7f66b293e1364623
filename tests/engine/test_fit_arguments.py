"""fit's own arguments: every bad value is an ElasticaError naming the argument, never a traceback."""

import numpy as np
import pytest

from freecad_elastica.engine import ElasticaError, fit
from freecad_elastica.engine.examples import bezier_points

P = bezier_points("C-deep", 40)


@pytest.mark.parametrize("value", ["abc", -1, 0, 2.5, float("nan"), float("inf"), 10 ** 20,
                                   10 ** 400, True, [3]])
def test_bad_max_iter_is_refused_by_name(value):
    with pytest.raises(ElasticaError, match="max_iter"):
        fit(P, max_iter=value)


@pytest.mark.parametrize("value", [(0.0,), (np.nan, 0.0), (np.inf, 0.0), ("a", "b"), 3.0,
                                   (0.0, 1.0, 2.0)])
def test_bad_tangents_are_refused_by_name(value):
    with pytest.raises(ElasticaError, match="tangents"):
        fit(P, fix_tangents=True, tangents=value)


def test_start_must_be_an_elastica():
    with pytest.raises(ElasticaError, match="start"):
        fit(P, start=(1.0, 2.0))


def test_a_small_evaluation_limit_still_meets_the_end_conditions_or_says_so():
    r = fit(P, fix_endpoints=True, max_iter=3)
    ends = r.elastica.points(np.array([0.0, 1.0]))
    assert np.hypot(*(ends[0] - P[0])) <= 1e-9 * r.length
    assert np.hypot(*(ends[-1] - P[-1])) <= 1e-9 * r.length
    assert np.isfinite(r.R4)
