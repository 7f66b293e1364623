"""The geometric stage of the fit: all seven parameters, each sample paired with its foot point.

The reduced problem (:mod:`.fit_reduced`) pairs samples with curve points at
fixed parameters τ_i, as §4 of Brander et al. does; its optimum sits
~1e-5·L off an exact elastica at 200 samples (the arc length of a sample
is only estimated).  This stage minimizes the paired-with-foot-points
objective instead,

    F⊥(p) = ½ [ w_0 |γ(0) − x_0|² + Σ_interior w_i min_t |γ_p(t) − x_i|² + w_n |γ(1) − x_n|² ]

over p = (k, s0, ℓ, S, φ, x0, y0); it is zero exactly when the samples lie
on the curve.  The end samples stay paired with t = 0 and 1 (this pins the
segment's extent); with held ends they are constraints instead of terms.
By the envelope theorem the gradient is §4's formula at the foot points,
and the Gauss–Newton model uses the *normal* residuals n_i·(γ(τ_i) − x_i)
(the foot points absorb the tangential part).  :meth:`FootProblem.model`
feeds :mod:`.levenberg_marquardt`; :func:`slsqp_finish` lets NLopt SLSQP
confirm the point with the end conditions as equality constraints (the
solver that produces the reported fit).

Negative k is the mirror image: (−k, s0, ℓ, a) ≡ (k, −s0, −ℓ, −a) (from
ζ_k(−s) = −conj ζ_k(s)), so a step may cross k = 0 (nearly straight input
has its optimum there) without a bound.
"""

import math

import numpy as np

from .elastica import Elastica
from .elliptic import evaluate
from .fit_reduced import through_ends
from ..errors import ElasticaError
from ..slsqp import minimize

#: Newton iterations of the foot points per evaluation (warm: 1–3 are used) ...
FEET_ITERATIONS = 12
#: ... ending once no foot point moved by more than this (the error left is ~its square)
NEWTON_DONE = 1e-7
#: SLSQP's relative objective tolerance in the finish (the LM answer is already a minimum)
FINISH_FTOL = 1e-9
#: ... and its step tolerance in y (p = p0 + M·y: residuals move by about |Δy|)
FINISH_XTOL = 1e-11
#: ... and a run that gains less than this fraction of F confirms the point
CONFIRM_GAIN = 1e-8
#: F below which gains do not matter (normalized frame: distances ~1e-12 of the length)
F_NEGLIGIBLE = 1e-24
_MIRROR = np.array([-1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 1.0])


def _wrap(x):
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def signed_curve(p):
    """(Elastica, mirrored) for any real k: negative k mapped to the same curve with k > 0."""
    k, s0, ell, S, phi, x0, y0 = (float(v) for v in p)
    if k < 0.0:
        return Elastica(-k, -s0, -ell, S, phi + math.pi, x0, y0), True
    return Elastica(k, s0, ell, S, phi, x0, y0), False


def frame(el, t):
    """Points, velocity dγ/dt and curvature of an Elastica at t, from one evaluation."""
    t = np.asarray(t, dtype=float)
    s = el.s0 + el.ell * t
    ev = evaluate(s, el.k)
    c, sn = math.cos(el.phi), math.sin(el.phi)
    zx, zy = 2.0 * ev.e - s, 2.0 * el.k * (1.0 - ev.cn)
    vx, vy = 2.0 * ev.dn * ev.dn - 1.0, 2.0 * el.k * ev.sn * ev.dn
    S, Sl = el.S, el.S * el.ell
    pts = np.column_stack([S * (c * zx - sn * zy) + el.x0, S * (sn * zx + c * zy) + el.y0])
    vel = np.column_stack([Sl * (c * vx - sn * vy), Sl * (sn * vx + c * vy)])
    kappa = math.copysign(2.0 * el.k / S, el.ell) * ev.cn
    return pts, vel, kappa


def feet(el, X, t, iterations=FEET_ITERATIONS):
    """Foot-point parameters of the samples X (m, 2) on el, Newton from t.

    Newton on f(t) = (γ(t) − x)·γ'(t) with f' = |γ'|² + (γ − x)·γ'' and
    γ'' = κ·L·i·γ' (constant speed L); f' is kept ≥ 0.1·L² (a descent
    step) and a step is capped at 0.05 in t, so a sample far from the curve
    cannot jump to another branch of the foot-point equation.
    """
    t = np.array(t, dtype=float)
    L = el.length
    LL = L * L
    for _ in range(iterations):
        g, v, kap = frame(el, t)
        d = g - X
        f1 = d[:, 0] * v[:, 0] + d[:, 1] * v[:, 1]
        f2 = LL + (kap * L) * (d[:, 1] * v[:, 0] - d[:, 0] * v[:, 1])
        f2 = np.where(f2 > 0.1 * LL, f2, LL)
        dt = np.clip(-f1 / f2, -0.05, 0.05)
        t += dt
        # Newton converges quadratically: after a step below 1e-7 the error left is ~1e-14
        if float(np.max(np.abs(dt))) < NEWTON_DONE:
            break
    return t


class FootProblem:
    """F⊥ and the end constraints for one normalized sample (see module doc)."""

    n_eq_of = {"free": 0, "ends": 4, "tangents": 2, "ends+tangents": 6}

    def __init__(self, P, w, tau, mode, theta_a=0.0, theta_b=0.0):
        self.P, self.mode = P, mode
        self.tau = np.array(tau, dtype=float)
        self.tau[0], self.tau[-1] = 0.0, 1.0
        self.hold_ends = mode.startswith("ends")
        self.tangents = "tangents" in mode
        self.theta_a, self.theta_b = theta_a, theta_b
        w = np.array(w, dtype=float)
        if self.hold_ends:            # the ends are constraints, not terms
            w[0] = w[-1] = 0.0
        self.sw = np.sqrt(w)
        self.n_eq = self.n_eq_of[mode]
        self.evaluations = 0
        self._memo = {}               # the last few evaluations by p (see _remember)
        self.frozen_feet = None       # set by slsqp_finish: F⊥ a function of p alone

    #: evaluations kept: SLSQP's best point is seldom its last, and the finish asks
    #: for the feet there again
    MEMO = 4

    def forget(self):
        """Drop the kept evaluations (the frozen feet changed what an evaluation gives)."""
        self._memo = {}

    def _remember(self, key, value):
        if len(self._memo) >= self.MEMO:
            self._memo.pop(next(iter(self._memo)))
        self._memo[key] = value
        return value

    def _evaluate(self, p):
        key = tuple(float(v) for v in p)
        if key in self._memo:
            return self._memo[key]
        self.evaluations += 1
        try:
            el, mirrored = signed_curve(p)
        except ElasticaError:        # S <= 0 or ℓ = 0: outside the model's domain
            return self._remember(key, None)
        n = len(self.P)
        tau = (self.frozen_feet if self.frozen_feet is not None else self.tau).copy()
        with np.errstate(all="ignore"):
            tau[1:-1] = feet(el, self.P[1:-1], tau[1:-1])
            t_all = np.concatenate([tau, [0.0, 1.0]])
            J = el.jacobian(t_all)                       # one evaluation with ∂/∂k ...
            g = el.points(t_all)                         # ... serves all of these
            v = el.velocity(t_all)[:n]                   # same t: the same evaluation
            # over all of t_all, the evaluation above serves them; the ends are kept
            theta = el.tangent_angle(t_all)[n:] if self.tangents else None
            Jt = el.tangent_angle_jacobian(t_all)[n:] if self.tangents else None
        if mirrored:
            J = J * _MIRROR
            Jt = Jt * _MIRROR if Jt is not None else None
        d = g[:n] - self.P
        speed = np.hypot(v[:, 0], v[:, 1])
        nrm = np.column_stack([-v[:, 1], v[:, 0]]) / speed[:, None]
        # interior: normal residuals; ends: both components (paired with t = 0, 1)
        r_n = self.sw * (nrm[:, 0] * d[:, 0] + nrm[:, 1] * d[:, 1])
        J_n = self.sw[:, None] * (nrm[:, 0, None] * J[:n, 0] + nrm[:, 1, None] * J[:n, 1])
        tang = np.column_stack([v[:, 0], v[:, 1]]) / speed[:, None]
        ends = [0, n - 1]
        r_t = self.sw[ends] * (tang[ends, 0] * d[ends, 0] + tang[ends, 1] * d[ends, 1])
        J_t = self.sw[ends, None] * (tang[ends, 0, None] * J[ends, 0]
                                     + tang[ends, 1, None] * J[ends, 1])
        r = np.concatenate([r_n, r_t])
        Jr = np.vstack([J_n, J_t])
        c = C = None
        if self.n_eq:
            rows, jac = [], []
            if self.hold_ends:
                rows.append((g[n:] - self.P[[0, -1]]).ravel())
                jac.append(J[n:].reshape(4, 7))
            if self.tangents:
                rows.append(_wrap(theta - np.array([self.theta_a, self.theta_b])))
                jac.append(Jt)
            c, C = np.concatenate(rows), np.vstack(jac)
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(Jr))
                and (c is None or (np.all(np.isfinite(c)) and np.all(np.isfinite(C))))):
            return self._remember(key, None)
        if self.frozen_feet is None:
            self.tau = tau                               # warm start for the next point
        return self._remember(key, (r, Jr, c, C, tau))

    # -- Levenberg–Marquardt ----------------------------------------------
    def model(self, p):
        out = self._evaluate(p)
        return None if out is None else out[:4]

    def feet_at(self, p):
        out = self._evaluate(p)
        return None if out is None else out[4]

    # -- NLopt-facing callables -------------------------------------------
    def fun(self, p):
        out = self._evaluate(p)
        if out is None:
            return 1e300, np.zeros(7)
        r, J = out[:2]
        return 0.5 * float(r @ r), J.T @ r

    def eq(self, p):
        out = self._evaluate(p)
        if out is None:
            return np.full(self.n_eq, 1e3), np.zeros((self.n_eq, 7))
        return out[2], out[3]


def root_inverse_of_gram(J, floor=1e-7):
    """(JᵀJ)^(−1/2) from the SVD of J (singular values floored at ``floor``·σ_max).

    The Gauss–Newton preconditioner; from J rather than JᵀJ (its condition
    is squared there), and by an SVD (OpenBLAS threads eigh even at 7×7).
    """
    _, sv, Vt = np.linalg.svd(J, full_matrices=False)
    sv = np.maximum(sv, floor * max(float(sv.max()), 1e-300))
    return (Vt.T / sv) @ Vt


def slsqp_finish(prob, p, max_eval=3):
    """NLopt SLSQP on F⊥ from p (a Levenberg–Marquardt solution): the reported constrained fit.

    The foot points are frozen at p's (so F⊥ is a function of p alone, as
    SLSQP's line search needs) and SLSQP runs in y with p = p0 + M·y,
    M = (JᵀJ)^(−1/2) the Gauss–Newton preconditioner at p: its identity
    start model is then the Gauss–Newton model, and from a solution it stops
    after a step or two.  The wrapper keeps the best feasible point.
    """
    out0 = prob._evaluate(p)
    if out0 is None:
        return None
    # the frozen feet are those of p's evaluation, which stays cached as F⊥ at p
    prob.frozen_feet = out0[4].copy()
    J = out0[1]
    M = root_inverse_of_gram(J)

    def fun(y):
        f, g = prob.fun(p + M @ y)
        return f, M.T @ g

    def eq(y):
        c, C = prob.eq(p + M @ y)
        return c, C @ M

    f0 = prob.fun(p)[0]
    out = minimize(fun, np.zeros(7), eq=eq if prob.n_eq else None, n_eq=prob.n_eq,
                   max_eval=max_eval, eq_tol=1e-13, feas_tol=1e-10, xtol_rel=0.0,
                   ftol_rel=FINISH_FTOL, ftol_abs=1e-30, xtol_abs=FINISH_XTOL)
    if (not out.converged and out.constraint_violation <= 1e-10
            and f0 - out.f <= CONFIRM_GAIN * f0 + F_NEGLIGIBLE):
        # SLSQP kept probing but found nothing: the LM point is its minimum
        out.converged = True
        out.message = ("SLSQP confirms the Gauss-Newton point (gains < %g of F in %d evaluations)"
                       % (CONFIRM_GAIN, out.evaluations))
    out.x = p + M @ out.x
    prob.frozen_feet = None
    # the evaluations with frozen feet stay kept: their feet are converged too, and the
    # finish asks for those at SLSQP's best point
    return out


class HeldEndsFootProblem:
    """F⊥ with held ends in the shape parameters q = (k, s0, ℓ) alone.

    With γ(0) = x_0 and γ(1) = x_n, (a, b) are functions of q (the ``ends``
    modes of :mod:`.fit_reduced`), so the four end equations hold exactly
    and only the tangent conditions remain as constraints: the feasible set
    is far less curved than the same set in seven parameters, where
    Gauss–Newton steps were seen to leave it by 0.1·L.  Each evaluation puts
    the samples at their foot points on the curve of q (warm Newton from the
    last ones) and differentiates at fixed feet (envelope theorem); the
    residuals are the normal components n_i·(γ(τ_i) − x_i).
    """

    def __init__(self, problem, q, tau):
        self.problem = problem
        self.tau = np.array(tau, dtype=float)
        self.tau[0], self.tau[-1] = 0.0, 1.0
        self.sw = np.sqrt(problem.weights)
        self.n_eq = problem.reduced().n_eq
        self.evaluations = 0
        self.sign = 1.0 if q[2] >= 0 else -1.0
        self.X_ends = problem.P[[0, -1], 0] + 1j * problem.P[[0, -1], 1]

    def model(self, q):
        self.evaluations += 1
        q = np.asarray(q, dtype=float)
        if not (np.all(np.isfinite(q)) and q[2] * self.sign > 0):
            return None
        with np.errstate(all="ignore"):
            curve = through_ends(q, self.X_ends[0], self.X_ends[1])
            if curve is None:
                return None
            tau = self.tau.copy()
            tau[1:-1] = feet(curve, self.problem.P[1:-1], tau[1:-1])
            red = self.problem.reduced(tau)
            res = red.residuals(q)
            if res is None:
                return None
            out = red._evaluate(q)
            vel = out["a"] * out["dZ"][:, 1]             # ∝ γ'(τ_i) (∂ζ/∂s times a)
            nrm = 1j * vel / np.abs(vel)
            r = (nrm.conjugate() * out["r"]).real * self.sw
            J = (nrm.conjugate()[:, None] * out["dr"]).real * self.sw[:, None]
            c = C = None
            if red.n_eq:
                c, C = red.eq(q)
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(J))
                and (c is None or (np.all(np.isfinite(c)) and np.all(np.isfinite(C))))):
            return None
        self.tau = tau
        self.curve = curve
        return r, J, c, C
