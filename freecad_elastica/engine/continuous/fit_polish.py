"""Fallback of the geometric stage: NLopt SLSQP restarted with the Gauss–Newton preconditioner.

Levenberg–Marquardt (:mod:`.fit_stages`) ends most fits in a few
evaluations; on a few hard shapes (long curved valleys towards the circle,
the flat valleys of nearly straight input with held tangents) it spends its
budget without converging.  Then this polish takes over from its point:
SLSQP on F⊥ (:class:`.fit_foot.FootProblem`, foot points frozen per run so
F⊥ is a function of p), restarted every ``RESTART_EVAL`` evaluations with
M = (JᵀJ)^(−1/2) at the current point, so that its first step from the
identity model is a Gauss–Newton step with SLSQP's line search.
"""

import math

import numpy as np

from .fit_chart import ChartedProblem
from .fit_foot import FootProblem, frame, signed_curve
from ..slsqp import SLSQPOutcome, minimize

#: evaluations of one SLSQP restart, and the most restarts
RESTART_EVAL = 25
MAX_RESTARTS = 16


class _Frozen:
    """A FootProblem whose foot points restart from the same parameters at every evaluation."""

    def __init__(self, prob):
        self.prob = prob
        self.mode = prob.mode
        self.n_eq_of = prob.n_eq_of

    def fun(self, p):
        return self.prob.fun(p)

    def eq(self, p):
        return self.prob.eq(p)

    def gauss_newton_hessian(self, p):
        out = self.prob.model(p)
        if out is None:
            return np.eye(7)
        return out[1].T @ out[1]

    def model(self, p):
        return self.prob.model(p)


def _decrement(prob, p, M, n_eq):
    """½|g|² of the preconditioned gradient projected onto the constraints' null space."""
    g = M.T @ prob.fun(p)[1]
    if n_eq:
        J = prob.eq(p)[1] @ M
        g = g - J.T @ np.linalg.lstsq(J @ J.T, J @ g, rcond=None)[0]
    return 0.5 * float(g @ g)


def _root_inverse(H):
    """H^(−1/2) of a symmetric PSD H, by an SVD (OpenBLAS threads eigh even at 7×7)."""
    U, vals, _ = np.linalg.svd(0.5 * (H + H.T))
    vals = np.maximum(vals, 1e-12 * max(float(vals.max()), 1e-300))
    return (U / np.sqrt(vals)) @ U.T


def polish(el, P, w, tau, mode, *, theta_a=0.0, theta_b=0.0, max_eval=400, intrinsic=False):
    """SLSQP on F⊥ from the Elastica ``el`` (normalized frame); returns (outcome, problem, el).

    SLSQP is restarted every ``RESTART_EVAL`` evaluations with the
    Gauss–Newton preconditioner of the current point: its first step from
    the identity model is then a Gauss–Newton step with SLSQP's line search,
    which converges fast on these (nearly) zero-residual problems, where a
    single long quasi-Newton run crawls along the flat valleys of nearly
    straight or nearly circular curves.  Converged when a restart gains
    less than 1e-6 of F (distances then move by < 5e-7 of themselves), when
    it moves the curve by less than 1e-9·L, or by less than 5% of the rms
    residual distance while gaining under 1% of F (the flat valleys of
    nearly straight input, condition numbers ~1e11, would otherwise be
    followed for thousands of evaluations for changes far below the fit's
    own error), or
    when the Gauss–Newton decrement ½|Pᵀ Mᵀ ∇F⊥|² (P: onto the
    constraints' null space) is below 1e-10·F — no step can gain more.

    ``intrinsic``: solve in the coordinates of :mod:`.fit_chart` (curvature
    data and midpoint frame) instead of the seven parameters; there the
    nearly straight valleys are short and straight, so the same stopping
    rules no longer end the run up to 30% above the valley's bottom.
    """
    foot = FootProblem(P, w, tau, mode, theta_a, theta_b)
    foot.frozen_feet = foot.tau.copy()
    prob = _Frozen(foot)
    n_eq = prob.n_eq_of[mode]
    p_start = el.params.astype(float)
    if intrinsic:
        obj = ChartedProblem(prob, p_start)
        x = obj.chart.to_v(p_start)
        to_p = obj.to_p
        if not obj.regular(x):  # k = 0 (a line): the chart is singular there
            return (SLSQPOutcome(x=p_start, f=prob.fun(p_start)[0], evaluations=0,
                                 iterations=0, converged=False,
                                 message="intrinsic chart singular at the start",
                                 constraint_violation=np.inf), foot, el)
    else:
        obj, x, to_p = prob, p_start, (lambda y: y)
    f_prev = obj.fun(x)[0]
    p = p_start
    evals = iters = 0
    status = None
    failure = "evaluation limit (%d) reached" % max_eval
    for _ in range(MAX_RESTARTS):
        M = _root_inverse(obj.gauss_newton_hessian(x))
        if _decrement(obj, x, M, n_eq) <= 1e-10 * abs(f_prev) + 1e-26:
            status = "Gauss-Newton decrement below tolerance"
            break
        budget = min(RESTART_EVAL, max_eval - evals)
        if budget <= 0:
            break
        x0 = x
        feet_now = foot.feet_at(to_p(x0) if intrinsic else x0)
        if feet_now is not None:
            foot.frozen_feet = feet_now.copy()
            foot.forget()

        def fun(y, x0=x0, M=M):
            f, g = obj.fun(x0 + M @ y)
            return f, M.T @ g

        def eq(y, x0=x0, M=M):
            c, J = obj.eq(x0 + M @ y)
            return c, J @ M

        out = minimize(fun, np.zeros(7), eq=eq if n_eq else None, n_eq=n_eq, max_eval=budget,
                       eq_tol=1e-13, feas_tol=1e-10, xtol_rel=0.0, ftol_rel=1e-12,
                       ftol_abs=1e-26)
        evals += out.evaluations
        iters += out.iterations
        x = x0 + M @ out.x
        p0, p = p, to_p(x)
        if p is None:  # SLSQP's best point is one the chart could map; be safe anyway
            x, p = x0, p0
            failure = "the intrinsic chart lost SLSQP's point"
            break
        improvement, f_prev = f_prev - out.f, out.f
        if improvement <= 1e-6 * abs(out.f) + 1e-26:
            status = "restarted SLSQP gains < 1e-6 of F"
            break
        # the sample is normalized to unit length: this is the movement in units of L
        moved = float(np.max(np.hypot(*(frame(signed_curve(p)[0], foot.frozen_feet)[0]
                                        - frame(signed_curve(p0)[0], foot.frozen_feet)[0]).T)))
        rms = math.sqrt(2.0 * max(out.f, 0.0))  # rms residual distance (unit length, Σw = 1)
        if moved <= 1e-9 or (moved <= 0.05 * rms and improvement <= 1e-2 * out.f):
            status = "restarted SLSQP moves the curve < max(1e-9 L, 5% of the residual)"
            break
    foot.frozen_feet = None
    foot.forget()
    violation = float(np.max(np.abs(prob.eq(p)[0]))) if n_eq else 0.0
    result = SLSQPOutcome(x=p, f=f_prev, evaluations=evals, iterations=iters,
                          converged=status is not None,
                          message=status or failure,
                          constraint_violation=violation)
    foot.fun(p)  # leave foot.tau at the final point's feet
    return result, foot, signed_curve(p)[0]
