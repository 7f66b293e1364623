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


def relative_residual(J, x, r):
    """max_i |r_i| / Σ_j |J_ij x_j|: the residual against the size of the terms it balances.

    For the linear parts of the systems (the second and fourth differences of
    (2) and (10), the closing sums) Σ_j |J_ij x_j| is the sum of the terms'
    magnitudes, so round-off alone leaves a relative residual of ~1e-15.
    """
    scale = np.abs(J) @ np.abs(x)
    return float(np.max(np.abs(r) / np.maximum(scale, 1e-300)))


def newton(system, x0, tol=1e-11, max_iter=80, n_angles=None, accept=1e-9, rel_accept=1e-12):
    """Solve system.residual(x) = 0 from x0; convergence when max |residual| <= tol.

    When no step can decrease the residual any more, the point counts as
    converged if max |residual| <= ``accept``, or if the residual is at the
    round-off floor, :func:`relative_residual` <= ``rel_accept``.  The floor
    can lie above 1e-9: the Ψ-equations of (10) divide a fourth difference by
    l⁴, so with N = 100 links over a unit span round-off alone is ~1e-7.

    The relative test is used only where the system says the floor is
    structural (``system.floor_trusted(x)``): always for (2), (4), (10), (12)
    (their 1/l² and 1/l⁴), and for (6), (8) only while no turn passes the
    limit by more than 2 % — beyond it the terms u^{2m} explode, and a stall
    there means the limit cannot be kept, not round-off.

    ``n_angles`` is how many leading entries of x are angles (capped steps).
    """
    x = np.array(x0, dtype=float)
    n_angles = len(x) if n_angles is None else n_angles
    r = _eval(system, x)
    if r is None:
        return NewtonOutcome(x, np.inf, 0, False, "the initial guess gives a non-finite residual")
    J = None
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
            return _at_floor(system, x, r, J, it, tol, accept, rel_accept,
                             "Newton stalled (no step decreases the residual)")
        x, r = xt, rt
        if float(np.max(np.abs(r))) <= tol:
            return NewtonOutcome(x, float(np.max(np.abs(r))), it, True,
                                 "converged in %d Newton steps" % it)
    return _at_floor(system, x, r, J, max_iter, tol, accept, rel_accept,
                     "no convergence in %d Newton steps" % max_iter)


def _at_floor(system, x, r, J, it, tol, accept, rel_accept, why):
    """Outcome when Newton can go no further: converged if at the accepted level or round-off."""
    res = float(np.max(np.abs(r)))
    if res <= max(tol, accept):
        return NewtonOutcome(x, res, it, True, "converged in %d Newton steps (%s at %.1e)"
                             % (it, why.split(" (")[0].lower(), res))
    rel = relative_residual(J, x, r) if J is not None else np.inf
    if rel <= rel_accept and system.floor_trusted(x):
        return NewtonOutcome(x, res, it, True,
                             "converged to round-off in %d Newton steps (relative residual "
                             "%.1e; the terms are too large for an absolute %.0e)"
                             % (it, rel, accept))
    return NewtonOutcome(x, res, it, False, why)
