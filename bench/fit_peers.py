"""The peers of bench/fit_bench.py's cold table: general solvers on the fit's own problem.

Every peer minimizes §4's objective at fixed τ (the chord-length parameters of
``Sample.from_points``), F(p) = ½ Σ w_i |γ_p(τ_i) − P_i|², over the 7
parameters p = (k, s0, ell, S, phi, x0, y0) of ``Elastica``, with the
analytic Jacobian ``Elastica.jacobian``; each returns a :class:`PeerRun`
(its Elastica, its residual and Jacobian evaluation counts, and for IPOPT
its constraint residuals).  The bench measures the answers' R4 by foot
points, as it does the fit's.

- :func:`least_squares_peer`: ``scipy.optimize.least_squares`` "lm" or "trf"
  on the residuals sqrt(w_i)·(γ(τ_i) − P_i), ``x_scale="jac"``.
- :func:`peer_from_fit_starts`: one of those from each of the fit's own 3 best
  ranked starts, the best answer kept (the ranking's time counted).
- :func:`ipopt_peer`: IPOPT (cyipopt, when it imports; ``tools/build_cyipopt.sh``)
  on F with the gradient Jᵀr and the Gauss–Newton Hessian JᵀJ (the
  constraints' second derivatives left out); ``ends+tangents`` adds the 6
  equalities γ(0) = P_0, γ(1) = P_n and θ(0) = θ_a, θ(1) = θ_b with the end
  tangents the fit itself uses (:func:`end_tangents`).
"""

import dataclasses
import time

import numpy as np
from scipy.optimize import least_squares

from freecad_elastica.engine import Elastica, ElasticaError, initial_guess
from freecad_elastica.engine.objective import Sample

try:
    import cyipopt
except ImportError:        # the column says "not built"; the rest of the bench runs
    cyipopt = None


@dataclasses.dataclass
class PeerRun:
    elastica: Elastica
    nfev: int                  # residual / objective evaluations (γ at every τ_i)
    njev: int                  # Jacobian evaluations
    status: str = ""
    constraint_violation: float = 0.0     # ends+tangents: max of |γ−P|/L and angle errors
    calls: dict = dataclasses.field(default_factory=dict)   # IPOPT: callbacks, exit status


def wrap_angle(x):
    """x reduced to (−π, π]."""
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def end_tangents(pts):
    """The end tangent angles (θ_a, θ_b) that ``fit(..., fix_tangents=True)`` estimates
    from the sample: the normalized problem's, built the way the fit builds it."""
    from freecad_elastica.engine.continuous.fit import make_problem
    from freecad_elastica.engine.guard import entered
    with entered():
        problem, _ = make_problem(np.asarray(pts, dtype=float), "ends+tangents")
    return problem.theta_a, problem.theta_b


def constraint_violation(el, pts, tangents):
    """The fit's measure of the ends+tangents residuals: endpoint distances over the
    curve length and tangent angle errors in radians, the largest."""
    ends = el.points(np.array([0.0, 1.0]))
    th = el.tangent_angle(np.array([0.0, 1.0]))
    L = el.length
    return float(max(np.hypot(*(ends[0] - pts[0])) / L, np.hypot(*(ends[1] - pts[-1])) / L,
                     abs(wrap_angle(th[0] - tangents[0])), abs(wrap_angle(th[1] - tangents[1]))))


def least_squares_peer(pts, start, method):
    """least_squares ("lm" or "trf") on §4's residuals at fixed τ."""
    sample = Sample.from_points(pts)
    sw = np.sqrt(sample.weights)

    def resid(p):
        try:
            el = Elastica(*p)
        except (ElasticaError, ValueError):
            return np.full(2 * len(pts), 1e6)
        return ((el.points(sample.tau) - pts) * sw[:, None]).ravel()

    def jac(p):
        try:
            el = Elastica(*p)
        except (ElasticaError, ValueError):
            return np.zeros((2 * len(pts), 7))
        return (el.jacobian(sample.tau) * sw[:, None, None]).reshape(-1, 7)

    out = least_squares(resid, start.params, jac=jac, method=method, x_scale="jac",
                        max_nfev=2000)
    return PeerRun(Elastica(*out.x), int(out.nfev), int(out.njev or 0), str(out.status))


def fit_starts(pts, keep=3, mode="free", tangents=None):
    """The fit's own ``keep`` best ranked starts (initializer and shape table, one
    evaluation each, on the reduced problem of ``mode``) as Elastica of the input's
    frame, and the CPU seconds they took."""
    from freecad_elastica.engine.continuous.fit import make_problem, ranked_starts
    from freecad_elastica.engine.guard import entered
    t0 = time.process_time()
    with entered():
        problem, guess = make_problem(np.asarray(pts, dtype=float), mode, tangents)
        qs, red = ranked_starts(problem, guess, keep)
        starts = []
        for q in qs:
            curve = red.elastica(q)
            if curve is not None:
                starts.append(problem.to_user(curve))
    return starts, time.process_time() - t0


def peer_from_fit_starts(pts, method, r4_of):
    """``least_squares_peer`` from each of the fit's 3 best starts; the best answer by
    ``r4_of(curve, pts)`` (not timed). Returns (R4, CPU seconds with the ranking,
    summed nfev, summed njev), R4 None when every start failed."""
    starts, t_all = fit_starts(pts)
    best, nfev, njev = None, 0, 0
    for start in starts:
        t0 = time.process_time()
        try:
            run = least_squares_peer(pts, start, method)
        except Exception:  # noqa: BLE001 - a peer's failure is a result
            t_all += time.process_time() - t0
            continue
        t_all += time.process_time() - t0
        nfev, njev = nfev + run.nfev, njev + run.njev
        r = r4_of(run.elastica, pts)
        if best is None or r < best:
            best = r
    return best, t_all, nfev, njev


class _IpoptNLP:
    """cyipopt's problem object: F, Jᵀr, the Gauss–Newton JᵀJ and (ends+tangents) the 6
    end equalities.  One model evaluation per distinct x (γ, or γ with its Jacobian,
    shared by the callbacks that ask at the same x)."""

    HESS_ROWS, HESS_COLS = np.tril_indices(7)

    def __init__(self, pts, tangents=None):
        sample = Sample.from_points(pts)
        self.pts, self.tau, self.w = pts, sample.tau, sample.weights
        self.sw = np.sqrt(sample.weights)
        self.tangents = tangents
        self.t_ends = np.array([0.0, 1.0])
        self.ends = np.concatenate([pts[0], pts[-1]])
        self._x = self._el = self._r = self._J = None
        self.nfev = self.njev = 0
        self.calls = dict(objective=0, gradient=0, constraints=0, jacobian=0, hessian=0)

    def _at(self, x, want_jac=False):
        if self._x is None or not np.array_equal(x, self._x):
            try:
                el = Elastica(*x)
                r = ((el.points(self.tau) - self.pts) * self.sw[:, None]).ravel()
            except (ElasticaError, ValueError, FloatingPointError):
                raise cyipopt.CyIpoptEvaluationError() from None
            if not np.all(np.isfinite(r)):
                raise cyipopt.CyIpoptEvaluationError()
            self._x, self._el, self._r, self._J = np.array(x, dtype=float), el, r, None
            self.nfev += 1
        if want_jac and self._J is None:
            self._J = (self._el.jacobian(self.tau) * self.sw[:, None, None]).reshape(-1, 7)
            self.njev += 1
        return self._el

    def objective(self, x):
        self.calls["objective"] += 1
        self._at(x)
        return 0.5 * float(self._r @ self._r)

    def gradient(self, x):
        self.calls["gradient"] += 1
        self._at(x, True)
        return self._J.T @ self._r

    def constraints(self, x):
        self.calls["constraints"] += 1
        el = self._at(x)
        th = el.tangent_angle(self.t_ends)
        return np.concatenate([el.points(self.t_ends).ravel() - self.ends,
                               wrap_angle(th - np.asarray(self.tangents))])

    def jacobian(self, x):
        self.calls["jacobian"] += 1
        el = self._at(x)
        return np.vstack([el.jacobian(self.t_ends).reshape(4, 7),
                          el.tangent_angle_jacobian(self.t_ends)]).ravel()

    def hessianstructure(self):
        return self.HESS_ROWS, self.HESS_COLS

    def hessian(self, x, lagrange, obj_factor):
        self.calls["hessian"] += 1
        self._at(x, True)
        H = obj_factor * (self._J.T @ self._J)
        return H[self.HESS_ROWS, self.HESS_COLS]


IPOPT_OPTIONS = {
    "tol": 1e-10,
    "print_level": 0,
    "sb": "yes",                          # no banner
    "hessian_approximation": "exact",     # the exact callback is the Gauss–Newton JᵀJ
    "mu_strategy": "adaptive",
    "max_iter": 200,                      # ~2000 evaluations, as least_squares' max_nfev
    # tol 1e-10 (F in the input's units) is out of reach on some inputs: on C-shallow the
    # dual infeasibility stalls near 2.5e-7 (~2.5e-9 of its start value), where the line
    # search finds none of the decrease the Gauss-Newton step predicts and backtracks to
    # nothing for ~10 iterations (~300 evaluations) before IPOPT's "acceptable" exit (15
    # acceptable iterates by default). Here that exit after 2 acceptable iterates, with the
    # end equalities still held to 1e-10 (IPOPT's defaults: 1e-4 and 1e-2, absolute)
    "acceptable_tol": 1e-6,
    "acceptable_iter": 2,
    "constr_viol_tol": 1e-10,
    "acceptable_constr_viol_tol": 1e-10,
}


def ipopt_peer(pts, start, mode="free", tangents=None):
    """IPOPT from ``start`` on F (free) or F under the 6 end equalities (ends+tangents,
    ``tangents`` = (θ_a, θ_b)); raises RuntimeError when cyipopt is not built."""
    if cyipopt is None:
        raise RuntimeError("cyipopt is not built")
    pts = np.asarray(pts, dtype=float)
    nlp = _IpoptNLP(pts, tangents if mode == "ends+tangents" else None)
    m = 6 if mode == "ends+tangents" else 0
    inf = 2e19                            # IPOPT's "no bound"
    if m:
        problem = cyipopt.Problem(n=7, m=m, problem_obj=nlp, lb=[-inf] * 7, ub=[inf] * 7,
                                  cl=np.zeros(m), cu=np.zeros(m))
    else:
        problem = cyipopt.Problem(n=7, m=0, problem_obj=nlp, lb=[-inf] * 7, ub=[inf] * 7)
    for key, value in IPOPT_OPTIONS.items():
        problem.add_option(key, value)
    x, info = problem.solve(np.array(start.params, dtype=float))
    el = Elastica(*x)
    cv = constraint_violation(el, pts, tangents) if m else 0.0
    run = PeerRun(el, nlp.nfev, nlp.njev, info["status_msg"].decode()
                  if isinstance(info["status_msg"], bytes) else str(info["status_msg"]), cv)
    run.calls = dict(nlp.calls, status=int(info["status"]))
    return run


def ipopt_from_initializer(pts, mode="free", tangents=None):
    """(PeerRun, CPU seconds, whether the start was the fit's best ranked one): IPOPT from
    the initializer's start (its time not counted, as for the least_squares peers), or,
    where that start is no elastica (an arc), from the fit's best ranked start of ``mode``
    (that ranking, initializer included, timed with the solve)."""
    start = initial_guess(pts).elastica
    t0 = time.process_time()
    ranked = start.kind != "elastica"
    if ranked:
        starts, _ = fit_starts(pts, 1, mode, tangents)
        if not starts:
            raise RuntimeError("no elastica start")
        start = starts[0]
    run = ipopt_peer(pts, start, mode, tangents)
    return run, time.process_time() - t0, ranked
