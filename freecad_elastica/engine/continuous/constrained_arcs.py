"""Lines and circular arcs that meet prescribed end conditions exactly.

The elastica family's closure contains the straight segment (k = 0) and the
circular arc (k → ∞, λ = 0 in (2.1)).  With end conditions a constrained
optimum can lie on that boundary — e.g. a nearly circular curve with fixed
ends and tangents, where the elastica fits improve without bound as
k → ∞.  So the fitter also offers these exact candidates:

* ends fixed: the one-parameter family of arcs through both end points,
  indexed by the angle α between the start tangent and the chord
  (α = 0 is the chord itself); the best α for the orthogonal L² distance is
  found by bounded scalar minimization.
* ends and start tangent fixed: the unique arc through both ends leaving the
  start at the given angle (a candidate when its end tangent also matches).
* both tangent directions fixed (ends free): the arc's shape is fixed by the
  start angle and the turning θ_B − θ_A, so its radius and position are a
  linear least-squares problem, alternated with foot-point pairing.

An arc with half-turn α over a chord c has swept angle 2α, length
|c|·α / sin α and curvature 2α / length (signed: α > 0 turns left).
"""

import math

import numpy as np
from scipy.optimize import minimize_scalar

from .circular_arc import CircularArc
from .elastica import Elastica
from .fit_projection import foot_parameters


def arc_through_ends(start, end, alpha):
    """The arc (or, for α = 0, the segment) from start to end leaving at chord angle + α."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    chord = end - start
    c = float(np.hypot(*chord))
    beta = math.atan2(chord[1], chord[0])
    if abs(alpha) < 1e-12:
        return Elastica.line(start, end)
    length = c * alpha / math.sin(alpha)
    return CircularArc.through(start, beta + alpha, 2.0 * alpha / length, length)


def _through_ends_objective(pts, weights, alpha):
    """Orthogonal ½Σw·d² of the arc through both end samples with chord angle α, in closed
    form: the end samples lie on it, every other sample's foot point is on its circle
    (the line through both ends for α → 0), so d_i = | |x_i − centre| − R |."""
    A, B = pts[0], pts[-1]
    chord = B - A
    c = math.hypot(chord[0], chord[1])
    beta = math.atan2(chord[1], chord[0])
    u = np.array([math.cos(beta), math.sin(beta)])
    rel = pts[1:-1] - A
    if abs(alpha) < 1e-9:           # the chord's line
        d = rel[:, 0] * (-u[1]) + rel[:, 1] * u[0]
    else:
        radius = c / (2.0 * math.sin(alpha))          # signed: α > 0 turns left
        start = beta + alpha
        centre = radius * np.array([-math.sin(start), math.cos(start)])
        d = np.hypot(rel[:, 0] - centre[0], rel[:, 1] - centre[1]) - abs(radius)
    return 0.5 * float(np.dot(weights[1:-1], d * d))


def best_arc_through_ends(pts, weights, tau0):
    """The arc through the first and last sample closest to the sample (orthogonal L²).

    ``tau0`` is not needed (the distances are closed form) and kept for the callers.
    """
    def f(alpha):
        return _through_ends_objective(pts, weights, alpha)

    res = minimize_scalar(f, bounds=(-3.0, 3.0), method="bounded",
                          options={"xatol": 1e-12, "maxiter": 200})
    return arc_through_ends(pts[0], pts[-1], float(res.x))


def arc_with_start_tangent(pts, start_angle):
    """The arc through both end samples leaving the first at ``start_angle``."""
    chord = pts[-1] - pts[0]
    beta = math.atan2(chord[1], chord[0])
    alpha = (start_angle - beta + math.pi) % (2.0 * math.pi) - math.pi
    if abs(abs(alpha) - math.pi) < 1e-9:
        return None
    return arc_through_ends(pts[0], pts[-1], alpha)


def arc_with_tangents(pts, weights, tau0, start_angle, turning, rounds=6):
    """The arc leaving at ``start_angle`` and turning by ``turning`` closest to the sample.

    γ(t) = b + S·R_φ·ζ_∞(ℓt) with ℓ = turning and φ fixed; for the samples'
    parameters t_i the best radius S and centre offset b are linear least
    squares; the t_i are then re-paired with foot points, a few rounds.
    """
    if abs(turning) < 1e-12:
        return Elastica.line(pts[0], pts[-1])
    phi = start_angle - (math.pi if turning < 0 else 0.0)
    X = pts[:, 0] + 1j * pts[:, 1]
    U = complex(math.cos(phi), math.sin(phi))
    tau = np.array(tau0, dtype=float)
    arc = None
    for _ in range(rounds):
        s = turning * tau
        Z = U * (np.sin(s) + 1j * (1.0 - np.cos(s)))
        W = weights.sum()
        Zc = Z - np.dot(weights, Z) / W
        Xc = X - np.dot(weights, X) / W
        S = float(np.real(np.dot(weights, Zc.conjugate() * Xc)) / np.dot(weights, np.abs(Zc) ** 2))
        if not S > 0:
            # no arc with these tangents faces the sample: the chord stands in (callers drop
            # a candidate that misses the asked tangents; they never expected None here)
            return arc if arc is not None else Elastica.line(pts[0], pts[-1])
        b = np.dot(weights, X - S * Z) / W
        arc = CircularArc(math.inf, 0.0, turning, S, phi, b.real, b.imag)
        tau = foot_parameters(arc, pts, tau, iterations=20)
        t0, t1 = tau[0], tau[-1]
        if not t1 > t0:
            break
    return arc
