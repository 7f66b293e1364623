"""``fit_discrete``: the best discrete elastica for an ordered sample, by (4.1) and NLopt SLSQP.

Pipeline:

1. equal-chord resampling to N points (:mod:`.resample`; default N = the number of input
   points, so an equal-link polyline is fitted vertex by vertex as it is);
2. the §4.2 initializer (:mod:`.initializer`), run on the resampled polyline;
3. SLSQP (the shared :func:`..slsqp.minimize`) over the shape (ω, q, k) alone, the
   similarity (x0, y0, h, φ) projected out exactly (:mod:`.varpro`), in the well-scaled
   variables of :mod:`.chart` (with fixed tangents the total turning is eliminated there,
   and the explicit constraint is tried as well).  Starts: the initializer's shape, the
   initializer re-run with k pinned just below and above 1, and the turning scan of
   :mod:`.starts`.  Each start
   gets a short polish (``POLISH_EVAL`` evaluations); the best ``RUNS`` are run to
   convergence and the best feasible end point wins.

Everything runs in a frame centred on the resampled polyline and scaled to unit length.
Reported numbers (decisions): ``objective`` F = h·ℒ (ℒ of (4.1), h and L = (N−1)·h those
of the resampled input, reported as ``length``), so that ``R4`` = √(2F/L³) is comparable with Brander's R4 (it pairs vertex n with the n-th
resampled point, as Brander's F pairs by arc length, where the continuous fit's R4 uses
foot points and so comes out a little lower); ``max_distance`` and ``rms_distance`` are
those of the input samples to their foot points on the fitted polyline, as the continuous
fit measures them; ``gradient_norm`` is ‖∇F‖ (h held) over
the seven parameters (free fit) or the reduced gradient projected on the tangent space of
the active constraints (constrained fits); tangents are compared with the input's end
tangents estimated by :func:`..sampled_geometry.estimate_geometry`; ``iterations`` is the
shared wrapper's count (improvements of the best feasible point) summed over the polish and
the full runs that led to the result, ``evaluations`` counts every objective evaluation of
every start.
"""

import math

import numpy as np

from ..errors import ElasticaError
from ..guard import public
from ..scaling import rescale_fit
from ..inputs import MIN_POINTS, angle_pair, clean_points, flag, whole_in
from ..results import FitResult
from ..sampled_geometry import estimate_geometry
from .chart import Chart, TurningEliminated, run
from .initializer import discrete_initial_guess, discrete_objective
from .model import DiscreteElastica
from .resample import resample_equal_chords
from .starts import turning_scan
from .varpro import Reduced

#: moduli of the extra starts (the initializer re-run with k pinned)
EXTRA_K = (0.97, 1.03)
#: full SLSQP runs from the best this many polished starts
RUNS = 2
#: fresh SLSQP runs allowed when a full run ends unconverged
RESTARTS = 2
#: evaluations of the short polish given to every start
POLISH_EVAL = 60
#: shapes kept from the turning scan
SCAN_KEEP = 6
#: tolerance on the tangent constraints (radians) given to NLopt
EQ_TOL = 1e-12
MAX_EVAL = 600
#: the most vertices a discrete fit takes (N, or the samples when N is not given)
MAX_N = 2000
#: SLSQP's stopping tolerances (relative change of ℒ, of the variables)
FTOL_REL = 1e-13
XTOL_REL = 1e-10
#: ℒ in the unit-length frame at which a fit is exact to rounding
EXACT = 1e-26


@public("fit_discrete", rescale=rescale_fit, N=whole_in(MIN_POINTS, MAX_N, True, False),
        fix_endpoints=flag, fix_tangents=flag, tangents=angle_pair)
def fit_discrete(points, N=None, *, fix_endpoints=False, fix_tangents=False, tangents=None):
    """Fit a :class:`DiscreteElastica` of N vertices to ``points``; returns a :class:`FitResult`.

    ``fix_endpoints`` makes the first and last vertices the input's end points;
    ``fix_tangents`` makes the end tangents θ₀, θ_{N−1} those of the input (estimated from
    the sample, or ``tangents=(angle_start, angle_end)`` in radians, keeping the sample's
    number of whole turns — as the continuous ``fit``).  ``constraint_residuals`` holds the
    asked end conditions' errors, as in the continuous fit: end point distances divided by
    the curve length, tangent angle errors in radians.

    Bounds: N is at most ``MAX_N`` (2000); without N a sample of more than ``MAX_N``
    points is resampled to ``MAX_N`` vertices (the cost grows with N, not the samples).
    """
    pts = clean_points(points)
    if N is None and len(pts) > MAX_N:
        N = MAX_N
    if N is not None and (isinstance(N, bool) or not isinstance(N, (int, np.integer))
                          or N < MIN_POINTS):
        raise ElasticaError("the number of vertices N must be an integer >= %d, got %r"
                            % (MIN_POINTS, N))
    G, _ = resample_equal_chords(pts, N)
    N = len(G)
    centre = G.mean(axis=0)
    L = float(np.hypot(*np.diff(G, axis=0).T).sum())
    Gn = ((G - centre) / L) @ np.array([1.0, 1j])
    tau0 = dtau = 0.0
    if fix_tangents:
        theta = estimate_geometry(pts).theta
        tau0, tau1 = float(theta[0]), float(theta[-1])
        if tangents is not None:
            ta, tb = (float(v) for v in tangents)
            tau1 = tb + 2 * math.pi * round((tau1 - tb - (tau0 - ta)) / (2 * math.pi))
            tau0 = ta
        dtau = tau1 - tau0
    mode = {(False, False): "free", (True, False): "endpoints",
            (False, True): "tangents", (True, True): "both"}[(bool(fix_endpoints),
                                                              bool(fix_tangents))]
    red = Reduced(Gn, mode, tau0, dtau)
    init = discrete_initial_guess(G)
    # with fixed tangents both formulations run: eliminating the turning wins near circles
    # and lines, the explicit constraint on inflectional curves (where ℓ = 0 can solve it)
    problems = [TurningEliminated(red), Chart(red)] if fix_tangents else [Chart(red)]
    runs, evaluations = _search(problems, _starts(G, init))
    runs = [r for r in runs if np.isfinite(r.f)]
    if not runs:
        raise ElasticaError("the discrete fit found no usable elastica for this input")
    best = min(runs, key=_rank)
    if not best.converged:
        # a converged run within 0.1 % of ℒ (0.05 % of R4) is the more trustworthy report: the
        # unconverged one typically gains that by using the constraint tolerance
        alike = [r for r in runs if r.converged and _rank(r)[0] == _rank(best)[0]
                 and r.f <= best.f * (1.0 + 1e-3) + 1e-300]
        best = min(alike, key=_rank) if alike else best
    result = _result(best, red, G, centre, L, init, evaluations, fix_endpoints, fix_tangents,
                     tau0, dtau)
    foot = polyline_distances(pts, result.points)
    result.max_distance = float(foot.max())
    result.rms_distance = float(math.sqrt(np.mean(foot ** 2)))
    return result


def _search(problems, starts):
    """Polish every start briefly, then run the best ``RUNS`` to convergence.

    Returns the end points of the full runs and the number of evaluations spent.
    """
    evaluations = 0
    polished = []
    for problem in problems:
        for shape in starts:
            y0 = problem.x_of(shape)
            if y0 is None:
                continue  # the fixed turning cannot be met near this start
            out = _run(problem, y0, POLISH_EVAL)
            if out is None:
                continue
            evaluations += out.evaluations
            polished.append((out, problem))
            if out.f <= EXACT and not _rank(out)[0]:
                break  # the input is a discrete elastica (to rounding): nothing can beat it
    polished.sort(key=lambda pair: _rank(pair[0]))
    runs = []
    for out, problem in polished[:RUNS]:
        # restarts renew SLSQP's quasi-Newton model, alternating the formulations: the
        # explicit constraint can creep along a flat valley that the elimination crosses
        order = problems[problems.index(problem):] + problems[:problems.index(problem)]
        chain = out.iterations  # iterations along the way to this run's end point
        for attempt in range(RESTARTS + 1):
            current = order[attempt % len(order)]
            y0 = current.x_of(out.x)
            full = None if y0 is None else _run(current, y0, MAX_EVAL)
            if full is None:
                continue
            evaluations += full.evaluations
            if _rank(full) <= _rank(out):
                chain += full.iterations
                out = full
            if out.converged:
                break
        out.iterations = chain
        runs.append(out)
    return runs, evaluations


def _starts(G, init):
    """The initializer's shape, the initializer with k pinned, and the turning scan's."""
    shapes = [(init.omega, init.q, init.k)]
    for k in EXTRA_K:
        try:
            extra = discrete_initial_guess(G, k_override=k)
        except ElasticaError:
            continue
        shapes.append((extra.omega, extra.q, extra.k))
    links = np.diff(G, axis=0)
    psi = np.unwrap(np.arctan2(links[:, 1], links[:, 0]))
    shapes.extend(turning_scan(psi, keep=SCAN_KEEP))
    return [np.array(s, dtype=float) for s in shapes]


def _run(problem, y0, max_eval):
    return run(problem, y0, max_eval=max_eval, eq_tol=EQ_TOL, ftol_rel=FTOL_REL,
               xtol_rel=XTOL_REL)


def _rank(out):
    """Feasible before infeasible, then by ℒ."""
    f = out.f if np.isfinite(out.f) else math.inf
    return (out.constraint_violation > 100 * EQ_TOL, f)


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
    # F and R4 are normalized by the *input's* link length and length (Brander's L), so they
    # are functions of the target polyline and ℒ alone
    length = L
    F = discrete_objective(pts, G, L / (N - 1))
    cres = {}
    theta = el.theta(N)
    if fix_endpoints:
        cres["start_point"] = float(d[0] / length)
        cres["end_point"] = float(d[-1] / length)
    if fix_tangents:
        cres["start_tangent"] = float(abs(_wrap(theta[0] - tau0)))
        cres["end_tangent"] = float(abs(_wrap(theta[-1] - tau0 - dtau)))
    violation = max(cres.values()) if cres else 0.0
    gnorm = _gradient_norm(el, G, red, s)
    converged = bool(best.converged and violation <= 1e-8)
    return FitResult(
        elastica=el, points=pts, R4=math.sqrt(max(2.0 * F, 0.0) / length ** 3), objective=F,
        max_distance=float(d.max()), rms_distance=float(math.sqrt(np.mean(d ** 2))),
        iterations=best.iterations, evaluations=evaluations, gradient_norm=gnorm,
        converged=converged, message=best.message, constraint_violation=float(violation),
        constraint_residuals=cres, residuals=dict(init.residuals), start=init.elastica,
        model="discrete", length=length, fix_endpoints=bool(fix_endpoints),
        fix_tangents=bool(fix_tangents))


def polyline_distances(points, poly, chunk=256):
    """Distance of each of ``points`` to its foot point on the polyline ``poly``.

    Exact, in O(n log N) for large inputs: the nearest vertex at distance u
    bounds the foot distance, so both ends of the nearest segment lie within
    u + (longest link) of the point; when the 8 nearest vertices (a k-d tree)
    reach beyond that radius, the segments at those vertices hold the answer.
    Rows where they do not, and small inputs, take every segment.
    """
    points = np.asarray(points, dtype=float)
    if len(points) * len(poly) <= 1_000_000 or len(poly) <= 8:
        return _distances_to_segments(points, poly, chunk)
    from scipy.spatial import cKDTree
    links = np.hypot(*np.diff(poly, axis=0).T)
    dist, idx = cKDTree(poly).query(points, k=8)
    complete = dist[:, -1] > dist[:, 0] + links.max()
    n_seg = len(poly) - 1
    seg = np.clip(np.concatenate([idx - 1, idx], axis=1), 0, n_seg - 1)      # (n, 16)
    a, d = poly[seg], poly[seg + 1] - poly[seg]                              # (n, 16, 2)
    rel = points[:, None, :] - a
    dd = np.maximum(np.einsum("nij,nij->ni", d, d), 1e-300)
    t = np.clip(np.einsum("nij,nij->ni", rel, d) / dd, 0.0, 1.0)
    gap = rel - t[:, :, None] * d
    out = np.sqrt(np.min(np.einsum("nij,nij->ni", gap, gap), axis=1))
    if not complete.all():
        out[~complete] = _distances_to_segments(points[~complete], poly, chunk)
    return out


def _distances_to_segments(points, poly, chunk=256):
    """:func:`polyline_distances` against every segment (O(n·N))."""
    a, d = poly[:-1], np.diff(poly, axis=0)
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    out = np.empty(len(points))
    for i in range(0, len(points), chunk):
        p = points[i:i + chunk, None, :]
        t = np.clip(np.einsum("pij,ij->pi", p - a, d) / dd, 0.0, 1.0)
        gap = a + t[:, :, None] * d - p
        out[i:i + chunk] = np.sqrt(np.min(np.einsum("pij,pij->pi", gap, gap), axis=1))
    return out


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
