"""The two local solves of the fit, and the normalized problem they share.

*Reduced stage*: Levenberg–Marquardt (:mod:`.levenberg_marquardt`) on the
variable-projection problem in q = (k, s0, ℓ) of :mod:`.fit_reduced`
(samples paired at estimated arc-length fractions, §4), with Kaufman's
Jacobian, in the log chart z = (log k, s0, log|ℓ|) where the valleys towards
the circle (k → ∞, ℓ → 0) and the line (k → 0) are nearly straight; the
tangent conditions are equality constraints in q.  *Geometric stage*: the
same solver on all seven parameters with every sample paired with its foot
point (:mod:`.fit_foot`), the end conditions as equality constraints, then
NLopt SLSQP from its answer (:func:`.fit_foot.slsqp_finish`), whose point is
the reported fit.
"""

import math

import numpy as np

from ..errors import ElasticaError
from .fit_chart import ChartedProblem, ShapeDataChart
from .fit_foot import FootProblem, HeldEndsFootProblem, feet, signed_curve, slsqp_finish
from .fit_polish import polish
from .fit_projection import recut
from .fit_reduced import ReducedProblem
from .levenberg_marquardt import solve
from ..inputs import trapezoid_weights
from ..sampled_geometry import chord_geometry, estimate_geometry

#: a shape that drifts past this k is the circle's valley: the exact arc covers it
K_MAX = 30.0
#: evaluations of one reduced solve and of the geometric stage
REDUCED_EVAL = 40
FOOT_EVAL = 40
#: the geometric LM stops when a step promises or gains less than this fraction of F:
#: SLSQP's finish then confirms the point to the same relative gain (fit_foot.CONFIRM_GAIN)
GEOMETRIC_FTOL = 1e-8
#: evaluation budget of each fallback polish run
POLISH_EVAL = 400
#: the reduced stage stops when a step gains less than this fraction of F (the
#: geometric stage that follows moves the optimum by more: §4's pairing is off by O(h²))
REDUCED_FTOL = 1e-4
#: a reduced solve is abandoned when, after this many evaluations, F exceeds
#: GIVE_UP_RATIO × the best F found so far
GIVE_UP_AFTER = 5
GIVE_UP_RATIO = 3.0
#: ... or when it comes this close (chart coordinates) to a minimum already found
SAME_MINIMUM = 0.01
#: the starts are ranked and solved on at most this many samples
SCREENING_SAMPLES = 2000
#: absolute floor of F in the normalized frame (distances ~1e-15 of the length)
F_ABS = 1e-30


class NormalizedProblem:
    """The sample moved and scaled to unit chord length, and what every local solve needs."""

    def __init__(self, pts, mode, tangents, geometry=None, warm_turning=None):
        self.centre = pts.mean(axis=0)
        self.scale = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        self.P = (pts - self.centre) / self.scale
        self.tangents, self.mode = tangents, mode
        self.evaluations = 0
        if warm_turning is not None:      # a warm refit: chord geometry, the start's turns
            self.set_geometry(chord_geometry(self.P, warm_turning))
        elif geometry is None:
            self.set_geometry(estimate_geometry(self.P))
        elif hasattr(geometry, "weights"):
            self.set_geometry(geometry)
        # else the caller sets it (make_problem of a dense sample)

    def set_geometry(self, geometry):
        """Weights, arc-length fractions and the end tangents from a geometry estimate."""
        self.geom = geometry
        tangents = self.tangents
        self.weights = self.geom.weights
        self.tau0 = self.geom.s / self.geom.length
        theta = self.geom.theta
        self.theta_a, self.theta_b = float(theta[0]), float(theta[-1])
        if tangents is not None:
            ta, tb = tangents
            # keep the measured number of whole turns, take the given directions
            self.theta_a = ta
            self.theta_b = tb + 2 * np.pi * np.round((self.theta_b - tb - (self.theta_a - ta))
                                                     / (2 * np.pi))
        self.turning = self.theta_b - self.theta_a

    def reduced(self, tau=None):
        return ReducedProblem(self.P, self.weights, self.tau0 if tau is None else tau,
                              self.mode, theta_a=self.theta_a, turning=self.turning)

    def screening_index(self):
        """At most ``SCREENING_SAMPLES`` samples, evenly by index, both ends included."""
        n = len(self.P)
        if n <= SCREENING_SAMPLES:
            return np.arange(n)
        return np.unique(np.round(np.linspace(0, n - 1, SCREENING_SAMPLES)).astype(int))

    def screening_weights(self):
        """Trapezoid weights in arc length of the screening subset."""
        index = self.screening_index()
        return self.weights if len(index) == len(self.P) else trapezoid_weights(self.geom.s[index])

    def screening(self):
        """The reduced problem on the screening subset: the starts are ranked and solved
        there (its cost does not grow with dense samples); the geometric stage uses all."""
        index = self.screening_index()
        if len(index) == len(self.P):
            return self.reduced()
        return ReducedProblem(self.P[index], self.screening_weights(), self.tau0[index],
                              self.mode, theta_a=self.theta_a, turning=self.turning)

    def foot(self, tau):
        return FootProblem(self.P, self.weights, tau, self.mode, self.theta_a, self.theta_b)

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


class LogChart:
    """z = (log k, s0, log|ℓ|), the sign of ℓ kept; starts with k ≤ 1e-6 keep k linear."""

    def __init__(self, q):
        self.sign = 1.0 if q[2] >= 0 else -1.0
        self.log_k = q[0] > 1e-6

    def to_z(self, q):
        k = math.log(q[0]) if self.log_k else q[0]
        return np.array([k, q[1], math.log(abs(q[2]))])

    def to_q(self, z):
        # clipped exponents: a wild trial step stays finite (and is then rejected)
        k = math.exp(min(z[0], 8.0)) if self.log_k else z[0]
        return np.array([k, z[1], self.sign * math.exp(min(max(z[2], -40.0), 8.0))])

    def dq_dz(self, q):
        return np.array([q[0] if self.log_k else 1.0, 1.0, q[2]])


def _charted(model, chart):
    """``model`` in q seen in the chart's z (chain rule on both Jacobians)."""
    def in_z(z):
        q = chart.to_q(z)
        out = model(q)
        if out is None:
            return None
        r, J, c, C = out
        d = chart.dq_dz(q)[None, :]
        return r, J * d, c, (C * d if C is not None else None)
    return in_z


def reduced_solve(problem, q, *, max_eval=REDUCED_EVAL, best_f=np.inf, red=None, found=()):
    """LM on the reduced problem from q (see module doc): (LMOutcome with .x = q, ReducedProblem).

    Abandoned after ``GIVE_UP_AFTER`` evaluations when F is above ``GIVE_UP_RATIO``·``best_f``,
    or as soon as it is within ``SAME_MINIMUM`` (in the chart) of a minimum in ``found``.
    """
    red = red if red is not None else problem.reduced()
    chart = LogChart(q)
    known = [chart.to_z(m) for m in found if m[2] * q[2] > 0 and (m[0] > 1e-6) == chart.log_k]

    def give_up(f, evaluations, z):
        if evaluations >= GIVE_UP_AFTER and f > GIVE_UP_RATIO * best_f:
            return True
        return evaluations >= 2 and any(np.max(np.abs(z - m)) < SAME_MINIMUM for m in known)

    def model(q):
        res = red.residuals(q)
        if res is None:
            return None
        c = C = None
        if red.n_eq:
            c, C = red.eq(q)
            if not (np.all(np.isfinite(c)) and np.all(np.isfinite(C))):
                return None
        return res[0], res[1], c, C

    before = red.evaluations
    out = solve(_charted(model, chart), chart.to_z(np.asarray(q, dtype=float)), max_eval=max_eval,
                ftol=REDUCED_FTOL, f_abs=F_ABS, give_up=give_up, second_order=True)
    out.x = chart.to_q(out.x)
    problem.evaluations += red.evaluations - before
    return out, red


def to_geometric(problem, red, q):
    """The reduced solution q as a full Elastica and foot parameters (free ends: re-cut)."""
    curve = red.elastica(q)
    if curve is None:
        return None
    fp = problem.foot(problem.tau0)
    p = curve.params
    tau = fp.feet_at(p)
    if tau is None:
        return None
    if not problem.mode.startswith("ends"):
        # with free ends the first and last samples sit at t = 0 and 1 (fit_projection.recut)
        t_ends = feet(curve, problem.P[[0, -1]], np.array([0.0, 1.0]))
        full = np.concatenate([[t_ends[0]], tau[1:-1], [t_ends[1]]])
        # re-cut the curve's own (k >= 0) shape: a reduced q with k < 0 is its mirror
        # form (−k, −s0, −ℓ, −a), whose (k, s0, ℓ) do not go with the curve's S and φ
        q_new, full = recut(np.array([curve.k, curve.s0, curve.ell]), full)
        if not (q_new[2] != 0 and np.all(np.isfinite(full))):
            return None
        p = np.array([q_new[0], q_new[1], q_new[2], curve.S, curve.phi, curve.x0, curve.y0])
        fp = problem.foot(np.clip(full, 0.0, 1.0))
    return fp, p


def _give_up_above(best_f):
    """Abandon a geometric solve 3 evaluations in when it is 2 % above ``best_f``."""
    if not np.isfinite(best_f):
        return None
    return lambda f, evaluations, x: evaluations >= 3 and f > 1.02 * best_f


def geometric_lm(problem, fp, p, *, max_eval=FOOT_EVAL, best_f=np.inf):
    """LM on F⊥ from p: (LMOutcome with .x the seven parameters, FootProblem with its feet).

    With held ends the LM runs in q alone (:class:`.fit_foot.HeldEndsFootProblem`)
    seen in its curvature data (:class:`.fit_chart.ShapeDataChart`; the log chart
    where that one is singular); with free ends in the intrinsic chart of :mod:`.fit_chart`
    (in the seven parameters where that chart is singular: k = 0).
    """
    if problem.mode.startswith("ends"):
        held = HeldEndsFootProblem(problem, p[:3], fp.tau)
        # in the curvature-data chart where it is regular (k > 0): nearly straight and
        # nearly circular shapes took 40 and more steps in (log k, s0, log|ℓ|)
        chart = ShapeDataChart(p[:3])
        if chart.regular(p[:3]):
            model = chart.charted(held.model)
        else:
            chart = LogChart(p[:3])
            model = _charted(held.model, chart)
        lm = solve(model, chart.to_z(p[:3]), max_eval=max_eval, ftol=GEOMETRIC_FTOL,
                   f_abs=F_ABS, give_up=_give_up_above(best_f), second_order=True)
        problem.evaluations += held.evaluations
        q_lm = chart.to_q(lm.x)
        if not np.isfinite(lm.f) or q_lm is None or held.model(q_lm) is None:
            return None
        lm.x = held.curve.params
        fp.tau = held.tau
        return lm, fp
    before = fp.evaluations
    charted = ChartedProblem(fp, p)
    v0 = charted.chart.to_v(p)
    if charted.regular(v0):
        lm = solve(charted.model, v0, max_eval=max_eval, ftol=GEOMETRIC_FTOL, f_abs=F_ABS,
                   give_up=_give_up_above(best_f))
        p_lm = charted.to_p(lm.x)
        lm.x = p_lm if p_lm is not None else p
    else:
        lm = solve(fp.model, p, max_eval=max_eval, ftol=GEOMETRIC_FTOL, f_abs=F_ABS,
                   give_up=_give_up_above(best_f))
    problem.evaluations += fp.evaluations - before
    if not np.isfinite(lm.f):
        return None
    return lm, fp


def finish(problem, lm, fp, *, max_eval=FOOT_EVAL, polish=True):
    """NLopt SLSQP from the LM answer (the reported fit), the polish where LM stalled
    (unless ``polish`` is false): (SLSQP outcome, FootProblem, Elastica, LM outcome) or None."""
    before = fp.evaluations
    final = slsqp_finish(fp, lm.x)
    problem.evaluations += fp.evaluations - before
    if final is None:
        return None
    try:
        curve, _ = signed_curve(final.x)
    except ElasticaError:  # S <= 0 or ℓ = 0: no candidate
        return None
    fp.tau = fp.feet_at(final.x)
    if polish and not (lm.converged and final.converged):
        return _polished(problem, final, fp, curve, lm, max_eval)
    return final, fp, curve, lm


def geometric_solve(problem, fp, p, *, max_eval=FOOT_EVAL, polish=True):
    """:func:`geometric_lm` then :func:`finish`."""
    done = geometric_lm(problem, fp, p, max_eval=max_eval)
    return None if done is None else finish(problem, *done, max_eval=max_eval, polish=polish)


def _polished(problem, final, fp, curve, lm, max_eval):
    """The restarted-SLSQP polish (:mod:`.fit_polish`) from where LM stalled, in the seven
    parameters and then in the intrinsic chart; the lower converged answer is kept."""
    common = dict(theta_a=problem.theta_a, theta_b=problem.theta_b, max_eval=POLISH_EVAL)
    best = (final, fp, curve, lm)
    for intrinsic in (False, True):
        out, fp2, curve2 = polish(best[2], problem.P, problem.weights, best[1].tau, problem.mode,
                                  intrinsic=intrinsic, **common)
        problem.evaluations += fp2.evaluations
        if out.f <= best[0].f * (1.0 + 1e-9) + F_ABS and (out.converged or not best[0].converged):
            best = (out, fp2, curve2, lm)
    return best
