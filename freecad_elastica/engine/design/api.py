"""design(): discrete elastica between end conditions (Bruckstein, Holt & Netravali 2001).

Conventions (the paper's, §1 and Fig. 1):

* N + 1 equal links of length l join the N + 2 vertices P₀ … P_{N+1};
  N counts the interior joints P₁ … P_N ("N, one less than the number of
  links", §2.1).
* Ψ_i is the direction of link P_iP_{i+1}, i = 0 … N.  The given angles are
  the directions of the first and the last *link*: Ψ₀ = start_angle,
  Ψ_N = end_angle.  θ_i = Ψ_i − Ψ_{i−1} (i = 1 … N) is the turn at P_i.
* Energies are the paper's, not renormalised: (1) and (5) sum over the N
  joints, Σ_{i=1}^{N} [α(θ_i/l)² + β]·l (so β multiplies N·l, not the length
  (N + 1)·l); (9) sums over i = 0 … N; (3), (7), (11) are dimensionless.
* Euclidean kinds fix L = |end − start| and free l; similarity kinds fix
  l = 1 in the paper's frame, free L = Σ cos Ψ_i, and the answer is then
  scaled so that it ends at ``end``.

Parameters and their defaults (the paper's figures use α = β = 1 with L = 10
for the classical and minimum-variation kinds, KL ≈ 5–8 and m = 100 for the
turn-limited ones; the defaults reproduce those *shapes* at any scale):

* α > 0, default 1.
* β ≥ 0: classical 100α/L² (β/α = 1 at L = 10, and the shape depends only
  on βL²/α); min_variation 10⁴α/L⁴ (likewise); turn_limited α; similarity 0
  (problem (3) exactly); similarity_turn_limited and similarity_min_variation 1.
* K > 0: for turn_limited a *curvature* limit (1/length; the turn limit per
  joint is lK), default 6/L; for similarity_turn_limited a turn *angle* per
  joint (radians, l = 1), default 0.4 (Figs. 17–20).  Not used by the others.
* m: a positive integer, the penalty exponent of C_{K,m}; default 100.  At an
  optimum the turns stay below lK·(2β/((2m − 1)α))^{1/(2m)} — 0.977·lK for
  m = 100 and α = β — by the first integral of the continuous problem (to
  O(1/N), tests/engine/test_design_clc.py), so the limit holds unless
  β > (2m − 1)α/2.
* end_turns = (θ₀, θ_{N+1}) for the minimum-variation kinds: Ψ_{−1} = Ψ₀ − θ₀,
  Ψ_{N+1} = Ψ_N + θ_{N+1}; default (0, 0), as in all of the paper's examples.
"""

import math

import numpy as np

from ..errors import ElasticaError
from ..guard import public
from ..inputs import MAX_ANGLE, point2, real_number
from .frames import PaperFrame, polyline
from .result import DesignResult
from .solve import solve, target_system
from .units import restore, unit_problem

KINDS = ("classical", "similarity", "turn_limited", "similarity_turn_limited",
         "min_variation", "similarity_min_variation")
SIMILARITY_KINDS = ("similarity", "similarity_turn_limited", "similarity_min_variation")
#: Dense Newton costs O(N³) a step; beyond this N, ask for fewer links.
MAX_N = 2048
#: spans L = |end - start| accepted (beta's default for min_variation is 1e4 alpha / L^4)
SPAN_RANGE = (1e-60, 1e60)


def _number(name, value):
    return real_number(name, value)


def _point(name, value):
    return point2(name, value)


def _check_span(L):
    """Refuse spans whose energies and multipliers (∝ L^-4 at most) cannot be represented."""
    lo, hi = SPAN_RANGE
    if L != 0.0 and not lo <= L <= hi:
        raise ElasticaError(
            "the distance between start and end must be from %g to %g (the energies scale as "
            "powers of it up to L^-4), got %.3g; change the unit" % (lo, hi, L))


def _parameters(kind, N, alpha, beta, K, m, end_turns, L, psi0, psiN):
    if kind not in KINDS:
        raise ElasticaError("kind must be one of %s, got %r" % (", ".join(KINDS), kind))
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)):
        raise ElasticaError("N must be an integer (the number of interior joints), got %r" % (N,))
    if not 2 <= N <= MAX_N:
        raise ElasticaError("N must be between 2 and %d (N + 1 links), got %d" % (MAX_N, N))
    alpha = _number("alpha", alpha)
    if alpha <= 0:
        raise ElasticaError("alpha must be positive, got %g" % alpha)
    if kind in SIMILARITY_KINDS and L == 0.0:
        raise ElasticaError("kind %r needs distinct start and end points (the similarity-"
                            "invariant problems fix the end's direction, not its distance)" % kind)
    if beta is None:
        if kind in ("classical", "min_variation") and L == 0.0:
            raise ElasticaError("start and end coincide: pass beta explicitly (its default "
                                "scales with the distance L between them)")
        beta = {"classical": lambda: 100.0 * alpha / L ** 2,
                "min_variation": lambda: 1e4 * alpha / L ** 4,
                "turn_limited": lambda: alpha,
                "similarity": lambda: 0.0}.get(kind, lambda: 1.0)()
    beta = _number("beta", beta)
    if beta < 0:
        raise ElasticaError("beta must be non-negative, got %g" % beta)
    if abs(math.sin(psi0) + math.sin(psiN)) > N - 1:
        raise ElasticaError(
            "impossible end angles for N = %d: the closing condition Σ sin Ψ_i = 0 needs "
            "|sin Ψ₀ + sin Ψ_N| <= N − 1 (paper's frame, end on the x-axis)" % N)
    p = {"N": int(N), "alpha": alpha, "beta": beta, "L": L, "psi0": psi0, "psiN": psiN}
    if kind in ("turn_limited", "similarity_turn_limited"):
        if K is None:
            if kind == "turn_limited" and L == 0.0:
                raise ElasticaError("start and end coincide: pass K explicitly (its default "
                                    "is 6/L)")
            K = 6.0 / L if kind == "turn_limited" else 0.4
        K = _number("K", K)
        if K <= 0:
            raise ElasticaError("K must be positive, got %g" % K)
        if m is None:
            m = 100
        try:
            bad_m = isinstance(m, bool) or float(m) != int(m) or int(m) < 1
        except (TypeError, ValueError, OverflowError):
            bad_m = True
        if bad_m:
            raise ElasticaError("m must be a positive integer (the penalty is θ^{2m}), got %r" % (m,))
        p["K"], p["m"] = K, int(m)
        if kind == "similarity_turn_limited" and abs(psiN - psi0) > N * K:
            raise ElasticaError(
                "impossible turn limit: the total turn |Ψ_N − Ψ₀| = %.4g rad exceeds N·K = %.4g "
                "(N joints turning at most K each)" % (abs(psiN - psi0), N * K))
    if kind in ("min_variation", "similarity_min_variation"):
        try:
            t0, t1 = (float(t) for t in end_turns)
        except (TypeError, ValueError):
            raise ElasticaError("end_turns must be a pair (θ₀, θ_{N+1}), got %r" % (end_turns,)) from None
        if not (math.isfinite(t0) and math.isfinite(t1)):
            raise ElasticaError("end_turns must be finite, got %r" % (end_turns,))
        p["turns"] = (t0, t1)
    return p


@public("design")
def design(start, start_angle, end, end_angle, N, *, kind="classical", alpha=1.0,
           beta=None, K=None, m=None, end_turns=(0.0, 0.0)):
    """The polyline of N + 1 equal links from ``start`` to ``end`` minimising the kind's energy.

    ``kind``: "classical" (§2, energy (1), system (2)), "similarity" (§3, (3)/(4)),
    "turn_limited" (§4, (5)/(6)), "similarity_turn_limited" (§5, (7)/(8)),
    "min_variation" (§6.1, (9)/(10)), "similarity_min_variation" (§6.2, (11)/(12)).

    ``N`` is the number of interior joints: the answer has N + 2 vertices and
    N + 1 links.  ``start_angle`` and ``end_angle`` (radians) are the
    directions Ψ₀, Ψ_N of the first and last *links*; they are not reduced
    modulo 2π, their difference is the total turn.  ``alpha`` (> 0) weighs
    bending, ``beta`` (>= 0) length or reach; ``K`` is a curvature limit
    (turn_limited) or a turn angle per joint (similarity_turn_limited);
    ``m`` (a positive integer) the penalty exponent; ``end_turns`` the
    (θ₀, θ_{N+1}) of the minimum-variation kinds.  Defaults (None) are
    chosen per kind, see the docstring of ``freecad_elastica.engine.design.api``.

    Returns a :class:`DesignResult`; raises :class:`ElasticaError` for bad input.
    When no start leads Newton to a solution the result has converged = False
    and a message saying what was tried and, where it can tell, why it failed
    (its numbers are then those of the closest attempt).
    """
    start, end = _point("start", start), _point("end", end)
    # an angle beyond MAX_ANGLE (1e6 rad) is no direction the frames can turn exactly
    allowed = "a finite angle in radians of at most %g in magnitude" % MAX_ANGLE
    a0, a1 = (real_number(n, v, allowed=allowed, low=-MAX_ANGLE, high=MAX_ANGLE)
              for n, v in (("start_angle", start_angle), ("end_angle", end_angle)))
    frame, L = PaperFrame.between(start, end)
    _check_span(L)
    psi0, psiN = float(frame.angle_to_paper(a0)), float(frame.angle_to_paper(a1))
    p = _parameters(kind, N, alpha, beta, K, m, end_turns, L, psi0, psiN)
    q, span = unit_problem(kind, p)
    attempt, message = solve(kind, q)
    if attempt is None:
        raise ElasticaError("design failed for kind %r: every start gave non-finite "
                            "numbers (%s)" % (kind, message))
    system, x = target_system(kind, p), restore(kind, attempt.x, span)
    psi, multipliers, l = system.unpack(x)
    residual_norm = float(np.max(np.abs(system.residual(x))))
    paper_pts = polyline(psi, l)
    if kind in SIMILARITY_KINDS:
        reach = paper_pts[-1, 0]
        # a failed attempt may reach backwards; keep the scale positive for drawing it
        frame = frame.scaled(L / reach if reach > 0 else L / (N + 1))
    world = frame.to_world(paper_pts)
    converged = attempt.ok
    if converged:
        world[0], world[-1] = start, end      # equal up to the residual, now exactly
    angles = frame.angle_to_world(psi)
    angles[0], angles[-1] = a0, a1
    params = {k: v for k, v in p.items() if k not in ("psi0", "psiN")}
    params["kind"] = kind
    energy = system.energy(x)
    if not all(np.all(np.isfinite(v)) for v in (world, angles, [l, residual_norm, energy])):
        raise ElasticaError("design failed for kind %r: %s" % (kind, message))
    return DesignResult(kind, params, world, angles, l * frame.scale, energy,
                        multipliers, psi, l, residual_norm, frame, converged, message,
                        attempt.outcome.iterations,
                        local_minimum=converged and attempt.local_minimum)
