"""Final stage of the fit: all seven parameters, each sample paired with its foot point.

The reduced problem (:mod:`.fit_reduced`) pairs samples with curve points at
fixed parameters τ_i, as §4 of Brander et al. does.  Alternating it with
foot-point re-pairing converges only linearly (≈ 0.4 per round at 200
samples), so the last stage minimizes the paired-with-foot-points
objective directly:

    F⊥(p) = ½ [ w_0 |γ(0) − x_0|² + Σ_interior w_i min_t |γ_p(t) − x_i|² + w_n |γ(1) − x_n|² ]

over p = (k, s0, ℓ, S, φ, x0, y0), with NLopt SLSQP.  The end samples stay
paired with t = 0 and t = 1 (this pins the segment's extent; with every
sample free to slide, s0 and ℓ would not be determined).  By the envelope
theorem (∂|γ(t) − x|²/∂t = 0 at the foot point) the gradient is §4's
gradient formula evaluated at the foot points: ∂F⊥/∂p_j = Σ w_i (γ(τ_i) −
x_i)·∂γ/∂p_j(τ_i), with the analytic Jacobian of :class:`.Elastica`.  SLSQP
is preconditioned by the Gauss–Newton Hessian of the *normal* residuals
n_i·(γ(τ_i) − x_i) (the foot points absorb the tangential part), so it
converges in a few dozen evaluations from the reduced problem's answer.

End conditions are equality constraints: γ(0) = x_0, γ(1) = x_n (four
equations) and the tangent angles at t = 0 and t = 1 (two equations,
radians, wrapped to (−π, π]).
"""

import math

import numpy as np

from .elastica import Elastica
from .elliptic import evaluate
from ..errors import ElasticaError
from .fit_chart import ChartedProblem
from ..slsqp import SLSQPOutcome, minimize


def _wrap(x):
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def frame(el, t):
    """Points, velocity dγ/dt and curvature of an Elastica at t, from one evaluation."""
    t = np.asarray(t, dtype=float)
    s = el.s0 + el.ell * t
    ev = evaluate(s, el.k)
    c, sn = np.cos(el.phi), np.sin(el.phi)
    zx, zy = 2.0 * ev.e - s, 2.0 * el.k * (1.0 - ev.cn)
    vx, vy = 2.0 * ev.dn * ev.dn - 1.0, 2.0 * el.k * ev.sn * ev.dn
    S, Sl = el.S, el.S * el.ell
    pts = np.column_stack([S * (c * zx - sn * zy) + el.x0, S * (sn * zx + c * zy) + el.y0])
    vel = np.column_stack([Sl * (c * vx - sn * vy), Sl * (sn * vx + c * vy)])
    kappa = np.sign(el.ell) * 2.0 * el.k * ev.cn / S
    return pts, vel, kappa


def feet(el, X, t, iterations=6):
    """Foot-point parameters of the samples X (m, 2) on el, Newton from t."""
    t = np.array(t, dtype=float)
    L = el.length
    cap = 0.5 / max(len(t), 1)
    for _ in range(iterations):
        g, v, kap = frame(el, t)
        d = g - X
        f1 = np.einsum("ij,ij->i", d, v)
        # γ'' = κ·L·i·γ' (constant speed L): its dot with d
        acc_dot = kap * L * (d[:, 1] * v[:, 0] - d[:, 0] * v[:, 1])
        f2 = L * L + acc_dot
        f2 = np.where(f2 > 0.1 * L * L, f2, L * L)
        dt = np.clip(-f1 / f2, -cap, cap)
        t += dt
        if np.max(np.abs(dt)) < 1e-16:
            break
    return t


class FootProblem:
    """F⊥ and the end constraints for one normalized sample (see module doc)."""

    def __init__(self, P, w, tau, mode, theta_a=0.0, theta_b=0.0):
        self.P, self.w, self.mode = P, w, mode
        self.tau0 = np.array(tau, dtype=float)
        self.tau0[0], self.tau0[-1] = 0.0, 1.0
        self.tau = self.tau0.copy()
        self.theta_a, self.theta_b = theta_a, theta_b
        self.evaluations = 0
        self._key = None

    def curve(self, p):
        return Elastica(*p)

    def _eval(self, p):
        key = tuple(p)
        if key == self._key:
            return self._val
        self.evaluations += 1
        el = self.curve(p)
        # feet always from the same start, so that F⊥ is a function of p alone
        tau = self.tau0.copy()
        tau[1:-1] = feet(el, self.P[1:-1], tau[1:-1], iterations=8)
        self.tau = tau
        if self.mode.startswith("ends"):  # the ends are constraints, not terms
            w = self.w.copy()
            w[0] = w[-1] = 0.0
        else:
            w = self.w
        g, v, _ = frame(el, tau)
        r = g - self.P
        J = el.jacobian(tau)
        F = 0.5 * float(np.dot(w, np.einsum("ij,ij->i", r, r)))
        grad = np.einsum("i,ij,ijk->k", w, r, J)
        self._key, self._val = key, (F, grad, el, r, J, v, w)
        return self._val

    def fun(self, p):
        try:
            F, grad = self._eval(p)[:2]
        except ElasticaError:  # left the valid parameter set (S <= 0, k < 0)
            return 1e300, np.zeros(7)
        return F, grad

    def gauss_newton_hessian(self, p):
        """Σ w (n·J)ᵀ(n·J) for interior samples, full JᵀJ for the paired ends."""
        _, _, el, r, J, v, w = self._eval(p)
        n = np.column_stack([-v[:, 1], v[:, 0]]) / np.hypot(v[:, 0], v[:, 1])[:, None]
        nJ = np.einsum("ij,ijk->ik", n, J)
        H = np.einsum("i,ij,ik->jk", w[1:-1], nJ[1:-1], nJ[1:-1])
        for i in (0, -1):
            H += w[i] * J[i].T @ J[i]
        return H

    n_eq_of = {"free": 0, "ends": 4, "tangents": 2, "ends+tangents": 6}

    def eq(self, p):
        try:
            el = Elastica(*p)
        except ElasticaError:  # outside the parameter set: report it as far off
            n = self.n_eq_of[self.mode]
            return np.full(n, 1e3), np.zeros((n, 7))
        rows, jac = [], []
        if self.mode.startswith("ends"):
            ends = el.points(np.array([0.0, 1.0]))
            Je = el.jacobian(np.array([0.0, 1.0]))
            rows.extend((ends - self.P[[0, -1]]).ravel())
            jac.extend(Je.reshape(4, 7))
        if "tangents" in self.mode:
            th = el.tangent_angle(np.array([0.0, 1.0]))
            Jt = el.tangent_angle_jacobian(np.array([0.0, 1.0]))
            rows.extend([_wrap(th[0] - self.theta_a), _wrap(th[1] - self.theta_b)])
            jac.extend(Jt)
        return np.array(rows), np.array(jac)


def _decrement(prob, p, M, n_eq):
    """½|g|² of the preconditioned gradient projected onto the constraints' null space."""
    g = M.T @ prob.fun(p)[1]
    if n_eq:
        J = prob.eq(p)[1] @ M
        g = g - J.T @ np.linalg.lstsq(J @ J.T, J @ g, rcond=None)[0]
    return 0.5 * float(g @ g)


def _root_inverse(H):
    vals, vecs = np.linalg.eigh(0.5 * (H + H.T))
    vals = np.maximum(vals, 1e-12 * max(float(vals.max()), 1e-300))
    return (vecs / np.sqrt(vals)) @ vecs.T


#: evaluations of one SLSQP restart, and the most restarts
RESTART_EVAL = 25
MAX_RESTARTS = 16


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
    prob = FootProblem(P, w, tau, mode, theta_a, theta_b)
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
                                 constraint_violation=np.inf), prob, el)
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
        moved = float(np.max(np.hypot(*(frame(Elastica(*p), prob.tau)[0]
                                        - frame(Elastica(*p0), prob.tau)[0]).T)))
        rms = math.sqrt(2.0 * max(out.f, 0.0))  # rms residual distance (unit length, Σw = 1)
        if moved <= 1e-9 or (moved <= 0.05 * rms and improvement <= 1e-2 * out.f):
            status = "restarted SLSQP moves the curve < max(1e-9 L, 5% of the residual)"
            break
    violation = float(np.max(np.abs(prob.eq(p)[0]))) if n_eq else 0.0
    result = SLSQPOutcome(x=p, f=f_prev, evaluations=evals, iterations=iters,
                          converged=status is not None,
                          message=status or failure,
                          constraint_violation=violation)
    prob.fun(p)  # leave prob.tau at the final point's feet
    return result, prob, Elastica(*p)
