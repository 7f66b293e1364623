"""Bad input gets an ElasticaError naming the problem; never a NaN in a result."""

import math

import numpy as np
import pytest

from freecad_elastica.engine import ElasticaError
from freecad_elastica.engine.design import KINDS, design

OK = dict(start=(0, 0), start_angle=1.0, end=(10, 0), end_angle=-1.0, N=16)


def _call(**over):
    kw = dict(OK, **over)
    return design(kw.pop("start"), kw.pop("start_angle"), kw.pop("end"), kw.pop("end_angle"),
                  kw.pop("N"), **kw)


@pytest.mark.parametrize("over,word", [
    (dict(start=(math.nan, 0)), "start"),
    (dict(end=(0, math.inf)), "end"),
    (dict(end=(1, 2, 3)), "end"),
    (dict(start="here"), "start"),
    (dict(start_angle=math.nan), "start_angle"),
    (dict(end_angle=None), "end_angle"),
    (dict(N=1), "N"),
    (dict(N=0), "N"),
    (dict(N=3.5), "N"),
    (dict(N=10 ** 6), "N"),
    (dict(kind="spline"), "kind"),
    (dict(alpha=0.0), "alpha"),
    (dict(alpha=math.nan), "alpha"),
    (dict(beta=-1.0), "beta"),
    (dict(kind="turn_limited", K=0.0), "K"),
    (dict(kind="turn_limited", K=-2.0), "K"),
    (dict(kind="turn_limited", m=0), "m"),
    (dict(kind="turn_limited", m=2.5), "m"),
    (dict(kind="similarity_turn_limited", K=0.1, start_angle=3.0, end_angle=-3.0),
     "impossible turn limit"),
    (dict(kind="min_variation", end_turns=(math.nan, 0.0)), "end_turns"),
    (dict(kind="min_variation", end_turns=3.0), "end_turns"),
])
def test_bad_input_names_the_problem(over, word):
    with pytest.raises(ElasticaError, match=word):
        _call(**over)


@pytest.mark.parametrize("kind", ["similarity", "similarity_turn_limited",
                                  "similarity_min_variation"])
def test_similarity_kinds_refuse_coincident_ends(kind):
    with pytest.raises(ElasticaError, match="distinct start and end"):
        _call(kind=kind, end=(0, 0))


@pytest.mark.parametrize("kind,word", [("classical", "beta"), ("turn_limited", "K"),
                                       ("min_variation", "beta")])
def test_coincident_ends_need_explicit_scale(kind, word):
    with pytest.raises(ElasticaError, match=word):
        _call(kind=kind, end=(0, 0), **({"beta": 1.0} if kind == "turn_limited" else {}))


def test_results_never_hold_nan():
    for kind in KINDS:
        for a1 in (-3.0, -1.0, 0.5, 3.0):
            try:
                r = _call(kind=kind, end_angle=a1)
            except ElasticaError:
                continue
            for arr in (r.points, r.angles, [r.energy, r.link_length, r.residual_norm],
                        list(r.multipliers.values())):
                assert np.all(np.isfinite(arr)), (kind, a1)
            assert r.converged or r.message


def test_impossible_closing_condition():
    """Three links starting and ending straight up cannot end on the x-axis."""
    with pytest.raises(ElasticaError, match="closing condition"):
        _call(N=2, start_angle=math.pi / 2, end_angle=math.pi / 2)


def test_no_solution_is_reported_not_hidden():
    """Problem (3) whose only stationary point has Σ cos Ψ_i < 0 (end on the negative x-axis)."""
    r = design((0, 0), 2.48, (3.58, -19.02), -0.49, 16, kind="similarity")
    assert not r.converged
    assert r.message.startswith("no solution found (the reach")
    assert np.all(np.isfinite(r.points)) and np.isfinite(r.residual_norm)


def test_exceeded_turn_limit_is_named():
    r = design((0, 0), 3.02, (8.99, 1.65), 2.9, 16, kind="similarity_turn_limited")
    assert not r.converged
    assert "times the limit K" in r.message
