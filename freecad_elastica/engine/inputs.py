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

import math
import numbers

import numpy as np

from .errors import ElasticaError

#: relative distance (of the curve length) below which end meets start
CLOSED_RTOL = 1e-6
#: the fewest distinct points any fit accepts
MIN_POINTS = 4
#: the most samples any fit accepts (the fits' cost is linear in the samples above ~20,000,
#: and 2 million points are ~32 MB of coordinates)
MAX_POINTS = 2_000_000
#: the largest coordinate magnitude accepted; beyond it lengths and objectives (∝ L³)
#: cannot be represented in floating point
MAX_COORDINATE = 1e150
#: the shortest curve accepted (below it the fits' squared distances underflow)
MIN_LENGTH = 1e-150
#: the largest angle magnitude (radians) accepted where an angle is asked for
MAX_ANGLE = 1e6


def show(value, limit=60):
    """A short printable form of ``value`` for messages (a 400-digit integer is cut)."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a hostile __repr__ must not hide the real message
        text = "<%s>" % type(value).__name__
    if isinstance(value, np.ndarray) and value.size > 8:
        text = "array of shape %s" % (value.shape,)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _is_real(value):
    """True for ints, floats and numpy real scalars (not bool, str, complex)."""
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, numbers.Real)


def real_number(name, value, *, allowed="a finite number", low=None, high=None,
                positive=False):
    """``value`` as a float, or an ElasticaError naming ``name``, the value and what is allowed.

    ``low``/``high`` bound it (inclusive); ``positive`` asks for > 0.
    """
    bad = ElasticaError("%s must be %s, got %s" % (name, allowed, show(value)))
    if not _is_real(value):
        raise bad
    try:
        v = float(value)
    except (OverflowError, ValueError, TypeError):
        raise bad from None
    if not math.isfinite(v) or (positive and not v > 0.0):
        raise bad
    if (low is not None and v < low) or (high is not None and v > high):
        raise bad
    return v


def whole_number(name, value, low, high, *, allow_none=False, floats=True):
    """``value`` as an int in [low, high], else ElasticaError; an integral float (3.0) is
    accepted when ``floats``."""
    if value is None and allow_none:
        return None
    allowed = "%s from %d to %d%s" % ("a whole number" if floats else "an integer", low, high,
                                      " (or None)" if allow_none else "")
    bad = ElasticaError("%s must be %s, got %s" % (name, allowed, show(value)))
    if not _is_real(value) or not (floats or isinstance(value, (int, np.integer))):
        raise bad
    try:
        ok = float(value).is_integer() and low <= value <= high
    except (OverflowError, ValueError, TypeError):  # beyond a float, NaN
        ok = False
    if not ok:
        raise bad
    return int(value)


def flag(name, value):
    """A yes/no option: bool (or numpy bool, 0, 1), else ElasticaError."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and value in (0, 1):
        return bool(value)
    raise ElasticaError("%s must be True or False, got %s" % (name, show(value)))


def angle_pair(name, value, *, allow_none=True):
    """Two finite angles in radians (start, end) as floats, or None; else ElasticaError."""
    if value is None and allow_none:
        return None
    bad = ElasticaError("%s must be two finite angles in radians (start, end), each at most "
                        "%g in magnitude, got %s" % (name, MAX_ANGLE, show(value)))
    if isinstance(value, (str, bytes)):
        raise bad
    try:
        items = list(value)
    except TypeError:
        raise bad from None
    if len(items) != 2:
        raise bad
    out = []
    for item in items:
        try:
            out.append(real_number(name, item, low=-MAX_ANGLE, high=MAX_ANGLE))
        except ElasticaError:
            raise bad from None
    return tuple(out)


def point2(name, value):
    """An (x, y) pair of finite coordinates (|x|, |y| <= MAX_COORDINATE) as a float array."""
    bad = ElasticaError("%s must be an (x, y) pair of finite numbers of magnitude at most %g, "
                        "got %s" % (name, MAX_COORDINATE, show(value)))
    if isinstance(value, (str, bytes)):
        raise bad
    try:
        items = list(np.asarray(value, dtype=object).reshape(-1))
    except (TypeError, ValueError):
        raise bad from None
    if len(items) != 2:
        raise bad
    try:
        return np.array([real_number(name, v, low=-MAX_COORDINATE, high=MAX_COORDINATE)
                         for v in items])
    except ElasticaError:
        raise bad from None


def choice(name, value, options):
    """``value`` if it is one of ``options`` (strings), else ElasticaError listing them."""
    if not isinstance(value, str) or value not in options:
        raise ElasticaError("%s must be one of %s, got %s"
                            % (name, ", ".join(repr(o) for o in options), show(value)))
    return value


def positive(name, value):
    """A positive finite number (ElasticaError otherwise)."""
    return real_number(name, value, allowed="a positive finite number", positive=True)


def optional_positive(name, value):
    """None, or a positive finite number."""
    if value is None:
        return None
    return real_number(name, value, allowed="a positive finite number (or None)",
                       positive=True)


def optional_flag(name, value):
    """None, True or False."""
    return None if value is None else flag(name, value)


def whole_in(low, high, allow_none=False, floats=True):
    """A check for a whole number in [low, high] (for ``guard.public``)."""
    return lambda name, value: whole_number(name, value, low, high, allow_none=allow_none,
                                            floats=floats)


def one_of(*options):
    """A check for one of the given strings (for ``guard.public``)."""
    return lambda name, value: choice(name, value, options)


def optional_callable(name, value):
    """None or a callable."""
    if value is None or callable(value):
        return value
    raise ElasticaError("%s must be a function or None, got %s" % (name, show(value)))


def _bad_row(points):
    """A message naming the first row of a sequence that is not an (x, y) number pair."""
    try:
        rows = list(points)
    except TypeError:
        return "points must be a sequence of (x, y) number pairs, got %s" % show(points)
    for i, row in enumerate(rows):
        if isinstance(row, (str, bytes)):
            return "points row %d is %s, not an (x, y) number pair" % (i, show(row))
        try:
            cells = list(row)
        except TypeError:
            return "points row %d is %s, not an (x, y) number pair" % (i, show(row))
        if len(cells) != 2:
            return ("points row %d has %d values (%s); each row must be one (x, y) pair"
                    % (i, len(cells), show(row)))
        for cell in cells:
            if cell is None:
                return "points row %d has a missing value (None): %s" % (i, show(row))
            if not _is_real(cell):
                return ("points row %d has %s, which is not a real number (points must be "
                        "(x, y) number pairs)" % (i, show(cell)))
            try:
                float(cell)
            except (OverflowError, ValueError):
                return ("points row %d has %s, too large for a floating-point number"
                        % (i, show(cell)))
    return None


def as_point_array(points):
    """Return ``points`` as a float array of shape (n, 2), or raise ElasticaError.

    At most ``MAX_POINTS`` rows.  The message names the first bad row (a
    missing value, a non-number, a row of the wrong length, an integer too
    large for a float) rather than numpy's wording.
    """
    if points is None or isinstance(points, (str, bytes)):
        raise ElasticaError("points must be a sequence of (x, y) number pairs, got %s"
                            % show(points))
    if isinstance(points, np.ndarray):
        if points.dtype.names:
            raise ElasticaError(
                "points must be a plain (n, 2) number array, got a structured array with "
                "fields %s (use np.column_stack of the fields)" % (points.dtype.names,))
        if points.dtype.kind not in "iuf" and points.dtype != object:
            raise ElasticaError("points must be real numbers, got an array of dtype %s"
                                % points.dtype)
    if isinstance(points, np.ndarray):
        count = points.shape[0] if points.ndim else None
        empty = points.size == 0
    else:
        try:
            count = len(points)
        except TypeError:           # a number, a generator: refused below
            count = None
        empty = count == 0
    if empty:
        raise ElasticaError("no points were given (an empty sequence)")
    if count is not None and count > MAX_POINTS:
        raise ElasticaError("too many points: %d; at most %d are accepted (thin the sample)"
                            % (len(points), MAX_POINTS))
    try:
        raw = np.asarray(points)
    except (TypeError, ValueError, OverflowError):     # ragged rows, say
        raise ElasticaError(_bad_row(points) or "points must be a sequence of (x, y) number "
                            "pairs, got %s" % show(points)) from None
    if raw.dtype.kind not in "iuf":
        # strings, bytes, None, booleans, huge integers (object arrays): numpy would turn
        # "1" and b"1" into numbers and None into NaN, so the rows are looked at one by one
        message = _bad_row(points) if raw.ndim >= 1 else None
        if message:
            raise ElasticaError(message)
        if raw.dtype.kind in "bcSUV":
            raise ElasticaError("points must be real numbers, got an array of dtype %s"
                                % raw.dtype)
    try:
        arr = raw.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise ElasticaError("points must be a sequence of (x, y) number pairs, got %s"
                            % show(points)) from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ElasticaError("points must have shape (n, 2), one (x, y) pair a row; got shape %s"
                            % (arr.shape,))
    return arr


def clean_points(points, *, allow_closed=False, min_points=MIN_POINTS):
    """Validate an ordered planar sample and drop exact consecutive duplicates.

    Raises :class:`ElasticaError` for NaN or infinite coordinates,
    coordinates beyond ``MAX_COORDINATE``, fewer than ``min_points``
    distinct points, a curve of zero length (or shorter than
    ``MIN_LENGTH``), more than ``MAX_POINTS`` samples and (unless
    ``allow_closed``) a closed curve.
    """
    arr = as_point_array(points)
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        rows = np.flatnonzero(bad)
        raise ElasticaError(
            "points contain NaN or infinite coordinates (first at row %d of %d: %s)"
            % (rows[0], len(arr), show(tuple(arr[rows[0]]))))
    if len(arr) == 0:
        raise ElasticaError("no points were given")
    big = np.abs(arr).max()
    if big > MAX_COORDINATE:
        row = int(np.argmax(np.abs(arr).max(axis=1)))
        raise ElasticaError(
            "points have a coordinate of magnitude %.3g (row %d); at most %g is accepted "
            "(move the curve nearer the origin or change its unit)" % (big, row, MAX_COORDINATE))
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
        raise ElasticaError("the curve has zero length (its points differ only by rounding: "
                            "length %.3g at coordinates of magnitude %.3g)" % (length, scale))
    if length < MIN_LENGTH:
        raise ElasticaError("the curve is too short to fit: length %.3g; at least %g is "
                            "accepted (change its unit)" % (length, MIN_LENGTH))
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
