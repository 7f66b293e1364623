"""Gross outliers of a scanned sample: found, left out of the fit, reported.

One sample 0.5·L off the curve among 1,000 with noise 0.01·L weighs as much
in the least-squares objective as ~2,500 inliers, so 1 % of such samples
decide the fit.  They are handled by rejection with a documented threshold
(a hard rule, so that the answer is the ordinary least-squares fit of the
samples kept, and the samples left out can be named):

* *Pre-screen* (before any fit, so that the outliers cannot spoil the
  geometry estimate and the start): each sample is compared with the
  coordinate-wise median of the midpoints of its neighbour pairs
  (x_{i−j} + x_{i+j})/2, j in ``SPANS`` (pairs with both members; the
  ``EDGE`` end samples by extrapolation, with a wider allowance); a midpoint is off a smooth
  curve by only j²h²κ/2 (the median is about the j = 5 one on a clean
  curve), and the median ignores pairs spoiled by other outliers, even by
  a burst of up to ~8 consecutive ones (the spans grow like Fibonacci
  numbers so that most pairs reach past it).  A *suspect* is a sample
  farther from it, normal to the curve, than ``GROSS`` times the median of
  these distances, than ``SPAN`` times the sample spacing and than ``HALF``
  its pairs' median chord (clean curves are never that far off: it would
  take a turning of ~0.3 rad per sample, or 4 rad along a chord),
  or farther along the curve than that and ``ALONG`` median chords of its
  pairs (uneven spacing moves a clean sample along by half a chord at most).
* *Rule on the fit* (the outliers reported): the distance d_i of each
  sample to the fitted curve is compared with σ_r = 1.4826·median(d) (the
  noise level, the outliers barely move a median); sample i is an outlier
  when d_i > ``CUT``·σ_r, d_i also exceeds the median d of its ``NEAR``
  neighbours on each side by ``CUT``·σ_r (an outlier is isolated: the
  smooth misfit of a curve that is no elastica is not one) and
  d_i > ``ROUND_OFF``·L.  Under Gaussian noise P(d > 5σ) ≈ 6e-7 per sample.
* The fit is repeated on the samples kept until the outliers of the rule
  are the samples left out (at most ``ROUNDS`` fits); a round whose σ_r
  exceeds ``WORSE`` times the previous one's is undone (the samples it took
  back spoiled the fit of the others: a burst of outliers may lie near
  another part of the curve, yet break the order of the sample).  When the
  pre-screen finds nothing and the rule finds nothing in the ordinary fit,
  that fit is returned untouched, so clean input gives the same answer
  bit for bit.  Held end samples are never outliers (they are conditions).

The same wrapper re-places the ends of a free fit to noise-dominated
samples, and takes the held tangents of such samples from a free fit
(:mod:`.extent`).  Only a call of ``fit`` from outside the engine (or
through ``fit_many``) rejects outliers: the piecewise search's span fits
keep every sample, its tolerance is a promise about all of them.  A
sample of which half or more would be outliers is fitted whole (it is no
curve with a few bad samples).
"""

import dataclasses
import functools

import numpy as np

from . import guard
from .extent import foot_parameters_extended, noisy_tangents, with_noisy_ends
from .inputs import clean_points
from .noise_level import noise_level

#: index distances of the neighbour pairs whose midpoints predict a sample in the pre-screen
#: (those up to a quarter of the samples are used)
SPANS = (1, 2, 3, 5, 8, 13, 21)
#: a suspect is farther from its prediction than GROSS × the median such distance ...
GROSS = 6.0
#: ... and than SPAN × the sample spacing
SPAN = 4.0
#: ... and than HALF × the median chord of its pairs; or farther along than ALONG × that chord
HALF, ALONG = 0.5, 2.0
#: samples at each end that have no pair of neighbours around them, judged by extrapolation
#: with an allowance of EDGE_CHORDS chords
EDGE, EDGE_CHORDS = 3, 8.0
#: the rule on the fit: distances beyond CUT × σ_r, isolated among NEAR neighbours a side
CUT = 5.0
NEAR = 10
#: distances below this fraction of the length are round-off, never outliers
ROUND_OFF = 1e-9
#: how far (in gaps between the fitted samples) past its ends the curve is continued for the rule
REACH = 3.0
#: a round whose σ_r exceeds WORSE × the previous one's is undone
WORSE = 1.1
#: fits at most, the ordinary one included
ROUNDS = 4
#: fewest samples on which outliers are looked for
MIN_SAMPLES = 20


def _predictions(xy, spans):
    """(n, len(spans), 2) midpoints (x_{i−j} + x_{i+j})/2 and chords x_{i+j} − x_{i−j}, and
    (n, len(spans)) whether both x_{i±j} exist (see module doc)."""
    n = len(xy)
    i = np.arange(n)
    lo = np.clip(i[:, None] - np.asarray(spans), 0, n - 1)
    hi = np.clip(i[:, None] + np.asarray(spans), 0, n - 1)
    both = (i[:, None] - np.asarray(spans) >= 0) & (i[:, None] + np.asarray(spans) < n)
    return 0.5 * (xy[lo] + xy[hi]), xy[hi] - xy[lo], both


def _row_medians(a):
    """np.nanmedian(a, axis=1), the same numbers, by one sort (np.median's own overhead
    was most of the pre-screen's cost): NaNs sort last, so a row with c numbers has its
    median at sorted positions (c − 1)//2 and c//2 (one number, or the mean of two, as
    np.median takes it); a row without numbers gives NaN.  ``a`` is (rows, columns) or
    (rows, columns, components), so that one call serves several quantities."""
    flat = a.ndim == 2
    b = a[:, :, None] if flat else a
    ordered = np.sort(b, axis=1)
    counts = b.shape[1] - np.isnan(b).sum(axis=1)
    rows = np.arange(len(b))[:, None]
    comps = np.arange(b.shape[2])[None, :]
    lo = ordered[rows, np.maximum(counts - 1, 0) // 2, comps]
    hi = ordered[rows, np.minimum(counts // 2, b.shape[1] - 1), comps]
    out = np.where(counts > 0, 0.5 * (lo + hi), np.nan)
    return out[:, 0] if flat else out


def _median(v):
    """np.median of a 1-D array without NaNs, by a sort (same number, less overhead)."""
    ordered = np.sort(v)
    m = len(ordered)
    if m == 0 or np.isnan(ordered[-1]):
        return np.nan
    return 0.5 * (ordered[(m - 1) // 2] + ordered[m // 2])


def suspects(xy):
    """Boolean mask of the pre-screen's suspects (all False for fewer than MIN_SAMPLES).

    The offset from the prediction is split along and across the local chord
    direction.  Across, it is judged as in the module doc.  Along, unevenly
    spaced samples are off their neighbours' midpoints by up to half a chord,
    so that part only counts beyond ``ALONG`` times the median chord (an
    outlier thrown along the tangent line lies far from a bending curve).
    Only pairs with both members count; the ``EDGE`` first and last samples are
    judged by :func:`_edge_suspects` (an extrapolation to an end of an unevenly
    spaced sample is off by far more than a midpoint).
    """
    n = len(xy)
    out = np.zeros(n, dtype=bool)
    if n < MIN_SAMPLES:
        return out
    spans = [j for j in SPANS if 4 * j <= n]
    mid, chords, both = _predictions(xy, spans)
    nan = np.where(both, 1.0, np.nan)[..., None]
    mid, chords = mid * nan, chords * nan
    length = np.hypot(chords[..., 0], chords[..., 1])
    unit = chords / np.maximum(length, 1e-300)[..., None]
    inner = slice(EDGE, n - EDGE)
    # the median direction, prediction and chord: pairs spoiled by outliers do not count
    med = _row_medians(np.concatenate([unit[inner], mid[inner], length[inner, :, None]],
                                      axis=2))
    direction, chord = med[:, :2], med[:, 4]
    direction /= np.maximum(np.hypot(direction[:, 0], direction[:, 1]), 1e-300)[:, None]
    off = xy[inner] - med[:, 2:4]
    across = np.abs(direction[:, 0] * off[:, 1] - direction[:, 1] * off[:, 0])
    along = np.abs(direction[:, 0] * off[:, 0] + direction[:, 1] * off[:, 1])
    # across: a midpoint is off a clean curve by ≤ chord²κ/8, below HALF a chord unless the
    # chord turns by more than 4 rad
    floor = np.maximum(np.maximum(GROSS * _median(across), SPAN * noise_level(xy).spacing),
                       HALF * chord)
    out[inner] = (across > floor) | (along > np.maximum(floor, ALONG * chord))
    # within the widest span of an end fewer pairs have both members (fewer to outvote a
    # neighbouring outlier): there the extrapolations from inside judge too
    m = min(spans[-1], n // 4)
    low = float(np.min(floor)) if len(floor) else 0.0
    out[:m] |= _edge_suspects(xy, spans, low, m)
    out[n - m:] |= _edge_suspects(xy[::-1], spans, low, m)[::-1]
    return out


def _edge_suspects(xy, spans, floor, m):
    """Suspects among the m first samples: predicted by 2x_{i+j} − x_{i+2j}, which on an
    unevenly spaced clean sample errs by up to 6 chords x_{i+2j} − x_{i+j} (measured: the
    example Béziers at 30–200 samples, spacing even, random, t² and t^0.5; worst
    two-inflections at t^0.5), so the offset counts beyond ``EDGE_CHORDS`` of them."""
    i = np.arange(m)[:, None]
    j = np.asarray([s for s in spans if m + 2 * s <= len(xy)])
    a, b = xy[i + j], xy[i + 2 * j]
    chords = a - b
    length = np.hypot(chords[..., 0], chords[..., 1])
    med = _row_medians(np.concatenate([2 * a - b, chords / np.maximum(length, 1e-300)[..., None],
                                       length[..., None]], axis=2))
    direction = med[:, 2:4]
    direction /= np.maximum(np.hypot(direction[:, 0], direction[:, 1]), 1e-300)[:, None]
    off = xy[:m] - med[:, :2]
    across = np.abs(direction[:, 0] * off[:, 1] - direction[:, 1] * off[:, 0])
    along = np.abs(direction[:, 0] * off[:, 0] + direction[:, 1] * off[:, 1])
    limit = np.maximum(floor, EDGE_CHORDS * med[:, 4])
    return (across > limit) | (along > limit)


def rule(d, length, held_ends):
    """Boolean mask of the outliers among the distances ``d`` to the fitted curve."""
    n = len(d)
    if n < MIN_SAMPLES or not np.max(d) > ROUND_OFF * length:
        return np.zeros(n, dtype=bool)
    sigma = 1.4826 * float(_median(d))
    # the median over 2·NEAR + 1 samples around each (shifted inwards at the ends, so that
    # an end sample is compared with its neighbours, not with copies of itself)
    w = min(2 * NEAR + 1, n)
    starts = np.clip(np.arange(n) - NEAR, 0, n - w)
    near = _row_medians(d[starts[:, None] + np.arange(w)])
    out = (d > CUT * sigma) & (d - near > CUT * sigma) & (d > ROUND_OFF * length)
    if held_ends:
        out[[0, -1]] = False
    return out


def distances(curve, xy, keep=None):
    """(distance, foot point) of every sample on the segment t in [0, 1] of ``curve``, or, with
    ``keep`` (the samples fitted), on the curve continued past each end by ``REACH`` times the
    widest gap between the fitted samples' feet: an end sample left out lies past the end
    of the fit by about one gap, which does not make it an outlier, but a sample far out
    along the curve's continuation would drag the end out to it if it were kept."""
    t = foot_parameters_extended(curve, xy)
    margin = 0.0
    if keep is not None:
        gaps = np.diff(np.sort(t[keep]))
        margin = REACH * max(float(gaps.max()) if len(gaps) else 0.0, 1.0 / (len(xy) - 1.0))
    foot = curve.points(np.clip(t, -margin, 1.0 + margin))
    return np.hypot(*(foot - xy).T), foot


def _merged(result, xy, keep):
    """``result`` (a fit of xy[keep]) as the result for every sample: foot points of all,
    the samples left out as ``outliers``; distances and R4 stay those of the kept ones."""
    _, foot = distances(result.elastica, xy)
    if len(result.points) == int(keep.sum()):      # (else the fit dropped repeated points)
        foot[keep] = result.points
    return dataclasses.replace(result, points=foot,
                               outliers=tuple(int(i) for i in np.flatnonzero(~keep)))


def _enough(keep):
    """``keep``, or every sample when it keeps half of them or fewer."""
    return keep if 2 * int(keep.sum()) > len(keep) else np.ones(len(keep), dtype=bool)


def rejecting_outliers(fit_fn):
    """Decorator of ``fit``: the fit with gross outliers left out (see module doc)."""
    @functools.wraps(fit_fn)
    def wrapper(points, **options):
        if guard.outermost_entry() != "fit":   # e.g. a span fit of the piecewise search
            return fit_fn(points, **options)
        xy = clean_points(points)
        held = bool(options.get("fix_endpoints"))
        out = suspects(xy)
        if held:
            out[[0, -1]] = False
        keep = _enough(~out)
        best = None                      # (σ_r, result, keep) of the closest fit so far
        for round_ in range(ROUNDS):
            result = fit_fn(xy[keep], **noisy_tangents(fit_fn, xy[keep], options))
            d = np.zeros(len(xy))
            if not keep.all():
                d = distances(result.elastica, xy, keep)[0]
            # the kept samples' own distances are the fit's (exact foot points), unless the
            # fit dropped some of them as repeated points (then measured here)
            if len(result.points) == int(keep.sum()):
                d[keep] = np.hypot(*(result.points - xy[keep]).T)
            else:
                d[keep] = distances(result.elastica, xy[keep])[0]
            sigma = 1.4826 * float(_median(d))
            if best is not None and sigma > WORSE * best[0] + ROUND_OFF * result.length:
                # samples taken back spoiled the fit of the others (a burst near another part
                # of the curve is close to it, yet breaks the order): the previous fit stands
                _, result, keep = best
                break
            best = (sigma, result, keep)
            found = rule(d, result.length, held)
            if np.array_equal(found, ~keep) or round_ == ROUNDS - 1:
                break       # (after ROUNDS fits, the samples left out of the last one)
            keep = _enough(~found)
        free = not (options.get("fix_endpoints") or options.get("fix_tangents"))
        result = with_noisy_ends(result, xy[keep], free)
        if keep.all():
            return result
        return _merged(result, xy, keep)
    return wrapper
