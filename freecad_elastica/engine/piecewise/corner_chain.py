"""Corners as G0 joins: cut the curve at its corners, fit each span, assemble one result.

A curve with corners (:mod:`.corners`, or indices the caller gives) is cut
at the corner samples into spans: an open curve from its start to the first
corner, corner to corner, the last corner to its end; a closed curve from
corner to corner round the loop (the seam at its first corner; one corner
gives one span from it back to it).  Each span is an open ``fit_piecewise``
call with the asked continuity inside it; its ends at corners hold the
corner sample's point but not a tangent (a G0 join), its ends at the ends of
an open curve are held as ``hold_ends`` asks.  The spans' pieces, tables,
deviations and verdicts are put together in one :class:`PiecewiseResult`
whose ``corners`` are the caller's sample indices and whose table has an
``end_join`` column: the join at each piece's end, "corner", the asked
continuity, or "end" (an open curve's last piece).
"""

import numpy as np

from ..errors import ElasticaError
from ..inputs import MIN_POINTS, as_point_array, show
from . import corners as detection
from .result import PiecewiseResult, join_residuals
from .table import SegmentTable

JOIN_COLUMN = "end_join"


def argument(name, value):
    """``corners``: None (detect), False (none) or a sequence of whole-number sample indices."""
    if value is None or value is False:
        return value
    bad = ElasticaError("%s must be None (detect), False (no corners) or a sequence of sample "
                        "indices (whole numbers), got %s" % (name, show(value)))
    if isinstance(value, (str, bytes, bool, np.bool_)) or np.ndim(value) > 1:
        raise bad
    try:
        items = list(value)
    except TypeError:
        raise bad from None
    out = []
    for item in items:
        if isinstance(item, (bool, np.bool_)) or not isinstance(item, (int, np.integer)):
            if not (isinstance(item, (float, np.floating)) and float(item).is_integer()):
                raise bad
        out.append(int(item))
    return out


def _kept(points):
    """Which of the caller's points the driver keeps (it drops exact consecutive repeats)."""
    raw = np.asarray(as_point_array(points), dtype=float)
    keep = np.ones(len(raw), dtype=bool)
    keep[1:] = np.any(raw[1:] != raw[:-1], axis=1)
    return keep


def caller_rows(points, arr_len):
    """For each row of the cleaned array, the caller's index of its point (a straight return
    the driver added to close the curve maps to 0, the point it returns to)."""
    rows = np.flatnonzero(_kept(points))
    return np.concatenate([rows, np.zeros(max(arr_len - len(rows), 0), dtype=int)])[:arr_len]


def to_rows(given, points, arr, closed):
    """The caller's corner indices ``given`` as sorted rows of the cleaned ``arr`` (validated).

    Negative indices count from the end; an open curve's first and last samples join
    nothing and are dropped; on a closed curve the closing sample is its first.
    """
    keep = _kept(points)
    n = len(keep)
    bad = [i for i in given if not -n <= i < n]
    if bad:
        raise ElasticaError("corners must be sample indices from 0 to %d (or negative from the "
                            "end); got %s" % (n - 1, show(bad)))
    row_of = np.cumsum(keep) - 1                 # a repeated point is its first copy's row
    out = set()
    for i in given:
        r = int(row_of[i % n])
        if closed:
            out.add(r % (len(arr) - 1))
        elif 0 < r < len(arr) - 1:
            out.add(r)
    return sorted(out)


def find(points, arr, closed, given):
    """Corner rows of the cleaned ``arr``: detected (``given`` None) or the caller's."""
    if given is None:
        return detection.detect(arr, closed)
    return to_rows(given, points, arr, closed)


def spans(arr, rows, closed):
    """[(first row, last row, samples)] from corner to corner (rows may pass the seam)."""
    n = len(arr)
    if closed:
        body = arr[:-1]
        m = len(body)
        cuts = list(rows) + [rows[0] + m]
        loop = np.vstack([body, body, body[:1]])
        return [(a, b, loop[a:b + 1]) for a, b in zip(cuts[:-1], cuts[1:])]
    cuts = [0] + list(rows) + [n - 1]
    return [(a, b, arr[a:b + 1]) for a, b in zip(cuts[:-1], cuts[1:])]


def _enough(pts):
    """A span of fewer than MIN_POINTS distinct samples, filled in along its polyline."""
    if len(np.unique(pts, axis=0)) >= MIN_POINTS:
        return pts
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    u = np.linspace(0.0, s[-1], 2 * MIN_POINTS)
    return np.column_stack([np.interp(u, s, pts[:, 0]), np.interp(u, s, pts[:, 1])])


def fit(points, arr, rows, *, closed, fit_span, continuity, hold_ends, max_segments, tolerance):
    """Fit every span with ``fit_span(pts, ends, max_segments)`` and assemble the result.

    ``ends`` is a pair ("corner" | "end"); ``fit_span`` is ``fit_piecewise`` on the span.
    """
    parts = spans(arr, rows, closed)
    if len(parts) > max_segments:
        raise ElasticaError("tolerance %g could not be met within max_segments = %d pieces: %d "
                            "corners cut the curve into %d spans of a piece at least; raise "
                            "max_segments, or give the corners (or corners=False)"
                            % (tolerance, max_segments, len(rows), len(parts)))
    results = []
    for j, (a, b, pts) in enumerate(parts):
        ends = ("corner" if closed or j > 0 else "end",
                "corner" if closed or j < len(parts) - 1 else "end")
        budget = max_segments - (len(parts) - 1)
        try:
            results.append(fit_span(_enough(pts), ends, budget))
        except ElasticaError as exc:
            wrap = len(arr) - 1 if closed else len(arr)
            raise ElasticaError("span %d of %d (samples %d to %d, cut at corners; %d of "
                                "max_segments = %d pieces left for it): %s"
                                % (j, len(parts), a % wrap, b % wrap, budget, max_segments,
                                   exc)) from None
    caller = caller_rows(points, len(arr))
    return assemble(results, parts, [int(caller[r]) for r in rows], closed=closed,
                    continuity=continuity, hold_ends=hold_ends, max_segments=max_segments,
                    tolerance=tolerance)


def assemble(results, parts, corner_indices, *, closed, continuity, hold_ends, max_segments,
             tolerance):
    """One :class:`PiecewiseResult` of the span results (pieces in order along the curve)."""
    segments, rows, blade_checks, failed, kinds, joins_kind = [], [], [], [], [], []
    for j, res in enumerate(results):
        last_span = j == len(results) - 1
        for i, seg in enumerate(res.segments):
            k = len(segments)
            end = "corner" if i == len(res.segments) - 1 else continuity
            if end == "corner" and last_span and not closed:
                end = "end"
            row = dict(res.table.rows[i], index=k)
            row[JOIN_COLUMN] = end
            rows.append(row)
            segments.append(seg)
            blade_checks.append(res.blade[i])
            kinds.append(end)
            if i in res.failed_pieces:
                failed.append(k)
    pieces = [seg.elastica for seg in segments]
    joins = join_residuals(pieces, closed)
    for join in joins:
        join["kind"] = kinds[join["join"]]
    first = results[0]
    columns = [c for c in first.table.columns if not c.startswith("meets_")]
    limit_cols = [c for c in first.table.columns if c.startswith("meets_")]
    table = SegmentTable(rows, [JOIN_COLUMN] + limit_cols, columns=columns)
    max_distance = max(r.max_distance for r in results)
    over = len(segments) > max_segments
    converged = all(r.converged for r in results) and not over
    spans_text = "%d corner%s, %d span%s" % (len(corner_indices), "" if len(corner_indices) == 1
                                              else "s", len(results), "" if len(results) == 1
                                              else "s")
    if converged:
        message = "%d pieces within %.3g (max deviation %.3g); %s" % (
            len(segments), tolerance, max_distance, spans_text)
    else:
        why = ["span %d: %s" % (j, r.message) for j, r in enumerate(results) if not r.converged]
        if over:
            why.append("%d pieces, more than max_segments = %d" % (len(segments), max_segments))
        message = "%s; %s" % (spans_text, "; ".join(why))
    bis = [r.bisection_segments for r in results]
    return PiecewiseResult(
        segments=segments, max_distance=float(max_distance), tolerance=float(tolerance),
        continuity=continuity, closed=bool(closed), converged=bool(converged), message=message,
        table=table, joins=joins, blade=blade_checks, failed_pieces=failed,
        bisection_segments=None if any(b is None for b in bis) else int(sum(bis)),
        search_segments=int(sum(r.search_segments for r in results)),
        single_fits=int(sum(r.single_fits for r in results)),
        hold_ends=bool(hold_ends and not closed), limits=first.limits,
        corners=sorted(corner_indices))
