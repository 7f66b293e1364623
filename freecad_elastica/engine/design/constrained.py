"""Fall-back: SLSQP on the constrained problem itself, then Newton on the system.

When Newton from the paper's starts finds no root, the energy is minimised
directly under the closing conditions (l Σ cos Ψ_i = L and Σ sin Ψ_i = 0 for
the Euclidean kinds, Σ sin Ψ_i = 0 for the similarity kinds) with scipy's
SLSQP, and Newton polishes the answer to the tolerance.  The gradient of
the energy is the kind's residual with the multipliers set to zero (each
Ψ-equation of (2), (6), (10) is ∂E/∂Ψ_j divided by l; the l-equation is
∂E/∂l), so no second derivation is needed.

This also tells the caller *why* a similarity problem may have no answer:
the minimiser can have Σ cos Ψ_i < 0, i.e. the end would land on the
negative x-axis, which (3), (7), (11) exclude.
"""

import numpy as np
from scipy.optimize import minimize

from .newton import newton


def slsqp_then_newton(system, psi, l, tol, accept, max_iter=400):
    """Return (x, NewtonOutcome) or None if SLSQP fails outright."""
    N = system.N
    n = N - 1
    zeros = np.zeros(system.n_multipliers)
    free = system.free_length

    def full(y):
        if free:
            return np.concatenate((y[:n], zeros, y[n:]))
        return np.concatenate((y, zeros))

    def energy(y):
        return system.energy(full(y))

    def grad(y):
        r = system.residual(full(y))
        if free:
            return np.concatenate((r[:n] * y[-1], [r[-1]]))
        return r[:n]

    def closing(y):
        psi_ = system.angles(full(y))
        c = [np.sin(psi_).sum()]
        if free:
            c.insert(0, y[-1] * np.cos(psi_).sum() - system.L)
        return np.array(c)

    def closing_jac(y):
        psi_ = system.angles(full(y))
        row_s = np.cos(psi_[1:N])
        if not free:
            return row_s[None, :]
        row_c = np.concatenate((-y[-1] * np.sin(psi_[1:N]), [np.cos(psi_).sum()]))
        return np.vstack((row_c, np.concatenate((row_s, [0.0]))))

    y0 = np.asarray(psi, float)[1:-1]
    bounds = [(None, None)] * n
    if free:
        y0 = np.append(y0, l)
        bounds.append((1e-12 * max(l, 1.0), None))
    with np.errstate(all="ignore"):
        try:
            res = minimize(energy, y0, jac=grad, method="SLSQP", bounds=bounds,
                           constraints=[{"type": "eq", "fun": closing, "jac": closing_jac}],
                           options={"maxiter": max_iter, "ftol": 1e-15})
        except (ValueError, FloatingPointError, OverflowError):
            return None
    if not np.all(np.isfinite(res.x)):
        return None
    x = full(res.x)
    psi1, _, l1 = system.unpack(x)
    x = system.pack(psi1, system.multiplier_guess(psi1, l1), l1)
    return newton(system, x, tol=tol, accept=accept, n_angles=n)
