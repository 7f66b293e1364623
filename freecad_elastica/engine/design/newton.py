"""Damped Newton–Raphson on an optimality system (the paper's solver, §2.1, §4.1).

The paper runs plain Newton–Raphson from a careful initial guess.  Plain
Newton diverges from poorer guesses (and for m = 100 the Jacobian changes by
orders of magnitude within a step), so each step is shortened by
backtracking until the residual's 2-norm decreases, and the angle part of a
step is capped at ``MAX_ANGLE_STEP`` radians.  Close to the solution the full
step is always accepted, so the quadratic convergence is kept.
"""

import numpy as np

#: the largest change of any Ψ_j in one step (radians)
MAX_ANGLE_STEP = 0.5


class NewtonOutcome:
    def __init__(self, x, residual_norm, iterations, converged, message):
        self.x, self.residual_norm = x, residual_norm
        self.iterations, self.converged, self.message = iterations, converged, message


def _finite(r):
    return r is not None and np.all(np.isfinite(r))


def _eval(system, x):
    with np.errstate(all="ignore"):
        try:
            r = system.residual(x)
        except (FloatingPointError, OverflowError, ZeroDivisionError):
            return None
    return r if _finite(r) else None


def newton(system, x0, tol=1e-11, max_iter=80, n_angles=None, accept=1e-9):
    """Solve system.residual(x) = 0 from x0; convergence when max |residual| <= tol.

    When no step can decrease the residual any more (round-off floor: the
    (lK)^{-1} factors of (6) are large for big N), the point counts as
    converged if max |residual| <= ``accept``.

    ``n_angles`` is how many leading entries of x are angles (capped steps).
    """
    x = np.array(x0, dtype=float)
    n_angles = len(x) if n_angles is None else n_angles
    r = _eval(system, x)
    if r is None:
        return NewtonOutcome(x, np.inf, 0, False, "the initial guess gives a non-finite residual")
    for it in range(1, max_iter + 1):
        with np.errstate(all="ignore"):
            J = system.jacobian(x)
        if not np.all(np.isfinite(J)):
            return NewtonOutcome(x, float(np.max(np.abs(r))), it, False,
                                 "the Jacobian became non-finite")
        try:
            dx = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            dx = np.linalg.lstsq(J, -r, rcond=None)[0]
        big = np.max(np.abs(dx[:n_angles])) if n_angles else 0.0
        if big > MAX_ANGLE_STEP:
            dx *= MAX_ANGLE_STEP / big
        norm0 = np.linalg.norm(r)
        t, accepted = 1.0, False
        while t > 1e-6:
            xt = x + t * dx
            rt = _eval(system, xt)
            if rt is not None and np.linalg.norm(rt) < (1 - 1e-4 * t) * norm0:
                accepted = True
                break
            t *= 0.5
        if not accepted:
            # at round-off level no step can decrease the norm: accept the state as is
            return NewtonOutcome(x, float(np.max(np.abs(r))), it,
                                 float(np.max(np.abs(r))) <= max(tol, accept),
                                 "Newton stalled (no step decreases the residual)")
        x, r = xt, rt
        if float(np.max(np.abs(r))) <= tol:
            return NewtonOutcome(x, float(np.max(np.abs(r))), it, True,
                                 "converged in %d Newton steps" % it)
    return NewtonOutcome(x, float(np.max(np.abs(r))), max_iter, False,
                         "no convergence in %d Newton steps" % max_iter)
