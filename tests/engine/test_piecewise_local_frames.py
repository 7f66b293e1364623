"""The piecewise driver's local tangent angles and curvatures (``geometry.local_frames``).

All the samples' windows are solved at once; each is checked against an
independent per-window ``np.polyfit`` written here, and against the exact tangent
and curvature of known curves (an elastica, a circle through its seam).
"""

import numpy as np
import pytest

from freecad_elastica.engine.continuous.elastica import Elastica
from freecad_elastica.engine.inputs import chord_arclength
from freecad_elastica.engine.piecewise.geometry import local_frame, local_frames

OFFSETS = {0: np.arange(-4, 5), -1: np.arange(-8, 1), 1: np.arange(0, 9)}


def polyfit_frame(pts, s, i, side, closed):
    """Tangent angle and curvature from np.polyfit of x(s), y(s) on sample i's window."""
    n = len(pts)
    offs = OFFSETS[side]
    if closed:
        m = n - 1
        j = (i + offs) % m
        sj = s[j] - s[i % m]
        sj = np.where(offs > 0, np.where(sj < 0, sj + s[-1], sj),
                      np.where(sj > 0, sj - s[-1], sj))
    else:
        lo = min(max(i + offs[0], 0), max(n - len(offs), 0))
        j = np.arange(lo, min(lo + len(offs), n))
        sj = s[j] - s[i]
    deg = min(3, len(j) - 1)
    cx = np.polyfit(sj, pts[j, 0], deg)[::-1]
    cy = np.polyfit(sj, pts[j, 1], deg)[::-1]
    d1 = np.array([cx[1], cy[1]])
    d2 = 2.0 * np.array([cx[2], cy[2]]) if deg >= 2 else np.zeros(2)
    return np.arctan2(d1[1], d1[0]), (d1[0] * d2[1] - d1[1] * d2[0]) / np.hypot(*d1) ** 3


def _open_sample(n, seed=3):
    rng = np.random.default_rng(seed)
    el = Elastica(0.8, 0.3, 1.6, 10.0, 0.4, 1.0, -2.0)
    t = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0.0, 1.0, n - 2)]))
    return el, t, el.points(t)


@pytest.mark.parametrize("side", [-1, 0, 1])
@pytest.mark.parametrize("n", [5, 9, 60])
def test_batched_windows_match_per_window_polyfit(side, n):
    _, _, pts = _open_sample(n)
    s = chord_arclength(pts)
    got = local_frames(pts, s, np.arange(n), False, side=side)
    ref = np.array([polyfit_frame(pts, s, i, side, False) for i in range(n)])
    np.testing.assert_allclose(np.angle(np.exp(1j * (got[:, 0] - ref[:, 0]))), 0.0, atol=1e-10)
    np.testing.assert_allclose(got[:, 1], ref[:, 1], rtol=1e-7, atol=1e-9)
    for i in (0, n // 2, n - 1):           # the single-sample form is the same computation
        assert local_frame(pts, s, i, False, side=side) == pytest.approx(tuple(got[i]), abs=1e-12)


def test_closed_windows_wrap_across_the_seam():
    n = 181                                   # 2° a step
    theta = np.linspace(0.0, 2 * np.pi, n)
    pts = np.column_stack([3.0 * np.cos(theta), 3.0 * np.sin(theta)])
    pts[-1] = pts[0]
    s = chord_arclength(pts)
    for side in (-1, 0, 1):
        got = local_frames(pts, s, np.arange(n - 1), True, side=side)
        ref = np.array([polyfit_frame(pts, s, i, side, True) for i in range(n - 1)])
        np.testing.assert_allclose(np.angle(np.exp(1j * (got[:, 0] - ref[:, 0]))), 0.0,
                                   atol=1e-10)
        np.testing.assert_allclose(got[:, 1], ref[:, 1], rtol=1e-7)
        # the circle's own tangent and curvature at every sample, the seam included (a
        # cubic in chord length, not arc length: one-sided over 16° it is off by 2.2e-4 rad
        # and 0.8 % in curvature, the same at every sample; centred, exact in the angle)
        tangent = theta[:-1] + np.pi / 2
        err = np.angle(np.exp(1j * (got[:, 0] - tangent)))
        assert np.max(np.abs(err)) < (1e-12 if side == 0 else 3e-4)
        assert np.ptp(err) < 1e-12                  # no sample, the seam's, is different
        assert np.max(np.abs(got[:, 1] * 3.0 - 1.0)) < 1e-2


def test_dense_elastica_tangent_and_curvature_are_recovered():
    el, t, pts = _open_sample(400)
    s = chord_arclength(pts)
    got = local_frames(pts, s, np.arange(len(pts)), False, side=0)
    true_angle = el.tangent_angle(t)
    true_kappa = el.curvature(t)
    assert np.max(np.abs(np.angle(np.exp(1j * (got[:, 0] - true_angle))))) < 1e-5
    assert np.max(np.abs(got[:, 1] - true_kappa)) < 1e-2 * np.max(np.abs(true_kappa))
