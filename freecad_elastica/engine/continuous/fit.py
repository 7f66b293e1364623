"""``fit``: the elastica closest to a sampled planar curve (Brander et al. §4).

Pipeline: the sample is checked (:func:`~..inputs.clean_points`) and
normalized to unit chord length around its centroid (the fit is similarity
invariant); the affine initializer (§3–4, :func:`~.initializer.initial_guess`)
gives its candidate starts and the arc-length, tangent and turning estimates;
a scan of shape space against a table built once per process
(:mod:`.fit_starts`) adds starts for other basins (the problem is
non-convex, Fig. 1).  Every start is ranked by one evaluation of the
reduced objective; the best ``N_SOLVE`` race through a few steps of
Levenberg–Marquardt on the variable-projection problem in (k, s0, ℓ), and
the best ``N_CONTINUE`` unfinished ones run on to their minima; the
best of those (within ``GEOMETRIC_RATIO``) go on to the geometric stage —
Levenberg–Marquardt on all seven parameters with every sample paired with
its foot point, end conditions as constraints — and NLopt SLSQP, started
from that answer, produces the reported fit (:mod:`.fit_stages`).  The exact
line and circular arc compete too; the smallest foot-point objective that
meets the asked end conditions wins.  A warm refit (``start=``) runs the
geometric stage from ``start`` alone and falls back to the cold pipeline
only when that local solve fails.
"""

import dataclasses
import operator

import numpy as np

from .constrained_arcs import arc_with_start_tangent, arc_with_tangents, best_arc_through_ends
from .elastica import Elastica
from .fit_foot import feet
from .fit_projection import foot_parameters
from .fit_reduced import wrap_angle
from .fit_stages import (K_MAX, NormalizedProblem, finish, geometric_lm, geometric_solve,
                         reduced_solve, to_geometric)
from .fit_starts import shape_scan
from .initializer import initial_guess
from ..errors import ElasticaError
from ..guard import public
from ..scaling import rescale_fit
from ..inputs import angle_pair, clean_points, flag
from ..sampled_geometry import dense_geometry, estimate_geometry
from ..objective import r4
from ..results import FitResult
from ..robust import rejecting_outliers

#: scanned shapes taken into the ranking (best turning profiles first)
N_SCAN = 12
#: starts solved by the reduced stage (best by one evaluation of the objective)
N_SOLVE = 8
#: evaluations each ranked start gets before the race is judged, and how many of the
#: unfinished ones then run to the end (:func:`_probe_and_continue`).  On the 96 Bézier
#: cases of bench/fit_bench.py and bench/global_check.py (60, 200, 1000 samples) 6 starts
#: with 3 or 4 probe evaluations still reach every answer and 5 miss two; 8 keep a margin
PROBE_EVAL = 3
N_CONTINUE = 2
#: reduced solutions within this factor of the best go on to the geometric stage (at most 2)
GEOMETRIC_RATIO = 1.3
N_GEOMETRIC = 2
#: above this many samples the initializer and the geometry run on an even subset
GEOMETRY_SAMPLES = 20000
_NO_GEOMETRY = object()
#: evaluations per local solve unless ``max_iter`` says otherwise
DEFAULT_EVAL = 40
#: the largest evaluation budget ``max_iter`` may ask for
MAX_EVAL_LIMIT = 100000


def _mode(fix_endpoints, fix_tangents):
    if fix_endpoints and fix_tangents:
        return "ends+tangents"
    return "ends" if fix_endpoints else ("tangents" if fix_tangents else "free")


def _distinct(qs):
    """Drop repeated shape parameters (the initializer's variants often coincide)."""
    kept = []
    for q in qs:
        q = np.asarray(q, dtype=float)
        if kept:
            K = np.array(kept)
            if np.min(np.max(np.abs(q - K) / (1.0 + np.abs(K)), axis=1)) <= 1e-3:
                continue
        kept.append(q)
    return kept


def _guess_starts(guess):
    """Shape parameters of the initializer's candidates, and its exact line/arc candidates."""
    qs, degenerate = [], []
    for cand in [guess.elastica] + list(getattr(guess, "candidates", [])):
        if cand.kind in ("arc", "line"):
            degenerate.append(cand)
        if cand.kind != "arc" and np.isfinite(cand.k):
            qs.append(np.array([cand.k, cand.s0, cand.ell]))
    return qs, degenerate


def ranked_starts(problem, guess, keep=N_SOLVE):
    """The ``keep`` best distinct starts q = (k, s0, ℓ) by one evaluation of the reduced F each.

    Candidates: the initializer's, and the ``N_SCAN`` best turning profiles
    of the shape-space table.  Ranked on the reduced problem of the same
    mode (held ends fix (a, b); tangent conditions are not enforced in a
    ranking evaluation, only the ends).
    """
    qs, _ = _guess_starts(guess)
    qs.extend(shape_scan(problem.tau0, problem.geom.theta - problem.geom.theta[0], keep=N_SCAN))
    red = problem.screening()
    scored = []
    for q in _distinct(qs):
        f = red.value(q)
        if np.isfinite(f):
            scored.append((f, q))
    problem.evaluations += red.evaluations
    scored.sort(key=operator.itemgetter(0))
    return [q for _, q in scored[:keep]], red


def _probe_and_continue(problem, starts, red, max_eval):
    """Reduced solves from the ranked starts, raced: every start gets ``PROBE_EVAL``
    evaluations (abandoned early when clearly worse than another's F, or on reaching a
    minimum already found); the ``N_CONTINUE`` best unfinished probes then run to the end.
    Returns [(F, q)] of the finished solves and [(violation, F, q)] of infeasible ones.

    A start's F after a few Levenberg–Marquardt steps ranks it far better than
    its F at the start, and a start crawling down a long valley no longer
    spends the whole budget before a better basin is looked at.
    """
    solved, infeasible, open_probes = [], [], []
    best_f = np.inf

    def keep(out):
        """Take a finished solve; True when it is a usable minimum."""
        nonlocal best_f
        if not np.isfinite(out.f) or abs(out.x[0]) > K_MAX or red.elastica(out.x) is None:
            return False
        if red.n_eq and out.violation > 1e-8:
            infeasible.append((out.violation, out.f, out.x))
            return False
        solved.append((out.f, out.x))
        best_f = min(best_f, out.f)
        return True

    probe = min(PROBE_EVAL, max_eval)
    for q in starts:
        out, _ = reduced_solve(problem, q, max_eval=probe, best_f=best_f, red=red,
                               found=[x for _, x in solved])
        if out.converged or out.message.startswith("abandoned") or probe >= max_eval:
            keep(out)
        elif np.isfinite(out.f):
            open_probes.append(out)
            best_f = min(best_f, out.f)       # its minimum lies below its F now
    open_probes.sort(key=operator.attrgetter("f"))
    usable = 0
    for out in open_probes:
        # a probe that ends in the circle's valley (k > K_MAX, covered by the exact arc)
        # does not count: the next one is continued instead
        if usable >= N_CONTINUE:
            break
        done, _ = reduced_solve(problem, out.x, max_eval=max_eval - probe,
                                best_f=min((f for f, _ in solved), default=np.inf), red=red,
                                found=[x for _, x in solved])
        usable += keep(done)
    return solved, infeasible


def _cold(problem, guess, max_eval):
    """Reduced solves from the ranked starts, the geometric stage on the best few."""
    starts, _ = ranked_starts(problem, guess, N_SOLVE)
    red = problem.screening()
    solved, infeasible = _probe_and_continue(problem, starts, red, max_eval)
    solved.sort(key=operator.itemgetter(0))
    if not solved and infeasible:
        # no start reached the asked end conditions in the reduced stage: the geometric
        # stage (constraints by null-space steps, then SLSQP) starts from the nearest
        infeasible.sort(key=operator.itemgetter(0))
        solved = [(f, q) for _, f, q in infeasible[:N_GEOMETRIC]]
    candidates = []
    taken = []
    for f, q in solved:
        if f > GEOMETRIC_RATIO * solved[0][0] and taken or len(taken) >= N_GEOMETRIC:
            break
        if any(abs(f - g) <= 1e-9 * g for g in taken):
            continue                     # the same minimum reached from another start
        taken.append(f)
        red.fun(q)                       # (a, b) at q for the full Elastica
        start = to_geometric(problem, red, q)
        # a second basin is abandoned once it is clearly above the first one's answer
        best = min((c[0].f for c in candidates), default=np.inf)
        done = (geometric_lm(problem, *start, max_eval=max_eval, best_f=best)
                if start is not None else None)
        if done is not None:
            candidates.append(done)
    if not candidates:
        return []
    # SLSQP confirms the best LM answer only
    lm, fp = min(candidates, key=lambda item: item[0].f)
    done = finish(problem, lm, fp, max_eval=max_eval)
    return [done] if done is not None else []


def finish_start(problem, red, q, max_eval):
    """The geometric stage from a reduced solution q: (outcome, FootProblem, curve, LM outcome).

    Shared with the exhaustive multi-start check (tests, bench/global_check.py),
    so that both measure the same local solver.
    """
    red.fun(q)                           # (a, b) at q for the full Elastica
    start = to_geometric(problem, red, q)
    if start is None:
        return None
    return geometric_solve(problem, *start, max_eval=max_eval)


def make_problem(pts, mode, tangents=None):
    """The initializer's guess and the normalized problem built on its geometry.

    Above ``GEOMETRY_SAMPLES`` samples the initializer (and with it the
    geometry estimate) runs on an even subset and the dense geometry is
    interpolated from it (:func:`~..sampled_geometry.dense_geometry`): the
    cost stays linear in the number of samples.
    """
    n = len(pts)
    if n <= GEOMETRY_SAMPLES:
        guess = initial_guess(pts)
        return NormalizedProblem(pts, mode, tangents, geometry=guess.geometry), guess
    index = np.unique(np.round(np.linspace(0, n - 1, GEOMETRY_SAMPLES)).astype(int))
    guess = initial_guess(pts[index])
    problem = NormalizedProblem(pts, mode, tangents, geometry=_NO_GEOMETRY)
    subset = guess.geometry
    if subset is None:            # an exact line or arc: chord length is exact there
        subset = estimate_geometry(problem.P[index])
    else:                         # the initializer's frame: the subset's centroid and chord length
        sub_scale = float(np.hypot(*np.diff(pts[index], axis=0).T).sum())
        subset = dataclasses.replace(subset, s=subset.s * (sub_scale / problem.scale))
    problem.set_geometry(dense_geometry(problem.P, index, subset))
    return problem, guess


def _warm(problem, start, max_eval, polish=True):
    """The geometric stage from the given Elastica alone (None when it cannot start)."""
    el = problem.to_normalized(start)
    fp = problem.foot(problem.tau0)
    p = el.params
    if not problem.mode.startswith("ends"):
        t_ends = feet(el, problem.P[[0, -1]], np.array([0.0, 1.0]))
        t0, t1 = float(t_ends[0]), float(t_ends[1])
        if not (np.isfinite(t0) and np.isfinite(t1) and t1 != t0):
            return None
        # re-cut so that the end samples' foot points are t = 0 and 1 (fit_projection.recut)
        p = np.array([el.k, el.s0 + el.ell * t0, el.ell * (t1 - t0), el.S, el.phi, el.x0, el.y0])
    return geometric_solve(problem, fp, p, max_eval=max_eval, polish=polish)


def _check_max_iter(max_iter):
    if max_iter is None:
        return None
    ok = False
    if not isinstance(max_iter, bool) and isinstance(max_iter, (int, np.integer, float, np.floating)):
        try:
            ok = float(max_iter).is_integer() and 1 <= max_iter <= MAX_EVAL_LIMIT
        except (OverflowError, ValueError):      # an int too large for a float, NaN
            ok = False
    if not ok:
        raise ElasticaError("max_iter must be a whole number from 1 to %d (or None), got %r"
                            % (MAX_EVAL_LIMIT, max_iter))
    return int(max_iter)


@public("fit", rescale=rescale_fit, fix_endpoints=flag, fix_tangents=flag, tangents=angle_pair)
@rejecting_outliers
def fit(points, *, fix_endpoints=False, fix_tangents=False, start=None, max_iter=None,
        tangents=None):
    """Fit one elastica segment to an ordered planar sample.

    ``points``: (n, 2) array-like, any spacing.  ``fix_endpoints``: the
    elastica passes through the first and last point.  ``fix_tangents``:
    its end tangent directions equal the input's (estimated from the
    sample, or ``tangents=(angle_start, angle_end)`` in radians).
    ``start``: an :class:`Elastica` to continue from (a warm refit: a local
    solve from it, the cold pipeline only if that fails).  ``max_iter``:
    evaluation limit per local solve.  Returns a :class:`~.results.FitResult`;
    ``R4`` and the distances are measured with each sample paired to its
    foot point on the fitted curve; ``constraint_violation`` is the largest
    of the asked end residuals, endpoint distances divided by the curve
    length and tangent angle errors in radians.
    """
    pts = clean_points(points)
    mode = _mode(fix_endpoints, fix_tangents)
    max_eval = _check_max_iter(max_iter)
    if start is not None and not isinstance(start, Elastica):
        raise ElasticaError("start must be an Elastica")
    tangents = _check_tangents(tangents)
    if start is not None and start.kind != "arc":
        result = _warm_fit(pts, mode, tangents, start, max_eval or DEFAULT_EVAL)
        if result is not None:
            return result
    problem, guess = make_problem(pts, mode, tangents)
    _, degenerate = _guess_starts(guess)
    if tangents is None:
        _exact_tangents_of_degenerate(problem, pts, degenerate)
    candidates = []
    for out, fp, curve, _ in _cold(problem, guess, max_eval or DEFAULT_EVAL):
        candidates.append((problem.to_user(curve), out, out.iterations, fp.tau))
    for curve in degenerate + _constrained_degenerate(problem, pts, mode):
        candidates.append((curve, None, 0, None))
    if not candidates:
        raise ElasticaError("no elastica could be fitted to these points")
    init = start if start is not None else guess.elastica
    return _choose(problem, pts, candidates, dict(guess.residuals), init, mode)


def _warm_fit(pts, mode, tangents, start, max_eval):
    """The warm refit's result, or None when its local solve does not converge on the
    asked end conditions (then the cold pipeline runs).

    No initializer and no full geometry estimate: chord-length weights and
    the end tangents of :func:`~..sampled_geometry.chord_geometry`, the
    whole turns counted on ``start``.
    """
    problem = _warm_problem(pts, mode, tangents, start)
    warm = _warm(problem, start, max_eval)
    if warm is None or not (warm[0].converged and warm[0].constraint_violation <= 1e-9):
        return None
    out, fp, curve, lm = warm
    R4_start = r4(lm.f_start * problem.scale ** 3, problem.geom.length * problem.scale) \
        if np.isfinite(lm.f_start) else np.nan
    return _choose(problem, pts, [(problem.to_user(curve), out, out.iterations, fp.tau)],
                   {"R4": R4_start}, start, mode)


def _warm_problem(pts, mode, tangents, start):
    turning = float(np.diff(start.tangent_angle(np.array([0.0, 1.0])))[0])
    return NormalizedProblem(pts, mode, tangents, warm_turning=turning)


def warm_curve(pts, mode, tangents, start, max_eval=DEFAULT_EVAL):
    """The local solve of a warm refit alone, for callers that judge the curve themselves
    (the piecewise search's span verdicts): no polish where Levenberg–Marquardt stalls, no
    cold fallback, no scoring.  The Elastica in the input's frame, or None when the solve
    does not meet the asked end conditions (``mode`` as in :func:`_mode`; ``pts`` clean).
    """
    problem = _warm_problem(pts, mode, tangents, start)
    warm = _warm(problem, start, max_eval, polish=False)
    if warm is None or not warm[0].constraint_violation <= 1e-9:
        return None
    return problem.to_user(warm[2])


def _check_tangents(tangents):
    if tangents is None:
        return None
    try:
        ta, tb = (float(v) for v in tangents)
    except (TypeError, ValueError):
        raise ElasticaError("tangents must be two angles in radians (start, end), got %r"
                            % (tangents,)) from None
    if not (np.isfinite(ta) and np.isfinite(tb)):
        raise ElasticaError("tangents must be finite angles in radians, got %r" % (tangents,))
    return ta, tb


def _exact_tangents_of_degenerate(problem, pts, degenerate):
    """Take the end tangents from an exact line/arc when the samples lie on one.

    The tangents estimated from samples carry an error (~1e-8 rad on an exact
    arc), which would make the exact arc miss a 1e-9 rad tangent constraint
    and leave an elastica 1e-3 mm away as the answer.  When a degenerate
    candidate passes through every sample (to 1e-10·L), its tangents *are*
    the input curve's.
    """
    L = problem.geom.length * problem.scale
    for curve in degenerate:
        tau = foot_parameters(curve, pts, problem.tau0, iterations=30)
        if np.hypot(*(curve.points(tau) - pts).T).max() <= 1e-10 * L:
            th = curve.tangent_angle(np.array([0.0, 1.0]))
            problem.theta_a, problem.theta_b = float(th[0]), float(th[1])
            problem.turning = problem.theta_b - problem.theta_a
            return


def _constrained_degenerate(problem, pts, mode):
    """Exact lines/arcs meeting the end conditions (see :mod:`.constrained_arcs`); their
    parameters are searched on the screening subset, their scores come from all samples."""
    index = problem.screening_index()
    pts = pts[index]
    w = problem.screening_weights() * problem.scale
    if mode == "tangents":
        return [arc_with_tangents(pts, w, problem.tau0[index], problem.theta_a, problem.turning)]
    if not mode.startswith("ends"):
        return []
    out = [best_arc_through_ends(pts, w, problem.tau0[index])]
    if "tangents" in mode:
        arc = arc_with_start_tangent(pts, problem.theta_a)
        if arc is not None:
            out.append(arc)
    return out


def _end_residuals(problem, curve, pts, mode):
    """The asked end conditions' residuals: relative endpoint distances, angles (rad)."""
    res = {}
    L = curve.length
    if mode.startswith("ends"):
        ends = curve.points(np.array([0.0, 1.0]))
        res["start_point"] = float(np.hypot(*(ends[0] - pts[0])) / L)
        res["end_point"] = float(np.hypot(*(ends[1] - pts[-1])) / L)
    if "tangents" in mode:
        th = curve.tangent_angle(np.array([0.0, 1.0]))
        res["start_tangent"] = float(abs(wrap_angle(th[0] - problem.theta_a)))
        res["end_tangent"] = float(abs(wrap_angle(th[1] - problem.theta_b)))
    return res


def _choose(problem, pts, candidates, residuals, init_curve, mode):
    """Score every candidate by the orthogonal objective; build the FitResult."""
    w = problem.weights * problem.scale
    scored = []
    for curve, out, iters, tau in candidates:
        # a fitted candidate comes with its converged feet (one Newton step polishes them
        # in the input's frame); an exact line or arc starts from the chord parameters
        tau = (foot_parameters(curve, pts, problem.tau0, iterations=30) if tau is None
               else foot_parameters(curve, pts, tau, iterations=1))
        if mode.startswith("ends"):
            tau[0], tau[-1] = 0.0, 1.0
        foot = curve.points(tau)
        d = foot - pts
        dist = np.hypot(*d.T)
        F = 0.5 * float(np.dot(w, dist ** 2))
        cons = _end_residuals(problem, curve, pts, mode)
        viol = max(cons.values()) if cons else 0.0
        if out is None and viol > 1e-9:
            continue  # an exact line/arc that cannot meet the asked end conditions
        scored.append((F, curve, out, iters, tau, foot, dist, cons, viol))
    if not scored:
        raise ElasticaError("no curve meeting the asked end conditions was found")
    scored.sort(key=lambda item: item[0])
    F, curve, out, iters, tau, foot, dist, cons, viol = scored[0]
    L = float(problem.geom.length * problem.scale)
    if out is None:
        converged, message, evals, gnorm = True, "exact %s" % curve.kind, 0, 0.0
    else:
        converged = bool(out.converged and viol <= 1e-8)
        message = out.message
        evals = problem.evaluations
        gnorm = _gradient_norm(problem, curve, tau)
    residuals = dict(residuals)
    return FitResult(
        # the canonical parameters trace the same points (to rounding): the feet stand
        elastica=curve.canonical(), points=foot, R4=r4(F, L), objective=F,
        max_distance=float(dist.max()), rms_distance=float(np.sqrt(np.dot(w, dist ** 2) / L)),
        iterations=int(iters), evaluations=int(evals), gradient_norm=gnorm,
        converged=converged, message=message, constraint_violation=float(viol),
        constraint_residuals=cons, residuals=residuals, start=init_curve,
        model="continuous", length=L, fix_endpoints=mode.startswith("ends"),
        fix_tangents="tangents" in mode)


def _gradient_norm(problem, curve, tau):
    """‖∇F‖ of the reduced problem, projected on the constraints' tangent space."""
    el = problem.to_normalized(curve)
    red = problem.reduced(tau)
    q = np.array([el.k, el.s0, el.ell])
    _, g = red.fun(q)
    if red.n_eq:
        _, J = red.eq(q)
        g = g - J.T @ np.linalg.lstsq(J @ J.T, J @ g, rcond=None)[0]
    return float(np.linalg.norm(g) * problem.scale ** 3)
