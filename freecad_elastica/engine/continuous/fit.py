"""``fit``: the elastica closest to a sampled planar curve (Brander et al. §4).

Pipeline (each step documented in its module):

1. :func:`~.inputs.clean_points` rejects bad input; the sample is moved and
   scaled to unit length (the fit is similarity invariant; this keeps the
   numbers O(1)).
2. :func:`~.sampled_geometry.estimate_geometry` gives arc length, end
   tangents and the total turning.
3. Starts: the affine initializer (§3–4, :func:`~.initializer.initial_guess`)
   with its alternative branches, plus a scan of the shape space
   (:mod:`.fit_starts`) — the problem is non-convex (Fig. 1).
4. Each start is solved by NLopt SLSQP on the reduced problem in
   (k, s0, ℓ) (:mod:`.fit_reduced`: S, φ, x0, y0 eliminated by variable
   projection; analytic gradient; end conditions as linear eliminations or
   equality constraints).
5. The best starts are refined with parameter correction
   (:mod:`.fit_projection`): the objective becomes the orthogonal distance,
   minimized over all seven parameters (:mod:`.fit_polish`), then once more
   in the intrinsic chart of :mod:`.fit_chart` (curvature data and midpoint
   frame), where the flat valleys of nearly straight input are straight.
6. The exact line and circular arc (λ = 0) compete as well; the smallest
   objective that meets the asked constraints wins.
"""

import math

import numpy as np

from .elastica import Elastica
from ..errors import ElasticaError
from .constrained_arcs import arc_with_start_tangent, arc_with_tangents, best_arc_through_ends
from .fit_polish import polish
from .fit_projection import foot_parameters, recut
from .fit_reduced import ReducedProblem, wrap_angle
from .fit_starts import shape_scan
from .initializer import initial_guess
from ..inputs import clean_points
from ..objective import r4
from ..results import FitResult
from ..sampled_geometry import estimate_geometry
from ..slsqp import minimize

K_MAX = 30.0
ELL_MAX = 400.0
#: evaluations per local SLSQP solve unless ``max_iter`` says otherwise
DEFAULT_MAX_EVAL = 400
#: largest change of log k, s0 or log|ℓ| in one screening solve
SCREEN_STEP = 2.0
#: shapes taken from the shape-space scan, and how many of them (best F) are screened
N_SCAN = 30
N_SCAN_PROFILE = 6
N_SCAN_KEPT = 6
#: evaluations of each start's screening solve (the best few are then refined)
SCREEN_EVAL = 40
#: how many of the best screened solutions get the parameter-correction refinement
N_REFINE = 3
#: outer parameter-correction rounds at most
N_PROJECTION = 2
#: a screened start is refined only if its objective is within this factor of the best's
REFINE_RATIO = 2.0
#: evaluations of each parameter-correction round after the first (warm starts)
ROUND_EVAL = 150


def _mode(fix_endpoints, fix_tangents):
    if fix_endpoints and fix_tangents:
        return "ends+tangents"
    return "ends" if fix_endpoints else ("tangents" if fix_tangents else "free")


class _Problem:
    """The normalized sample and what every local solve needs."""

    def __init__(self, pts, mode, tangents):
        self.centre = pts.mean(axis=0)
        chord = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        self.scale = chord
        self.P = (pts - self.centre) / chord
        self.geom = estimate_geometry(self.P)
        self.weights = self.geom.weights
        self.tau0 = self.geom.s / self.geom.length
        theta = self.geom.theta
        self.theta_a, self.theta_b = float(theta[0]), float(theta[-1])
        if tangents is not None:
            ta, tb = (float(v) for v in tangents)
            # keep the measured number of whole turns, take the given directions
            self.theta_a = ta
            self.theta_b = tb + 2 * np.pi * np.round((self.theta_b - tb - (self.theta_a - ta))
                                                     / (2 * np.pi))
        self.turning = self.theta_b - self.theta_a
        self.mode = mode
        self.evaluations = 0

    def reduced(self, tau):
        return ReducedProblem(self.P, self.weights, tau, self.mode,
                              theta_a=self.theta_a, turning=self.turning)

    def to_user(self, el):
        """An Elastica of the normalized frame mapped back to the input's frame."""
        p = el.to_dict()
        p["S"] = p["S"] * self.scale
        p["x0"] = p["x0"] * self.scale + self.centre[0]
        p["y0"] = p["y0"] * self.scale + self.centre[1]
        return type(el).from_dict(p)

    def to_normalized(self, el):
        p = el.to_dict()
        p["S"] = p["S"] / self.scale
        p["x0"] = (p["x0"] - self.centre[0]) / self.scale
        p["y0"] = (p["y0"] - self.centre[1]) / self.scale
        return type(el).from_dict(p)


def _preconditioner(red, q):
    """M with Mᵀ H M ≈ I for the Gauss–Newton Hessian H at q (symmetric inverse root).

    SLSQP's quasi-Newton model starts from the identity; in y with
    q = q0 + M·y the reduced problem is close to that, so SLSQP needs a few
    dozen evaluations instead of hundreds in the long curved valleys of the
    elastica family (and its steps are well scaled in k, s0 and ℓ alike).
    """
    H = red.gauss_newton_hessian(q)
    if not np.all(np.isfinite(H)):
        return np.eye(len(q))
    vals, vecs = np.linalg.eigh(0.5 * (H + H.T))
    top = max(float(vals.max()), 1e-300)
    vals = np.maximum(vals, 1e-10 * top)
    return (vecs / np.sqrt(vals)) @ vecs.T


def _restore(red, q, M, iterations=40):
    """Move q onto the constraint set by Gauss–Newton steps of least norm (in the M metric).

    SLSQP from an infeasible start was seen to stall on the constraints
    (ends + tangents leave a one-dimensional feasible set in (k, s0, ℓ));
    starting it on the set avoids that.
    """
    for _ in range(iterations):
        c, J = red.eq(q)
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(J))):
            break
        if np.max(np.abs(c)) < 1e-14:
            break
        Jm = J @ M
        with np.errstate(all="ignore"):
            dy = -Jm.T @ np.linalg.lstsq(Jm @ Jm.T, c, rcond=None)[0]
        norm = np.linalg.norm(dy)
        if not np.isfinite(norm):
            break
        if norm > 0.5:  # trust region in the preconditioned metric
            dy *= 0.5 / norm
        q = q + M @ dy
    return q


class _LogChart:
    """Coordinates z = (log k, s0, log|ℓ|) for the shape parameters (sign of ℓ kept).

    The elastica family bends towards the circle along k·ℓ ≈ const
    (k → ∞, ℓ → 0) and towards the line along k → 0; in logarithms those
    valleys are nearly straight, which is what SLSQP's quasi-Newton model
    can follow.  Starts with k ≤ 1e-6 (lines) keep the linear chart.
    """

    def __init__(self, q):
        self.sign = 1.0 if q[2] >= 0 else -1.0
        self.log_k = q[0] > 1e-6

    def to_z(self, q):
        k = math.log(q[0]) if self.log_k else q[0]
        return np.array([k, q[1], math.log(abs(q[2]))])

    def to_q(self, z):
        # clipped exponents: SLSQP's trial steps may be wild; the objective stays finite
        k = math.exp(min(z[0], 8.0)) if self.log_k else z[0]
        return np.array([k, z[1], self.sign * math.exp(min(max(z[2], -40.0), 8.0))])

    def dq_dz(self, q):
        return np.array([q[0] if self.log_k else 1.0, 1.0, q[2]])


def _local(problem, q, tau, max_eval, max_step=None):
    """One SLSQP solve of the reduced problem from q with fixed parameters tau.

    Solved in the log chart (:class:`_LogChart`), preconditioned by the
    Gauss–Newton Hessian there.  No bounds are needed: k stays positive in
    the chart (a linear-chart start may pass through 0, see
    :func:`.fit_reduced.signed_zeta_partials`) and ℓ keeps its sign.
    """
    red = problem.reduced(tau)
    chart = _LogChart(q)
    q = np.asarray(q, dtype=float)
    z_fun = _ChartProblem(red, chart)
    z0 = chart.to_z(q)
    M = _preconditioner(z_fun, z0)
    if red.n_eq:
        z0 = _restore(z_fun, z0, M)
        M = _preconditioner(z_fun, z0)

    def fun(y):
        f, g = z_fun.fun(z0 + M @ y)
        return f, M.T @ g

    def eq(y):
        c, J = z_fun.eq(z0 + M @ y)
        return c, J @ M

    # screening solves get a trust box: log k, s0 and log|ℓ| change by at most
    # max_step (short SLSQP runs otherwise fly off to k → ∞ or ℓ → 0 from starts
    # that lie in a good basin); refinement runs are free
    box = np.inf if max_step is None else max_step / max(float(np.abs(M).sum(axis=1).max()), 1e-300)
    out = minimize(fun, np.zeros(3), eq=eq if red.n_eq else None, n_eq=red.n_eq,
                   lower=np.full(3, -box) if max_step else None,
                   upper=np.full(3, box) if max_step else None,
                   max_eval=max_eval, eq_tol=1e-12, feas_tol=1e-9, xtol_rel=0.0,
                   ftol_rel=1e-14, ftol_abs=1e-30)
    out.x = chart.to_q(z0 + M @ out.x)
    problem.evaluations += red.evaluations
    return out, red


class _ChartProblem:
    """The reduced problem seen in chart coordinates z (chain rule through dq/dz)."""

    def __init__(self, red, chart):
        self.red, self.chart = red, chart

    def fun(self, z):
        q = self.chart.to_q(z)
        f, g = self.red.fun(q)
        return f, g * self.chart.dq_dz(q)

    def eq(self, z):
        q = self.chart.to_q(z)
        c, J = self.red.eq(q)
        return c, J * self.chart.dq_dz(q)[None, :]

    def gauss_newton_hessian(self, z):
        q = self.chart.to_q(z)
        d = self.chart.dq_dz(q)
        return self.red.gauss_newton_hessian(q) * np.outer(d, d)


def _refine(problem, q, max_eval, give_up_above=np.inf):
    """Parameter-correction rounds from a first-stage solution q (see fit_projection).

    A chain is abandoned (None) when its first round ends worse than
    ``give_up_above`` or drifts to |k| > K_MAX: that is the long valley
    towards the circle (k → ∞, ℓ → 0), which the exact arc candidate covers.
    """
    tau = problem.tau0.copy()
    hold_ends = problem.mode.startswith("ends")
    history = []
    iterations = 0
    out = red = None
    for round_ in range(N_PROJECTION):
        out, red = _local(problem, q, tau, max_eval if round_ == 0 else min(ROUND_EVAL, max_eval))
        iterations += out.iterations
        q = out.x
        if abs(q[0]) > K_MAX or (round_ == 0 and out.f > give_up_above):
            return None
        curve = red.elastica(q)
        if curve is None:
            break
        history.append(out.f)
        new_tau = foot_parameters(curve, problem.P, tau)
        if hold_ends:
            new_tau[0], new_tau[-1] = 0.0, 1.0
            new_tau[1:-1] = np.clip(new_tau[1:-1], 0.0, 1.0)
        else:
            q, new_tau = recut(q, new_tau)
        change = float(np.max(np.abs(new_tau - tau)))
        tau = new_tau
        if change < 1e-13 or (len(history) > 1 and history[-2] - history[-1] <= 1e-15 * max(history[-2], 1e-300)):
            break
    out, red = _local(problem, q, tau, max_eval)
    iterations += out.iterations
    if abs(out.x[0]) > K_MAX:
        return None
    return out, red, tau, iterations


def finish_start(problem, q, max_eval=DEFAULT_MAX_EVAL, give_up_above=np.inf):
    """Refinement and polish of one screened shape q: (outcome, FootProblem, iterations, curve).

    None when the chain is abandoned (see :func:`_refine`).  The polish runs
    twice: in the seven parameters, then in the intrinsic chart of
    :mod:`.fit_chart`, whose result is kept when it is lower and converged —
    the first alone stops up to 30% (in F) above the bottom of the flat
    valleys of nearly straight input.  Shared with the exhaustive multi-start check
    (tests, bench/global_check.py), so both measure the same local solver.
    """
    refined = _refine(problem, q, max_eval, give_up_above)
    if refined is None:
        return None
    out, red, tau, iters = refined
    curve = red.elastica(out.x)
    if curve is None:
        return None
    common = dict(theta_a=problem.theta_a, theta_b=problem.theta_b, max_eval=max_eval)
    out, fp, curve = polish(curve, problem.P, problem.weights, tau, problem.mode, **common)
    problem.evaluations += fp.evaluations
    iters += out.iterations
    out2, fp2, curve2 = polish(curve, problem.P, problem.weights, fp.tau, problem.mode,
                               intrinsic=True, **common)
    problem.evaluations += fp2.evaluations
    iters += out2.iterations
    if out2.converged and out2.f < out.f:
        out, fp, curve = out2, fp2, curve2
    return out, fp, iters, curve


def _distinct(qs):
    """Drop repeated shape parameters (the initializer's variants often coincide)."""
    kept = []
    for q in qs:
        q = np.asarray(q, dtype=float)
        if all(np.max(np.abs(q - p) / (1.0 + np.abs(p))) > 1e-3 for p in kept):
            kept.append(q)
    return kept


def _start_shapes(problem, pts, start):
    """Shape parameters q = (k, s0, ℓ) to start from, and the exact degenerate curves."""
    degenerate = []
    qs = []
    residuals = {}
    init_curve = None
    if start is not None:
        if not isinstance(start, Elastica):
            raise ElasticaError("start must be an Elastica")
        qs.append(np.array([start.k, start.s0, start.ell]))
        init_curve = start
    guess = initial_guess(pts)
    residuals = dict(guess.residuals)
    if init_curve is None:
        init_curve = guess.elastica
    for cand in [guess.elastica] + list(getattr(guess, "candidates", [])):
        if cand.kind == "arc":
            degenerate.append(cand)
        else:
            if cand.kind == "line":
                degenerate.append(cand)
            if start is None and np.isfinite(cand.k):
                qs.append(np.array([cand.k, cand.s0, cand.ell]))
    if start is None:
        scanned = shape_scan(problem.tau0, problem.geom.theta - problem.geom.theta[0],
                             keep=N_SCAN)
        # the best few by turning profile, and the best few of a wider scan by F
        qs.extend(scanned[:N_SCAN_PROFILE])
        qs.extend(_best_by_objective(problem, scanned[N_SCAN_PROFILE:], N_SCAN_KEPT))
    return qs, degenerate, residuals, init_curve


def _best_by_objective(problem, qs, keep):
    """The ``keep`` shapes with the smallest reduced objective at the start itself.

    The turning-profile scan is blind to position; one evaluation of F per
    shape is cheap and ranks the scanned starts far better (nearly straight
    input, whose turning profile is tiny, needs it most).
    """
    red = problem.reduced(problem.tau0)
    scored = []
    for q in qs:
        f = red.fun(q)[0]
        if np.isfinite(f):
            scored.append((f, q))
    problem.evaluations += red.evaluations
    scored.sort(key=lambda item: item[0])
    return [q for _, q in scored[:keep]]


def fit(points, *, fix_endpoints=False, fix_tangents=False, start=None, max_iter=None,
        tangents=None):
    """Fit one elastica segment to an ordered planar sample.

    ``points``: (n, 2) array-like, any spacing.  ``fix_endpoints``: the
    elastica passes through the first and last point.  ``fix_tangents``:
    its end tangent directions equal the input's (estimated from the
    sample, or ``tangents=(angle_start, angle_end)`` in radians).
    ``start``: an :class:`Elastica` to start from instead of the
    initializer and the scan.  ``max_iter``: evaluation limit per local
    SLSQP solve.  Returns a :class:`~.results.FitResult`; ``R4`` and the
    distances are measured with each sample paired to its foot point on the
    fitted curve; ``constraint_violation`` is the largest of the asked end
    residuals, endpoint distances divided by the curve length and tangent
    angle errors in radians.
    """
    pts = clean_points(points)
    mode = _mode(fix_endpoints, fix_tangents)
    max_eval = int(max_iter) if max_iter else DEFAULT_MAX_EVAL
    problem = _Problem(pts, mode, tangents)
    qs, degenerate, residuals, init_curve = _start_shapes(problem, pts, start)
    if tangents is None:
        _exact_tangents_of_degenerate(problem, pts, degenerate)

    first = []
    for q in _distinct(qs):
        out, red = _local(problem, q, problem.tau0, min(SCREEN_EVAL, max_eval), SCREEN_STEP)
        if np.isfinite(out.f) and red.elastica(out.x) is not None:
            first.append((out.f, out.x))
    first.sort(key=lambda item: item[0])
    best = None
    f_first = first[0][0] if first else np.inf
    chosen = _distinct([q for f, q in first if f <= REFINE_RATIO * f_first])[:N_REFINE]
    for q in chosen:
        finished = finish_start(problem, q, max_eval,
                                give_up_above=1.5 * best[0].f if best is not None else np.inf)
        if finished is None:
            continue
        out, fp, iters, curve = finished
        if best is None or out.f < best[0].f:
            best = (out, fp, fp.tau, iters, curve)
    candidates = []
    if best is not None:
        out, red, tau, iters, curve = best
        candidates.append((problem.to_user(curve), out, iters))
    for curve in degenerate + _constrained_degenerate(problem, pts, mode):
        candidates.append((curve, None, 0))
    if not candidates:
        raise ElasticaError("no elastica could be fitted to these points")
    return _choose(problem, pts, candidates, residuals, init_curve, mode)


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
    """Exact lines/arcs meeting the end conditions (see :mod:`.constrained_arcs`)."""
    w = problem.weights * problem.scale
    if mode == "tangents":
        return [arc_with_tangents(pts, w, problem.tau0, problem.theta_a, problem.turning)]
    if not mode.startswith("ends"):
        return []
    out = [best_arc_through_ends(pts, w, problem.tau0)]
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
    for curve, out, iters in candidates:
        tau = foot_parameters(curve, pts, problem.tau0, iterations=30)
        if mode.startswith("ends"):
            tau[0], tau[-1] = 0.0, 1.0
        d = curve.points(tau) - pts
        dist = np.hypot(*d.T)
        F = 0.5 * float(np.dot(w, dist ** 2))
        cons = _end_residuals(problem, curve, pts, mode)
        viol = max(cons.values()) if cons else 0.0
        if out is None and viol > 1e-9:
            continue  # an exact line/arc that cannot meet the asked end conditions
        scored.append((F, curve, out, iters, tau, dist, cons, viol))
    if not scored:
        raise ElasticaError("no curve meeting the asked end conditions was found")
    scored.sort(key=lambda item: item[0])
    F, curve, out, iters, tau, dist, cons, viol = scored[0]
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
        elastica=curve, points=curve.points(tau), R4=r4(F, L), objective=F,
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
