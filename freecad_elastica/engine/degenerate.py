"""Exact straight-line and circular-arc fits, and the detector for λ ≈ 0.

Brander et al. §2.1: λ = 0 exactly when the curvature is constant, i.e. the
curve is a straight segment or a circular arc.  There (3.2) is singular (a
line) or gives λ = 0 (a circle), S = λ^(-1/2) is infinite and (3.8)
divides by zero, so the initializer detects these cases first and fits them
directly.

Both fits are least squares in the sense of §4: they minimize
F = ½ Σ w_i |γ(τ_i) − x_i|² with the sample's chord parameters τ_i = s_i/L
and trapezoid weights w_i (``objective.Sample``), γ traversed from the first
input point.

* ``fit_line``: γ(τ) = p + τ·d is linear in (p, d), so F is minimized
  exactly by one weighted linear regression.  Returned as the k = 0
  elastica (ζ_0(s) = (s, 0)) with s₀ = 0, ℓ = 1, S = |d|.
* ``fit_circle_arc``: γ(τ) = c + r(cos(ψ₀ + ωτ), sin(ψ₀ + ωτ)).  Start
  from the algebraic (Kåsa) circle through the sample, which is exact on
  exact arcs, fit ψ₀ + ωτ to the unwrapped polar angles, then take
  Gauss–Newton steps on F (accepted only when F decreases).
"""

import dataclasses
import math

import numpy as np

from .elastica import Elastica
from .circular_arc import CircularArc
from .errors import ElasticaError
from .inputs import clean_points
from .objective import Sample

#: relative distance (of L) below which a sample counts as exactly straight / circular
EXACT_RTOL = 1e-9
#: Gauss–Newton steps of the arc fit
ARC_STEPS = 8


def fit_line(points):
    """The straight segment minimizing F of §4, as the k = 0 ``Elastica``."""
    pts = clean_points(points)
    return _line_from_sample(Sample.from_points(pts))


def _line_from_sample(sample):
    w = np.sqrt(sample.weights)
    A = np.stack([np.ones_like(sample.tau), sample.tau], axis=1) * w[:, None]
    coef = np.linalg.lstsq(A, sample.points * w[:, None], rcond=None)[0]
    p, d = coef[0], coef[1]
    speed = float(np.hypot(*d))
    if not speed > 0:
        raise ElasticaError("the least-squares line has zero length")
    return Elastica(0.0, 0.0, 1.0, speed, math.atan2(d[1], d[0]), p[0], p[1])


@dataclasses.dataclass
class _ArcParams:
    centre: np.ndarray
    radius: float
    psi0: float
    omega: float

    def points(self, tau):
        ang = self.psi0 + self.omega * tau
        return self.centre + self.radius * np.stack([np.cos(ang), np.sin(ang)], axis=1)


def _kasa(sample):
    """Algebraic circle: minimize Σ w (x² + y² + Dx + Ey + F)²; None when straight."""
    x, y = sample.points.T
    w = np.sqrt(sample.weights)
    A = np.stack([x, y, np.ones_like(x)], axis=1) * w[:, None]
    b = -(x * x + y * y) * w
    (D, E, F), *_ = np.linalg.lstsq(A, b, rcond=None)
    r2 = 0.25 * (D * D + E * E) - F
    if not np.isfinite(r2) or r2 <= 0:
        return None
    return np.array([-0.5 * D, -0.5 * E]), math.sqrt(r2)


def _arc_start(sample):
    kasa = _kasa(sample)
    if kasa is None:
        return None
    centre, radius = kasa
    rel = sample.points - centre
    psi = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    w = np.sqrt(sample.weights)
    A = np.stack([np.ones_like(sample.tau), sample.tau], axis=1) * w[:, None]
    psi0, omega = np.linalg.lstsq(A, psi * w, rcond=None)[0]
    return _ArcParams(centre, radius, float(psi0), float(omega))


def _arc_F(arc, sample):
    d = arc.points(sample.tau) - sample.points
    return 0.5 * float(np.dot(sample.weights, np.einsum("ij,ij->i", d, d)))


def _gauss_newton(arc, sample):
    """Refine (c, r, ψ₀, ω) on F by plain Gauss–Newton, keeping only descents."""
    w = np.sqrt(sample.weights)
    F = _arc_F(arc, sample)
    for _ in range(ARC_STEPS):
        ang = arc.psi0 + arc.omega * sample.tau
        cs, sn = np.cos(ang), np.sin(ang)
        res = (arc.points(sample.tau) - sample.points) * w[:, None]
        J = np.zeros((len(ang), 2, 5))
        J[:, 0, 0] = 1.0
        J[:, 1, 1] = 1.0
        J[:, :, 2] = np.stack([cs, sn], axis=1)
        J[:, :, 3] = arc.radius * np.stack([-sn, cs], axis=1)
        J[:, :, 4] = J[:, :, 3] * sample.tau[:, None]
        J *= w[:, None, None]
        step = np.linalg.lstsq(J.reshape(-1, 5), -res.reshape(-1), rcond=None)[0]
        trial = _ArcParams(arc.centre + step[:2], arc.radius + step[2],
                           arc.psi0 + step[3], arc.omega + step[4])
        if not trial.radius > 0:
            break
        Ft = _arc_F(trial, sample)
        if not Ft < F:
            break
        improved = F - Ft
        arc, F = trial, Ft
        if improved <= 1e-15 * max(F, 1e-300):
            break
    return arc


def fit_circle_arc(points):
    """The circular arc minimizing F of §4, as a ``CircularArc``.

    Raises ``ElasticaError`` when the sample is straight (no finite circle).
    """
    pts = clean_points(points)
    arc = _arc_from_sample(Sample.from_points(pts))
    if arc is None:
        raise ElasticaError("the points are collinear: no circular arc fits them; use fit_line")
    return arc


def _arc_from_sample(sample):
    start = _arc_start(sample)
    if start is None or not start.radius < 1e12 * sample.length:
        return None
    arc = _gauss_newton(start, sample)
    if arc.omega == 0.0:
        return None
    p0 = arc.points(np.zeros(1))[0]
    side = math.copysign(1.0, arc.omega)
    start_angle = arc.psi0 + side * 0.5 * math.pi
    return CircularArc.through(p0, start_angle, side / arc.radius, arc.radius * abs(arc.omega))


def max_distance(curve, sample):
    """Largest distance |γ(τ_i) − x_i| over the sample (matched by parameter)."""
    return float(np.max(np.hypot(*(curve.points(sample.tau) - sample.points).T)))


def detect_degenerate(sample):
    """The exact line or arc through ``sample``, or None when it is neither.

    "Exact" means every sample lies within ``EXACT_RTOL``·L of the fitted
    line or full circle (distance to the curve, not matched by parameter,
    so nonuniform sampling does not matter).  Lines are tried first: a
    straight sample has no finite circle.
    """
    tol = EXACT_RTOL * sample.length
    if _straightness(sample) <= tol:
        return _line_from_sample(sample)
    arc = _arc_from_sample(sample)
    if arc is not None and _circle_gap(arc, sample) <= tol:
        return arc
    return None


def _straightness(sample):
    """Largest distance of a sample from the principal axis of the sample."""
    centred = sample.points - sample.points.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    return float(np.max(np.abs(centred @ vt[1])))


def _circle_gap(arc, sample):
    """Largest distance of a sample from the full circle of ``arc`` (not parameter matched)."""
    centre = arc.points(np.array([0.0]))[0] - arc.S * _unit_normal_start(arc)
    return float(np.max(np.abs(np.hypot(*(sample.points - centre).T) - arc.S)))


def _unit_normal_start(arc):
    # γ(t) = S R_φ ζ_∞(s0 + ℓt): the centre is γ − S R_φ (sin s, −cos s) at any s
    s = arc.s0
    v = np.array([math.sin(s), -math.cos(s)])
    c, sn = math.cos(arc.phi), math.sin(arc.phi)
    return np.array([c * v[0] - sn * v[1], sn * v[0] + c * v[1]])
