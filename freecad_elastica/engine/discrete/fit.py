"""``fit_discrete``: the best discrete elastica for an ordered sample, by (4.1) and NLopt SLSQP.

Pipeline:

1. equal-chord resampling to N points (:mod:`.resample`; default N = the number of input
   points, so an equal-link polyline is fitted vertex by vertex as it is);
2. the §4.2 initializer (:mod:`.initializer`), run on the resampled polyline;
3. SLSQP (the shared :func:`..slsqp.minimize`) over the shape (ω, q, k) alone, the
   similarity (x0, y0, h, φ) projected out exactly (:mod:`.varpro`), from a few starts: the
   initializer's and the initializer re-run with the modulus pinned on both sides of k = 1
   and further out; the best feasible end point wins.

Everything runs in a frame centred on the resampled polyline and scaled to unit length.
Reported numbers (decisions): ``objective`` F = h·ℒ (ℒ of (4.1)), so that
``R4`` = √(2F/L³) is comparable with Brander's R4 of the continuous fit; distances are
vertex to vertex, ‖ζₙ − γₙ‖, against the resampled input; ``gradient_norm`` is ‖∇F‖ over
the seven parameters (free fit) or the reduced gradient projected on the tangent space of
the active constraints (constrained fits); tangents are compared with the input's end
tangents estimated by :func:`..sampled_geometry.estimate_geometry`.
"""

import math

import numpy as np

from ..errors import ElasticaError
from ..inputs import clean_points
from ..results import FitResult
from ..sampled_geometry import estimate_geometry
from ..slsqp import minimize
from .initializer import discrete_initial_guess, discrete_objective
from .model import DiscreteElastica
from .resample import resample_equal_chords
from .varpro import Reduced

#: moduli of the extra starts (the initializer re-run with k pinned)
EXTRA_K = (0.5, 0.85, 0.97, 1.03, 1.3, 3.0)
#: SLSQP runs from the best this many starts (by reduced objective)
RUNS = 4
#: shape bounds (ω, q, k): loose, only to keep SLSQP away from meaningless regions
LOWER = np.array([-20.0, -1e4, 0.0])
UPPER = np.array([20.0, 1e4, 1e3])
#: tolerance on the tangent constraints (radians) given to NLopt
EQ_TOL = 1e-10
MAX_EVAL = 600
#: ℒ (unit-length frame) at which the fit is exact to rounding
EXACT = 1e-26


def fit_discrete(points, N=None, *, fix_endpoints=False, fix_tangents=False):
    """Fit a :class:`DiscreteElastica` of N vertices to ``points``; returns a :class:`FitResult`.

    ``fix_endpoints`` makes the first and last vertices the input's end points;
    ``fix_tangents`` makes the end tangents θ₀, θ_{N−1} those of the input.
    """
    pts = clean_points(points)
    G, _ = resample_equal_chords(pts, N)
    N = len(G)
    centre = G.mean(axis=0)
    L = float(np.hypot(*np.diff(G, axis=0).T).sum())
    Gn = ((G - centre) / L) @ np.array([1.0, 1j])
    tau0 = dtau = 0.0
    if fix_tangents:
        theta = estimate_geometry(pts).theta
        tau0, dtau = float(theta[0]), float(theta[-1] - theta[0])
    mode = {(False, False): "free", (True, False): "endpoints",
            (False, True): "tangents", (True, True): "both"}[(bool(fix_endpoints),
                                                              bool(fix_tangents))]
    red = Reduced(Gn, mode, tau0, dtau)
    init = discrete_initial_guess(G)
    starts = _starts(G, init)
    runs, evaluations = [], 0
    for s in starts[:RUNS]:
        out = minimize(red.objective, s, eq=red.constraints if red.n_eq else None,
                       n_eq=red.n_eq, lower=LOWER, upper=UPPER, eq_tol=EQ_TOL,
                       max_eval=MAX_EVAL)
        evaluations += out.evaluations
        if np.isfinite(out.f):
            runs.append(out)
            if out.f <= EXACT and out.constraint_violation <= 100 * EQ_TOL:
                break  # an exact fit (to rounding): no other start can do better
    feasible = [r for r in runs if r.constraint_violation <= 100 * EQ_TOL]
    if not (feasible or runs):
        raise ElasticaError("the discrete fit found no usable elastica for this input")
    best = min(feasible or runs, key=lambda r: r.f)
    return _result(best, red, G, centre, L, init, evaluations, fix_endpoints, fix_tangents,
                   tau0, dtau)


def _starts(G, init):
    """Shapes to start from, best reduced-objective first among the extras."""
    shapes = [(init.omega, init.q, init.k)]
    for k in EXTRA_K:
        try:
            extra = discrete_initial_guess(G, k_override=k)
        except ElasticaError:
            continue
        shapes.append((extra.omega, extra.q, extra.k))
    shapes = [np.clip(np.array(s, dtype=float), LOWER, UPPER) for s in shapes]
    # keep the initializer's own start first; order the rest by the free reduced objective
    probe = Reduced(((G - G.mean(axis=0)) / 1.0) @ np.array([1.0, 1j]), "free")
    rest = sorted(shapes[1:], key=lambda s: _safe_value(probe, s))
    return [shapes[0]] + rest


def _safe_value(red, s):
    try:
        v = red.objective(s)[0]
    except (ElasticaError, FloatingPointError, ValueError, ZeroDivisionError):
        return math.inf
    return v if math.isfinite(v) else math.inf


def _result(best, red, G, centre, L, init, evaluations, fix_endpoints, fix_tangents,
            tau0, dtau):
    s = best.x
    a, b, _, _ = red.solve(s, derivatives=False)
    unit = DiscreteElastica.from_similarity(a, b, s[0], s[1], s[2])
    el = DiscreteElastica(centre[0] + L * unit.x0, centre[1] + L * unit.y0, L * unit.h,
                          unit.phi, unit.z / L, unit.q, unit.k)
    N = len(G)
    pts = el.points(N)
    d = np.hypot(*(pts - G).T)
    F = discrete_objective(pts, G, el.h)
    length = (N - 1) * el.h
    cres = {}
    theta = el.theta(N)
    if fix_endpoints:
        cres["start_point"] = float(d[0])
        cres["end_point"] = float(d[-1])
    if fix_tangents:
        cres["start_tangent"] = float(abs(_wrap(theta[0] - tau0)))
        cres["end_tangent"] = float(abs(_wrap(theta[-1] - tau0 - dtau)))
    violation = max(cres.values()) if cres else 0.0
    gnorm = _gradient_norm(el, G, red, s)
    converged = bool(best.converged and (violation <= 1e-8 * max(L, 1.0)))
    return FitResult(
        elastica=el, points=pts, R4=math.sqrt(max(2.0 * F, 0.0) / length ** 3), objective=F,
        max_distance=float(d.max()), rms_distance=float(math.sqrt(np.mean(d ** 2))),
        iterations=best.iterations, evaluations=evaluations, gradient_norm=gnorm,
        converged=converged, message=best.message, constraint_violation=float(violation),
        constraint_residuals=cres, residuals=dict(init.residuals), start=init.elastica,
        model="discrete", length=length, fix_endpoints=bool(fix_endpoints),
        fix_tangents=bool(fix_tangents))


def _wrap(x):
    return (x + math.pi) % (2.0 * math.pi) - math.pi


def _gradient_norm(el, G, red, s):
    """‖∇F‖ (7 parameters, input units) for a free fit; projected reduced gradient otherwise."""
    N = len(G)
    if red.mode == "free":
        r = el.points(N) - G
        grad = el.h * np.einsum("ni,nij->j", r, el.jacobian(N))
        return float(np.linalg.norm(grad))
    _, g = red.objective(s)
    if red.n_eq:
        _, J = red.constraints(s)
        q, _ = np.linalg.qr(J.T)
        g = g - q @ (q.T @ g)
    return float(np.linalg.norm(g))
