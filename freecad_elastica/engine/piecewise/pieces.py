"""One piece of the chain as a function of its seven parameters (k, s0, ℓ, S, φ, x0, y0).

The joint fit varies the parameters of all pieces at once and needs, per
piece, the points, the end tangent angles and the curvatures with their
derivatives.  The analytic ``jacobian`` of ``Elastica`` is used for points;
tangent-angle and curvature derivatives use the Elastica's own
``tangent_angle_jacobian`` / ``curvature_jacobian`` when it has them and
central differences in the parameters otherwise (both are smooth in the
parameters, so central differences are accurate to ~1e-10 relative, ample
for constraint Jacobians; the constraint *values* are always exact).

A circular arc (k = ∞) keeps k fixed: only its six finite parameters vary.

Signed k.  ``Elastica`` takes k ≥ 0, so a straight piece (k = 0) sits on
the bound and can bend to one side only: a Newton step that needs the
other side is clipped and the joins stay open (the stadium's line-to-arc
joins were left 7e-4 apart, and a central difference at k = 0 built an
elastica with k < 0).  But ζ_k(s) = (2E(s, k) − s, 2k(1 − cn(s, k))) (2.3)
is even in k in its first and odd in its second component, so it extends
analytically to k < 0 as the mirror image M·ζ_|k|, M = diag(1, −1); and
M·ζ(s) = R_π·ζ(−s) (E odd, cn even in s).  Hence the signed parameters
(k < 0, s0, ℓ, S, φ, x0, y0) are the curve

    Elastica(−k, −s0, −ℓ, S, φ + π, x0, y0),

which ``rebuild`` returns, marked as mirrored so that ``params_of`` and
the Jacobians speak in the signed parameters (d/d(k, s0, ℓ) change sign).
The joint fit's k then moves freely through 0.
"""

import math

import numpy as np

NAMES = ("k", "s0", "ell", "S", "phi", "x0", "y0")


#: d(own parameters)/d(signed parameters) of a mirrored piece (see the module docstring)
MIRROR = np.array([-1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 1.0])


def _mirrored(piece):
    return bool(getattr(piece, "_signed_mirror", False))


def params_of(piece):
    """The seven (signed) parameters of ``piece``."""
    p = np.array([float(getattr(piece, n)) for n in NAMES])
    if _mirrored(piece):
        p = p * MIRROR
        p[4] -= math.pi
    return p


def rebuild(template, params):
    """The curve of ``template``'s class with the seven signed ``params``."""
    d = template.to_dict()
    values = [float(v) for v in params]
    arc = math.isinf(float(d["k"]))
    mirror = not arc and values[0] < 0.0
    if mirror:  # k < 0: the mirror image, an Elastica with k > 0 (module docstring)
        values = list(np.asarray(values) * MIRROR)
        values[4] += math.pi
    for name, value in zip(NAMES, values):
        if name in d and not (name == "k" and arc):
            d[name] = value
    piece = type(template).from_dict(d)
    if mirror:
        piece._signed_mirror = True
    return piece


def signed(piece, jac):
    """A Jacobian in ``piece``'s own parameters (last axis) → in its signed parameters."""
    return jac * MIRROR if _mirrored(piece) else jac


def free_mask(piece):
    """Which of the seven parameters the joint fit may move (k stays ∞ for arcs)."""
    p = params_of(piece)
    return np.isfinite(p)


def _central(func, template, params, mask, wrap=False):
    """Central-difference derivative of ``func(curve)`` (an array) w.r.t. the free params."""
    base = np.atleast_1d(func(rebuild(template, params)))
    jac = np.zeros((len(base), len(params)))
    for i in np.flatnonzero(mask):
        h = 1e-6 * max(1.0, abs(params[i]))
        up, dn = params.copy(), params.copy()
        up[i] += h
        dn[i] -= h
        diff = np.atleast_1d(func(rebuild(template, up))) - np.atleast_1d(func(rebuild(template, dn)))
        if wrap:
            diff = np.pi - np.mod(np.pi - diff, 2.0 * np.pi)
        jac[:, i] = diff / (2.0 * h)
    return base, jac


def angle_and_jac(piece, t, mask):
    """Tangent angles at ``t`` (array) and their (len(t), 7) parameter Jacobian."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if hasattr(piece, "tangent_angle_jacobian"):
        jac = signed(piece, np.asarray(piece.tangent_angle_jacobian(t),
                                       dtype=float).reshape(len(t), 7))
        if np.all(np.isfinite(jac[:, mask])):
            return np.atleast_1d(piece.tangent_angle(t)), np.where(mask, jac, 0.0)
    return _central(lambda c: c.tangent_angle(t), piece, params_of(piece), mask, wrap=True)


def curvature_and_jac(piece, t, mask):
    """Curvatures at ``t`` and their (len(t), 7) parameter Jacobian."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if hasattr(piece, "curvature_jacobian"):
        jac = signed(piece, np.asarray(piece.curvature_jacobian(t),
                                       dtype=float).reshape(len(t), 7))
        if np.all(np.isfinite(jac[:, mask])):
            return np.atleast_1d(piece.curvature(t)), np.where(mask, jac, 0.0)
    return _central(lambda c: c.curvature(t), piece, params_of(piece), mask)


def points_and_jac(piece, t, mask):
    """Points at ``t`` (n, 2) and the (n, 2, 7) Jacobian with fixed columns zeroed."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    jac = np.asarray(piece.jacobian(t), dtype=float)
    if not np.all(np.isfinite(jac[:, :, mask])):
        pts, j2 = _central(lambda c: c.points(t).ravel(), piece, params_of(piece), mask)
        return pts.reshape(-1, 2), j2.reshape(len(t), 2, 7)
    pts = piece.S * jac[:, :, 3] + np.array([piece.x0, piece.y0])  # see frame_and_jac
    return pts, np.where(mask, signed(piece, jac), 0.0)


def frame_and_jac(piece, t, mask):
    """Points, velocities and the point Jacobian from one ``jacobian`` call.

    For γ = S·R_φ·ζ(s0 + ℓt) + (x0, y0): ∂γ/∂S = R_φ·ζ, so γ = S·∂γ/∂S + (x0, y0),
    and ∂γ/∂s0 = S·R_φ·ζ'(s), so dγ/dt = ℓ·∂γ/∂s0.  Elliptic evaluations
    dominate the cost, and this saves two of every three.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    jac = np.asarray(piece.jacobian(t), dtype=float)
    if not np.all(np.isfinite(jac[:, :, mask])):
        pts, j2 = points_and_jac(piece, t, mask)
        return pts, np.asarray(piece.velocity(t), dtype=float).reshape(-1, 2), j2
    pts = piece.S * jac[:, :, 3] + np.array([piece.x0, piece.y0])
    vel = piece.ell * jac[:, :, 1]  # own parameters: dγ/dt does not depend on the sign chart
    return pts, vel, np.where(mask, signed(piece, jac), 0.0)


def length_and_grad(piece):
    """Piece length S·|ℓ| and its gradient in the seven parameters."""
    p = params_of(piece)
    g = np.zeros(7)
    g[2] = p[3] * math.copysign(1.0, p[2])
    g[3] = abs(p[2])
    return p[3] * abs(p[2]), g
