"""Recovery of s₀ and ℓ for the affine initializer (Brander et al. §3 after (3.9), and §4).

Once k, S and φ are known, every sample has a level u, and
Δ(u) = u_max − u = 2kS(1 − cn(s, k)) by (3.9).  The start and end values
s₀, s₁ = s₀ + ℓ follow from the amplitude of the first and last sample, and
the amplitude needs to know on which monotone piece of u ("segment") a sample
lies.  Two ways are implemented:

``phase_by_counting`` — the paper's way.  The monotone segments of u are
counted, a segment only counting when its height is at least a threshold
(the paper uses half of u_max − u_min, §4; the initializer also tries a
tiny threshold, i.e. all oscillations, Fig. 6 left against right, and the
paper's threshold inside with low end pieces counted, since the first and
last segments of a curve are only parts of an oscillation).  Values
outside [u_min, u_max] are clipped (Fig. 6), which is the paper's clipping
of the right-hand side of (3.9) to [−1, 1], resp. [√(1 − 1/k²), 1].

``phase_by_tangent`` — our addition, used as a further candidate: the
tangent angle fixes the segment of *every* sample, so no counting is needed
and tiny end segments (an end just past a u-extremum) cannot be misread.

Conventions and corrections of the paper (decided here, tested in
tests/engine/test_initializer.py):

* k < 1: am(s, k) runs through segment j = …, −1, 0, 1, … as
  am ∈ [jπ, (j+1)π]; u decreases on even j.  For k ≥ 1 the amplitude that
  appears is am(ks, 1/k) (from sn(s, k) = sn(ks, 1/k)/k, App. A) and the
  segments have width π/2.  The paper's "am(s₀/k, k)" and "am(s₁/k, k)" in
  the k ≥ 1 formulas are typos for am(ks₀, 1/k), am(ks₁, 1/k), the only
  reading consistent with its own s_i = F(am(ks_i, 1/k), 1/k)/k.
* When u increases on the first segment the paper puts the start on segment
  j = 1 (am₀ = 2π − arccos …, resp. π − arcsin …).  We use j = −1 instead
  (am₀ = −arccos …, resp. −arcsin …): this shifts s₀ and s₁ by one full
  period 4K, so it is the same curve, and unlike the paper's choice it stays
  finite at k = 1, where F(·, 1) is only finite on (−π/2, π/2).
* For k ≥ 1 the tangent angle of ζ_k is exactly 2·am(ks, 1/k) (because
  cn(s,k) = dn(ks,1/k)), and for k < 1 it is 2·arcsin(k·sn(s,k)).
"""

import functools
import math

import numpy as np

from .elliptic import ellip_f
from ..inputs import trapezoid_weights

#: samples used by the tangent-phase least squares at most
TANGENT_SAMPLES = 257


def s_from_amplitude(am, k):
    """s with the given amplitude: F(am, k) for k < 1, F(am, 1/k)/k for k ≥ 1 (§3)."""
    am = np.asarray(am, dtype=float)
    if k < 1.0:
        return ellip_f(am, k)
    return ellip_f(am, 1.0 / k) / k


def segment_width(k):
    """Width in amplitude of one monotone segment of u: π for k < 1, π/2 for k ≥ 1."""
    return math.pi if k < 1.0 else 0.5 * math.pi


def clipped_delta(u, u_min, u_max):
    """Δ(u) = u_max − u, clipped to [0, u_max − u_min] (the clipping of Fig. 6)."""
    return np.clip(u_max - np.asarray(u, dtype=float), 0.0, max(u_max - u_min, 0.0))


def base_amplitude(delta, k, S):
    """The amplitude of a sample on segment 0, from (3.9).

    k < 1: arccos(1 − Δ/(2kS));  k ≥ 1: arcsin √((Δ/S)(k − Δ/(4S))).
    """
    delta = np.asarray(delta, dtype=float)
    if k < 1.0:
        return np.arccos(np.clip(1.0 - delta / (2.0 * k * S), -1.0, 1.0))
    q = (delta / S) * (k - delta / (4.0 * S))
    return np.arcsin(np.sqrt(np.clip(q, 0.0, 1.0)))


def amplitude_on_segment(j, base, k):
    """Amplitude of a sample with base amplitude ``base`` on segment ``j``.

    u decreases on even segments, where the amplitude is j·W + base; on odd
    ones it is (j + 1)·W − base (W the segment width).
    """
    W = segment_width(k)
    if j % 2 == 0:
        return j * W + base
    return (j + 1) * W - base


def monotone_turns(u, threshold, end_threshold=None):
    """Turning points of u that bound monotone segments of height ≥ threshold.

    Returns (turns, first_direction): indices of the interior turning points
    and +1 / −1 for u increasing / decreasing on the first counted segment.
    A rise or fall smaller than ``threshold`` is not a segment of its own
    (hysteresis), so noise and the small oscillations of Fig. 6 (right) are
    ignored; a short piece at either end joins its neighbour (the paper's
    rule).  With ``end_threshold``, a piece at either end counts as soon as
    it is that high: the first and last segments of a curve are only parts
    of an oscillation and may be low although they are real.
    """
    u = np.asarray(u, dtype=float)
    return _turns(u.tolist(), _extremum_candidates(u), threshold, end_threshold)


def _extremum_candidates(u):
    """Indices (a list) of the local extrema of u and of both ends."""
    n = len(u)
    d = np.sign(np.diff(u))
    # only local extrema (and the ends) can be turning points; steps of exactly
    # zero (a flat top sampled symmetrically) must not hide an extremum
    moves = np.flatnonzero(d)
    flips = moves[np.flatnonzero(d[moves][1:] != d[moves][:-1])] + 1
    return [0] + flips.tolist() + [n - 1]


def _turns(u, cand, threshold, end_threshold):
    """:func:`monotone_turns` on u as a list of floats and its extremum candidates."""
    n = len(u)
    direction, hi, lo, ext, first = 0, 0, 0, 0, 0
    turns = []
    for i in cand[1:]:
        v = u[i]
        if direction == 0:
            if v > u[hi]:
                hi = i
            if v < u[lo]:
                lo = i
            if u[hi] - u[lo] >= threshold and u[hi] > u[lo]:
                direction = first = 1 if hi > lo else -1
                ext, start = (hi, lo) if direction > 0 else (lo, hi)
                if end_threshold is not None and start > 0 \
                        and abs(u[start] - u[0]) >= end_threshold:
                    turns.append(start)
                    first = -direction
        elif direction > 0:
            if v >= u[ext]:
                ext = i
            elif u[ext] - v >= threshold:
                turns.append(ext)
                direction, ext = -1, i
        else:
            if v <= u[ext]:
                ext = i
            elif v - u[ext] >= threshold:
                turns.append(ext)
                direction, ext = 1, i
    if first == 0:
        if end_threshold is not None and end_threshold < threshold:
            return _turns(u, cand, end_threshold, None)
        first = 1 if u[-1] > u[0] else -1
    elif end_threshold is not None and ext < n - 1 and abs(u[-1] - u[ext]) >= end_threshold:
        turns.append(ext)
    return turns, first


def counting_amplitudes(u, u_min, u_max, k, S, threshold, end_threshold=None):
    """(am₀, am₁, number of segments) by the paper's segment counting (§3 after (3.9), §4).

    Assumes the orientation with ℓ > 0 (curvature ≥ 0 for k ≥ 1; the caller
    reverses negatively curved non-inflectional input, as the Remark says).
    """
    return counting_amplitudes_all(u, u_min, u_max, k, S, [(threshold, end_threshold)])[0]


def counting_amplitudes_all(u, u_min, u_max, k, S, thresholds):
    """:func:`counting_amplitudes` for every (threshold, end_threshold) of ``thresholds``.

    The extrema of u and the end amplitudes on segment 0 are found once for all.
    """
    u = np.asarray(u, dtype=float)
    values, cand = u.tolist(), _extremum_candidates(u)
    base = base_amplitude(clipped_delta([values[0], values[-1]], u_min, u_max), k, S)
    out = []
    for threshold, end_threshold in thresholds:
        turns, first = _turns(values, cand, threshold, end_threshold)
        n_seg = len(turns) + 1
        j0 = 0 if first < 0 else -1
        j1 = j0 + n_seg - 1
        out.append((amplitude_on_segment(j0, base[0], k), amplitude_on_segment(j1, base[1], k),
                    n_seg))
    return out


def phase_by_counting(u, u_min, u_max, k, S, threshold, end_threshold=None):
    """(s₀, s₁, number of segments) by segment counting; s_i from the amplitudes."""
    am0, am1, n_seg = counting_amplitudes(u, u_min, u_max, k, S, threshold, end_threshold)
    s0, s1 = s_from_amplitude([am0, am1], k)
    return float(s0), float(s1), n_seg


def phase_by_tangent(theta_rel, delta, k, S, tau, weights, length):
    """(s₀, ℓ) from the tangent angle of every sample.

    ``theta_rel`` is the continuous tangent angle minus φ, ``delta`` = Δ(u),
    ``tau`` the samples' arc-length fractions and ``length`` the curve's
    length L.  k ≥ 1: am(ks, 1/k) = θ_rel / 2 exactly (any 2π offset of θ
    is one period).  k < 1: sn = sin(θ_rel/2)/k from the tangent and cn
    from (3.9) give am = atan2(sn, cn), well conditioned at every phase.
    Since s = s₀ + σ/S on an elastica, |ℓ| = L/S; its sign is the trend of
    the samples' s, and s₀ is the weighted mean of s_i − ℓτ_i with weights
    w_i·(dam/ds)², which discount samples where s is ill-determined by the
    angle (the nearly straight tails of k ≈ 1, where dam/ds → 0).

    (:func:`tangent_amplitudes` and :func:`tangent_phase` are its two
    halves, for a caller that evaluates F for several amplitudes at once.)
    """
    prep = tangent_amplitudes(theta_rel, delta, k, S, tau, weights)
    return tangent_phase(prep, s_from_amplitude(prep[0], k), S, length)


@functools.lru_cache(maxsize=32)
def _tangent_pick(n):
    pick = np.unique(np.linspace(0, n - 1, TANGENT_SAMPLES).round().astype(int))
    pick.flags.writeable = False
    return pick


def tangent_amplitudes(theta_rel, delta, k, S, tau, weights):
    """First half of :func:`phase_by_tangent`: (am, rate², τ, weights) of the samples used."""
    theta_rel = np.asarray(theta_rel, dtype=float)
    if len(theta_rel) > TANGENT_SAMPLES:
        # a mean over a few hundred samples is as good, and F costs per sample
        pick = _tangent_pick(len(theta_rel))
        theta_rel, delta, tau = theta_rel[pick], np.asarray(delta)[pick], np.asarray(tau)[pick]
        weights = trapezoid_weights(tau)
    if k < 1.0:
        # inflectional: |θ_rel| < π, so fix the 2π branch on the first sample
        theta_rel = theta_rel - 2.0 * math.pi * np.round(theta_rel[0] / (2.0 * math.pi))
        sn = np.sin(0.5 * theta_rel) / k
        cn = 1.0 - np.asarray(delta, dtype=float) / (2.0 * k * S)
        am = np.unwrap(np.arctan2(sn, cn))
        rate2 = 1.0 - (k * np.sin(am)) ** 2
    else:
        am = 0.5 * theta_rel
        rate2 = k * k - np.sin(am) ** 2
    return am, rate2, tau, weights


def tangent_phase(prep, s, S, length):
    """Second half of :func:`phase_by_tangent`: (s₀, ℓ) from ``s`` = F(am), or None."""
    _, rate2, tau, weights = prep
    good = np.isfinite(s)
    if np.count_nonzero(good) < 2:
        return None
    W = (weights * np.maximum(rate2, 0.0))[good]
    if not np.sum(W) > 0:
        return None
    tg, sg = np.asarray(tau, dtype=float)[good], s[good]
    tm = np.dot(W, tg) / np.sum(W)
    slope = np.dot(W, (tg - tm) * sg)
    ell = math.copysign(length / S, slope)
    s0 = float(np.dot(W, sg - ell * tg) / np.sum(W))
    return s0, ell
