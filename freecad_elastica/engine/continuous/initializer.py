"""The affine initializer of Brander et al. §3–4: ``initial_guess(points)``.

Recipe (paper's names and numbers):

1. Estimate arc length, tangents and curvature of the sample
   (``sampled_geometry``: local quintic fits in chord length, data-driven
   window; integrals ∫ f ds by the trapezoid rule in that arc length).
2. Solve (3.2) for λ₁, λ₂, α: the weighted least-squares fit of
   κ ≈ λ₂x − λ₁y + α (3.1), done as a √w-scaled lstsq rather than by
   forming the normal matrix, which is the same minimizer, better
   conditioned.  Residual R1.
3. u = (λ₂x − λ₁y)/λ, sin θ_u by (3.3), β by (3.5), residual R2.
4. k by (3.8), S = λ^(−1/2), φ = atan2(λ₂, λ₁) by (2.3).  Inflectional iff
   k < 1 (equivalently min P > −1, Fig. 5).  For k ≥ 1 and negative
   curvature (ℓ < 0) the sample is reversed, as the paper's Remark says,
   and the result is reversed back, so that t = 0 is the first input point.
5. s₀, ℓ by (3.9) and segment counting with the minimal height of §4 and
   the clipping of Fig. 6 (``initializer_phase``), residual R3.
6. Translation (x₀, y₀) by (3.10); residual R4 = √(2F/L³) (``objective``).
   F and (3.10) use the fitted arc length of step 1 as the parameter
   (τ = s/L) and its trapezoid weights, the parameterization the fitter
   uses too; on clean samples it equals chord length to O(h²), and on
   noisy, unevenly spaced ones it does not run fast where samples crowd,
   which chord length does (each chord gains ≈ σ²/h).

Deliberate improvements on the paper, which follows one path:

* Several start curves are built and ranked by R4 (best first); the best
  is ``.elastica``, all are in ``.candidates`` for the fitter's multi-start
  (the problem is non-convex, Fig. 1).  They cover: the other branch when
  k is near 1 (k ↦ 1/k), both orientations of a non-inflectional curve
  whose curvature sign is mixed, segment counts with the paper's minimal
  height (half of u_max − u_min), the same but with low end pieces counted
  (an end is only part of an oscillation), and with all oscillations
  (Fig. 6 right and left), the tangent-phase recovery of s₀, ℓ (``phase_by_tangent``),
  and the degenerate line / arc when the curve is nearly straight or
  nearly circular.  Each is scored with the translation of (3.10) and also
  with S, φ, x₀, y₀ re-solved as one linear least-squares problem (for fixed
  k, s₀, ℓ the curve is linear in S·e^{iφ} and x₀ + iy₀).
* Exact lines and circular arcs (λ = 0, where (3.8) divides by zero) are
  detected first and fitted exactly (``degenerate``).

Measured (tests/engine/test_initializer.py's generator: exact elastica from
the pendulum ODE, nonuniform jittered sampling, k in {0.2 … 3}, 0.3 to 2
periods, both traversal directions): largest curve distance of the start
≤ 2e-6·L at 1000 samples and ≤ 3.1e-4·L at 200 (worst case k = 0.99, two
periods); the paper's single path (minimal height H/2, (3.10)) alone is
off by up to 0.3·L on the same cases, because a low end piece of an exact
elastica is not counted.

The computation runs in coordinates centred at the sample's centroid and
scaled by its chord length, so that (3.2) is well scaled for any input
units; the reported λ₁, λ₂, α, β, u_min, u_max are converted back to the
input's units.
"""

import dataclasses
import math
from typing import Dict, List

import numpy as np

from .degenerate import arc_from_sample, line_from_sample, detect_degenerate
from .elastica import Elastica, basic_zeta
from ..errors import ElasticaError
from .initializer_phase import (counting_amplitudes_all, s_from_amplitude, tangent_amplitudes,
                                tangent_phase)
from ..guard import public
from ..scaling import rescale_guess
from ..inputs import clean_points
from ..objective import Sample, objective, r4
from ..sampled_geometry import estimate_geometry

#: |k − 1| below which the other branch (k ↦ 1/k) is also tried
BORDER = 0.15
#: the paper's minimal oscillation height, as a fraction of u_max − u_min (§4)
PAPER_HEIGHT = 0.5
#: minimal height when all oscillations count (Fig. 6 left), fraction of u_max − u_min
SMALL_HEIGHT = 1e-9
#: k below which no elliptic branch is built (the sample is straight for it)
K_TINY = 1e-6
#: λ·L² below which the curve is treated as a line or a circle
LAMBDA_TINY = 1e-10
#: |∫κ ds| / ∫|κ| ds below which a non-inflectional curve's orientation is ambiguous
ORIENTATION_CLEAR = 0.9


@dataclasses.dataclass
class AffineFit:
    """λ₁, λ₂, α of (3.2), β of (3.5), k of (3.8) and the residuals R1, R2."""

    lambda1: float
    lambda2: float
    alpha: float
    beta: float
    R1: float
    R2: float
    u: np.ndarray

    @property
    def lam(self):
        return math.hypot(self.lambda1, self.lambda2)

    @property
    def delta_minus_sq(self):
        """δ₋² = α² − 2λ(β − 1) = 4k²/S² (after (3.7))."""
        return max(self.alpha ** 2 - 2.0 * self.lam * (self.beta - 1.0), 0.0)

    @property
    def k(self):
        return math.sqrt(self.delta_minus_sq) / (2.0 * math.sqrt(self.lam))   # (3.8)

    @property
    def S(self):
        return 1.0 / math.sqrt(self.lam)                                      # (2.3)

    @property
    def phi(self):
        return math.atan2(self.lambda2, self.lambda1)                         # (2.3)

    def interval(self, k, positive=True):
        """[u_min, u_max] of §3 for modulus k; ``positive`` selects ℓ > 0 when k ≥ 1.

        Expressed with k and S: δ₋ = 2k/S and δ₊ = √(δ₋² − 4λ), so the
        interval follows any branch's k, not only the fitted one.
        """
        lam, a = self.lam, self.alpha
        dm = 2.0 * k * math.sqrt(lam)
        if k < 1.0:
            return (-a - dm) / lam, (-a + dm) / lam
        dp = math.sqrt(max(dm * dm - 4.0 * lam, 0.0))
        if positive:
            return (-a + dp) / lam, (-a + dm) / lam
        return (-a - dm) / lam, (-a - dp) / lam


def affine_fit(geo):
    """(3.2), (3.3), (3.5) and the residuals R1, R2 of §4 on a ``SampledGeometry``."""
    x, y = geo.points.T
    w, kap = geo.weights, geo.curvature
    sw = np.sqrt(w)
    A = np.stack([-y, x, np.ones_like(x)], axis=1)
    sol = np.linalg.lstsq(A * sw[:, None], kap * sw, rcond=None)[0]
    l1, l2, alpha = (float(v) for v in sol)
    res = kap - A @ sol
    norm = float(np.dot(w, kap * kap))
    R1 = math.sqrt(float(np.dot(w, res * res)) / norm) if norm > 0 else 0.0
    lam = math.hypot(l1, l2)
    if not lam > 0:
        return AffineFit(l1, l2, alpha, 0.0, R1, 0.0, np.zeros_like(x))
    u = (l2 * x - l1 * y) / lam
    sin_tu = (l1 * geo.tangent[:, 0] + l2 * geo.tangent[:, 1]) / lam          # (3.3)
    L = geo.length
    beta = float(np.dot(w, sin_tu - 0.5 * lam * u * u - alpha * u)) / L      # (3.5)
    P = 0.5 * lam * u * u + alpha * u + beta
    R2 = math.sqrt(float(np.dot(w, (sin_tu - P) ** 2)) / L)
    return AffineFit(l1, l2, alpha, beta, R1, R2, u)


@dataclasses.dataclass
class InitialGuess:
    """What ``initial_guess`` found: the start curve, alternatives and the §3 quantities.

    ``residuals`` holds R1, R2, R3 of the paper's path and R4 of ``elastica``.
    λ₁, λ₂, α, β, u_min, u_max are in the input's units; for an exact line
    or arc (λ = 0) they are λ₁ = λ₂ = β = 0, α = the constant curvature and
    u_min = u_max = 0, and k is 0 (line) or inf (arc).
    """

    elastica: Elastica
    residuals: Dict[str, float]
    candidates: List[Elastica]
    candidate_R4: List[float]
    candidate_labels: List[str]
    lambda1: float
    lambda2: float
    alpha: float
    beta: float
    k: float
    u_min: float
    u_max: float
    inflectional: bool
    S: float = 0.0
    phi: float = 0.0
    geometry: object = None


def _rotate(z, phi):
    c, s = math.cos(phi), math.sin(phi)
    out = np.empty(z.shape)
    x, y = z[:, 0], z[:, 1]
    out[:, 0] = c * x - s * y
    out[:, 1] = s * x + c * y
    return out


def _score_context(sample):
    """What every candidate's scoring shares: normalized weights, complex samples, their mean."""
    w = sample.weights / np.sum(sample.weights)
    xc = sample.points[:, 0] + 1j * sample.points[:, 1]
    xm = w @ xc
    return w, xc, xm, xc - xm


def _score(k, s0, ell, S, phi, sample, context=None):
    """Both translations of a (k, s₀, ℓ, S, φ): (3.10), and the similarity least squares.

    ``context`` is :func:`_score_context` of ``sample`` when the caller has it.
    (ζ_k is evaluated per start, not for all starts at once: one long
    evaluation need not give the same bits as several short ones.)
    """
    z = basic_zeta(s0 + ell * sample.tau, k)
    if not np.all(np.isfinite(z)):
        return []
    w, xc, xm, xc_centred = _score_context(sample) if context is None else context
    out = []
    g0 = S * _rotate(z, phi)
    b = w @ (sample.points - g0)                                               # (3.10)
    out.append(("3.10", (k, s0, ell, S, phi, b[0], b[1]), objective(g0 + b, sample)))
    zc = z[:, 0] + 1j * z[:, 1]
    zm = w @ zc
    zc_centred = zc - zm
    den = float(w @ np.abs(zc_centred) ** 2)
    if den > 0:
        a = (w @ (np.conj(zc_centred) * xc_centred)) / den
        if abs(a) > 0:
            bb = xm - a * zm
            g = a * zc + bb
            F = 0.5 * float(sample.weights @ np.abs(g - xc) ** 2)
            out.append(("similarity", (k, s0, ell, abs(a), math.atan2(a.imag, a.real),
                                       bb.real, bb.imag), F))
    return out


def _phases(geo, aff, k):
    """(label, s₀, s₁, φ) of every phase recovery, in the oriented geometry's direction."""
    S, phi = aff.S, aff.phi
    u_min, u_max = aff.interval(k, positive=True)
    height = u_max - u_min
    out = []
    small = max(SMALL_HEIGHT * height, 4.0 * geo.noise)
    variants = (("count-half", PAPER_HEIGHT * height, None),
                ("count-half-ends", PAPER_HEIGHT * height, small),
                ("count-all", small, None))
    ams = [am[:2] for am in counting_amplitudes_all(
        aff.u, u_min, u_max, k, S, [(threshold, ends) for _, threshold, ends in variants])]
    tangent = tangent_amplitudes(geo.theta - phi, u_max - aff.u, k, S, geo.s / geo.length,
                                 geo.weights)
    # one F evaluation for the counted ends and the tangent phases together
    s_all = s_from_amplitude(np.concatenate([np.ravel(ams), tangent[0]]), k)
    s = s_all[:2 * len(variants)].reshape(-1, 2)
    for (label, _, _), (s0, s1) in zip(variants, s):
        out.append((label, float(s0), float(s1), phi))
    res = tangent_phase(tangent, s_all[2 * len(variants):], S, geo.length)
    if res is not None:
        s0, ell = res
        # a k ≥ 1 phase running backwards describes the curve with ℓ < 0 and φ + π
        out.append(("tangent", s0, s0 + ell, phi + (math.pi if (k >= 1 and ell < 0) else 0.0)))
    return out


def _branches(aff, geo):
    """(k, orientation) pairs to try: the fitted k, and 1/k too when k is near 1."""
    k = aff.k
    ks = [k]
    if abs(k - 1.0) < BORDER:
        ks.append(1.0 / k if k != 1.0 else 1.0 - 1e-6)
    total = float(np.dot(geo.weights, geo.curvature))
    absolute = float(np.dot(geo.weights, np.abs(geo.curvature)))
    clear = absolute > 0 and abs(total) >= ORIENTATION_CLEAR * absolute
    out = []
    for kb in ks:
        if kb < K_TINY:
            continue        # ζ_k with k → 0 is a straight line: the line candidate covers it
        if kb < 1.0:
            out.append((kb, False))
        else:
            # the orientation the curvature's sign asks for first (it is the primary)
            first = total < 0
            out.append((kb, first))
            if not clear:
                out.append((kb, not first))
    return out, total, absolute


def _outside_fraction(u, u_min, u_max, weights):
    """R3 of §4: the fraction of length where u lies outside [u_min, u_max]."""
    out = (u < u_min) | (u > u_max)
    return float(np.dot(weights, out) / np.sum(weights))


@public("initial_guess", rescale=rescale_guess)
def initial_guess(points):
    """Brander et al.'s affine initializer (§3–4) on an ordered (n, 2) sample.

    Returns an ``InitialGuess`` (see its docstring and the module docstring).
    Raises ``ElasticaError`` for input that ``clean_points`` refuses or whose
    tangent is undefined somewhere.
    """
    pts = clean_points(points)
    centre = pts.mean(axis=0)
    chord = Sample.from_points(pts)
    scale = chord.length
    exact = detect_degenerate(Sample.from_points((pts - centre) / scale))
    if exact is not None:
        return _degenerate_result(exact, chord)
    geo0 = estimate_geometry(pts)
    geo = geo0.transformed(centre, scale)
    # candidates are scored on the fitted arc length, as the fitter does: the
    # chord length of noisy, unevenly spaced samples runs fast where they crowd
    sample0, sample = _arclength_sample(pts, geo0), _arclength_sample(geo.raw, geo)
    aff = affine_fit(geo)
    lam_ok = aff.lam * geo.length ** 2 > LAMBDA_TINY and np.isfinite(aff.lam)
    scored = []    # (R4, label, Elastica in the input's coordinates)
    R3 = 0.0
    branches, total, absolute = _branches(aff, geo) if lam_ok else ([], 0.0, 0.0)
    primary = True
    context = _score_context(sample)
    backwards = None                # the reversed geometry and its fit, formed once
    for kb, reverse in branches:
        if reverse:
            if backwards is None:
                og = geo.reversed()
                backwards = og, affine_fit(og)
            og, oaff = backwards
        else:
            og, oaff = geo, aff
        if primary:
            lo, hi = oaff.interval(kb, positive=True)
            R3 = _outside_fraction(oaff.u, lo, hi, og.weights)
            primary = False
        seen = set()
        for label, s0, s1, phi in _phases(og, oaff, kb):
            if reverse:
                s0, s1 = s1, s0
            key = (float(s0), float(s1), float(phi))
            if key in seen or not (np.isfinite(s0) and np.isfinite(s1)) or s1 == s0:
                continue
            seen.add(key)
            tag = "%s/%s/%s" % ("inflectional" if kb < 1 else "non-inflectional",
                                "reversed" if reverse else "forward", label)
            for how, params, F in _score(kb, s0, s1 - s0, oaff.S, phi, sample, context):
                if np.isfinite(F):
                    scored.append((r4(F, sample.length), tag + "/" + how,
                                   _to_original(params, centre, scale)))
    turning = absolute if lam_ok else float(np.dot(geo.weights, np.abs(geo.curvature)))
    kappa_mean = float(np.dot(geo.weights, geo.curvature)) / geo.length
    kappa_rms = math.sqrt(float(np.dot(geo.weights, geo.curvature ** 2)) / geo.length)
    nearly_circular = kappa_rms > 0 and abs(kappa_mean) >= 0.8 * kappa_rms
    if not lam_ok or turning < 0.5 or aff.k > 2.0 or nearly_circular:
        scored.extend(_degenerate_scores(sample0))
    if not scored:
        raise ElasticaError("no start elastica could be built from these points")
    return _assemble(scored, sample0, aff if lam_ok else None, geo, centre, scale,
                     R3, branches[0] if branches else None)


def _arclength_sample(points, geo):
    """An ``objective.Sample`` whose parameters are the fitted arc length of ``geo``."""
    return Sample(points=points, s=geo.s, tau=geo.s / geo.length, weights=geo.weights,
                  length=geo.length)


def _to_original(params, centre, scale):
    """An Elastica of normalized coordinates x_n = (x − centre)/scale, in the input's."""
    k, s0, ell, S, phi, x0, y0 = params
    phi = math.atan2(math.sin(phi), math.cos(phi))
    return Elastica(k, s0, ell, S * scale, phi, x0 * scale + centre[0], y0 * scale + centre[1])


def _degenerate_scores(sample0):
    """The least-squares line and arc as (R4, label, curve) candidates."""
    out = []
    for label, fit in (("line", line_from_sample), ("arc", arc_from_sample)):
        curve = fit(sample0)
        if curve is not None:
            F = objective(curve.points(sample0.tau), sample0)
            if np.isfinite(F):
                out.append((r4(F, sample0.length), label, curve))
    return out


def _degenerate_result(exact, sample0):
    """The result for an exact line or arc: refit in the input's coordinates."""
    line = exact.k == 0
    curve = line_from_sample(sample0) if line else arc_from_sample(sample0)
    R4 = r4(objective(curve.points(sample0.tau), sample0), sample0.length)
    alpha = 0.0 if line else math.copysign(1.0, curve.ell) / curve.S
    return InitialGuess(
        elastica=curve, residuals={"R1": 0.0, "R2": 0.0, "R3": 0.0, "R4": R4},
        candidates=[curve], candidate_R4=[R4], candidate_labels=["line" if line else "arc"],
        lambda1=0.0, lambda2=0.0, alpha=alpha, beta=0.0, k=0.0 if line else math.inf,
        u_min=0.0, u_max=0.0, inflectional=bool(line), S=float(curve.S), phi=float(curve.phi))


def _assemble(scored, sample0, aff, geo, centre, scale, R3, primary):
    """Rank the candidates by R4, drop repeats, convert the §3 quantities to input units."""
    scored.sort(key=lambda item: item[0])
    cands, r4s, labels = [], [], []
    for R4, label, curve in scored:
        if any(abs(R4 - q) <= 1e-12 * max(q, 1e-300) and _same_curve(curve, c, sample0)
               for q, c in zip(r4s, cands)):
            continue
        cands.append(curve)
        r4s.append(float(R4))
        labels.append(label)
    best = cands[0]
    residuals = {"R1": aff.R1 if aff else 0.0, "R2": aff.R2 if aff else 0.0,
                 "R3": float(R3), "R4": r4s[0]}
    if aff is None:
        return InitialGuess(best, residuals, cands, r4s, labels, 0.0, 0.0,
                            float(np.dot(geo.weights, geo.curvature) / geo.length / scale),
                            0.0, float(best.k), 0.0, 0.0, bool(best.k < 1), float(best.S),
                            float(best.phi), geo)
    lam_n = aff.lam
    d = (aff.lambda2 * centre[0] - aff.lambda1 * centre[1]) / lam_n      # u offset
    alpha = aff.alpha / scale - lam_n * d / scale ** 2
    beta = aff.beta - lam_n * d * d / (2.0 * scale ** 2) - alpha * d
    if primary is None:     # λ > 0 but no elliptic branch was built: the observed u range
        lo, hi = float(np.min(aff.u)), float(np.max(aff.u))
    else:
        kp, reverse = primary
        lo, hi = aff.interval(kp, positive=not reverse)
    return InitialGuess(
        elastica=best, residuals=residuals, candidates=cands, candidate_R4=r4s,
        candidate_labels=labels, lambda1=aff.lambda1 / scale ** 2,
        lambda2=aff.lambda2 / scale ** 2, alpha=float(alpha), beta=float(beta), k=aff.k,
        u_min=lo * scale + d, u_max=hi * scale + d, inflectional=bool(aff.k < 1.0),
        S=aff.S * scale, phi=aff.phi, geometry=geo)


def _same_curve(a, b, sample0):
    pa, pb = a.points(sample0.tau), b.points(sample0.tau)
    return float(np.max(np.hypot(*(pa - pb).T))) <= 1e-9 * sample0.length
