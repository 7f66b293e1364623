"""Which system, which starts, in which order: the solving strategy per kind.

Every kind is solved by damped Newton (:mod:`.newton`) on the paper's
optimality system, from the paper's initial guesses first (§4.1, §5.1,
§6.1.1) and then from others, each one a start for the same system:

* classical and similarity kinds: a CLC start of radius L/6 (the paper
  solves (2) and (4) "using the technique" of the limited kinds, §2.1, §3.1),
  other radii only if it fails;
* minimum-variation kinds (§6): also a CLC start and the classical (or
  similarity) design with the same ends — the paper had to tailor starts by
  hand here (§6.1.1);
* turn_limited with K·L < 4 (the circles may meet, §4.1): continuation in K
  from K = 6/L.

Every primary start is run and the admissible solution of least energy
wins, strict local minima (:mod:`.second_order`) before saddles: Newton
finds stationary points, and from a poor start (the §6.1.1 start for
Ψ_N = −135° in Fig. 23, say) it converges to a wiggly saddle of twice the
energy.  The fall-backs (after ``FALLBACK`` in a strategy) run only when no
primary start gave a local minimum: continuation in m for the turn-limited kinds (the
paper: a good start "was especially critical" near a barrier, §7), then
continuation in K, and last SLSQP on the constrained problem
(:mod:`.constrained`).
"""

import math

import numpy as np

from .euclidean import EuclideanSystem
from .constrained import slsqp_then_newton
from .initial_guess import clc_angles, min_variation_angles, shortest_clc, spiral_angles
from .min_variation import MinVariationSystem, SimilarityMinVariationSystem
from .newton import NewtonOutcome, newton
from .second_order import is_local_minimum
from .similarity import SimilaritySystem

#: Newton's target for max |residual|; results are accepted up to ACCEPT_TOL
NEWTON_TOL = 1e-11
ACCEPT_TOL = 1e-9
#: below this K·L the turn-limited kind also tries continuation in K from K = 6/L
#: (as a primary start when K·L < 4, else as a fall-back)
K_CONTINUATION_KL = 6.0
#: yielded by a strategy between its primary starts and its fall-backs
FALLBACK = "fallback"


def _m_ladder(m):
    """1 = m₀ < m₁ < … < m, growing by about 1.6 a rung."""
    rungs, r = [], 1.0
    while r < m:
        rungs.append(int(round(r)))
        r *= 1.6
    rungs.append(m)
    return sorted(set(rungs))


class Attempt:
    def __init__(self, system, x, outcome, label):
        self.system, self.x, self.outcome, self.label = system, x, outcome, label
        self._minimum = None

    @property
    def local_minimum(self):
        if self._minimum is None:
            with np.errstate(all="ignore"):
                try:
                    self._minimum = is_local_minimum(self.system, self.x)
                except (np.linalg.LinAlgError, ValueError):
                    self._minimum = False
        return self._minimum

    @property
    def ok(self):
        o = self.outcome
        return o.converged and self.system.admissible(self.x) is None

    def describe(self):
        o = self.outcome
        why = self.system.admissible(o.x) if o.converged else None
        return "%s: %s%s" % (self.label, o.message, "; " + why if why else "")


def _run(system, psi, l, label):
    lam = system.multiplier_guess(psi, l)
    x0 = system.pack(psi, lam, l)
    out = newton(system, x0, tol=NEWTON_TOL, accept=ACCEPT_TOL, n_angles=system.N - 1)
    return Attempt(system, out.x, out, label)


def _best(attempts_iter):
    """(least-energy acceptable attempt or None, every attempt made)."""
    tried = []
    for att in attempts_iter:
        if att is FALLBACK:
            if any(a.ok and a.local_minimum for a in tried):
                break                  # a saddle alone does not stop the search
            continue
        tried.append(att)
    good = [a for a in tried if a.ok and vars(a.system) == vars(tried[0].system)]
    if not good:
        return None, tried
    # minima before saddles, then the least energy
    return min(good, key=lambda a: (not a.local_minimum, a.system.energy(a.x))), tried


def _clc_start(psi0, psiN, L, N, R):
    """(angles, l₀, word) of the §4.1 start, or the evenly spread start when no CSC path fits."""
    path = shortest_clc(psi0, psiN, L, R)
    if path is None or not path.length > 1e-12 * R:     # no CSC path, or the empty one
        psi, l0 = spiral_angles(psi0, psiN, L, N, R)
        return psi, l0, "spread-turn"
    psi, l0 = clc_angles(path, N)
    return psi, l0, "CLC (%s)" % path.word


def _guess_radius(L, p):
    """Radius of the CLC start when the kind has no curvature limit: L/6 (K L = 6, as in Figs. 14, 16)."""
    if L > 0:
        return L / 6.0
    return math.sqrt(p["alpha"] / p["beta"]) if p["beta"] > 0 else 1.0


# -- the Euclidean kinds -------------------------------------------------------

def _euclidean_system(p, K, m):
    return EuclideanSystem(p["N"], p["psi0"], p["psiN"], p["L"], p["alpha"], p["beta"], K, m)


def _classical_attempts(p):
    N, L = p["N"], p["L"]
    system = _euclidean_system(p, 1.0, 1)
    base = _guess_radius(L, p)
    for f in (1.0, 0.5, 2.0, 0.25):          # other radii only if the first fails
        psi, l0, what = _clc_start(p["psi0"], p["psiN"], L, N, base * f)
        yield _run(system, psi, l0, "classical, %s start R = %.3g" % (what, base * f))
        yield FALLBACK


def _turn_limited_attempts(p):
    N, L, K, m = p["N"], p["L"], p["K"], p["m"]
    system = _euclidean_system(p, K, m)
    psi, l0, what = _clc_start(p["psi0"], p["psiN"], L, N, 1.0 / K)
    yield _run(system, psi, l0, "%s start, m = %d" % (what, m))
    kc = 0.0 < K * L < 0.99 * K_CONTINUATION_KL and not p.get("from_k_continuation")
    if kc and K * L < 4.0:
        # L < 4R: the circles may meet and the CLC start be far off (§4.1); the branch
        # followed from K = 6/L is often lower in energy, so it competes from the start
        yield _k_continuation(p, system)
    yield FALLBACK
    yield from _ladder(p, lambda mm: _euclidean_system(p, K, mm), psi, l0)
    if kc and K * L >= 4.0:
        yield _k_continuation(p, system)


def _k_continuation(p, target):
    """Continuation in K from K₀ = 6/L (circles well inside the span) down to the asked K.

    When L < 4/K the CLC start may not exist with the asked winding, and the
    answer grows loops (§4.1: "the path having to travel far away from the
    circles").  The step in log K is halved whenever Newton fails.
    """
    K0, K = K_CONTINUATION_KL / p["L"], p["K"]
    base, _ = _best(_turn_limited_attempts(dict(p, K=K0, from_k_continuation=True)))
    label = "continuation in K from %.3g" % K0
    if base is None:
        return Attempt(target, np.full(p["N"] + 2, np.nan), _failed("no design at K = %.3g" % K0),
                       label)
    x, logk, step, solves = base.x, math.log(K0), math.log(K / K0) / 12, 0
    while solves < 80:
        trial = max(logk + step, math.log(K))          # K < K₀, so the steps are negative
        system = _euclidean_system(p, math.exp(trial), p["m"])
        out = newton(system, x, tol=NEWTON_TOL, accept=ACCEPT_TOL, n_angles=p["N"] - 1)
        solves += 1
        if out.converged and system.admissible(out.x) is None:
            x, logk = out.x, trial
            if trial == math.log(K):
                out = newton(target, x, tol=NEWTON_TOL, accept=ACCEPT_TOL, n_angles=p["N"] - 1)
                return Attempt(target, out.x, out, label)
        else:
            step /= 2
            if abs(step) < 1e-4:
                break
    return Attempt(target, x, _failed("stuck at K = %.4g" % math.exp(logk)), label)


def _failed(message):
    return NewtonOutcome(None, math.inf, 0, False, message)


def _ladder(p, make, psi, l0):
    """Continuation in m from m = 1, starting at the CLC guess."""
    x = None
    for mm in _m_ladder(p["m"]):
        system = make(mm)
        if x is None:
            att = _run(system, psi, l0, "continuation in m, rung m = %d" % mm)
        else:
            out = newton(system, x, tol=NEWTON_TOL, accept=ACCEPT_TOL, n_angles=p["N"] - 1)
            att = Attempt(system, out.x, out, "continuation in m, rung m = %d" % mm)
        if not att.ok:
            yield att
            return
        x = att.x
    yield att


def _min_variation_attempts(p):
    N, L = p["N"], p["L"]
    system = MinVariationSystem(N, p["psi0"], p["psiN"], L, p["alpha"], p["beta"], p["turns"])
    R = _guess_radius(L, p)
    psi, l0 = min_variation_angles(p["psi0"], p["psiN"], L, N, R)
    yield _run(system, psi, l0, "§6.1.1 start")
    psi, l0, what = _clc_start(p["psi0"], p["psiN"], L, N, R)
    yield _run(system, psi, l0, "%s start" % what)
    cl = dict(p, beta=100.0 * p["alpha"] / L ** 2 if L > 0 else p["beta"])
    base, _ = _best(_classical_attempts(cl))
    if base is not None:
        psi, _, l = base.system.unpack(base.x)
        yield _run(system, psi, l, "classical design as start")


# -- the similarity kinds ------------------------------------------------------

def _similarity_attempts(p):
    N = p["N"]
    system = SimilaritySystem(N, p["psi0"], p["psiN"], p["alpha"], p["beta"], 1.0, 1)
    for f in (1.0, 0.5, 2.0, 0.25):
        # §5.1: the reach is unknown; guess L ≈ N
        psi, _, what = _clc_start(p["psi0"], p["psiN"], float(N), N, f * N / 6.0)
        yield _run(system, psi, 1.0, "%s start with L = N, R = %.3g" % (what, f * N / 6.0))
        yield FALLBACK


def _similarity_turn_limited_attempts(p):
    N, K, m = p["N"], p["K"], p["m"]
    make = lambda mm: SimilaritySystem(N, p["psi0"], p["psiN"], p["alpha"], p["beta"], K, mm)
    psi, _, what = _clc_start(p["psi0"], p["psiN"], float(N), N, 1.0 / K)
    yield _run(make(m), psi, 1.0, "%s start with L = N, m = %d" % (what, m))
    yield FALLBACK
    yield from _ladder(p, make, psi, 1.0)


def _similarity_min_variation_attempts(p):
    N = p["N"]
    system = SimilarityMinVariationSystem(N, p["psi0"], p["psiN"], p["alpha"], p["beta"],
                                          p["turns"])
    psi, _ = min_variation_angles(p["psi0"], p["psiN"], float(N), N, N / 6.0)
    yield _run(system, psi, 1.0, "§6.1.1 start with L = N")
    psi, _, what = _clc_start(p["psi0"], p["psiN"], float(N), N, N / 6.0)
    yield _run(system, psi, 1.0, "%s start with L = N" % what)
    base, _ = _best(_similarity_attempts(dict(p, beta=0.0, alpha=1.0)))
    if base is not None:
        psi, _, _ = base.system.unpack(base.x)
        yield _run(system, psi, 1.0, "similarity design as start")


def target_system(kind, p):
    """The system the kind poses for parameters p (what :func:`solve` answers)."""
    N, a0, a1, al, be = p["N"], p["psi0"], p["psiN"], p["alpha"], p["beta"]
    if kind == "classical":
        return EuclideanSystem(N, a0, a1, p["L"], al, be)
    if kind == "turn_limited":
        return EuclideanSystem(N, a0, a1, p["L"], al, be, p["K"], p["m"])
    if kind == "min_variation":
        return MinVariationSystem(N, a0, a1, p["L"], al, be, p["turns"])
    if kind == "similarity":
        return SimilaritySystem(N, a0, a1, al, be)
    if kind == "similarity_turn_limited":
        return SimilaritySystem(N, a0, a1, al, be, p["K"], p["m"])
    return SimilarityMinVariationSystem(N, a0, a1, al, be, p["turns"])


STRATEGIES = {
    "classical": _classical_attempts,
    "similarity": _similarity_attempts,
    "turn_limited": _turn_limited_attempts,
    "similarity_turn_limited": _similarity_turn_limited_attempts,
    "min_variation": _min_variation_attempts,
    "similarity_min_variation": _similarity_min_variation_attempts,
}


def _slsqp_fallback(target, tried):
    """SLSQP on the constrained problem from the closest failed start (see :mod:`.constrained`).

    The start may come from a continuation rung (another m); the problem
    solved is always the asked one, ``target``.
    """
    finite = [a for a in tried if np.isfinite(a.outcome.residual_norm)]
    if not finite:
        return None
    seed = min(finite, key=lambda a: a.outcome.residual_norm)
    psi, _, l = seed.system.unpack(seed.x)
    if not (np.all(np.isfinite(psi)) and np.isfinite(l) and l > 0):
        return None
    out = slsqp_then_newton(target, psi, l, NEWTON_TOL, ACCEPT_TOL)
    if out is None:
        return None
    return Attempt(target, out.x, out, "SLSQP on the constrained problem, then Newton")


def _hints(kind, p, attempt):
    """Why the failure is likely, read off the closest attempt."""
    psi, _, l = attempt.system.unpack(attempt.x)
    if p["beta"] == 0.0 and kind in ("classical", "turn_limited", "min_variation"):
        return ["β = 0 leaves the length free of cost, and the energy can fall for ever as the "
                "curve grows (l reached %.3g, in units of the span L when L > 0); give β > 0" % l]
    if kind not in ("turn_limited", "similarity_turn_limited"):
        return []
    ratio = float(np.max(np.abs(np.diff(psi)))) / (l * p["K"])
    if ratio <= 1.02:                # 1.02^200 ≈ 52: past the limit the numbers explode
        return []
    if kind == "similarity_turn_limited":
        return ["the closest attempt turns by up to %.3g times the limit K: the turn limit "
                "looks impossible for these end conditions; raise K or N" % ratio]
    return ["the closest attempt turns by up to %.3g times the limit lK (K·L = %.3g; below 4 "
            "the answer needs loops, §4.1); try a smaller m first" % (ratio, p["K"] * p["L"])]


def solve(kind, p):
    """Run the kind's starts; return (best Attempt, message).

    The returned attempt is the acceptable one of least energy, or else the
    one with the smallest residual (so that the caller can report it with
    converged = False).  When no start succeeds, SLSQP on the constrained
    problem is the last resort.
    """
    best, tried = _best(STRATEGIES[kind](p))
    # every strategy starts with the asked problem; later rungs may solve other m
    target = tried[0].system
    if best is None:
        last = _slsqp_fallback(target, tried)
        if last is not None:
            tried.append(last)
            if last.ok:
                best = last
    if best is not None:
        return best, "%s (%s)" % (best.outcome.message, best.label)
    own = [a for a in tried if vars(a.system) == vars(target)
           and np.isfinite(a.outcome.residual_norm)]
    if not own:
        return None, "; ".join(a.describe() for a in tried)
    worst = min(own, key=lambda a: a.outcome.residual_norm)
    why = [a.system.admissible(a.x) for a in own if a.outcome.converged]
    why = [w for w in why if w]
    why += _hints(kind, p, worst)
    head = "no solution found" + (" (%s)" % "; ".join(why) if why else "")
    return worst, head + ": " + "; ".join(a.describe() for a in tried)
