"""Warm refit (issue 11): ``fit(points, start=previous.elastica)`` after a designer drags a pole.

The warm answer is checked against the cold fit of the moved curve (R4 within
2 %) and against the asked end conditions measured on the curve itself; it
must never raise where the cold fit succeeds.  The issue's two reproducers
(nearly straight with ends and tangents held after a 0.05 % drag, which
raised; nearly circular, whose R4 came out ~1,000× the cold fit's) are cases.
"""

import numpy as np
import pytest

from freecad_elastica.engine import fit
from freecad_elastica.engine.examples import BEZIERS, bezier

MODES = {"free": {}, "ends+tangents": dict(fix_endpoints=True, fix_tangents=True)}
CASES = [
    ("nearly-straight", "ends+tangents", 0.0005),
    ("nearly-circular", "ends+tangents", 0.002),
    ("nearly-circular", "free", 0.002),
    ("C-asymmetric", "free", 0.003),
    ("S-symmetric", "ends+tangents", 0.001),
    ("loop-free-hook", "ends+tangents", 0.002),
    ("nearly-straight", "free", 0.002),
]


def _dragged(name, fraction, length, n=200):
    control = np.array(BEZIERS[name], dtype=float)
    moved = control.copy()
    moved[2] += fraction * length * np.array([0.6, 0.8])
    t = np.linspace(0.0, 1.0, n)
    return bezier(control, t), bezier(moved, t)


@pytest.mark.parametrize("name,mode,fraction", CASES)
def test_warm_refit_matches_cold(name, mode, fraction):
    opts = MODES[mode]
    before, _ = _dragged(name, 0.0, 1.0)
    previous = fit(before, **opts)
    _, after = _dragged(name, fraction, previous.length)
    warm = fit(after, start=previous.elastica, **opts)
    cold = fit(after, **opts)
    assert warm.converged and cold.converged
    assert warm.R4 <= 1.02 * cold.R4, (warm.R4, cold.R4)
    L = warm.length
    if mode == "ends+tangents":
        ends = warm.elastica.points(np.array([0.0, 1.0]))
        assert np.hypot(*(ends[0] - after[0])) <= 1e-9 * L
        assert np.hypot(*(ends[1] - after[-1])) <= 1e-9 * L
        # the same end tangents as the cold fit was asked for (both estimated from the sample)
        th_w = warm.elastica.tangent_angle(np.array([0.0, 1.0]))
        th_c = cold.elastica.tangent_angle(np.array([0.0, 1.0]))
        wrap = (th_w - th_c + np.pi) % (2 * np.pi) - np.pi
        assert np.max(np.abs(wrap)) <= 1e-8
    # the reported distance is the curve's: recompute it densely
    dense = warm.elastica.points(np.linspace(0.0, 1.0, 20001))
    d = np.min(np.hypot(dense[None, :, 0] - after[:, None, 0],
                        dense[None, :, 1] - after[:, None, 1]), axis=1).max()
    assert abs(d - warm.max_distance) <= 1e-4 * L
