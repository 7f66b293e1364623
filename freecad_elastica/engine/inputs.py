"""Validation and clean-up of sampled input curves.

Every public entry point of the engine passes its points through
:func:`clean_points`, so that bad input is rejected with one consistent,
readable :class:`ElasticaError` before any mathematics runs.

Decisions (documented here because the papers are silent on them):

* Exact consecutive duplicates (bitwise equal rows) are dropped; they carry
  no geometric information and would give zero-length steps.
* A curve counts as *closed* when its end point lies within
  ``CLOSED_RTOL`` times its length of its start point.  A single elastica
  segment cannot close up smoothly in the way a designer means it, so such
  input is refused unless the caller (the piecewise fitter) allows it.
"""

import numpy as np

from .errors import ElasticaError

#: relative distance (of the curve length) below which end meets start
CLOSED_RTOL = 1e-6
#: the fewest distinct points any fit accepts
MIN_POINTS = 4


def as_point_array(points):
    """Return ``points`` as a float array of shape (n, 2), or raise ElasticaError."""
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ElasticaError(
            "points must be a sequence of (x, y) number pairs: %s" % exc) from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ElasticaError(
            "points must have shape (n, 2), one (x, y) pair a row; got shape %s"
            % (arr.shape,))
    return arr


def clean_points(points, *, allow_closed=False, min_points=MIN_POINTS):
    """Validate an ordered planar sample and drop exact consecutive duplicates.

    Raises :class:`ElasticaError` for NaN or infinite coordinates, fewer than
    ``min_points`` distinct points, a curve of zero length and (unless
    ``allow_closed``) a closed curve.
    """
    arr = as_point_array(points)
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        rows = np.flatnonzero(bad)
        raise ElasticaError(
            "points contain NaN or infinite coordinates (first at row %d of %d)"
            % (rows[0], len(arr)))
    if len(arr) == 0:
        raise ElasticaError("no points were given")
    keep = np.ones(len(arr), dtype=bool)
    keep[1:] = np.any(arr[1:] != arr[:-1], axis=1)
    arr = arr[keep]
    distinct = len(np.unique(arr, axis=0))
    if distinct < min_points:
        raise ElasticaError(
            "at least %d distinct points are needed to fit an elastica; got %d"
            % (min_points, distinct))
    steps = np.hypot(*np.diff(arr, axis=0).T)
    length = float(steps.sum())
    scale = float(np.max(np.abs(arr))) or 1.0
    if not length > 1e-300 or length <= 1e-14 * scale:
        raise ElasticaError("the curve has zero length")
    if not allow_closed and is_closed(arr, length):
        raise ElasticaError(
            "the curve is closed (its end point equals its start point): a single "
            "elastica segment cannot close up; fit it piecewise instead "
            "(fit_piecewise, or the CLI's --piecewise TOL)")
    return arr


def is_closed(arr, length=None):
    """True when the end point of ``arr`` coincides with its start point."""
    if length is None:
        length = float(np.hypot(*np.diff(arr, axis=0).T).sum())
    return bool(np.hypot(*(arr[-1] - arr[0])) <= CLOSED_RTOL * length)


def chord_arclength(arr):
    """Cumulative chord length of the polyline ``arr`` (starts at 0)."""
    s = np.zeros(len(arr))
    s[1:] = np.cumsum(np.hypot(*np.diff(arr, axis=0).T))
    return s


def trapezoid_weights(s):
    """Weights w with sum(w * f) the trapezoid rule for ∫ f ds on nodes s."""
    w = np.zeros_like(s)
    ds = np.diff(s)
    w[:-1] += 0.5 * ds
    w[1:] += 0.5 * ds
    return w
