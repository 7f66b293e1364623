"""The joint fit of a whole chain of elastica with the continuity as constraints (§5).

All pieces' seven parameters (k, s0, ℓ, S, φ, x0, y0) are optimized
together: a constrained Gauss–Newton (``solver.gauss_newton``) in the
midpoint chart of ``chart``; when blade limits are set and that point
breaks one, the pieces' lengths that exceed ``max_length`` are held at it
as equalities (an active set, Gauss–Newton again), and only where that
fails or a curvature limit is broken NLopt SLSQP with the limits as
inequalities (``_meet_limits``).  The objective is the sum over pieces of the §4 objective

    F_i = ½ Σ_j w_j |γ_i(τ_j) − x_j|²

over the input samples x_j assigned to piece i, with τ_j the foot
parameters, re-projected at every evaluation (parameter correction): the
objective is the orthogonal distance, zero exactly when the samples lie on
the chain, so an exact elastica chain is recovered exactly, not only to
the accuracy of the chord-length parameterization.

Constraints at each join i → i+1 (and last → first for a closed chain):
G0: γ_i(1) = γ_{i+1}(0); G1: plus equal tangent angles, taken as the
wrapped difference in (−π, π] so that 2π turns do not count; G2: plus equal
curvature (2.4).  With ``ends`` held, the chain's first and last points
and tangent angles equal the input's.  Blade limits are inequalities (see
``blade.inequalities``).  The work is done in coordinates normalized to
the curve length (the caller's business), where every tolerance is relative.
"""

import dataclasses
from typing import Optional

import numpy as np

from . import pieces as pc
from .blade import inequalities
from .chart import ChartedProblem
from .geometry import assign_to_chain, foot_points, wrap_angle
from .solver import gauss_newton, minimize
from ..continuous.levenberg_marquardt import solve as lm_solve

#: how far (in t) pieces are continued when samples are re-assigned between rounds
EXTEND = 0.25

#: most data samples per piece in one SLSQP run (more cost time, not accuracy)
PER_PIECE = 120
#: foot-point steps per residual evaluation
FOOT_STEPS = 6
#: blade-limit rows c ≤ FEAS_TOL count as met (SLSQP's own feasibility tolerance)
FEAS_TOL = 1e-10
#: join residual a Gauss–Newton point with held lengths may leave to the final polish
#: (Newton steps onto the joins, ``_polish``; the unlimited fit leaves ~1e-8)
HELD_JOINS = 1e-6
#: Gauss–Newton runs with a growing set of held lengths before SLSQP takes over
ACTIVE_ROUNDS = 3
#: SLSQP stops after this many evaluations without progress (``solver.minimize``)
SLSQP_STALL = 60


@dataclasses.dataclass
class Ends:
    """Held chain ends (None when free or closed): points and tangent angles."""

    start_point: Optional[np.ndarray] = None
    start_angle: Optional[float] = None
    end_point: Optional[np.ndarray] = None
    end_angle: Optional[float] = None


@dataclasses.dataclass
class JointOutcome:
    pieces: list
    objective: float
    converged: bool
    message: str
    evaluations: int
    violation: float


class _Chain:
    """Parameter vector <-> pieces, with the constraint functions of the chain."""

    def __init__(self, templates, closed, continuity, ends, limits):
        self.templates = list(templates)
        self.m = len(self.templates)
        self.masks = [pc.free_mask(p) for p in self.templates]
        self.closed = closed
        self.order = {"G0": 0, "G1": 1, "G2": 2}[continuity]
        self.ends = ends
        self.limits = limits
        self.signs = [_curvature_sign(p) for p in self.templates]
        self._cache = (None, None)

    def x0(self):
        return np.concatenate([pc.params_of(p) for p in self.templates])

    def bounds(self):
        lo = np.full(7 * self.m, -np.inf)  # k is signed (``pieces``): no bound at k = 0
        lo[3::7] = 1e-9
        for i, mask in enumerate(self.masks):
            lo[7 * i:7 * i + 7][~mask] = -np.inf
        return lo

    def build(self, x):
        key = x.tobytes()
        if self._cache[0] != key:
            built = [pc.rebuild(t, x[7 * i:7 * i + 7]) for i, t in enumerate(self.templates)]
            self._cache = (key, built)
        return self._cache[1]

    def joins(self):
        last = self.m if self.closed else self.m - 1
        return [(i, (i + 1) % self.m) for i in range(last)]

    def n_eq(self):
        per_join = 2 + (self.order >= 1) + (self.order >= 2)
        n = per_join * len(self.joins())
        if self.ends.start_point is not None:
            n += 2 + (self.ends.start_angle is not None)
        if self.ends.end_point is not None:
            n += 2 + (self.ends.end_angle is not None)
        return n

    def _ends_of(self, parts, x):
        """Per piece: points, angles, curvatures at t = 0 and 1 with Jacobians (one call each)."""
        key = x.tobytes()
        if getattr(self, "_ends_key", None) == key:
            return self._ends_val
        need_angle = self.order >= 1 or self.ends.start_angle is not None \
            or self.ends.end_angle is not None
        vals = []
        for i, piece in enumerate(parts):
            v = {"p": pc.points_and_jac(piece, np.array([0.0, 1.0]), self.masks[i])}
            if need_angle:
                v["a"] = pc.angle_and_jac(piece, np.array([0.0, 1.0]), self.masks[i])
            if self.order >= 2:
                v["k"] = pc.curvature_and_jac(piece, np.array([0.0, 1.0]), self.masks[i])
            vals.append(v)
        self._ends_key, self._ends_val = key, vals
        return vals

    def eq(self, x):
        parts = self.build(x)
        ev = self._ends_of(parts, x)
        rows, jacs = [], []

        def add(value, blocks):
            row = np.zeros(7 * self.m)
            for i, g in blocks:
                row[7 * i:7 * i + 7] += g
            rows.append(value)
            jacs.append(row)

        for i, j in self.joins():
            (pa, ja), (pb, jb) = ev[i]["p"], ev[j]["p"]
            for c in range(2):
                add(pa[1, c] - pb[0, c], [(i, ja[1, c]), (j, -jb[0, c])])
            if self.order >= 1:
                (aa, ga), (ab, gb) = ev[i]["a"], ev[j]["a"]
                add(wrap_angle(aa[1] - ab[0]), [(i, ga[1]), (j, -gb[0])])
            if self.order >= 2:
                (ka, ga), (kb, gb) = ev[i]["k"], ev[j]["k"]
                add(ka[1] - kb[0], [(i, ga[1]), (j, -gb[0])])
        for which, t, point, angle in ((0, 0, self.ends.start_point, self.ends.start_angle),
                                       (self.m - 1, 1, self.ends.end_point, self.ends.end_angle)):
            if point is None:
                continue
            p, jp = ev[which]["p"]
            for c in range(2):
                add(p[t, c] - point[c], [(which, jp[t, c])])
            if angle is not None:
                a, ga = ev[which]["a"]
                add(wrap_angle(a[t] - angle), [(which, ga[t])])
        return np.array(rows, dtype=float), np.array(jacs, dtype=float).reshape(len(rows), 7 * self.m)

    def ineq(self, x):
        parts = self.build(x)
        values, jac = [], []
        for i, piece in enumerate(parts):
            v, g = inequalities(piece, self.masks[i], self.limits, self.signs[i])
            if self.limits.max_length is not None and i == 0:
                self.length_rows = []
            if self.limits.max_length is not None:
                self.length_rows.append(len(values) + len(v) - 1)  # its last row
            for row_v, row_g in zip(v, g):
                full = np.zeros(7 * self.m)
                full[7 * i:7 * i + 7] = row_g
                values.append(row_v)
                jac.append(full)
        return np.array(values, dtype=float), np.array(jac, dtype=float).reshape(len(values), 7 * self.m)

    def n_ineq(self):
        v, _ = self.ineq(self.x0())
        return len(v)


def _curvature_sign(piece):
    kap = np.asarray(piece.curvature(np.linspace(0.0, 1.0, 33)))
    return 1.0 if float(np.sum(kap)) >= 0.0 else -1.0


def _piece_data(owner, tau, pts, lengths, per_piece):
    """Per piece: sample indices (thinned to ``per_piece``), foot parameters and weights."""
    data = []
    for i, length in enumerate(lengths):
        sel = np.flatnonzero(owner == i)
        sel = sel[np.argsort(tau[sel], kind="stable")]
        if len(sel) > per_piece:
            sel = sel[np.unique(np.linspace(0, len(sel) - 1, per_piece).round().astype(int))]
        t = tau[sel]
        # trapezoid weights in τ: Σ w f ≈ ∫₀¹ f dt (times the piece length, a constant)
        w = np.zeros(len(t))
        if len(t) > 1:
            dt = np.diff(t)
            w[:-1] += 0.5 * dt
            w[1:] += 0.5 * dt
        w += 1e-3 / max(len(t), 1)  # keep isolated samples from getting zero weight
        data.append((sel, t, w * length))
    return data


def joint_fit(templates, pts, *, closed, continuity, ends, limits, scale,
              rounds=4, per_piece=PER_PIECE, max_eval=300, max_iter=20, xtol=1e-13, owner=None,
              weights=None):
    """Fit the chain started at ``templates`` to ``pts`` (normalized coordinates).

    ``scale`` is the distance regarded as O(1) in the objective (the
    tolerance): F is divided by scale² to keep SLSQP's numbers moderate.
    ``owner`` (piece index per sample) fixes which samples each piece
    fits — the segmentation's split — and then only the foot parameters are
    re-projected between rounds; without it samples are re-assigned to the
    nearest continued piece.  (The distance objective is flat along the
    chain where a join slides, so the split, not the solver, decides where
    the joins go.)  ``weights`` (one per sample, default 1) multiply the
    samples' quadrature weights: the driver's minimax reweighting.
    """
    pts = np.asarray(pts, dtype=float)
    chain = _Chain(templates, closed, continuity, ends, limits)
    m = chain.m
    x = chain.x0()
    n_eq, n_ineq = chain.n_eq(), chain.n_ineq()
    lower = chain.bounds()
    evaluations, message, converged, f_prev = 0, "start chain projected onto the joins", True, np.inf
    held = None   # the blade-limit rows held as equalities in the last round (``_meet_limits``)
    fixed = owner is not None
    if fixed:
        owner = np.asarray(owner, dtype=int)
        tau = _project(chain.build(x), pts, owner)
    else:
        owner, tau, _ = assign_to_chain(chain.build(x), pts, closed)
    for _ in range(max(rounds, 0)):
        lengths = [pc.length_and_grad(p)[0] for p in chain.build(x)]
        data = _piece_data(owner, tau, pts, lengths, per_piece)
        if weights is not None:
            data = [(sel, t, w * weights[sel]) for sel, t, w in data]
        res = _residuals(chain, data, pts, scale, pinned=_pinned_ends(closed, ends, len(pts)))
        charted = ChartedProblem(chain, res)
        y, ev, ok, message = gauss_newton(charted.residuals, charted.y0(x),
                                          eq=charted.eq if n_eq else None, lower=lower,
                                          max_iter=max_iter, xtol=xtol)
        if not ok and m > 1 and not limits.active:
            # Gauss-Newton in this form creeps where the join constraints curve (a full
            # step raises the ℓ1 merit and is cut back: a known chain stopped 1e-9 off
            # after 80 iterations): the null-space LM goes on from its last point
            y, ev_lm, ok, message = _continue_lm(charted, y, n_eq, lower, max_iter, xtol)
            ev += ev_lm
        x = charted.x_of(y)[0]
        evaluations += ev
        if n_ineq:
            # blade limits are inequalities: met already, or held as equalities, or SLSQP
            x, ok, message, ev, held = _meet_limits(chain, res, x, ok, message, n_eq, lower,
                                                    max_iter, xtol, max_eval)
            evaluations += ev
        converged = ok
        f = 0.5 * float(np.sum(res(x)[0] ** 2))
        if fixed:
            new_owner, new_tau = owner, _project(chain.build(x), pts, owner)
        else:
            new_owner, new_tau, _ = assign_to_chain(chain.build(x), pts, closed, extend=EXTEND)
        counts = np.bincount(new_owner, minlength=m)
        moved = float(np.max(np.abs(new_tau - tau))) if np.array_equal(new_owner, owner) else 1.0
        if np.all(counts >= 3):
            owner, tau = new_owner, new_tau
        if moved < 1e-12 or abs(f_prev - f) <= 1e-12 * max(f, 1e-30) or f < 1e-24:
            f_prev = f
            break
        f_prev = f
    if held is not None:
        x = _polish(held, x)   # the lengths held at max_length stay there
    elif n_eq:
        x = _polish(chain, x)
    viol = 0.0
    if n_eq:
        viol = float(np.max(np.abs(chain.eq(x)[0])))
    if n_ineq:
        viol = max(viol, float(np.max(chain.ineq(x)[0])))
    return JointOutcome(pieces=chain.build(x), objective=float(f_prev if np.isfinite(f_prev) else 0.0),
                        converged=bool(converged), message=message, evaluations=evaluations,
                        violation=viol)


class _Held:
    """The chain with some of its inequality rows held as equalities (for ``ChartedProblem``)."""

    def __init__(self, chain, rows):
        self.chain, self.rows = chain, np.asarray(rows, dtype=int)
        self.templates, self.masks, self.m = chain.templates, chain.masks, chain.m
        self.bounds = chain.bounds

    def eq(self, x):
        c, C = self.chain.eq(x)
        v, G = self.chain.ineq(x)
        return np.concatenate([c, v[self.rows]]), np.vstack([C, G[self.rows]])


def _meet_limits(chain, res, x, ok, message, n_eq, lower, max_iter, xtol, max_eval):
    """The Gauss–Newton point ``x`` made to meet the blade limits.

    Returns (x, ok, message, evaluations, held): ``held`` the chain with the
    rows held as equalities, for the final polish, or None.  Where ``x``
    meets the limits already it is a KKT point of the whole problem (the
    inequalities inactive) and is kept.  Where only pieces' lengths exceed
    ``max_length`` (one row per piece), those rows are held as equalities
    (length = max_length: the active set, with those held in the round
    before; more rows join it when Gauss–Newton, going on from ``x``, makes
    more pieces too long, up to ``ACTIVE_ROUNDS`` runs); kept when every
    limit is then met and the joins are as closed as
    Gauss–Newton leaves them (``HELD_JOINS``; the polish closes them with the
    lengths held).  Otherwise (curvature rows broken, or the active set
    failed) SLSQP with the inequalities runs from ``x``, as it did on every
    chain with limits before: it runs to its evaluation limit on chains of
    several pieces (300 evaluations, ~12,000 model evaluations, in each of 4
    rounds on the closed curve with ``max_length``), so it stops after
    ``SLSQP_STALL`` evaluations without progress.
    """
    v = chain.ineq(x)[0]
    if float(np.max(v)) <= FEAS_TOL:
        return x, ok, message, 0, None
    evaluations = 0
    rows = getattr(chain, "length_rows", [])
    broken = np.flatnonzero(v > FEAS_TOL)
    active = set(broken.tolist()) | set(getattr(chain, "held_rows", ()))
    for _ in range(ACTIVE_ROUNDS if active <= set(rows) else 0):
        held = _Held(chain, sorted(active))
        charted = ChartedProblem(held, res)
        try:
            y, ev, ok_h, msg = gauss_newton(charted.residuals, charted.y0(x), eq=charted.eq,
                                            lower=lower, max_iter=max_iter, xtol=xtol)
            evaluations += ev
            xh = charted.x_of(y)[0]
            joins = float(np.max(np.abs(held.eq(xh)[0])))
            v = chain.ineq(xh)[0]
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            break
        if joins > HELD_JOINS:
            break
        broken = set(np.flatnonzero(v > FEAS_TOL).tolist())
        if not broken:
            chain.held_rows = sorted(active)  # the next round starts from this active set
            return xh, ok_h, "lengths held at max_length: " + msg, evaluations, held
        if not broken <= set(rows):
            break
        active |= broken   # more pieces came out too long: hold them too
    out = minimize(_as_objective(res), x, eq=chain.eq if n_eq else None, n_eq=n_eq,
                   ineq=chain.ineq, n_ineq=len(v), lower=lower, max_eval=max_eval,
                   stall=SLSQP_STALL)
    return out.x, out.converged, out.message, evaluations + out.evaluations, None


def _project(parts, pts, owner):
    """Foot parameters of each sample on its own piece."""
    tau = np.zeros(len(pts))
    for i, piece in enumerate(parts):
        sel = np.flatnonzero(owner == i)
        if len(sel):
            tau[sel] = foot_points(piece, pts[sel])[0]
    return tau


def _pinned_ends(closed, ends, n):
    """{sample index: t} of the free ends of an open chain: the first sample paired with
    t = 0 of the first piece, the last with t = 1 of the last (as the single fit pairs its
    end samples).  Otherwise how far an end piece runs past its last sample is a direction
    the objective does not see (that sample's foot is then inside the piece, its residual
    zero): a known chain came back exact in shape, its last piece 6e-4·L too long."""
    if closed:
        return {}
    pinned = {}
    if ends.start_point is None:
        pinned[0] = 0.0
    if ends.end_point is None:
        pinned[n - 1] = 1.0
    return pinned


def _residuals(chain, data, pts, scale, pinned=None):
    """Distance residuals of the samples to their pieces, foot points re-projected each call.

    For a sample whose foot point is inside its piece the residual is the
    signed normal distance n·(γ(τ*) − x) with derivative n·∂γ/∂p (exact:
    ∂γ/∂τ ⟂ n at a foot point); at a clamped end (τ* = 0 or 1) it is the
    2-vector γ(τ*) − x.  Weights √w, divided by ``scale``.  ``pinned``
    ({sample index: t}, see :func:`_pinned_ends`) fixes the feet of free end samples.
    """
    feet = [np.asarray(t, dtype=float).copy() for (_, t, _) in data]
    pins = [[] for _ in data]       # per piece: (position in its samples, fixed t)
    for idx, tp in (pinned or {}).items():
        i = 0 if tp == 0.0 else len(data) - 1
        where = np.flatnonzero(data[i][0] == idx)
        if len(where):
            pins[i].append((int(where[0]), tp))

    def res(xv):
        parts = chain.build(xv)
        rs, Js = [], []
        for i, (sel, _, w) in enumerate(data):
            if not len(sel):
                continue
            x = pts[sel]
            t = feet[i]
            for j, tp in pins[i]:
                t[j] = tp
            for _ in range(FOOT_STEPS):  # foot-point Gauss-Newton steps, then the final frame
                g, v, jac = pc.frame_and_jac(parts[i], t, chain.masks[i])
                step = np.einsum("ij,ij->i", x - g, v) / np.maximum(np.einsum("ij,ij->i", v, v),
                                                                    1e-300)
                t_new = np.clip(t + step, 0.0, 1.0)
                for j, tp in pins[i]:
                    t_new[j] = tp
                if np.max(np.abs(t_new - t)) < 1e-13:
                    break
                t = t_new
            else:
                g, v, jac = pc.frame_and_jac(parts[i], t, chain.masks[i])
            feet[i] = t
            nrm = np.column_stack([-v[:, 1], v[:, 0]]) / np.maximum(np.hypot(*v.T), 1e-300)[:, None]
            sw = np.sqrt(w) / scale
            inner = (t > 0.0) & (t < 1.0)
            full = np.zeros((len(sel), 7 * chain.m))
            rows = np.einsum("ij,ij->i", nrm, g - x) * sw
            full[:, 7 * i:7 * i + 7] = np.einsum("ij,ijp->ip", nrm, jac) * sw[:, None]
            rs.append(rows[inner])
            Js.append(full[inner])
            for c in range(2):
                part = np.zeros((int(np.sum(~inner)), 7 * chain.m))
                part[:, 7 * i:7 * i + 7] = jac[~inner, c, :] * sw[~inner, None]
                rs.append((g[~inner, c] - x[~inner, c]) * sw[~inner])
                Js.append(part)
        return np.concatenate(rs), np.concatenate(Js)
    return res


def _as_objective(res):
    def fun(xv):
        r, J = res(xv)
        return 0.5 * float(r @ r), J.T @ r
    return fun


def _polish(chain, x, steps=4):
    """Newton steps onto the equality constraints (minimum-norm corrections).

    SLSQP stops at |c| ≈ its tolerance; a few Gauss–Newton steps x ← x − J⁺c
    make the joins continuous to rounding level without moving the fit.
    """
    for _ in range(steps):
        c, jac = chain.eq(x)
        if np.max(np.abs(c)) < 1e-15 or not (np.all(np.isfinite(c)) and np.all(np.isfinite(jac))):
            break
        dx = np.linalg.lstsq(jac, c, rcond=None)[0]
        trial = np.maximum(x - dx, chain.bounds())  # keep S > 0
        try:
            better = np.max(np.abs(chain.eq(trial)[0])) < np.max(np.abs(c))
        except (ValueError, ArithmeticError):  # the step left the model (ℓ = 0, ...)
            better = False
        if not better:
            break
        x = trial
    return x


def _continue_lm(charted, y0, n_eq, lower, max_iter, xtol):
    """Levenberg–Marquardt (:mod:`..continuous.levenberg_marquardt`: null-space steps
    for the join constraints) from y0: (y, evaluations, converged, message).  It keeps
    only steps that lower the merit, so the answer is never worse than y0."""

    def model(y):
        try:
            x = charted.x_of(y)[0]
            if lower is not None and np.any(x < lower):
                return None
            r, J = charted.residuals(y)
            c, C = charted.eq(y) if n_eq else (None, None)
        except (ValueError, ArithmeticError):
            return None
        return r, J, c, C
    # its step test is scaled by the Jacobian's column norms (~1/scale here): the decrease
    # and rejection tests end it instead
    out = lm_solve(model, y0, max_eval=max_iter, ftol=1e-14, xtol=1e-16 * xtol, second_order=True)
    if not np.isfinite(out.f):
        return y0, out.evaluations, False, out.message
    return out.x, out.evaluations, out.converged, out.message
