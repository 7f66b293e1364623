"""Euclidean-invariant designs: the classical system (2) and the turn-limited system (6).

Problem (5) (which is (1) when K = 1 and m = 1): minimise

    E = Σ_{i=1}^{N} [ α ((Ψ_i − Ψ_{i−1}) / (lK))^{2m} + β ] · l

over Ψ₁ … Ψ_{N−1} and the free link length l, with Ψ₀, Ψ_N given and the
closing conditions l Σ_{i=0}^{N} cos Ψ_i = L, Σ_{i=0}^{N} sin Ψ_i = 0.

The unknown vector is x = (Ψ₁, …, Ψ_{N−1}, λ₁, λ₂, l), N + 2 numbers, and the
residual is the paper's system (6) (system (2) for m = 1, K = 1), written as
printed: the Ψ_j equations are ∂G/∂Ψ_j divided by l, the last is ∂G/∂l.

The powers are evaluated as u^{2m−1}/(lK) with u = Δ/(lK) rather than
Δ^{2m−1}/(lK)^{2m}, which is the same number but cannot underflow for m = 100.
"""

import numpy as np


class EuclideanSystem:
    """System (6) for given (K, L, m, N, α, β, Ψ₀, Ψ_N); m = K = 1 gives system (2)."""

    n_multipliers = 2
    free_length = True

    def __init__(self, N, psi0, psiN, L, alpha, beta, K=1.0, m=1):
        self.N, self.psi0, self.psiN = int(N), float(psi0), float(psiN)
        self.L, self.alpha, self.beta = float(L), float(alpha), float(beta)
        self.K, self.m = float(K), int(m)

    # packing ---------------------------------------------------------
    def angles(self, x):
        """Ψ₀ … Ψ_N from the unknown vector."""
        return np.concatenate(([self.psi0], x[:self.N - 1], [self.psiN]))

    def pack(self, psi, multipliers, l):
        return np.concatenate((np.asarray(psi, float)[1:-1], multipliers, [l]))

    def unpack(self, x):
        """(Ψ₀ … Ψ_N, {λ₁, λ₂}, l)."""
        return self.angles(x), {"lambda1": x[-3], "lambda2": x[-2]}, x[-1]

    def link_length(self, x):
        return x[-1]

    def floor_trusted(self, x):
        """Round-off, not an exceeded limit, explains a stall (see newton.py)."""
        u = np.abs(np.diff(self.angles(x))) / (x[-1] * self.K)
        return self.m == 1 or float(np.max(u)) <= 1.02

    # the problem -------------------------------------------------------
    def energy(self, x):
        """Energy (5) ((1) for m = K = 1)."""
        psi, l = self.angles(x), x[-1]
        u = np.diff(psi) / (l * self.K)
        return float(np.sum(self.alpha * u ** (2 * self.m) + self.beta) * l)

    def residual(self, x):
        """System (6): N − 1 Ψ-equations, the two closing conditions, the l-equation."""
        N, m, a = self.N, self.m, self.alpha
        psi = self.angles(x)
        lam1, lam2, l = x[-3], x[-2], x[-1]
        lk = l * self.K
        u = np.diff(psi) / lk                      # Δ_i / (lK), i = 1 … N
        g = u ** (2 * m - 1)
        s, c = np.sin(psi), np.cos(psi)
        inner = slice(1, N)
        r = np.empty(N + 2)
        r[:N - 1] = (2 * m * a / lk) * (g[:-1] - g[1:]) - lam1 * s[inner] + lam2 * c[inner]
        r[N - 1] = l * c.sum() - self.L
        r[N] = s.sum()
        r[N + 1] = (-(2 * m - 1) * a * np.sum(u ** (2 * m)) + N * self.beta
                    + lam1 * c.sum() + lam2 * s.sum())
        return r

    def jacobian(self, x):
        """Analytic Jacobian of :meth:`residual` (checked by finite differences in the tests)."""
        N, m, a = self.N, self.m, self.alpha
        psi = self.angles(x)
        lam1, lam2, l = x[-3], x[-2], x[-1]
        lk = l * self.K
        u = np.diff(psi) / lk
        g = u ** (2 * m - 1)
        dg = (2 * m - 1) * u ** (2 * m - 2) / lk       # d g / d Δ
        s, c = np.sin(psi), np.cos(psi)
        n = N - 1
        J = np.zeros((N + 2, N + 2))
        coef = 2 * m * a / lk
        idx = np.arange(n)
        # Ψ_j appears in Δ_j (+1) and Δ_{j+1} (−1); row j−1, column j−1 in x.
        J[idx, idx] = coef * (dg[:-1] + dg[1:]) - lam1 * c[1:N] - lam2 * s[1:N]
        J[idx[1:], idx[:-1]] = -coef * dg[1:n]
        J[idx[:-1], idx[1:]] = -coef * dg[1:n]
        J[idx, N - 1] = -s[1:N]
        J[idx, N] = c[1:N]
        # both 1/lk and g(u) scale with l: d/dl of coef·(g_j − g_{j+1}) = −2m/l times it
        J[idx, N + 1] = -(2 * m / l) * coef * (g[:-1] - g[1:])
        J[N - 1, idx] = -l * s[1:N]
        J[N - 1, N + 1] = c.sum()
        J[N, idx] = c[1:N]
        du2m = 2 * m * u ** (2 * m - 1) / lk            # d u^{2m} / d Δ
        J[N + 1, idx] = (-(2 * m - 1) * a * (du2m[:-1] - du2m[1:])
                         - lam1 * s[1:N] + lam2 * c[1:N])
        J[N + 1, N - 1] = c.sum()
        J[N + 1, N] = s.sum()
        J[N + 1, N + 1] = (2 * m - 1) * a * 2 * m * np.sum(u ** (2 * m)) / l
        return J

    def multiplier_guess(self, psi, l):
        """Least-squares λ₁, λ₂ for given angles and l (the system is linear in them).

        The paper starts from λ₁ = −β, λ₂ = 0 (§4.1); solving the Ψ- and
        l-equations for the multipliers is as cheap and closer to the answer.
        """
        N, m, a = self.N, self.m, self.alpha
        psi = np.asarray(psi, float)
        lk = l * self.K
        u = np.diff(psi) / lk
        g = u ** (2 * m - 1)
        s, c = np.sin(psi), np.cos(psi)
        A = np.vstack((np.column_stack((-s[1:N], c[1:N])), [[c.sum(), s.sum()]]))
        b = -np.concatenate(((2 * m * a / lk) * (g[:-1] - g[1:]),
                             [-(2 * m - 1) * a * np.sum(u ** (2 * m)) + N * self.beta]))
        lam, *_ = np.linalg.lstsq(A, b, rcond=None)
        return lam

    def admissible(self, x):
        """None if x is a valid design, else the reason it is not."""
        if not x[-1] > 0.0:
            return "the link length l came out non-positive (%.3g)" % x[-1]
        return None
