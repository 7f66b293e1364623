"""Levenberg–Marquardt for ½|r(x)|² subject to c(x) = 0, for a few parameters and constraints.

Each iteration linearizes at x and solves min ½|r + Jδ|² + ½μ|δ̂|² subject to
c + Cδ = 0, in Marquardt's scaled variables δ̂ = D·δ (D: the largest column
norms of J seen so far), by the null-space method: δ̂ = t·δ̂_c + N·y with δ̂_c the
least-norm solution of the linearized constraints, t ∈ (0, 1] shortened with
each rejected step (a far infeasible start), and N an orthonormal basis of
their null space.  A thin QR of J, taken once per evaluation, makes every
damped solve a 7×7 problem whatever the number of residuals.  A step is kept
when it lowers the exact ℓ1 merit F + ρ|c|₁ (ρ above twice the multipliers'
estimate); μ follows Nielsen's rule.  With ``second_order=True`` a step rejected
because it left the curved constraint set is retried once with a second-order
correction (−C⁺c at the trial point, least norm in the scaled variables): without
it a solve along a curved constraint crawls in steps short enough to stay near
the set (the Maratos effect; seen as 40 evaluations of 3 per kept step).  It stops when a kept step promises less
than ``ftol``·F, moves x by less than ``xtol`` (scaled), or the evaluation
budget is spent.  Gauss–Newton quality near a solution: quadratic on
zero-residual problems, which is what exact recovery needs.

``model(x)`` returns ``(r, J, c, C)`` (c, C may be None when there are no
constraints) or None where x is outside the model's domain.
"""

import dataclasses

import numpy as np


@dataclasses.dataclass
class LMOutcome:
    x: np.ndarray
    f: float
    violation: float
    evaluations: int
    iterations: int
    converged: bool
    message: str
    state: tuple = None   # (r, J, c, C) at x
    f_start: float = np.nan


#: a step may not raise the constraint violation above this (ℓ1, problem units) ...
C_ALLOW = 1e-4
#: ... and this many rejected steps in a row end the solve (at a minimum to rounding)
MAX_REJECTED = 8
#: constraint violation (ℓ1) below which the stopping tests may end a solve
C_TOL = 1e-11


def _violation(c):
    return float(np.abs(c).sum()) if c is not None else 0.0


def _merit(f, c, rho):
    return f + (rho * float(np.abs(c).sum()) if c is not None else 0.0)


def solve(model, x0, *, max_eval=60, ftol=1e-12, xtol=1e-13, f_abs=0.0, mu0=1e-6,
          give_up=None, second_order=False):
    """Minimize ½|r|² s.t. c = 0 from x0 (see module doc).

    ``give_up(f, evaluations, x)`` → True ends the solve early (a multi-start
    abandons a start that is clearly worse than another's answer, or that is
    arriving at a minimum another start has already found).
    """
    with np.errstate(over="ignore", invalid="ignore"):   # wild trial steps are rejected, not warned
        return _solve(model, x0, max_eval, ftol, xtol, f_abs, mu0, give_up, second_order)


def _correction(c, C, D):
    """The least-norm step (scaled by D) that zeroes the linearized constraints c + Cδ."""
    U, sv, Vt = np.linalg.svd(C / D, full_matrices=False)
    m = int(np.sum(sv > 1e-14 * max(float(sv.max()), 1e-300)))
    return -(Vt[:m].T @ ((U[:, :m].T @ c) / sv[:m])) / D


def _solve(model, x0, max_eval, ftol, xtol, f_abs, mu0, give_up, second_order):
    x = np.asarray(x0, dtype=float)
    state = model(x)
    evals = 1
    if state is None:
        return LMOutcome(x, np.inf, np.inf, evals, 0, False, "start outside the model's domain")
    r, J, c, C = state
    f = f_start = 0.5 * float(r @ r)
    n = len(x)
    D = np.maximum(np.sqrt((J * J).sum(axis=0)), 1e-300)
    mu, nu, rho, tc = None, 2.0, 0.0, 1.0
    iters = rejected = 0
    fresh = True
    message = "evaluation limit (%d) reached" % max_eval
    converged = False
    while evals < max_eval:
        if give_up is not None and give_up(f, evals, x):
            message = "abandoned (worse than another start)"
            break
        if fresh:                              # a new point: factor once, reuse while rejecting
            D = np.maximum(D, np.sqrt((J * J).sum(axis=0)))
            U, sig, Vt = np.linalg.svd(J / D, full_matrices=False)
            qtr = U.T @ r
            R = sig[:, None] * Vt                 # Js = U·R, R small and square
            g = R.T @ qtr                         # scaled gradient Jsᵀ r
            if c is not None and len(c):
                Uc, sv, Vct = np.linalg.svd(C / D)
                m = int(np.sum(sv > 1e-14 * max(sv.max(), 1e-300)))
                N = Vct[m:].T
                dc = -Vct[:m].T @ ((Uc[:, :m].T @ c) / sv[:m])
                # multipliers of min |g + Csᵀλ|: λ = −(Csᵀ)⁺ g
                lam = -Uc[:, :m] @ ((Vct[:m] @ g) / sv[:m])
                rho = max(rho, 2.0 * float(np.abs(lam).max()) + 1e-300)
            else:
                N, dc = np.eye(n), np.zeros(n)
            RN = R @ N
            U2, s2, V2t = np.linalg.svd(RN, full_matrices=False)
            h_max = max(float(s2.max()) ** 2 if s2.size else 1.0, 1e-300)
            fresh = False
        if mu is None:
            mu = mu0 * h_max
        base = qtr + R @ (tc * dc)
        # (RNᵀRN + μI) y = −RNᵀ base, through the SVD of RN
        y = -(V2t.T @ ((s2 / (s2 * s2 + mu)) * (U2.T @ base))) if s2.size else np.zeros(0)
        ds = tc * dc + N @ y
        lin = base + RN @ y
        pred_f = 0.5 * float(qtr @ qtr - lin @ lin)   # the part of r outside J's range stays
        cnorm = float(np.abs(c).sum()) if c is not None else 0.0
        if cnorm > 0 and pred_f + rho * tc * cnorm <= 0:   # ρ too small for this step
            rho = 2.0 * (-pred_f / (tc * cnorm)) + rho
        pred = pred_f + rho * tc * cnorm       # the linearized violation is (1 − tc)·c
        step = ds / D
        if float(np.max(np.abs(ds))) <= xtol * (1.0 + float(np.max(np.abs(x * D)))):
            converged, message = True, "step below tolerance"
            break
        if pred <= ftol * f + f_abs and cnorm <= C_TOL:
            converged, message = True, "predicted decrease below tolerance"
            break
        x_new = x + step
        new = model(x_new)
        evals += 1
        if new is not None:
            r2, J2, c2, C2 = new
            f2 = 0.5 * float(r2 @ r2)
            gain = _merit(f, c, rho) - _merit(f2, c2, rho)
            ratio = gain / pred if pred > 0 else -1.0
            off_set = _violation(c2) > 2.0 * max(_violation(c), C_TOL)
            if (second_order and off_set and evals < max_eval and np.isfinite(f2)
                    and not (ratio > 1e-4 and _violation(c2) <= max(_violation(c), C_ALLOW))):
                fix = _correction(c2, C2, D)
                # a second-order correction is small beside the step; a large one means
                # the linearization failed (a far trial point), and it is not tried
                soc = None
                if np.all(np.isfinite(fix)) and np.max(np.abs(fix * D)) <= np.max(np.abs(ds)):
                    x_soc = x_new + fix
                    soc = model(x_soc)
                    evals += 1
                if soc is not None:
                    f3 = 0.5 * float(soc[0] @ soc[0])
                    gain3 = _merit(f, c, rho) - _merit(f3, soc[2], rho)
                    if np.isfinite(f3) and gain3 > gain:
                        x_new, new, (r2, J2, c2, C2), f2, gain = x_soc, soc, soc, f3, gain3
                        ratio = gain / pred if pred > 0 else -1.0
        if (new is not None and np.isfinite(f2) and ratio > 1e-4
                and _violation(c2) <= max(_violation(c), C_ALLOW)):
            x, r, J, c, C, f = x_new, r2, J2, c2, C2, f2
            state, fresh = new, True
            iters += 1
            mu *= max(0.1, 1.0 - (2.0 * ratio - 1.0) ** 3)
            nu, tc = 2.0, 1.0
            if gain <= ftol * f + f_abs and _violation(c) <= C_TOL:
                converged, message = True, "decrease below tolerance"
                break
        else:
            mu = max(mu * nu, 1e-3 * h_max)      # a small μ alone would take many rejections
            nu *= 2.0
            tc *= 0.25                         # a constraint correction too long for the model
            rejected += 1
            if rejected >= MAX_REJECTED:
                converged, message = True, "no descent step left (at a minimum to rounding)"
                break
            continue
        rejected = 0
    viol = float(np.abs(c).max()) if c is not None and len(c) else 0.0
    return LMOutcome(x, f, viol, evals, iters, converged, message, state, f_start)
