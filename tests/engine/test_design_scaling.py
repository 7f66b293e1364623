"""The scaling law of §4 and the invariances the frames promise.

§4: if (Ψ*, λ₁*, λ₂*, l*) solves (6) for (K, L), then (Ψ*, λ₁*, λ₂*, c·l*)
solves it for (K/c, c·L): the curve is scaled by c.  Checked on the paper's
system retyped in the tests, and on two designs solved separately.
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine.design import design

from .test_design_systems import sys2_6

D = math.radians


@pytest.mark.parametrize("c", [0.1, 2.5, 40.0])
@pytest.mark.parametrize("m", [1, 10, 100])
def test_section4_scaling_law(c, m):
    K, L = 0.4, 21.0
    a = design((0, 0), D(135), (L, 0), D(-45), 32, kind="turn_limited", K=K, m=m, beta=1.0)
    assert a.converged
    # the law on the paper's system itself (retyped in test_design_systems): the scaled
    # solution solves (6) for (K/c, cL).  The engine uses the law (units.py), so this
    # independent evaluation is the check that the law is right.
    psi, mu = list(a.paper_angles), a.multipliers
    res = sys2_6(psi, mu["lambda1"], mu["lambda2"], c * a.link_length, c * L, 1.0, 1.0,
                 K / c, m)
    assert np.max(np.abs(res)) <= 1e-9 * max(1.0, c)
    b = design((0, 0), D(135), (c * L, 0), D(-45), 32, kind="turn_limited", K=K / c, m=m,
               beta=1.0)
    assert b.converged
    assert np.allclose(b.paper_angles, a.paper_angles, atol=1e-8)
    assert b.link_length == pytest.approx(c * a.link_length, rel=1e-9)
    assert np.allclose(b.points, c * a.points, atol=1e-8 * c * L)
    for k in ("lambda1", "lambda2"):
        assert b.multipliers[k] == pytest.approx(a.multipliers[k], rel=1e-7, abs=1e-9)
    # energy (5) is Σ[α C + β]·l, so it scales with l
    assert b.energy == pytest.approx(c * a.energy, rel=1e-9)


def test_scaling_law_fails_for_a_wrong_scaling():
    """The check above can fail: scaling K by c instead of 1/c breaks (6)."""
    a = design((0, 0), D(135), (21, 0), D(-45), 32, kind="turn_limited", K=0.4, m=10, beta=1.0)
    psi, mu = list(a.paper_angles), a.multipliers
    res = sys2_6(psi, mu["lambda1"], mu["lambda2"], 2 * a.link_length, 42.0, 1.0, 1.0,
                 0.4 * 2, 10)
    assert np.max(np.abs(res)) > 1e-3


@pytest.mark.parametrize("kind,kw", [
    ("classical", dict(beta=1.0)),
    ("turn_limited", dict(K=0.5, m=20, beta=1.0)),
    ("min_variation", dict(beta=1.0)),
    ("similarity", {}),
    ("similarity_turn_limited", dict(K=0.4, m=30)),
    ("similarity_min_variation", {}),
])
def test_rigid_motion_moves_the_design(kind, kw):
    """A design asked anywhere in the plane is the paper-frame design moved rigidly."""
    a = design((0, 0), D(100), (8, 0), D(-30), 20, kind=kind, **kw)
    phi, t = 0.7, np.array([3.0, -5.0])
    R = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    end = t + R @ np.array([8.0, 0.0])
    b = design(t, D(100) + phi, end, D(-30) + phi, 20, kind=kind, **kw)
    assert a.converged and b.converged
    assert np.allclose(b.points, t + a.points @ R.T, atol=1e-8)
    assert np.allclose(b.angles, a.angles + phi, atol=1e-10)
    assert b.energy == pytest.approx(a.energy, rel=1e-9)
    # multipliers live in the paper's frame, so a rigid motion leaves them alone
    for k in a.multipliers:
        assert b.multipliers[k] == pytest.approx(a.multipliers[k], rel=1e-7, abs=1e-9)
    assert np.allclose(b.frame.to_paper(b.points), a.frame.to_paper(a.points), atol=1e-8)


@pytest.mark.parametrize("kind", ["similarity", "similarity_turn_limited",
                                  "similarity_min_variation"])
def test_similarity_kinds_are_scale_invariant(kind):
    a = design((0, 0), D(90), (1, 0), D(-45), 16, kind=kind)
    b = design((0, 0), D(90), (37, 0), D(-45), 16, kind=kind)
    assert np.allclose(b.points, 37 * a.points, atol=1e-9 * 37)
    assert b.energy == pytest.approx(a.energy, rel=1e-12)
    # the paper's frame has l = 1 and the end at (Σ cos Ψ_i, 0)
    assert a.paper_link_length == 1.0
    assert a.link_length == pytest.approx(1.0 / np.cos(a.paper_angles).sum(), rel=1e-12)


def test_winding_is_kept():
    """Ψ_N = −180° and +180° are different designs (Fig. 3): angles are not reduced mod 2π."""
    a = design((0, 0), D(135), (10, 0), D(-180), 32, beta=1.0)
    b = design((0, 0), D(135), (10, 0), D(180), 32, beta=1.0)
    assert a.converged and b.converged
    assert np.sum(a.turns) == pytest.approx(D(-315))
    assert np.sum(b.turns) == pytest.approx(D(45))
    assert np.max(np.abs(a.points - b.points)) > 1.0


def test_coincident_ends_for_euclidean_kind():
    """L = 0 is a valid Euclidean problem (a closed loop) when β is given."""
    r = design((1, 1), D(90), (1, 1), D(90 - 360), 24, beta=1.0)
    assert r.converged, r.message
    assert tuple(r.points[-1]) == (1.0, 1.0)
    assert r.residual_norm <= 1e-9


@pytest.mark.parametrize("kind", ["classical", "turn_limited", "min_variation"])
def test_default_parameters_scale_with_the_span(kind):
    """The documented defaults (β = 100α/L², K = 6/L, β = 10⁴α/L⁴) give the same shape at any L."""
    a = design((0, 0), D(45), (10, 0), D(-135), 24, kind=kind)
    for span in (0.02, 250.0, 1e5):            # solved at unit span, see units.py
        b = design((0, 0), D(45), (span, 0), D(-135), 24, kind=kind)
        assert b.converged, (span, b.message)
        assert np.allclose(b.points, span / 10 * a.points, atol=1e-8 * span)
    # and at L = 10 they are the paper's α = β = 1 (K = 0.6)
    ref = design((0, 0), D(45), (10, 0), D(-135), 24, kind=kind, beta=1.0,
                 **({"K": 0.6} if kind == "turn_limited" else {}))
    assert np.allclose(ref.points, a.points, atol=1e-9)
