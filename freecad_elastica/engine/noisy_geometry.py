"""The geometry of a sample whose noise dominates its spacing, from bin means.

When the noise σ normal to the curve exceeds ``SWITCH`` times the spacing h
of the samples (ρ = σ/h measured by :mod:`.noise_level`, without chord
length), the local fits of :mod:`.sampled_geometry` run in a chord length
that is mostly noise: at 1,000 samples and σ = 1 % of the length L the
polyline is ~17 L long, its estimated turning is tens of radians, and the
fit starts in a wrong basin.  Then consecutive samples are averaged in
bins of b; a bin mean has noise σ/√b and its neighbour is b·h away, so
ρ falls like b^(−3/2), and b is chosen to bring it to ``BIN_RATIO``, where
the ordinary estimate is accurate (tangents to a few 1e-2 rad, length to
1e-3 on the measured cases).  The ordinary estimate runs on the bin means,
and its arc length, tangent angle and curvature are carried back to every
sample by linear interpolation in the sample index (the bin mean belongs
to the bin's mean index; the ends are extrapolated with the end bins'
slopes and curvature).  The fit then pairs the *original* samples with this
geometry: only the parameterization, the weights and the start are taken
from the bins.  Clean samples have ρ ≈ hκ/2 (their turning per sample,
below 0.15 on 20 samples of every example Bézier), so below ``SWITCH`` = 1
nothing changes for them, bit for bit.  A clean curve sampled too sparsely
for its bends (~0.4 rad per sample) can reach ρ > 1 too, but there the
"noise" is curvature, which binning does not average out: the bin means'
ρ grows like b instead of falling like b^(−3/2), so binning is refused
unless it brings ρ below ρ/√b.  Samples fewer than 2·``MIN_BINS``
are never binned.  The warm refit's chord geometry
(:func:`~.sampled_geometry.chord_geometry`) is not changed.
"""

import numpy as np

from .inputs import trapezoid_weights
from .noise_level import noise_level

#: ρ = σ/h above which the geometry comes from bin means
SWITCH = 1.0
#: ρ of the bin means that the bin size aims at
BIN_RATIO = 0.5
#: fewest bins (the ordinary estimate needs a few windows of samples)
MIN_BINS = 24


def bin_size(ratio, n):
    """Samples per bin: ρ/b^1.5 = BIN_RATIO, at most n / MIN_BINS; 1 when no binning is due."""
    if not ratio > SWITCH or n < 2 * MIN_BINS:
        return 1
    return int(max(2, min(np.ceil((ratio / BIN_RATIO) ** (2.0 / 3.0)), n // MIN_BINS)))


def bin_means(xy, b):
    """(means, mean index) of consecutive groups of about b samples."""
    n = len(xy)
    starts = np.array([g[0] for g in np.array_split(np.arange(n), max(1, n // b))])
    counts = np.diff(np.append(starts, n))
    means = np.add.reduceat(xy, starts, axis=0) / counts[:, None]
    centres = starts + 0.5 * (counts - 1)
    return means, centres


def _extrapolated(x, xp, fp):
    """np.interp, but linear beyond both ends (continued with the end intervals' slopes)."""
    out = np.interp(x, xp, fp)
    lo, hi = x < xp[0], x > xp[-1]
    out[lo] = fp[0] + (x[lo] - xp[0]) * (fp[1] - fp[0]) / (xp[1] - xp[0])
    out[hi] = fp[-1] + (x[hi] - xp[-1]) * (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
    return out


def binned_geometry(xy, estimate, geometry_type):
    """The geometry of every sample from ``estimate`` on bin means, or None when ρ ≤ SWITCH.

    ``estimate(points)`` is the ordinary estimate and ``geometry_type`` the
    SampledGeometry class (passed in: this module is called from
    :mod:`.sampled_geometry`, which it must not import).
    """
    level = noise_level(xy)
    b = bin_size(level.ratio, len(xy))
    if b <= 1:
        return None
    means, centres = bin_means(xy, b)
    if noise_level(means).ratio > level.ratio / np.sqrt(b):
        return None
    g = estimate(means)
    index = np.arange(len(xy), dtype=float)
    s = _extrapolated(index, centres, g.s)
    if not np.all(np.diff(s) > 0):
        return None
    # tangent angle beyond the end bins: continued with their curvature
    theta = np.interp(s, g.s, g.theta)
    for end, side in ((0, s < g.s[0]), (-1, s > g.s[-1])):
        theta[side] = g.theta[end] + g.curvature[end] * (s[side] - g.s[end])
    curvature = np.interp(s, g.s, g.curvature)
    tangent = np.column_stack([np.cos(theta), np.sin(theta)])
    points = np.column_stack([_extrapolated(index, centres, g.points[:, j]) for j in (0, 1)])
    s -= s[0]
    return geometry_type(raw=xy, points=points, s=s, weights=trapezoid_weights(s),
                         tangent=tangent, theta=theta, curvature=curvature,
                         noise=level.sigma, half_window=int(g.half_window * b))
