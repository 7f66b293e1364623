"""Similarity-invariant designs: system (4) (§3) and the turn-limited system (8) (§5).

Problem (7): with unit links (l = 1) and the end free to slide along the
positive x-axis, minimise

    E = α Σ_{i=1}^{N} ((Ψ_i − Ψ_{i−1}) / K)^{2m} + β / Σ_{i=0}^{N} cos Ψ_i

subject to Σ sin Ψ_i = 0 and Σ cos Ψ_i > 0.  Here K is a turn *angle* per
joint (l = 1), not a curvature.

Decision: problem (3) is (7) with K = 1, m = 1, α = 1, β = 0 — the paper
itself solves (4) that way (§3.1).  The ``similarity`` kind keeps α and β
free (E = α Σ θ_i² + β/Σ cos Ψ_i); with the defaults α = 1, β = 0 it is
exactly (3), and its residual is exactly (4).

The unknown vector is x = (Ψ₁, …, Ψ_{N−1}, λ), N numbers.
"""

import numpy as np


class SimilaritySystem:
    """System (8) for given (K, m, N, α, β, Ψ₀, Ψ_N); K = m = α = 1, β = 0 gives (4)."""

    n_multipliers = 1
    free_length = False

    def __init__(self, N, psi0, psiN, alpha, beta, K=1.0, m=1):
        self.N, self.psi0, self.psiN = int(N), float(psi0), float(psiN)
        self.alpha, self.beta = float(alpha), float(beta)
        self.K, self.m = float(K), int(m)

    def angles(self, x):
        return np.concatenate(([self.psi0], x[:self.N - 1], [self.psiN]))

    def pack(self, psi, multipliers, l=1.0):
        return np.concatenate((np.asarray(psi, float)[1:-1], multipliers))

    def unpack(self, x):
        """(Ψ₀ … Ψ_N, {λ}, l = 1)."""
        return self.angles(x), {"lambda": x[-1]}, 1.0

    def link_length(self, x):
        return 1.0

    def floor_trusted(self, x):
        """Round-off, not an exceeded limit, explains a stall (see newton.py)."""
        return self.m == 1 or float(np.max(np.abs(np.diff(self.angles(x))))) <= 1.02 * self.K

    def energy(self, x):
        """Energy (7) ((3) for K = m = α = 1, β = 0)."""
        psi = self.angles(x)
        u = np.diff(psi) / self.K
        return float(self.alpha * np.sum(u ** (2 * self.m)) + self.beta / np.cos(psi).sum())

    def _bending(self, psi):
        """The ∂/∂Ψ_j of the bending term, j = 1 … N − 1, and its tridiagonal Jacobian."""
        m, K = self.m, self.K
        u = np.diff(psi) / K
        g = u ** (2 * m - 1)
        dg = (2 * m - 1) * u ** (2 * m - 2) / K
        coef = 2 * m * self.alpha / K
        return coef * (g[:-1] - g[1:]), coef * dg

    def residual(self, x):
        """System (8): N − 1 Ψ-equations and Σ sin Ψ_i = 0."""
        N = self.N
        psi = self.angles(x)
        lam = x[-1]
        s, c = np.sin(psi), np.cos(psi)
        C = c.sum()
        bend, _ = self._bending(psi)
        r = np.empty(N)
        r[:N - 1] = bend + self.beta * s[1:N] / C ** 2 + lam * c[1:N]
        r[N - 1] = s.sum()
        return r

    def jacobian(self, x):
        N = self.N
        psi = self.angles(x)
        lam = x[-1]
        s, c = np.sin(psi), np.cos(psi)
        C = c.sum()
        _, cdg = self._bending(psi)
        n = N - 1
        idx = np.arange(n)
        J = np.zeros((N, N))
        J[idx, idx] = cdg[:-1] + cdg[1:]
        J[idx[1:], idx[:-1]] = -cdg[1:n]
        J[idx[:-1], idx[1:]] = -cdg[1:n]
        # d/dΨ_k of β sin Ψ_j / C²: diagonal β cos Ψ_j / C², plus 2β sin Ψ_j sin Ψ_k / C³
        J[:n, :n] += 2 * self.beta * np.outer(s[1:N], s[1:N]) / C ** 3
        J[idx, idx] += self.beta * c[1:N] / C ** 2 - lam * s[1:N]
        J[idx, n] = c[1:N]
        J[n, idx] = c[1:N]
        return J

    def multiplier_guess(self, psi, l=1.0):
        psi = np.asarray(psi, float)
        N = self.N
        s, c = np.sin(psi), np.cos(psi)
        bend, _ = self._bending(psi)
        b = -(bend + self.beta * s[1:N] / c.sum() ** 2)
        lam, *_ = np.linalg.lstsq(c[1:N, None], b, rcond=None)
        return lam

    def admissible(self, x):
        C = np.cos(self.angles(x)).sum()
        if not C > 0.0:
            return ("the reach Σ cos Ψ_i came out %.3g; (3)/(7) need it positive "
                    "(the end must land on the positive x-axis)" % C)
        return None
