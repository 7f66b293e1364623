"""Exact straight-line and circular-arc fits, and the detector for λ ≈ 0.

Brander et al. §2.1: λ = 0 exactly when the curvature is constant, i.e. the
curve is a straight segment or a circular arc.  There (3.2) is singular (a
line) or gives λ = 0 (a circle), S = λ^(-1/2) is infinite and (3.8)
divides by zero, so the initializer detects these cases first and fits them
directly.

Both fits are least squares in the sense of §4, F = ½ Σ w_i |γ(τ_i) − x_i|²
with trapezoid weights w_i in arc length (``objective.Sample``), and both
curves are traversed from the first input point.

* ``fit_line``: γ(τ) = p + τ·d with the chord parameters τ_i = s_i/L is
  linear in (p, d), so F is minimized exactly by one weighted regression
  (on a straight sample chord fractions are exact arc fractions).  Returned as the k = 0
  elastica (ζ_0(s) = (s, 0)) with s₀ = 0, ℓ = 1, S = |d|.
* ``fit_circle_arc``: the circle minimizes ½ Σ w_i (|x_i − c| − r)², the
  §4 objective after parameter correction (each sample matched to its foot
  point); Gauss–Newton from the algebraic (Kåsa) circle, which is already
  exact on exact arcs.  The arc runs from the foot point of the first
  sample to that of the last.  Decision: F with the chord parameters τ_i
  themselves is *not* used for the arc, because on nonuniformly sampled
  exact arcs chord fractions differ from arc fractions by O(h²), so its
  minimizer is not the input arc (measured 3e-5 relative at 150 samples);
  the fitter's own parameter correction settles that last step.
"""

import math

import numpy as np

from .elastica import Elastica
from .circular_arc import CircularArc
from ..errors import ElasticaError
from ..inputs import clean_points
from ..objective import Sample

#: relative distance (of L) below which a sample counts as exactly straight / circular
EXACT_RTOL = 1e-9
#: Gauss–Newton steps of the circle fit at most
ARC_STEPS = 8


def fit_line(points):
    """The straight segment minimizing F of §4, as the k = 0 ``Elastica``."""
    pts = clean_points(points)
    return line_from_sample(Sample.from_points(pts))


def line_from_sample(sample):
    """``fit_line`` on an ``objective.Sample`` (no clean-up)."""
    w = np.sqrt(sample.weights)
    A = np.stack([np.ones_like(sample.tau), sample.tau], axis=1) * w[:, None]
    coef = np.linalg.lstsq(A, sample.points * w[:, None], rcond=None)[0]
    p, d = coef[0], coef[1]
    speed = float(np.hypot(*d))
    if not speed > 0:
        raise ElasticaError("the least-squares line has zero length")
    return Elastica(0.0, 0.0, 1.0, speed, math.atan2(d[1], d[0]), p[0], p[1])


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


def _radial_F(centre, radius, sample):
    return _radial(centre, radius, sample)[0]


def _radial(centre, radius, sample):
    """(F, x − c, |x − c|) of the circle (c, r): F = ½ Σ w (|x − c| − r)²."""
    rel = sample.points - centre
    dist = np.hypot(rel[:, 0], rel[:, 1])
    rho = dist - radius
    return 0.5 * float(np.dot(sample.weights, rho * rho)), rel, dist


def _geometric_circle(sample):
    """Minimize ½ Σ w (|x − c| − r)² by Gauss–Newton from Kåsa's circle (descents only)."""
    start = _kasa(sample)
    if start is None:
        return None
    centre, radius = start
    w = np.sqrt(sample.weights)
    F, rel, dist = _radial(centre, radius, sample)
    J = np.empty((len(dist), 3))
    for _ in range(ARC_STEPS):
        # (the residuals and distances of the accepted circle are those of its F)
        np.divide(rel, dist[:, None], out=J[:, :2])
        np.negative(J[:, :2], out=J[:, :2])
        J[:, 2] = -1.0
        J *= w[:, None]
        step = np.linalg.lstsq(J, -(dist - radius) * w, rcond=None)[0]
        c2, r2 = centre + step[:2], radius + step[2]
        if r2 > 0:
            F2, rel2, dist2 = _radial(c2, r2, sample)
        else:
            F2 = math.inf
        if not F2 < F:
            break
        gain = F - F2
        centre, radius, F, rel, dist = c2, r2, F2, rel2, dist2
        if gain <= 1e-15 * max(F, 1e-300):
            break
    return centre, radius


def fit_circle_arc(points):
    """The least-squares circular arc through ``points``, as a ``CircularArc``.

    Raises ``ElasticaError`` when the sample is straight (no finite circle).
    """
    pts = clean_points(points)
    arc = arc_from_sample(Sample.from_points(pts))
    if arc is None:
        raise ElasticaError("the points are collinear: no circular arc fits them; use fit_line")
    return arc


def arc_from_sample(sample):
    """``fit_circle_arc`` on an ``objective.Sample``; None when straight."""
    if _straightness(sample) <= EXACT_RTOL * sample.length:
        return None
    circle = _geometric_circle(sample)
    if circle is None or not circle[1] < 1e12 * sample.length:
        return None
    centre, radius = circle
    rel = sample.points - centre
    psi = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    omega = float(psi[-1] - psi[0])
    if omega == 0.0:
        return None
    side = math.copysign(1.0, omega)
    p0 = centre + radius * np.array([math.cos(psi[0]), math.sin(psi[0])])
    return CircularArc.through(p0, psi[0] + side * 0.5 * math.pi, side / radius,
                               radius * abs(omega))


def detect_degenerate(sample):
    """The exact line or arc through ``sample``, or None when it is neither.

    "Exact" means every sample lies within ``EXACT_RTOL``·L of the fitted
    line or full circle (distance to the curve, not matched by parameter,
    so nonuniform sampling does not matter).  Lines are tried first: a
    straight sample has no finite circle.
    """
    tol = EXACT_RTOL * sample.length
    if _straightness(sample) <= tol:
        return line_from_sample(sample)
    kasa = _kasa(sample)
    # Kåsa's algebraic circle is exact on exact arcs: far from it means no arc
    if kasa is None or np.max(np.abs(np.hypot(*(sample.points - kasa[0]).T) - kasa[1])) > 1e3 * tol:
        return None
    arc = arc_from_sample(sample)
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
