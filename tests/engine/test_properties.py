"""Property-based tests (issue 12), with hypothesis: a fixed seed (``derandomize``) and small
example budgets, so that CI time stays bounded (a few seconds a test).

* generated bad input always gives an ElasticaError (the conftest also fails the test if an
  entry point's internal-error guard is reached);
* generated exact elastica are fitted back, finite and converged;
* fits are invariant under similarities and reversal.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from freecad_elastica.engine import (Elastica, ElasticaError, design, fit, fit_discrete,
                                     fit_piecewise, initial_guess)

FAST = settings(derandomize=True, max_examples=100, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow])
FITS = settings(derandomize=True, max_examples=10, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow])

# ----------------------------------------------------------------------------- bad input
good_number = st.floats(-100.0, 100.0, allow_nan=False)
bad_cell = st.sampled_from([None, "x", "", float("nan"), float("inf"), -float("inf"),
                            10 ** 400, -10 ** 400, 1e200, [1.0], {}, 1j, b"1", object()])


@st.composite
def bad_points(draw):
    """A points argument with at least one defect (a bad cell, a ragged row, too few
    distinct points, a wrong container)."""
    n = draw(st.integers(5, 30))
    rows = [[draw(good_number), draw(good_number)] for _ in range(n)]
    kind = draw(st.sampled_from(["cell", "ragged", "few", "container", "closed", "flat"]))
    if kind == "cell":
        rows[draw(st.integers(0, n - 1))][draw(st.integers(0, 1))] = draw(bad_cell)
        return rows
    if kind == "ragged":
        i = draw(st.integers(0, n - 1))
        rows[i] = rows[i][:1] if draw(st.booleans()) else rows[i] + [0.0]
        return rows
    if kind == "few":
        return [rows[0], rows[1], rows[0], rows[1], rows[0]][:draw(st.integers(0, 5))]
    if kind == "closed":
        t = np.linspace(0.0, 2 * np.pi, n)
        return np.column_stack([np.cos(t), np.sin(t)]) * draw(st.floats(1e-3, 1e3))
    if kind == "flat":
        return np.zeros((n, draw(st.sampled_from([1, 3]))))
    return draw(st.sampled_from([None, 3.5, "points", b"\x00\x01", {"x": 1}, set(),
                                 np.zeros((3, 4, 2)), np.zeros(5, dtype=[("x", float)])]))


ENTRIES = {
    "fit": fit,
    "initial_guess": initial_guess,
    "fit_discrete": fit_discrete,
    "fit_piecewise": lambda p: fit_piecewise(p, 0.1),
}
OPEN_ONLY = ("fit", "initial_guess", "fit_discrete")


@pytest.mark.parametrize("entry", list(ENTRIES), ids=list(ENTRIES))
@FAST
@given(points=bad_points())
def test_bad_points_always_give_an_elastica_error(entry, points):
    if entry not in OPEN_ONLY and isinstance(points, np.ndarray) and points.shape[1:] == (2,) \
            and len(points) > 4:
        return                            # a closed curve is valid piecewise input
    with pytest.raises(ElasticaError) as info:
        ENTRIES[entry](points)
    assert "internal error" not in str(info.value)


NOT_A_NUMBER = [None, "abc", [1, 2, 3], object(), 1j, b"1"]
NOT_FINITE = [float("nan"), float("inf"), -float("inf"), 10 ** 400, -10 ** 400]
NOT_POSITIVE = [0, 0.0, -1, -1e300]
NOT_WHOLE = [2.5, True]
NOT_A_FLAG = ["yes", 2, -1, 0.5, None, [True]]
BAD = {   # argument -> values it must refuse
    "max_iter": NOT_A_NUMBER[1:] + NOT_FINITE + NOT_POSITIVE + NOT_WHOLE + [10 ** 20],
    "tangents": [(0.0,), (0.0, 1.0, 2.0), "ab", 3.0, (float("nan"), 0.0), (0.0, float("inf")),
                 (10 ** 400, 0.0), (1e300, 0.0), (None, 0.0)],
    "fix_endpoints": NOT_A_FLAG, "fix_tangents": NOT_A_FLAG, "start": ["abc", 3, (1.0, 2.0)],
    "tolerance": NOT_A_NUMBER + NOT_FINITE + NOT_POSITIVE + [True],
    "max_segments": NOT_A_NUMBER + NOT_FINITE + NOT_POSITIVE + NOT_WHOLE + [201],
    "continuity": ["G3", "g1", None, 1], "model": ["spline", None, 0],
    "closed": NOT_A_FLAG[:-2] + [[True]], "max_curvature": NOT_A_NUMBER[1:] + NOT_FINITE +
    NOT_POSITIVE, "max_length": NOT_A_NUMBER[1:] + NOT_FINITE + NOT_POSITIVE,
}
P = np.column_stack([np.linspace(0, 10, 40), np.sin(np.linspace(0, 3, 40))])


def bad(names):
    return st.sampled_from(names).flatmap(
        lambda name: st.tuples(st.just(name), st.sampled_from(BAD[name])))


@FAST
@given(case=bad(["max_iter", "tangents", "fix_endpoints", "fix_tangents", "start"]))
def test_bad_fit_options_always_give_an_elastica_error(case):
    name, value = case
    options = {name: value}
    if name == "tangents":
        options["fix_tangents"] = True
    with pytest.raises(ElasticaError) as info:
        fit(P, **options)
    assert name in str(info.value)


@FAST
@given(case=bad(["tolerance", "max_segments", "continuity", "model", "closed",
                 "max_curvature", "max_length"]))
def test_bad_piecewise_options_always_give_an_elastica_error(case):
    name, value = case
    args = {"tolerance": 0.1, name: value}
    tol = args.pop("tolerance")
    with pytest.raises(ElasticaError) as info:
        fit_piecewise(P, tol, **args)
    assert name in str(info.value)


ELASTICA_BAD = {0: NOT_A_NUMBER + NOT_FINITE + [-1, -1e-300, 1e101], 1: NOT_A_NUMBER +
                NOT_FINITE + [1e101], 2: NOT_A_NUMBER + NOT_FINITE + [0, 0.0, 1e101],
                3: NOT_A_NUMBER + NOT_FINITE + NOT_POSITIVE + [1e305],
                4: NOT_A_NUMBER + NOT_FINITE, 5: NOT_A_NUMBER + NOT_FINITE + [1e308],
                6: NOT_A_NUMBER + NOT_FINITE}


@FAST
@given(case=st.sampled_from(sorted(ELASTICA_BAD)).flatmap(
    lambda i: st.tuples(st.just(i), st.sampled_from(ELASTICA_BAD[i]))))
def test_bad_elastica_parameters_always_give_an_elastica_error(case):
    which, value = case
    params = [0.5, 0.1, 1.0, 2.0, 0.3, 0.0, 0.0]
    params[which] = value
    with pytest.raises(ElasticaError):
        Elastica(*params)


DESIGN_BAD = {"start": NOT_A_NUMBER + [(1.0,), (float("nan"), 0.0), (1e300, 0.0)],
              "end": NOT_A_NUMBER + [(1.0, 2.0, 3.0), (0.0, float("inf")), (1e100, 0.0)],
              "start_angle": NOT_A_NUMBER + NOT_FINITE, "end_angle": NOT_A_NUMBER + NOT_FINITE,
              "N": NOT_A_NUMBER + NOT_FINITE + NOT_WHOLE + [1, 10 ** 6], "alpha":
              NOT_A_NUMBER[1:] + NOT_FINITE + NOT_POSITIVE, "kind": ["spline", None]}


@FAST
@given(case=st.sampled_from(sorted(DESIGN_BAD)).flatmap(
    lambda n: st.tuples(st.just(n), st.sampled_from(DESIGN_BAD[n]))))
def test_bad_design_arguments_always_give_an_elastica_error(case):
    name, value = case
    args = {"start": (0.0, 0.0), "start_angle": 0.5, "end": (1.0, 0.0), "end_angle": -0.5,
            "N": 8, name: value}
    with pytest.raises(ElasticaError) as info:
        design(**args)
    assert name.split("_")[0] in str(info.value) or name == "N"


# ---------------------------------------------------------------------- valid elastica
@st.composite
def elastica(draw):
    k = draw(st.sampled_from([0.3, 0.6, 0.85, 1.3, 2.0]))
    return Elastica(k, draw(st.floats(-2.0, 2.0)), draw(st.sampled_from([-1, 1])) *
                    draw(st.floats(1.0, 3.0)), draw(st.floats(0.5, 20.0)),
                    draw(st.floats(-3.0, 3.0)), draw(st.floats(-50.0, 50.0)),
                    draw(st.floats(-50.0, 50.0)))


def curve_gap(a, b, n=300):
    """Largest distance between two curves as point sets (both ways, dense polylines)."""
    pa, pb = a.points(np.linspace(0, 1, n)), b.points(np.linspace(0, 1, n))
    d = np.hypot(*(pa[:, None, :] - pb[None, :, :]).T)
    return max(d.min(axis=0).max(), d.min(axis=1).max())


@FITS
@given(truth=elastica(), n=st.integers(25, 80), warp=st.floats(0.7, 1.5))
def test_exact_elastica_are_fitted_back_finite_and_converged(truth, n, warp):
    pts = truth.points(np.linspace(0.0, 1.0, n) ** warp)
    res = fit(pts)
    assert res.converged, res.message
    assert np.all(np.isfinite(res.elastica.params[1:])) and np.all(np.isfinite(res.points))
    for value in (res.R4, res.objective, res.max_distance, res.gradient_norm, res.length):
        assert math.isfinite(value)
    assert res.max_distance <= 1e-6 * truth.length
    assert curve_gap(res.elastica, truth) <= 1e-5 * truth.length


@FITS
@given(truth=elastica(), scale=st.floats(-6.0, 6.0), angle=st.floats(-3.1, 3.1),
       shift=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)))
def test_fit_is_invariant_under_similarities(truth, scale, angle, shift):
    # a slightly perturbed sample, so that the fit is not exact and the test means something
    t = np.linspace(0.0, 1.0, 50)
    pts = truth.points(t) + 0.01 * truth.length * np.column_stack([np.sin(7 * t), np.cos(5 * t)])
    c, s, f = math.cos(angle), math.sin(angle), 10.0 ** scale
    R = f * np.array([[c, s], [-s, c]])
    moved = pts @ R + np.array(shift)
    a, b = fit(pts), fit(moved)
    back = (b.points - np.array(shift)) @ np.linalg.inv(R)
    assert np.abs(back - a.points).max() <= 1e-5 * a.length
    assert b.R4 == pytest.approx(a.R4, rel=1e-4)
    assert b.max_distance == pytest.approx(f * a.max_distance, rel=1e-4)


@FITS
@given(truth=elastica())
def test_fit_is_invariant_under_reversal(truth):
    t = np.linspace(0.0, 1.0, 50)
    pts = truth.points(t) + 0.005 * truth.length * np.column_stack([np.sin(9 * t),
                                                                    np.cos(4 * t)])
    a, b = fit(pts), fit(pts[::-1])
    assert b.R4 == pytest.approx(a.R4, rel=1e-3)
    assert curve_gap(a.elastica, b.elastica) <= 1e-4 * a.length
    assert np.abs(b.points[::-1] - a.points).max() <= 1e-4 * a.length


@settings(derandomize=True, max_examples=4, deadline=None, database=None)
@given(truth=elastica(), scale=st.floats(-4.0, 4.0), angle=st.floats(-3.1, 3.1))
def test_discrete_fit_is_invariant_under_similarities(truth, scale, angle):
    pts = truth.points(np.linspace(0.0, 1.0, 60))
    c, s, f = math.cos(angle), math.sin(angle), 10.0 ** scale
    R = f * np.array([[c, s], [-s, c]])
    a, b = fit_discrete(pts, 30), fit_discrete(pts @ R + 5.0, 30)
    assert np.abs((b.points - 5.0) @ np.linalg.inv(R) - a.points).max() <= 1e-6 * a.length
    assert b.R4 == pytest.approx(a.R4, rel=1e-3, abs=1e-12)
