"""Signed k in the joint fit: k < 0 is the mirror image, so a straight piece can bend either way.

The joint fit once kept k ≥ 0; a straight piece (k = 0) then sat on the
bound and could bend to one side only (stadium joins left open, central
differences building k < 0).  Checked here against an independent
construction (reflecting the |k| curve by hand) and by finite differences.
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine.continuous.elastica import Elastica
from freecad_elastica.engine.piecewise import pieces as pc
from freecad_elastica.engine.piecewise.blade import BladeLimits
from freecad_elastica.engine.piecewise.joint_fit import Ends, joint_fit

T = np.linspace(0.0, 1.0, 41)
TEMPLATE = Elastica(0.5, 0.2, 1.0, 2.0, 0.3, 1.0, 2.0)


def point_polyline(p, poly):
    """Distance of each point of ``p`` to the polygon ``poly``."""
    a, d = poly[:-1], np.diff(poly, axis=0)
    t = np.clip(np.einsum("pij,ij->pi", p[:, None, :] - a[None], d) / np.einsum("ij,ij->i", d, d),
                0.0, 1.0)
    foot = a[None] + t[..., None] * d[None]
    return np.min(np.hypot(*(p[:, None, :] - foot).transpose(2, 0, 1)), axis=1)


def by_hand(k, s0, ell, S, phi, x0, y0):
    """S·R_φ·M·ζ_|k|(s0 + ℓt) + (x0, y0), M = diag(1, −1): the reflection done explicitly."""
    base = np.asarray(Elastica(abs(k), s0, ell, 1.0, 0.0).points(T)) * [1.0, -1.0 if k < 0 else 1.0]
    c, s = math.cos(phi), math.sin(phi)
    return S * base @ np.array([[c, s], [-s, c]]) + [x0, y0]


@pytest.mark.parametrize("k", [-1.4, -0.6, -1e-7, 0.0, 0.6])
def test_signed_parameters_are_the_mirror_image(k):
    x = np.array([k, 0.4, 1.3, 2.0, 0.3, 1.0, 2.0])
    piece = pc.rebuild(TEMPLATE, x)
    assert piece.k >= 0.0  # always a valid Elastica
    assert np.allclose(piece.points(T), by_hand(*x), atol=1e-12)
    assert np.allclose(pc.params_of(piece), x, atol=1e-15)


@pytest.mark.parametrize("k", [-0.6, -1e-8, 0.0, 1e-8, 0.6])
def test_jacobians_in_signed_parameters_match_differences(k):
    x = np.array([k, 0.4, 1.3, 2.0, 0.3, 1.0, 2.0])
    piece = pc.rebuild(TEMPLATE, x)
    mask = np.ones(7, dtype=bool)
    _, jp = pc.points_and_jac(piece, T, mask)
    _, ja = pc.angle_and_jac(piece, T, mask)
    _, jk = pc.curvature_and_jac(piece, T, mask)
    h = 1e-6
    for i in range(7):
        up, dn = x.copy(), x.copy()
        up[i] += h
        dn[i] -= h
        pu, pd = by_hand(*up), by_hand(*dn)  # independent of pieces.rebuild
        assert np.allclose((pu - pd) / (2 * h), jp[:, :, i], atol=1e-6)
        cu, cd = pc.rebuild(TEMPLATE, up), pc.rebuild(TEMPLATE, dn)
        da = np.remainder(cu.tangent_angle(T) - cd.tangent_angle(T) + math.pi, 2 * math.pi) - math.pi
        assert np.allclose(da / (2 * h), ja[:, i], atol=1e-5)
        assert np.allclose((cu.curvature(T) - cd.curvature(T)) / (2 * h), jk[:, i], atol=1e-5)


def test_a_straight_template_bends_to_either_side():
    # data on an elastica bending either way, from a line template with k = 0, s0 = 0,
    # where k > 0 bends counter-clockwise only: the clockwise case needs k < 0
    for sign in (1.0, -1.0):
        target = by_hand(sign * 0.3, 0.1, 0.8, 1.0, 0.2, 0.0, 0.0)
        line = Elastica.line(target[0], target[-1])
        out = joint_fit([line], target, closed=False, continuity="G0",
                        ends=Ends(target[0].copy(), None, target[-1].copy(), None),
                        limits=BladeLimits(), scale=1e-3)
        piece = out.pieces[0]
        dense = np.asarray(piece.points(np.linspace(0.0, 1.0, 2001)))
        # (with k >= 0 the clockwise case stayed a line, 0.04 away; the sagitta is 0.04)
        assert np.max(point_polyline(target, dense)) < 1e-4
        assert np.all(np.sign(piece.curvature(T)) == sign)
