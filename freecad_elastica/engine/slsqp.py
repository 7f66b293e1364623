"""A careful wrapper of NLopt's SLSQP (shared by the continuous, discrete and piecewise fits).

NLopt's SLSQP wants a finite tolerance on equality constraints, no
redundant constraints and an exact gradient, and it may raise
``RoundoffLimited`` at a perfectly good point.  This wrapper keeps the best
feasible point seen during the run and returns it whatever NLopt raises,
with NLopt's reason as the message.
"""

import dataclasses

import nlopt
import numpy as np

_REASONS = {
    nlopt.SUCCESS: "success",
    nlopt.STOPVAL_REACHED: "objective below stopval",
    nlopt.FTOL_REACHED: "relative/absolute objective tolerance reached",
    nlopt.XTOL_REACHED: "relative/absolute step tolerance reached",
    nlopt.MAXEVAL_REACHED: "evaluation limit reached",
    nlopt.MAXTIME_REACHED: "time limit reached",
}


@dataclasses.dataclass
class SLSQPOutcome:
    x: np.ndarray
    f: float
    evaluations: int
    iterations: int
    converged: bool
    message: str
    constraint_violation: float


def minimize(fun, x0, *, eq=None, n_eq=0, lower=None, upper=None, ftol_rel=1e-15,
             ftol_abs=0.0, xtol_rel=1e-12, max_eval=2000, eq_tol=None, feas_tol=None,
             xtol_abs=0.0):
    """Minimize ``fun(x) -> (f, grad)`` subject to ``eq(x) -> (c, jac) == 0``.

    ``eq`` returns a vector of ``n_eq`` constraint values and their (n_eq, n)
    Jacobian.  ``eq_tol`` (per constraint, default 1e-12) is what NLopt is
    told; ``feas_tol`` is what counts as feasible for keeping the best point
    (default 100 × eq_tol).  An *iteration* is counted each time the
    objective improves on the best feasible value (NLopt does not expose its
    major iterations).
    """
    x0 = np.asarray(x0, dtype=float)
    n = len(x0)
    opt = nlopt.opt(nlopt.LD_SLSQP, n)
    if lower is not None:
        opt.set_lower_bounds(np.asarray(lower, dtype=float))
    if upper is not None:
        opt.set_upper_bounds(np.asarray(upper, dtype=float))
    eq_tol = 1e-12 if eq_tol is None else eq_tol
    feas_tol = 100 * eq_tol if feas_tol is None else feas_tol
    best = {"x": x0.copy(), "f": np.inf, "viol": np.inf, "evals": 0, "iters": 0}
    last_c = {"viol": 0.0}

    def violation(x):
        if not n_eq:
            return 0.0
        try:
            c, _ = eq(x)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError):
            return np.inf
        c = np.abs(c)
        return float(np.max(c)) if np.all(np.isfinite(c)) else np.inf

    failure = {}

    def objective(x, grad):
        best["evals"] += 1
        try:
            f, g = fun(x)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            failure["error"] = exc
            raise nlopt.ForcedStop() from None
        if not np.isfinite(f) or not np.all(np.isfinite(g)):
            f, g = 1e300, np.zeros(n)
        if grad.size > 0:
            grad[:] = g
        viol = violation(x) if n_eq else 0.0
        if viol <= feas_tol and f < best["f"]:
            best.update(x=x.copy(), f=f, viol=viol)
            best["iters"] += 1
        return float(f)

    def constraints(result, x, grad):
        try:
            c, jac = eq(x)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            failure["error"] = exc
            raise nlopt.ForcedStop() from None
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(jac))):
            c, jac = np.full(n_eq, 1e6), np.zeros((n_eq, n))
        result[:] = c
        if grad.size > 0:
            grad[:] = jac
        last_c["viol"] = float(np.max(np.abs(c)))

    opt.set_min_objective(objective)
    if n_eq:
        opt.add_equality_mconstraint(constraints, np.full(n_eq, eq_tol))
    opt.set_ftol_rel(ftol_rel)
    if ftol_abs:
        opt.set_ftol_abs(ftol_abs)
    opt.set_xtol_rel(xtol_rel)
    if xtol_abs:
        opt.set_xtol_abs(float(xtol_abs))
    opt.set_maxeval(int(max_eval))
    try:
        x = opt.optimize(x0)
        code = opt.last_optimize_result()
        message = _REASONS.get(code, "nlopt result %d" % code)
        converged = code in (nlopt.SUCCESS, nlopt.FTOL_REACHED, nlopt.XTOL_REACHED,
                             nlopt.STOPVAL_REACHED)
        f = opt.last_optimum_value()
        viol = violation(x)
        if viol > feas_tol or not (f <= best["f"]):
            x, f, viol = best["x"], best["f"], best["viol"]
    except nlopt.RoundoffLimited:
        x, f, viol = best["x"], best["f"], best["viol"]
        message = "roundoff-limited: kept the best feasible point found"
        converged = np.isfinite(f)
    # nlopt.ForcedStop derives from Exception, not RuntimeError, in NLopt 2.7.1
    except (RuntimeError, ValueError, nlopt.ForcedStop) as exc:  # or bad numbers inside SLSQP
        x, f, viol = best["x"], best["f"], best["viol"]
        message = "SLSQP stopped (%s): kept the best feasible point found" % (
            failure.get("error", exc))
        converged = False
    if not np.isfinite(f):  # no feasible point was ever seen
        x = best["x"]
        f, _ = fun(x)
        viol = violation(x)
        converged = False
        message += "; no feasible point found"
    if best["evals"] >= max_eval:
        converged = False
        message = "evaluation limit (%d) reached" % max_eval
    return SLSQPOutcome(x=np.asarray(x), f=float(f), evaluations=best["evals"],
                        iterations=best["iters"], converged=bool(converged),
                        message=message, constraint_violation=float(viol))
