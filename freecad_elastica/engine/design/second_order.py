"""Second-order check: is a solution of the optimality system a constrained local minimum?

Newton finds stationary points of the Lagrangian, and saddles are among them
(a curve can balance on a loop it would rather shed).  At a solution the
Hessian of G (Euclidean kinds) or F (similarity kinds) in the free
variables y follows from the systems' Jacobian: the Ψ-equations of (2),
(6), (10) are ∂G/∂Ψ_j divided by l, and ∂G/∂Ψ_j = 0 there, so
∂²G/∂Ψ_j∂y = l·∂(equation j)/∂y; the l-equation is ∂G/∂l itself.  The
solution is a strict local minimum when that Hessian is positive definite on
the tangent space of the closing conditions (the null space of their
gradients, which are the multiplier columns of the Jacobian, transposed).
"""

import numpy as np
from scipy.linalg import null_space


def reduced_hessian_eigenvalues(system, x):
    """Eigenvalues of the Lagrangian's Hessian restricted to the constraint tangent space."""
    J = system.jacobian(x)
    n = system.N - 1
    k = system.n_multipliers
    if system.free_length:
        free = list(range(n)) + [n + k]           # Ψ₁ … Ψ_{N−1} and l
        H = J[np.ix_(free, free)].copy()
        H[:n] *= x[-1]
        A = _constraint_gradients(system, x)
    else:
        H = J[:n, :n]
        A = J[n:, :n]
    H = 0.5 * (H + H.T)
    Z = null_space(A)
    if Z.shape[1] == 0:
        return np.array([np.inf])
    return np.linalg.eigvalsh(Z.T @ H @ Z)


def _constraint_gradients(system, x):
    """Gradients of l Σ cos Ψ_i − L and l Σ sin Ψ_i in (Ψ₁ … Ψ_{N−1}, l)."""
    psi = system.angles(x)
    l = x[-1]
    s, c = np.sin(psi[1:-1]), np.cos(psi[1:-1])
    return np.vstack((np.append(-l * s, np.cos(psi).sum()),
                      np.append(l * c, np.sin(psi).sum())))


def is_local_minimum(system, x, rtol=1e-9):
    """True when the reduced Hessian is positive definite (beyond round-off)."""
    ev = reduced_hessian_eigenvalues(system, x)
    scale = max(1.0, float(np.max(np.abs(ev)))) if np.all(np.isfinite(ev)) else 1.0
    return bool(np.min(ev) > rtol * scale)
