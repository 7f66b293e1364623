"""Minimum-variation designs: Euclidean (9)–(10) (§6.1) and similarity-invariant (11)–(12) (§6.2).

With D_i = Ψ_{i+1} − 2Ψ_i + Ψ_{i−1} (i = 0 … N) and the phantom angles
Ψ_{−1} = Ψ₀ − θ₀, Ψ_{N+1} = Ψ_N + θ_{N+1} fixed by the end turns:

* (9):  E = Σ_{i=0}^{N} [ α (D_i / l²)² + β ] · l, l free, l Σ cos Ψ_i = L, Σ sin Ψ_i = 0;
* (11): E = α Σ_{i=0}^{N} D_i² + β / Σ cos Ψ_i, l = 1, Σ sin Ψ_i = 0.

Decisions where the printed paper is inconsistent (each checked in the
tests against the energies by finite differences):

* The Lagrangian G of §6.1 prints Nβl, but (9) sums β l over i = 0 … N and
  the l-equation of (10) has (N + 1)β; we use (N + 1)β throughout.
* (10) prints "−4Ψ_{j−1}" twice; the derivative of (9) is the fourth
  difference Ψ_{j+2} − 4Ψ_{j+1} + 6Ψ_j − 4Ψ_{j−1} + Ψ_{j−2}, used here.
* F of §6.2 prints α Σ (Ψ_i − Ψ_{i−1})²; (11) and (12) are the second
  difference squared and its fourth difference, used here.
"""

import numpy as np


def _extended(psi0, inner, psiN, turns):
    """Ψ_{−1}, Ψ₀ … Ψ_N, Ψ_{N+1}."""
    t0, t1 = turns
    return np.concatenate(([psi0 - t0, psi0], inner, [psiN, psiN + t1]))


def _fourth_difference_matrix(n):
    """d(Σ D_i²)/dΨ_j = 2·(fourth difference); its derivative in Ψ₁ … Ψ_{N−1} is 2·P."""
    P = np.zeros((n, n))
    for off, w in ((0, 6.0), (1, -4.0), (2, 1.0)):
        i = np.arange(n - off)
        P[i, i + off] = w
        P[i + off, i] = w
    return P


class MinVariationSystem:
    """System (10); x = (Ψ₁, …, Ψ_{N−1}, λ₁, λ₂, l)."""

    n_multipliers = 2
    free_length = True

    def __init__(self, N, psi0, psiN, L, alpha, beta, turns=(0.0, 0.0)):
        self.N, self.psi0, self.psiN = int(N), float(psi0), float(psiN)
        self.L, self.alpha, self.beta = float(L), float(alpha), float(beta)
        self.turns = (float(turns[0]), float(turns[1]))

    def angles(self, x):
        return np.concatenate(([self.psi0], x[:self.N - 1], [self.psiN]))

    def pack(self, psi, multipliers, l):
        return np.concatenate((np.asarray(psi, float)[1:-1], multipliers, [l]))

    def unpack(self, x):
        return self.angles(x), {"lambda1": x[-3], "lambda2": x[-2]}, x[-1]

    def link_length(self, x):
        return x[-1]

    def floor_trusted(self, x):
        """The 1/l⁴ of (10) sets the round-off floor (see newton.py)."""
        return True

    def _d(self, x):
        ext = _extended(self.psi0, x[:self.N - 1], self.psiN, self.turns)
        D = ext[2:] - 2 * ext[1:-1] + ext[:-2]          # D_0 … D_N
        return D, D[:-2] - 2 * D[1:-1] + D[2:]           # and the fourth differences, j = 1 … N−1

    def energy(self, x):
        """Energy (9)."""
        D, _ = self._d(x)
        l = x[-1]
        return float(np.sum(self.alpha * (D / l ** 2) ** 2 + self.beta) * l)

    def residual(self, x):
        N, a = self.N, self.alpha
        psi = self.angles(x)
        lam1, lam2, l = x[-3], x[-2], x[-1]
        D, F = self._d(x)
        s, c = np.sin(psi), np.cos(psi)
        r = np.empty(N + 2)
        r[:N - 1] = 2 * a * F / l ** 4 - lam1 * s[1:N] + lam2 * c[1:N]
        r[N - 1] = l * c.sum() - self.L
        r[N] = s.sum()
        r[N + 1] = (-3 * a * np.sum((D / l ** 2) ** 2) + (N + 1) * self.beta
                    + lam1 * c.sum() + lam2 * s.sum())
        return r

    def jacobian(self, x):
        N, a = self.N, self.alpha
        psi = self.angles(x)
        lam1, lam2, l = x[-3], x[-2], x[-1]
        D, F = self._d(x)
        s, c = np.sin(psi), np.cos(psi)
        n = N - 1
        idx = np.arange(n)
        J = np.zeros((N + 2, N + 2))
        J[:n, :n] = 2 * a * _fourth_difference_matrix(n) / l ** 4
        J[idx, idx] += -lam1 * c[1:N] - lam2 * s[1:N]
        J[idx, n] = -s[1:N]
        J[idx, n + 1] = c[1:N]
        J[idx, n + 2] = -8 * a * F / l ** 5
        J[n, idx] = -l * s[1:N]
        J[n, n + 2] = c.sum()
        J[n + 1, idx] = c[1:N]
        J[n + 2, idx] = -6 * a * F / l ** 4 - lam1 * s[1:N] + lam2 * c[1:N]
        J[n + 2, n] = c.sum()
        J[n + 2, n + 1] = s.sum()
        J[n + 2, n + 2] = 12 * a * np.sum(D ** 2) / l ** 5
        return J

    def multiplier_guess(self, psi, l):
        N, a = self.N, self.alpha
        x = self.pack(psi, [0.0, 0.0], l)
        D, F = self._d(x)
        s, c = np.sin(psi), np.cos(psi)
        A = np.vstack((np.column_stack((-s[1:N], c[1:N])), [[c.sum(), s.sum()]]))
        b = -np.concatenate((2 * a * F / l ** 4,
                             [-3 * a * np.sum((D / l ** 2) ** 2) + (N + 1) * self.beta]))
        lam, *_ = np.linalg.lstsq(A, b, rcond=None)
        return lam

    def admissible(self, x):
        if not x[-1] > 0.0:
            return "the link length l came out non-positive (%.3g)" % x[-1]
        return None


class SimilarityMinVariationSystem:
    """System (12); x = (Ψ₁, …, Ψ_{N−1}, λ)."""

    n_multipliers = 1
    free_length = False

    def __init__(self, N, psi0, psiN, alpha, beta, turns=(0.0, 0.0)):
        self.N, self.psi0, self.psiN = int(N), float(psi0), float(psiN)
        self.alpha, self.beta = float(alpha), float(beta)
        self.turns = (float(turns[0]), float(turns[1]))

    def angles(self, x):
        return np.concatenate(([self.psi0], x[:self.N - 1], [self.psiN]))

    def pack(self, psi, multipliers, l=1.0):
        return np.concatenate((np.asarray(psi, float)[1:-1], multipliers))

    def unpack(self, x):
        return self.angles(x), {"lambda": x[-1]}, 1.0

    def link_length(self, x):
        return 1.0

    def floor_trusted(self, x):
        return True

    def _d(self, x):
        ext = _extended(self.psi0, x[:self.N - 1], self.psiN, self.turns)
        D = ext[2:] - 2 * ext[1:-1] + ext[:-2]
        return D, D[:-2] - 2 * D[1:-1] + D[2:]

    def energy(self, x):
        """Energy (11)."""
        D, _ = self._d(x)
        return float(self.alpha * np.sum(D ** 2) + self.beta / np.cos(self.angles(x)).sum())

    def residual(self, x):
        N = self.N
        psi = self.angles(x)
        s, c = np.sin(psi), np.cos(psi)
        C = c.sum()
        _, F = self._d(x)
        r = np.empty(N)
        r[:N - 1] = 2 * self.alpha * F + self.beta * s[1:N] / C ** 2 + x[-1] * c[1:N]
        r[N - 1] = s.sum()
        return r

    def jacobian(self, x):
        N = self.N
        psi = self.angles(x)
        s, c = np.sin(psi), np.cos(psi)
        C = c.sum()
        n = N - 1
        idx = np.arange(n)
        J = np.zeros((N, N))
        J[:n, :n] = 2 * self.alpha * _fourth_difference_matrix(n)
        J[:n, :n] += 2 * self.beta * np.outer(s[1:N], s[1:N]) / C ** 3
        J[idx, idx] += self.beta * c[1:N] / C ** 2 - x[-1] * s[1:N]
        J[idx, n] = c[1:N]
        J[n, idx] = c[1:N]
        return J

    def multiplier_guess(self, psi, l=1.0):
        N = self.N
        psi = np.asarray(psi, float)
        s, c = np.sin(psi), np.cos(psi)
        _, F = self._d(self.pack(psi, [0.0]))
        b = -(2 * self.alpha * F + self.beta * s[1:N] / c.sum() ** 2)
        lam, *_ = np.linalg.lstsq(c[1:N, None], b, rcond=None)
        return lam

    def admissible(self, x):
        C = np.cos(self.angles(x)).sum()
        if not C > 0.0:
            return ("the reach Σ cos Ψ_i came out %.3g; (11) needs it positive" % C)
        return None
