"""Intrinsic coordinates for the last polish: curvature data and the midpoint frame.

In (k, s0, ℓ, S, φ, x0, y0) the nearly straight elastica are badly
conditioned (Gauss–Newton condition ~1e11): a short piece near an
inflection of ζ_k with k ≈ 1 and a long piece of a small-amplitude ζ_k
look alike, and moving between them changes every parameter at once
(on the nearly straight Bézier two nearby minima differ by 9% in S and by
3.6 curve lengths in x0).  The fit's local solvers then stop in that long
curved valley, up to 30% above its bottom in F.

The chart used here describes the same curve by what stays put along that
valley.  Curvature of the elastica obeys κ'' = C·κ − κ³/2 (from θ'' = −sin θ,
(2.2), and its first integral); with arc length scaled to the segment
(t ∈ [0, 1], κ̂ = L·κ) the curvature of ζ_k, 2k·cn (2.4), gives at the
midpoint s_m = s0 + ℓ/2

    u1 = κ̂(½)  = 2kℓ·cn(s_m)
    u2 = κ̂'(½) = −2kℓ²·sn(s_m)·dn(s_m)
    u3 = C     = ℓ²(2k² − 1)

(d²(2k cn)/ds² = (2k² − 1)·2k cn − (2k cn)³/2, the Jacobi identities).  These
three determine the shape up to similarity — κ̂(t) solves the ODE from
(u1, u2) at t = ½ — and for nearly straight curves they enter the
curve almost linearly (κ̂ ≈ u1 + u2 (t − ½) + u3 u2 (t − ½)³/6 + …: the
linearized elastica).  The similarity is given by the midpoint γ(½), the
tangent angle θ(½) there and the length L = S|ℓ|.  So

    v = (u1, u2, u3, γ_x(½), γ_y(½), θ(½), L).

v(p) is explicit; p(v) needs (k, s0, ℓ) from u, solved by Newton from the
previous point (the chart is local: ℓ keeps its sign, s0 its period), the
rest is explicit.  dp/dv is the inverse of the analytic dv/dp.
"""

import math

import numpy as np

from .elastica import Elastica
from .elliptic import evaluate
from ..errors import ElasticaError


def _data_from(ev, q, jacobian):
    """u(q) and (if asked) ∂u/∂q from the Jacobi values at the midpoint s_m (module doc)."""
    k, s0, ell = q
    cn, sn, dn = float(ev.cn[0]), float(ev.sn[0]), float(ev.dn[0])
    h = sn * dn                                  # −κ_ζ'/(2k)
    u = np.array([2 * k * ell * cn, -2 * k * ell * ell * h, ell * ell * (2 * k * k - 1)])
    if not jacobian:
        return u, None
    cn_k, sn_k, dn_k = float(ev.cn_k[0]), float(ev.sn_k[0]), float(ev.dn_k[0])
    h_s = cn * (dn * dn - k * k * sn * sn)       # d(sn dn)/ds
    h_k = sn_k * dn + sn * dn_k
    J = np.array([
        [2 * ell * (cn + k * cn_k), -2 * k * ell * h, 2 * k * cn - k * ell * h],
        [-2 * ell * ell * (h + k * h_k), -2 * k * ell * ell * h_s,
         -4 * k * ell * h - k * ell * ell * h_s],
        [4 * k * ell * ell, 0.0, 2 * ell * (2 * k * k - 1)],
    ])
    return u, J


def _midpoint(q, jacobian):
    """(s_m, Evaluation) at the midpoint s_m = s0 + ℓ·½: one Jacobi evaluation serves
    u, ∂u/∂q, γ(½), θ(½) and their partials (a fit's chart step needs all of them)."""
    k, s0, ell = (float(x) for x in q)
    s = np.array([s0 + ell * 0.5])              # the same rounding as Elastica._s at t = ½
    return s, evaluate(s, k, want_dk=jacobian)


def curvature_data(q, jacobian=True):
    """u(q) = (κ̂(½), κ̂'(½), C) and (if asked) ∂u/∂(k, s0, ℓ) (module doc)."""
    q = tuple(float(x) for x in q)
    return _data_from(_midpoint(q, jacobian)[1], q, jacobian)


#: Newton on u(q) = u* stops below this residual (relative to |u*|); the
#: elliptic functions' own rounding (~1e-15 of their largest term) sets the floor
DATA_TOL = 1e-14
DATA_ACCEPT = 1e-12


def _solve3(J, b):
    """J⁻¹b for a 3×3 J by Cramer's rule (np.linalg.solve costs 10× more under OpenBLAS threads)."""
    a, c = J.tolist(), b.tolist()
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
           - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    if not (det != 0.0 and math.isfinite(det)):
        raise np.linalg.LinAlgError("singular curvature-data Jacobian")
    x = []
    for j in range(3):
        m = [row[:] for row in a]
        for i in range(3):
            m[i][j] = c[i]
        x.append((m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                  - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                  + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det)
    return np.array(x)


def _shape_and_evaluation(u, q_near, iterations=12, backtrack=6):
    """(q, s_m, Evaluation with ∂/∂k at q, ∂u/∂q) with curvature_data(q) = u, or None.

    Damped Newton from q_near; every trial point is evaluated once, with
    its k-derivatives, so an accepted trial carries the Jacobian of the next
    step (one Jacobi evaluation per Newton step).  Newton stops at DATA_TOL or
    when a step no longer reduces the residual; the answer is accepted if its
    residual is below DATA_ACCEPT (relative).
    """
    q = np.array(q_near, dtype=float)
    target = np.asarray(u, dtype=float)
    scale = 1.0 + float(np.abs(target).max())
    try:
        s, ev = _midpoint(q, True)
        r, J = _data_from(ev, tuple(q.tolist()), True)
        norm = float(np.abs(r - target).max())
        for _ in range(iterations):
            if norm <= DATA_TOL * scale:
                break
            dq = _solve3(J, target - r)
            step, improved = 1.0, False
            # backtrack (keep k > 0 and ℓ's sign, reduce |r|) only while |r| is not yet
            # acceptable; near the rounding floor a full step that fails ends Newton
            tries = 1 if norm <= DATA_ACCEPT * scale else backtrack
            for _ in range(tries):
                trial = q + step * dq
                if trial[0] > 0 and trial[2] * q[2] > 0:
                    s_t, ev_t = _midpoint(trial, True)
                    r_t, J_t = _data_from(ev_t, tuple(trial.tolist()), True)
                    r_new = float(np.abs(r_t - target).max())
                    if r_new < norm:
                        improved = True
                        break
                step *= 0.5
            if not improved:
                break
            q, norm, s, ev, r, J = trial, r_new, s_t, ev_t, r_t, J_t
        return (q, s, ev, J) if norm <= DATA_ACCEPT * scale else None
    except (np.linalg.LinAlgError, ElasticaError, ValueError):
        return None


def shape_from_data(u, q_near, iterations=12):
    """(k, s0, ℓ) with curvature_data = u, by damped Newton from q_near; None if it fails."""
    found = _shape_and_evaluation(u, q_near, iterations)
    return None if found is None else found[0]


class IntrinsicChart:
    """p ↔ v for one polish run (module doc); p = (k, s0, ℓ, S, φ, x0, y0).

    Every map is taken from one Jacobi evaluation at the midpoint: the one of
    the last ``to_p`` serves the ``dv_dp`` that follows at the same p.
    """

    HALF = np.array([0.5])

    def __init__(self, p):
        self.q_first = self.q_last = np.asarray(p[:3], dtype=float)
        self._last = None               # (p as a tuple, s_m, Evaluation, ∂u/∂q)

    def _at_midpoint(self, p):
        key = tuple(float(x) for x in p)
        if self._last is not None and self._last[0] == key:
            return self._last[1:]
        s, ev = _midpoint(key[:3], True)
        Ju = _data_from(ev, key[:3], True)[1]
        self._last = (key, s, ev, Ju)
        return s, ev, Ju

    @staticmethod
    def _curve(p, s, ev):
        """The Elastica of p with the midpoint evaluation already in place."""
        el = Elastica(*p)
        el.remember_evaluation(s, ev)
        return el

    def to_v(self, p):
        s, ev, _ = self._at_midpoint(p)
        el = self._curve(p, s, ev)
        u = _data_from(ev, tuple(float(x) for x in p[:3]), False)[0]
        g = el.points(self.HALF)[0]
        th = float(el.tangent_angle(self.HALF)[0])
        return np.concatenate([u, g, [th, el.S * abs(el.ell)]])

    def dv_dp(self, p):
        s, ev, Ju = self._at_midpoint(p)
        el = self._curve(p, s, ev)
        D = np.zeros((7, 7))
        D[:3, :3] = Ju
        D[3:5, :] = el.jacobian(self.HALF)[0]
        D[5, :] = el.tangent_angle_jacobian(self.HALF)[0]
        D[6, 2] = el.S * math.copysign(1.0, el.ell)
        D[6, 3] = abs(el.ell)
        return D

    def to_p(self, v):
        """p for chart point v, or None when no shape near the last one has these data."""
        found = _shape_and_evaluation(v[:3], self.q_last)
        if found is None:  # Newton from the last point failed: try from where the run began
            found = _shape_and_evaluation(v[:3], self.q_first)
        if found is None:
            return None
        q, s, ev, Ju = found
        k, s0, ell = (float(x) for x in q)
        S = v[6] / abs(ell)
        if not (S > 0 and math.isfinite(S)):
            return None
        bare = self._curve((k, s0, ell, S, 0.0, 0.0, 0.0), s, ev)
        phi = float(v[5] - float(bare.tangent_angle(self.HALF)[0]))
        g = self._curve((k, s0, ell, S, phi, 0.0, 0.0), s, ev).points(self.HALF)[0]
        self.q_last = q
        p = np.array([k, s0, ell, S, phi, v[3] - g[0], v[4] - g[1]])
        self._last = (tuple(p.tolist()), s, ev, Ju)
        return p


class ChartedProblem:
    """A :class:`.fit_foot.FootProblem` seen in intrinsic coordinates v."""

    def __init__(self, prob, p):
        self.prob = prob
        self.chart = IntrinsicChart(p)
        self._key = None

    def _at(self, v):
        key = tuple(v)
        if key != self._key:
            p = self.chart.to_p(np.asarray(v, dtype=float))
            T = None
            if p is not None:
                try:
                    D = self.chart.dv_dp(p)
                    # an SVD, not inv: OpenBLAS threads LAPACK's inverse even at 7×7
                    U, sv, Vt = np.linalg.svd(D)
                    if not sv[-1] > 1e-14 * sv[0]:  # k = 0: s0 is no coordinate of u
                        raise np.linalg.LinAlgError("singular chart")
                    T = (Vt.T / sv) @ U.T  # dp/dv
                except (np.linalg.LinAlgError, ElasticaError):
                    p = None
            self._key, self._val = key, (p, T)
        return self._val

    def to_p(self, v):
        return self._at(v)[0]

    def regular(self, v):
        """True when v maps to parameters with an invertible chart Jacobian."""
        p, T = self._at(v)
        return p is not None and T is not None and bool(np.all(np.isfinite(T)))

    def fun(self, v):
        p, T = self._at(v)
        if p is None:
            return 1e300, np.zeros(7)
        f, g = self.prob.fun(p)
        return f, T.T @ g

    def eq(self, v):
        p, T = self._at(v)
        n = self.prob.n_eq_of[self.prob.mode]
        if p is None:
            return np.full(n, 1e3), np.zeros((n, 7))
        c, J = self.prob.eq(p)
        return c, J @ T

    def model(self, v):
        """(r, J, c, C) of the wrapped problem's ``model`` with Jacobians in v, or None."""
        p, T = self._at(v)
        if p is None or T is None or not np.all(np.isfinite(T)):
            return None
        out = self.prob.model(p)
        if out is None:
            return None
        r, J, c, C = out
        return r, J @ T, c, (C @ T if C is not None else None)

    def gauss_newton_hessian(self, v):
        p, T = self._at(v)
        return T.T @ self.prob.gauss_newton_hessian(p) @ T


#: Newton steps of one chart evaluation (a trial point it does not reach is a rejected step:
#: no long backtracking, full steps from a first-order prediction converge in one or two)
SHAPE_NEWTON = 5


class ShapeDataChart:
    """q = (k, s0, ℓ) ↔ u = curvature data (module doc), for the held-ends geometric stage.

    With both ends held the similarity is fixed and only the shape is left;
    in u nearly straight and nearly circular shapes are no longer the long
    curved valleys they are in (log k, s0, log|ℓ|).  Local like
    :class:`IntrinsicChart` (Newton from the last point; ℓ keeps its sign).
    """

    def __init__(self, q):
        self.q_first = self.q_last = np.asarray(q, dtype=float)
        self._last = None              # (u as a tuple, q, ∂q/∂u)

    def regular(self, q):
        u, J = curvature_data(q)
        try:
            _solve3(J, np.ones(3))
        except np.linalg.LinAlgError:
            return False
        return bool(q[0] > 0 and np.all(np.isfinite(J)))

    def to_z(self, q):
        return curvature_data(q, False)[0]

    def _at(self, z):
        key = tuple(float(x) for x in z)
        if self._last is None or self._last[0] != key:
            found = None
            if self._last is not None and self._last[2] is not None:
                # Newton from the first-order prediction: one step is then usually enough
                u0, q0, dq = self._last
                guess = q0 + dq @ (np.asarray(z, dtype=float) - np.asarray(u0))
                if guess[0] > 0 and guess[2] * q0[2] > 0:
                    found = _shape_and_evaluation(z, guess, SHAPE_NEWTON, 1)
            if found is None:
                # a shape far from the last one (the step is then rejected: no second try)
                found = _shape_and_evaluation(z, self.q_last, SHAPE_NEWTON, 2)
            if found is None:
                self._last = (key, None, None)
            else:
                q, _, _, Ju = found
                try:
                    inv = np.column_stack([_solve3(Ju, e) for e in np.eye(3)])
                except np.linalg.LinAlgError:
                    inv = None
                self.q_last = q
                self._last = (key, q, inv)
        return self._last[1:]

    def charted(self, model):
        """``model`` in q seen in u (chain rule on both Jacobians); None outside the chart."""
        def in_u(z):
            q, dq = self._at(z)
            if q is None or dq is None:
                return None
            out = model(q)
            if out is None:
                return None
            r, J, c, C = out
            return r, J @ dq, c, (C @ dq if C is not None else None)
        return in_u

    def to_q(self, z):
        return self._at(z)[0]
