"""Where a free fit to noisy samples should end.

With free ends the fitted segment runs from the foot point of the first
sample to that of the last (:mod:`.continuous.fit_foot` pins the end samples
at t = 0 and 1).  When the noise σ dominates the spacing, one sample puts
each end ±σ off along the curve; the samples beyond an end that is too short
are then measured to the end point, and at σ = 2 % of L that alone makes the
RMS distance of the fit 5–15 % worse than that of the true curve (measured:
3 elastica × 4 seeds, 200 to 10,000 samples).  Instead, the foot parameters
t_i of the ``WINDOW`` first (last) samples on the fitted curve are fitted by a
line in the sample index, and the curve is re-cut where that line puts the
first (last) sample: an average over the window, ±2σ/√WINDOW.  Only the
extent changes, not the shape; the re-cut is kept only when it lowers the
weighted sum of squared distances of the samples to the segment (the
weights of the fit, :func:`~.sampled_geometry.estimate_geometry`).  It runs
only for free ends (held tangents belong to the ends as fitted) and only
when the noise dominates the spacing (ρ > :data:`.noisy_geometry.SWITCH`),
so clean samples are untouched.

Held tangents that the caller does not give are estimated from the sample;
on noise-dominated samples the bin-mean geometry's end tangents are off by
0.1–0.45 rad (measured on the cases of tests/engine/scan_cases.py at 1 and 2 %
of L), those of a free fit with re-placed ends by ≤ 0.15 rad (one case in 12
worse), and the held-tangent fit is that much better (1,000 samples, σ = 1 %,
k = 1.02: RMS 1.52× the truth's with the geometry's tangents, 1.00× with the
free fit's).  So there the tangents are taken from a free fit
(:func:`noisy_tangents`), at the cost of a second fit.
"""

import dataclasses

import numpy as np
from scipy.spatial import cKDTree

from .continuous.elastica import Elastica
from .continuous.fit_projection import foot_parameters
from .noise_level import noise_level
from .noisy_geometry import SWITCH
from .objective import r4
from .sampled_geometry import estimate_geometry

#: samples at each end whose foot parameters place the end: n/20, within these bounds
WINDOW_MIN, WINDOW_MAX = 10, 100
#: the foot points are seeded from this many dense curve points, over t in [−MARGIN, 1 + MARGIN]
DENSE = 20000
MARGIN = 0.25


def foot_parameters_extended(curve, xy):
    """Foot parameters of xy on the curve continued beyond both ends (unclipped)."""
    t_dense = np.linspace(-MARGIN, 1.0 + MARGIN, DENSE)
    _, nearest = cKDTree(curve.points(t_dense)).query(xy)
    return foot_parameters(curve, xy, t_dense[nearest], iterations=12)


def recut(curve, xy):
    """The curve re-cut at the ends its end windows predict (see module doc), or None."""
    n = len(xy)
    m = int(np.clip(n // 20, WINDOW_MIN, WINDOW_MAX))
    if type(curve) is not Elastica or curve.kind != "elastica" or n < 4 * m:
        return None
    t = foot_parameters_extended(curve, xy)
    i = np.arange(m, dtype=float)
    ta = np.polyval(np.polyfit(i, t[:m], 1), 0.0)
    tb = np.polyval(np.polyfit(i, t[-m:], 1), m - 1.0)
    if not (np.isfinite(ta) and np.isfinite(tb) and tb > ta):
        return None
    return Elastica(curve.k, curve.s0 + curve.ell * ta, curve.ell * (tb - ta), curve.S,
                    curve.phi, curve.x0, curve.y0)


def _segment_distances(curve, xy):
    """(distances, points) of xy to the segment t in [0, 1] (feet clipped to it)."""
    t = np.clip(foot_parameters_extended(curve, xy), 0.0, 1.0)
    pts = curve.points(t)
    return np.hypot(*(pts - xy).T), pts


def with_noisy_ends(result, xy, free):
    """``result`` (a fit of xy) with its ends re-placed when that is due and helps."""
    if not free or noise_level(xy).ratio <= SWITCH:
        return result
    new = recut(result.elastica, xy)
    if new is None:
        return result
    w = estimate_geometry(xy).weights
    d_old, _ = _segment_distances(result.elastica, xy)
    d_new, pts = _segment_distances(new, xy)
    F_old, F = 0.5 * float(w @ d_old ** 2), 0.5 * float(w @ d_new ** 2)
    if not F < F_old:
        return result
    L = result.length
    return dataclasses.replace(
        result, elastica=new, points=pts, objective=F, R4=r4(F, L),
        max_distance=float(d_new.max()), rms_distance=float(np.sqrt(2.0 * F / L)),
        message=result.message + "; ends re-placed from the end samples' feet (noisy input)")


def end_tangents(curve):
    """(start, end) tangent angles of ``curve``: the start in (−π, π], the turning kept."""
    th = curve.tangent_angle(np.array([0.0, 1.0]))
    start = float(np.angle(np.exp(1j * th[0])))
    return start, start + float(th[1] - th[0])


def noisy_tangents(fit_fn, xy, options):
    """``options`` of a fit of xy, with ``tangents`` from a free fit when tangents are to be
    held, none are given and the noise dominates the spacing (see module doc)."""
    if not options.get("fix_tangents") or options.get("tangents") is not None \
            or noise_level(xy).ratio <= SWITCH:
        return options
    free = fit_fn(xy, **dict(options, fix_endpoints=False, fix_tangents=False, tangents=None))
    free = with_noisy_ends(free, xy, True)
    return dict(options, tangents=end_tangents(free.elastica))
