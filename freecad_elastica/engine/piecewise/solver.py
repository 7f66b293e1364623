"""NLopt SLSQP with equality *and* inequality constraints, keeping the best feasible point.

A thin extension of the shared wrapper ``engine.slsqp.minimize``, which has
equality constraints only; the blade limits of the piecewise fit (maximum
curvature, maximum length, no inflection) are inequalities c(x) ≤ 0.
Same conventions: ``fun(x) -> (f, grad)``, constraints return (values,
Jacobian), RoundoffLimited means "probably done".  With ``stall`` it also
stops when that many evaluations in a row made no progress (neither a
smaller least violation nor a better feasible objective): on the chains of
the blade tests it found its least violation within the first 100 of its
300 evaluations and then wandered, each evaluation a whole chain's residuals.
"""

import dataclasses

import nlopt
import numpy as np


#: rejected Gauss–Newton trials in a row that end a solve (μ grown 4¹²-fold, ~1.7e7): each
#: costs a whole chain's residuals, and on the G2 stadium the solves that went on to μ = 1e12
#: (up to 40 trials) found no descent step after the 12th
MAX_REJECTED = 12


@dataclasses.dataclass
class Outcome:
    x: np.ndarray
    f: float
    evaluations: int
    converged: bool
    message: str
    violation: float


def minimize(fun, x0, *, eq=None, n_eq=0, ineq=None, n_ineq=0, lower=None, upper=None,
             eq_tol=1e-12, feas_tol=1e-10, ftol_rel=1e-14, xtol_rel=1e-12, max_eval=400,
             stall=None):
    """Minimize ``fun`` subject to ``eq(x) = 0``, ``ineq(x) ≤ 0`` and bounds.

    ``stall``: stop after that many evaluations in a row that lowered neither
    the least constraint violation seen (by 0.1 %) nor the best feasible
    objective (by 1e-9 relative); the answer is then the best feasible point,
    or with none the last one (as at the evaluation limit).
    """
    x0 = np.asarray(x0, dtype=float)
    n = len(x0)
    opt = nlopt.opt(nlopt.LD_SLSQP, n)
    if lower is not None:
        opt.set_lower_bounds(np.asarray(lower, dtype=float))
        x0 = np.maximum(x0, lower)
    if upper is not None:
        opt.set_upper_bounds(np.asarray(upper, dtype=float))
        x0 = np.minimum(x0, upper)
    best = {"x": x0.copy(), "f": np.inf, "viol": np.inf, "evals": 0}
    least = {"x": x0.copy(), "viol": np.inf, "f": np.inf, "since": 0}

    def violation(x):
        v = 0.0
        try:
            v = _violation(x)
        except (ValueError, ArithmeticError):
            v = np.inf
        return v

    def _violation(x):
        v = 0.0
        if n_eq:
            v = max(v, float(np.max(np.abs(eq(x)[0]))))
        if n_ineq:
            v = max(v, float(np.max(ineq(x)[0])))
        return v

    def objective(x, grad):
        best["evals"] += 1
        try:
            f, g = fun(x)
        except (ValueError, ArithmeticError):  # parameters outside the model
            f, g = np.inf, np.zeros(n)
        if not np.isfinite(f) or not np.all(np.isfinite(g)):
            f, g = 1e300, np.zeros(n)
        if grad.size > 0:
            grad[:] = g
        if stall is not None:
            least["last"] = x.copy()
            viol = violation(x)
            gain = viol < (1.0 - 1e-3) * least["viol"] or \
                (viol <= feas_tol and f < least["f"] - 1e-9 * abs(least["f"]))
            if viol < least["viol"]:
                least.update(x=x.copy(), viol=viol)
            if viol <= feas_tol and f < least["f"]:
                least["f"] = f
            least["since"] = 0 if gain else least["since"] + 1
        if f < best["f"]:
            viol = violation(x)
            if viol <= feas_tol:
                best.update(x=x.copy(), f=f, viol=viol)
        if stall is not None and least["since"] >= stall:
            raise nlopt.ForcedStop("no progress in %d evaluations" % stall)
        return float(f)

    def wrap(func):
        def constraint(result, x, grad):
            try:
                c, jac = func(x)
            except (ValueError, ArithmeticError):
                c, jac = np.full(len(result), np.nan), np.zeros((len(result), n))
            bad = ~np.isfinite(c)
            result[:] = np.where(bad, 1e10, c)
            if grad.size > 0:
                grad[:] = np.nan_to_num(jac, nan=0.0, posinf=0.0, neginf=0.0)
        return constraint

    opt.set_min_objective(objective)
    if n_eq:
        opt.add_equality_mconstraint(wrap(eq), np.full(n_eq, eq_tol))
    if n_ineq:
        opt.add_inequality_mconstraint(wrap(ineq), np.full(n_ineq, eq_tol))
    opt.set_ftol_rel(ftol_rel)
    opt.set_xtol_rel(xtol_rel)
    opt.set_maxeval(int(max_eval))
    try:
        x = opt.optimize(x0)
        code = opt.last_optimize_result()
        converged = code in (nlopt.SUCCESS, nlopt.FTOL_REACHED, nlopt.XTOL_REACHED)
        message = "SLSQP finished (nlopt code %d)" % code
    except nlopt.RoundoffLimited:
        x, converged, message = best["x"], True, "roundoff-limited: kept the best feasible point"
    except (RuntimeError, ValueError, nlopt.ForcedStop) as exc:  # ForcedStop: not a RuntimeError
        x, converged, message = best["x"], False, "SLSQP stopped (%s)" % exc
        if stall is not None and not np.isfinite(best["f"]):
            x = least["last"]   # no feasible point: where it stopped, as at the evaluation limit
    try:
        f = float(fun(x)[0])
    except (ValueError, ArithmeticError):
        f = np.inf
    viol = violation(x)
    if (viol > feas_tol or not f <= best["f"]) and np.isfinite(best["f"]):
        x, f, viol = best["x"], best["f"], best["viol"]
    if best["evals"] >= max_eval:
        converged, message = False, "evaluation limit (%d) reached" % max_eval
    return Outcome(x=np.asarray(x), f=float(f), evaluations=best["evals"],
                   converged=bool(converged and viol <= feas_tol), message=message,
                   violation=float(viol))


def gauss_newton(residuals, x0, *, eq=None, lower=None, max_iter=60, xtol=1e-13):
    """Constrained Gauss–Newton (Levenberg–Marquardt SQP) for min ½|r(x)|² s.t. c(x) = 0.

    ``residuals(x) -> (r, J)``, ``eq(x) -> (c, C)``.  Each step solves the
    damped, linearized KKT system

        [JᵀJ + μD  Cᵀ] [dx]   [−Jᵀr]
        [C         0 ] [λ ] = [−c  ]

    (D = diag JᵀJ, Marquardt's scaling) and is accepted when the merit
    ½|r|² + ρ|c|₁ decreases (ρ above the multipliers).  For a data set
    that an elastica chain fits exactly the residual goes to zero and the
    convergence is quadratic, where quasi-Newton SLSQP stalls.  ``lower``
    bounds are kept by clipping.
    """
    x = np.asarray(x0, dtype=float).copy()
    if lower is not None:
        x = np.maximum(x, lower)
    n = len(x)
    mu, rho, evaluations = 1e-3, 1.0, 0

    def merit(xv):
        try:
            r, J = residuals(xv)
            c, C = eq(xv) if eq is not None else (np.zeros(0), np.zeros((0, n)))
        except (ValueError, ArithmeticError):  # parameters outside the model (ℓ = 0, ...)
            return np.inf, None, None, None, None
        return 0.5 * float(r @ r) + rho * float(np.sum(np.abs(c))), r, J, c, C

    m_x, r, J, c, C = merit(x)
    evaluations += 1
    if not (np.isfinite(m_x) and np.all(np.isfinite(J)) and np.all(np.isfinite(C))):
        return x, evaluations, False, "stopped: the start gives non-finite residuals"
    message, converged = "iteration limit (%d) reached" % max_iter, False
    for _ in range(max_iter):
        rejected = 0
        A = J.T @ J
        g = J.T @ r
        D = np.diag(np.maximum(np.diag(A), 1e-12 * max(np.max(np.diag(A)), 1e-300)))
        k = len(c)
        while True:
            K = np.zeros((n + k, n + k))
            K[:n, :n] = A + mu * D
            K[:n, n:] = C.T
            K[n:, :n] = C
            try:
                sol = np.linalg.lstsq(K, -np.concatenate([g, c]), rcond=None)[0]
            except np.linalg.LinAlgError:
                return x, evaluations, False, "stopped: singular Gauss-Newton system"
            dx, lam = sol[:n], sol[n:]
            if k:
                rho = max(rho, 2.0 * float(np.max(np.abs(lam))))
                m_x = 0.5 * float(r @ r) + rho * float(np.sum(np.abs(c)))
            trial = x + dx
            if lower is not None:
                trial = np.maximum(trial, lower)
            m_t, r_t, J_t, c_t, C_t = merit(trial)
            evaluations += 1
            if (np.isfinite(m_t) and m_t <= m_x and np.all(np.isfinite(J_t))
                    and np.all(np.isfinite(C_t))):
                break
            mu *= 4.0
            rejected += 1
            if mu > 1e12 or rejected >= MAX_REJECTED:  # no descent left here: a (local) minimum
                return x, evaluations, True, "stopped: no further decrease of the merit"
        step = float(np.max(np.abs(dx) / np.maximum(np.abs(x), 1.0)))
        gain = m_x - m_t
        x, m_x, r, J, c, C = trial, m_t, r_t, J_t, c_t, C_t
        mu = max(mu / 3.0, 1e-12)
        if step < xtol or gain <= xtol * max(m_x, 1e-300):
            message, converged = "converged (step %.1e)" % step, True
            break
    return x, evaluations, converged, message
