"""The optimizer's coordinates for the reduced discrete fit, and one preconditioned SLSQP run.

:class:`Chart` — x = (c·ℓ, c·q_mid, k) with c = √(1 + k²), ℓ = (N−1)·ω the elliptic span of
the whole curve and q_mid = q + ℓ/2 its middle.  For k ≫ 1, Θ = am(k·u, 1/k) depends on k·u,
so c·ℓ ≈ kℓ is the amplitude span, which stays put while k runs along the valley towards
the circle (k → ∞); for k ≪ 1, c ≈ 1.  All three are O(1) — SLSQP's quasi-Newton model
needs that.

:class:`TurningEliminated` — for fits with fixed tangents.  The condition
θ̃_{N−1} − θ̃₀ = Δτ (the total turning) is solved for x₀ = c·ℓ by Newton's method at every
point, so SLSQP works on (x₁, x₂) alone, with the gradient by the implicit-function
theorem.  (Given to SLSQP as an equality constraint, the turning made it creep along the
curved constraint manifold for hundreds of evaluations on the near-circular example.)
"""

import math

import numpy as np

from ..errors import ElasticaError
from ..slsqp import minimize

#: bounds on (c·ℓ, c·q_mid, k): loose, only to keep SLSQP in meaningful territory
LOWER = np.array([-1e4, -1e5, 0.0])
UPPER = np.array([1e4, 1e5, 1e3])
#: Newton steps allowed for the turning condition (it converges in a handful when it does)
NEWTON_ITERATIONS = 20


class Chart:
    """ℒ and its tangent constraints of a :class:`.varpro.Reduced` in the variables x."""

    def __init__(self, red):
        self.red = red
        self.m = red.N - 1
        self.n_eq = red.n_eq
        self.lower, self.upper = LOWER, UPPER
        self._turnings = {}

    def shape_of(self, x):
        x = np.asarray(x, dtype=float)
        c = math.sqrt(1.0 + x[2] ** 2)
        ell, qmid = x[0] / c, x[1] / c
        return np.array([ell / self.m, qmid - 0.5 * ell, x[2]])

    def x_of(self, s):
        c = math.sqrt(1.0 + s[2] ** 2)
        ell = s[0] * self.m
        return np.array([c * ell, c * (s[1] + 0.5 * ell), s[2]])

    def ds_dx(self, x):
        k = float(x[2])
        c = math.sqrt(1.0 + k * k)
        dc = k / c
        dell = np.array([1.0 / c, 0.0, -x[0] * dc / c ** 2])
        dqmid = np.array([0.0, 1.0 / c, -x[1] * dc / c ** 2])
        return np.array([dell / self.m, dqmid - 0.5 * dell, [0.0, 0.0, 1.0]])

    def objective(self, x):
        f, g = self.red.objective(self.shape_of(x))
        return f, g @ self.ds_dx(x)

    def constraints(self, x):
        c, J = self.red.constraints(self.shape_of(x))
        return c, J @ self.ds_dx(x)

    def turning(self, x):
        """The turning condition and its gradient in x (see :meth:`.varpro.Reduced.turning`).

        Remembered per point: Newton's last iterate is asked for again by the implicit
        gradient, and each evaluation of the elliptic functions has a fixed cost.
        """
        key = (float(x[0]), float(x[1]), float(x[2]))
        hit = self._turnings.get(key)
        if hit is None:
            c, g = self.red.turning(self.shape_of(x))
            hit = (c, g @ self.ds_dx(x))
            if len(self._turnings) > 5000:
                self._turnings.clear()
            self._turnings[key] = hit
        return hit

    def gn_diag(self, x):
        D = self.ds_dx(x)
        return np.diag(D.T @ self.red.gauss_newton(self.shape_of(x)) @ D)


class TurningEliminated:
    """The tangent-constrained problem with the turning condition solved for x₀."""

    def __init__(self, red):
        self.chart = Chart(red)
        self.n_eq = red.n_eq - 1  # the start-tangent condition of "both" stays a constraint
        self.lower, self.upper = LOWER[1:], UPPER[1:]
        self._last = None
        self._solved = {}  # y → x₀, so that a point SLSQP saw maps to the same x₀ again

    def _solve_x0(self, y, guess=None):
        """x₀ with turning(x₀, y) = Δτ, by safeguarded Newton; None if it does not converge."""
        key = (float(y[0]), float(y[1]))
        if guess is None and key in self._solved:
            return self._solved[key]
        x0 = self._newton(y, self._last if guess is None else guess)
        if len(self._solved) > 5000:
            self._solved.clear()
        self._solved[key] = x0
        return x0

    def _newton(self, y, x0):
        x0 = 0.0 if x0 is None else float(x0)
        for _ in range(NEWTON_ITERATIONS):
            x = np.array([x0, y[0], y[1]])
            try:
                g, grad = self.chart.turning(x)
            except (ValueError, ElasticaError):
                return None
            dg = grad[0]
            if abs(g) <= 1e-12:
                return x0
            if not (math.isfinite(g) and math.isfinite(dg)) or dg == 0.0:
                return None
            step = -g / dg
            limit = 0.5 * max(1.0, abs(x0))
            x0 += max(-limit, min(limit, step))
        return None

    def x_of(self, s):
        x = self.chart.x_of(s)
        x0 = self._solve_x0(x[1:], guess=x[0])
        if x0 is None or self._dx0_dy(np.array([x0, x[1], x[2]])) is None:
            return None
        self._last = x0
        self._solved[(float(x[1]), float(x[2]))] = x0
        return x[1:]

    def full_x(self, y):
        x0 = self._solve_x0(y)
        if x0 is None or self._dx0_dy(np.array([x0, y[0], y[1]])) is None:
            return None
        self._last = x0
        return np.array([x0, y[0], y[1]])

    def shape_of(self, y):
        x = self.full_x(y)
        if x is None:
            raise ElasticaError("the fixed total turning cannot be met at this shape")
        return self.chart.shape_of(x)

    def _dx0_dy(self, x):
        """∂x₀/∂y from the turning condition, or None where it does not fix x₀ (k = 0)."""
        _, t = self.chart.turning(x)
        if not (t[0] != 0.0 and np.all(np.isfinite(t))):
            return None
        return -t[1:] / t[0]

    def _implicit(self, x, grad_x):
        """d/dy of a function of x(y) with x₀ from the turning condition."""
        return grad_x[..., 1:] + grad_x[..., :1] * self._dx0_dy(x)

    def objective(self, y):
        x = self.full_x(y)
        if x is None:
            return math.inf, np.zeros(2)
        f, g = self.chart.objective(x)
        return f, self._implicit(x, g)

    def constraints(self, y):
        x = self.full_x(y)
        if x is None:
            return np.full(self.n_eq, math.inf), np.zeros((self.n_eq, 2))
        c, J = self.chart.constraints(x)
        return c[1:], self._implicit(x, J[1:])

    def gn_diag(self, y):
        x = self.full_x(y)
        if x is None:
            return np.ones(2)
        T = np.vstack([self._dx0_dy(x), np.eye(2)])  # dx/dy
        D = self.chart.ds_dx(x) @ T
        return np.diag(D.T @ self.chart.red.gauss_newton(self.chart.shape_of(x)) @ D)


def run(problem, y0, *, max_eval, eq_tol, ftol_rel, xtol_rel):
    """One SLSQP run from y0, diagonally preconditioned; returns the outcome with x a shape
    (None if no point of the run maps back to a shape).

    SLSQP starts its quasi-Newton model from the identity, so it works in y/d with
    dᵢ = 1/√Hᵢᵢ, H the Gauss–Newton matrix at the start: every variable then has unit
    curvature.  (A diagonal scaling keeps the box bounds; a full Cholesky scaling lost to
    it on the near-circular and near-straight examples, where H has condition numbers near
    1e11 and negative curvature along the flat direction.)
    """
    d = _scales(problem, y0)

    def fun(v):
        f, g = problem.objective(v * d)
        return f, g * d

    def eq(v):
        c, J = problem.constraints(v * d)
        return c, J * d[None, :]

    out = minimize(fun, y0 / d, eq=eq if problem.n_eq else None, n_eq=problem.n_eq,
                   lower=problem.lower / d, upper=problem.upper / d, eq_tol=eq_tol,
                   max_eval=max_eval, ftol_rel=ftol_rel, xtol_rel=xtol_rel)
    try:
        out.x = problem.shape_of(out.x * d)
    except ElasticaError:
        return None
    return out


def _scales(problem, y0):
    """1/√Hᵢᵢ (floored where H is degenerate); ones if H cannot be formed."""
    try:
        diag = problem.gn_diag(y0)
    except (ValueError, ElasticaError):
        return np.ones(len(y0))
    floor = 1e-12 * max(float(np.max(diag)), 1e-300)
    d = 1.0 / np.sqrt(np.maximum(diag, floor))
    return d if np.all(np.isfinite(d)) and np.all(d > 0) else np.ones(len(y0))
