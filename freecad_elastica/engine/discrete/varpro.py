"""Reduced objectives of the discrete fit: the similarity (a, b) projected out (variable projection).

Points are complex: ζₙ = a·Pₙ(s) + b with a = h·e^{iφ}, b = γ₀ and the shape s = (ω, q, k)
(:mod:`.shape`).  ℒ = ½Σ|ζₙ − Gₙ|² of (4.1) is quadratic in (a, b), and the endpoint
conditions are linear in (a, b), so for each constraint set (a, b) is eliminated exactly:

* free:       (a, b) by complex least squares; ∇ℒ by the envelope theorem, Re Σ r̄·a·∂P.
* endpoints:  b = G₀, a = (G_{N−1} − G₀)/P_{N−1}; ∇ℒ by the chain rule through a(s).
* tangents:   the start tangent fixes φ = τ₀ − θ̃₀(s), (h ≥ 0, b) by real/complex least
              squares (envelope again); one shape constraint θ̃_{N−1} − θ̃₀ = Δτ.
* both:       a, b from the endpoints; constraints θ̃_{N−1} − θ̃₀ = Δτ and
              arg(a·e^{i(θ̃₀ − τ₀)}) = 0.

The tangent of a discrete elastica at an end vertex is taken to be θ₀ (resp. θ_{N−1}), the
potential of (3.20) (decision): θₙ samples the continuous tangent angle at the vertex
(second order, since ψₙ = (θₙ + θₙ₊₁)/2 is the link's), whereas the end link's ψ₀ lags by h/2.
"""

import cmath
import math

import numpy as np

from .potential import theta_partials
from .shape import shape_frame

MODES = ("free", "endpoints", "tangents", "both")


class Reduced:
    """ℒ(s) and its constraints for one target polyline G (complex, N) and one mode."""

    def __init__(self, G, mode, tau0=0.0, dtau=0.0):
        self.G = np.asarray(G, dtype=complex)
        self.N = len(self.G)
        self.mode = mode
        self.tau0 = float(tau0)
        self.dtau = float(dtau)
        self.n_eq = {"free": 0, "endpoints": 0, "tangents": 1, "both": 2}[mode]
        self._cache = None

    # -- similarity for a shape ------------------------------------------------------
    def solve(self, s, derivatives=True):
        """(a, b, frame, da/ds or None) for the shape s (the last one is cached: SLSQP asks
        for the objective and the constraints at the same point)."""
        key = (float(s[0]), float(s[1]), float(s[2]), bool(derivatives))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        out = self._solve(s, derivatives)
        self._cache = (key, out)
        return out

    def _solve(self, s, derivatives):
        f = shape_frame(s[0], s[1], s[2], self.N, derivatives)
        G, P = self.G, f.P
        da = None
        if self.mode in ("endpoints", "both"):
            end = P[-1]
            b = G[0]
            a = (G[-1] - G[0]) / end if end != 0 else complex(np.inf)
            if derivatives:
                da = -a * f.dP[-1] / end
        elif self.mode == "free":
            Pc, Gc = P - P.mean(), G - G.mean()
            den = float(np.vdot(Pc, Pc).real)
            a = np.vdot(Pc, Gc) / den if den > 0 else 0j
            b = G.mean() - a * P.mean()
        else:  # tangents: a = h·e^{iφ(s)}, h real
            rot = cmath.exp(1j * (self.tau0 - f.theta[0]))
            Q = rot * P
            Qc, Gc = Q - Q.mean(), G - G.mean()
            den = float(np.vdot(Qc, Qc).real)
            # the best h >= 0 (ℒ is a convex quadratic in h; h < 0 would reverse the tangents)
            h = max(float(np.vdot(Qc, Gc).real) / den, 0.0) if den > 0 else 0.0
            a = h * rot
            b = G.mean() - a * P.mean()
            if derivatives:  # explicit dependence of a on s through φ(s), h held (envelope)
                da = -1j * a * f.dtheta[0]
        return a, b, f, da

    # -- objective and constraints ---------------------------------------------------
    def objective(self, s):
        """(ℒ, ∇ℒ) at shape s."""
        a, b, f, da = self.solve(s)
        r = a * f.P + b - self.G
        value = 0.5 * float(np.vdot(r, r).real)
        dr = a * f.dP
        if da is not None:
            dr = dr + f.P[:, None] * da[None, :]
        grad = np.real(np.conj(r) @ dr)
        return value, grad

    def gauss_newton(self, s):
        """Re(JᴴJ) (3 × 3) of the residual r(s) of the reduced problem — a preconditioner.

        For the projected modes (free, tangents) the columns a·∂P are projected off span{P, 1}
        (Kaufman's approximation of the variable-projection Jacobian).
        """
        a, _, f, da = self.solve(s)
        J = a * f.dP
        if da is not None:
            J = J + f.P[:, None] * da[None, :]
        if self.mode in ("free", "tangents"):
            B = np.column_stack([f.P, np.ones(self.N)])
            coef, *_ = np.linalg.lstsq(B, J, rcond=None)
            J = J - B @ coef
        return np.real(J.conj().T @ J)

    def turning(self, s):
        """(θ̃_{N−1} − θ̃₀ − Δτ, its gradient in s) from the two end vertices alone (cheap)."""
        u = np.array([s[1], s[1] + s[0] * (self.N - 1)])
        th, th_u, th_k = theta_partials(u, s[2])
        m = self.N - 1
        grad = 2.0 * np.array([th_u[1] * m, th_u[1] - th_u[0], th_k[1] - th_k[0]])
        return 2.0 * (th[1] - th[0]) - self.dtau, grad

    def constraints(self, s):
        """(c, ∂c/∂s) of the mode's tangent conditions (shape (n_eq,), (n_eq, 3))."""
        if self.n_eq == 0:
            return np.zeros(0), np.zeros((0, 3))
        a, _, f, da = self.solve(s)
        c = [f.theta[-1] - f.theta[0] - self.dtau]
        J = [f.dtheta[-1] - f.dtheta[0]]
        if self.mode == "both":
            w = a * cmath.exp(1j * (f.theta[0] - self.tau0))
            c.append(math.atan2(w.imag, w.real))
            J.append(np.imag(da / a) + f.dtheta[0])
        return np.array(c), np.array(J)
