"""Issue 12, piecewise: no piece is reported without samples; impossible limits are refused
before any fit runs."""

import types

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, ElasticaError, fit_piecewise
from freecad_elastica.engine.piecewise.blade import BladeLimits
from freecad_elastica.engine.piecewise.result import assemble


def _bridge_chain():
    """Samples on (0,0)-(1,0) and on (1,3)-(2,3); the middle piece (1,0)-(1,3) owns none,
    as a piece bridging the gap to an outlier does."""
    left = np.column_stack([np.linspace(0.0, 1.0, 11), np.zeros(11)])
    right = np.column_stack([np.linspace(1.0, 2.0, 11), np.full(11, 3.0)])
    pts = np.vstack([left, right])
    pieces = [Elastica.line((0, 0), (1, 0)), Elastica.line((1, 0), (1, 3)),
              Elastica.line((1, 3), (2, 3))]
    owner = np.array([0] * 11 + [2] * 11)
    dist = np.zeros(len(pts))
    dev = np.array([0.0, 1.5, 0.0])       # the bridge strays 1.5 from every sample
    outcome = types.SimpleNamespace(pieces=pieces, evaluations=1, converged=True, message="",
                                    violation=0.0)
    cands = [types.SimpleNamespace(elastica=p) for p in pieces]
    return pts, outcome, cands, owner, dist, dev


def test_a_piece_owning_no_sample_is_reported_with_the_samples_at_its_ends():
    pts, outcome, cands, owner, dist, dev = _bridge_chain()
    res = assemble(outcome, cands, pts, owner, dist, dev, closed=False, continuity="G0",
                   limits=BladeLimits(), tolerance=0.1, centre=np.array([10.0, 20.0]),
                   scale=2.0, greedy_count=3, bisection_count=3, fits=3, hold_ends=True)
    bridge = res.segments[1]
    # the samples at its two ends, (1, 0) and (1, 3) (the first sample of the right part)
    want = np.array([10.0, 20.0]) + 2.0 * np.array([[1.0, 0.0], [1.0, 3.0]])
    assert len(bridge.points) == 2
    assert np.allclose(np.sort(bridge.points, axis=0), np.sort(want, axis=0))
    # both lie on the bridge: their distances are 0, and so its rms; its deviation is the
    # two-sided 1.5 (x 2 in input units), so it misses the tolerance and says so
    assert bridge.rms_distance == pytest.approx(0.0, abs=1e-12)
    assert bridge.max_distance == pytest.approx(3.0)
    assert not res.converged and 1 in res.failed_pieces
    assert all(len(s.points) > 0 for s in res.segments)


@pytest.mark.parametrize("kwargs, words", [
    ({"max_length": 0.01}, ("max_length", "max_segments = 50")),
    ({"max_segments": 201}, ("max_segments", "from 1 to 200")),
    ({"closed": "yes"}, ("closed", "True or False")),
    ({"single_fit": 3}, ("single_fit", "function")),
    ({"max_curvature": float("inf")}, ("max_curvature", "positive finite")),
    ({"tolerance": 1e-12}, ("tolerance 1e-12", "at least")),
])
def test_impossible_or_bad_options_are_refused_at_once(kwargs, words):
    t = np.linspace(0.0, 1.0, 50)
    pts = np.column_stack([t, 0.2 * np.sin(3 * t)])
    kwargs = dict(kwargs)
    tol = kwargs.pop("tolerance", 0.01)
    with pytest.raises(ElasticaError) as info:
        fit_piecewise(pts, tol, **kwargs)
    for word in words:
        assert word in str(info.value)
