"""Corners as G0 joins: cut the curve at its corners, fit each span, assemble one result.

A curve with corners (:mod:`.corners`, or indices the caller gives) is cut
at the corner samples into spans: an open curve from its start to the first
corner, corner to corner, the last corner to its end; a closed curve from
corner to corner round the loop (the seam at its first corner; one corner
gives one span from it back to it).  Each span is an open ``fit_piecewise``
call with the asked continuity inside it; its ends at corners hold a point
but not a tangent (a G0 join), its ends at the ends of an open curve are held
as ``hold_ends`` asks.  The point held at a corner is its *vertex*, where the
lines through the samples on either side meet (:func:`.corners.vertex`), when
that lies within the tolerance of the input polyline: samples equal in arc
length rarely fall on a corner, and a span that ends on a sample a little
past it must turn round that bit of the next edge (the crossbar of an "H" at
0.25 mm: 16 pieces and a failed joint fit, against 12 straight pieces through
the vertices).  Each piece's deviation is measured two-sided against the whole
input (its nearest samples, and its points against the input polyline); if
the chain through the vertices misses the tolerance so measured, the spans are
fitted again with the corner samples as their ends.  The spans' pieces, tables,
deviations and verdicts are put together in one :class:`PiecewiseResult`
whose ``corners`` are the caller's sample indices and whose table has an
``end_join`` column: the join at each piece's end, "corner", the asked
continuity, or "end" (an open curve's last piece).
"""

import dataclasses

import numpy as np

from ..errors import ElasticaError
from ..inputs import MIN_POINTS, as_point_array, show
from . import corners as detection
from .geometry import assign_to_chain, piece_to_input, polyline_distance
from .result import PiecewiseResult, join_residuals
from .table import SegmentTable

JOIN_COLUMN = "end_join"
#: a corner's vertex replaces its sample as the spans' end when it lies within this part of
#: the tolerance of the input polyline (the chain then passes that far from the samples' chord)
VERTEX_SHARE = 1.0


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


def spans(arr, rows, closed, tolerance=None):
    """[(first row, last row, samples to fit)] from corner to corner (rows may pass the
    seam).

    With a ``tolerance``, a span's end at a corner is the corner's vertex where
    :func:`.corners.vertex` finds one within ``VERTEX_SHARE`` of the tolerance of the input
    polyline (the corner sample then goes to the span on its side), else the sample.
    """
    n = len(arr)
    corner_at = {r: _vertex(arr, r, closed, tolerance) for r in rows}
    if closed:
        body = arr[:-1]
        m = len(body)
        cuts = list(rows) + [rows[0] + m]
        loop = np.vstack([body, body, body[:1]])
    else:
        cuts, loop, m = [0] + list(rows) + [n - 1], arr, n
    out = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        pts = loop[a:b + 1]
        head, tail = corner_at.get(a % m), corner_at.get(b % m)
        if head is not None:
            pts = np.vstack([head[0], pts if head[1] > 0 else pts[1:]])
        if tail is not None:
            pts = np.vstack([pts if tail[1] < 0 else pts[:-1], tail[0]])
        out.append((a, b, pts))
    return out


def _vertex(arr, r, closed, tolerance):
    """The corner vertex at row ``r`` (:func:`.corners.vertex`) if it lies within
    ``VERTEX_SHARE`` · ``tolerance`` of the input polyline, else None."""
    if tolerance is None:
        return None
    found = detection.vertex(arr, r, closed)
    if found is None:
        return None
    body = arr[:-1] if closed else arr
    near = body[np.arange(r - 1, r + 2) % len(body)]
    if float(polyline_distance(found[0][None, :], near)[0]) > VERTEX_SHARE * tolerance:
        return None
    return found


def _measured(results, arr, closed):
    """Per span, the two-sided deviation of each piece from the whole input ``arr``: the
    samples nearest to it, and its own points against the input polyline."""
    pieces = [p for res in results for p in res.elastica]
    data = arr[:-1] if closed else arr
    owner, _, dist = assign_to_chain(pieces, data, closed)
    dev = [max(float(np.max(dist[owner == i])) if np.any(owner == i) else 0.0,
               piece_to_input(piece, arr)) for i, piece in enumerate(pieces)]
    out, k = [], 0
    for res in results:
        out.append(dev[k:k + len(res)])
        k += len(res)
    return out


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
    # through the corners' vertices first; if that chain misses the tolerance against the
    # input samples, again with the corner samples as the spans' ends
    vertices = any(_vertex(arr, r, closed, tolerance) is not None for r in rows)
    for share in ((tolerance, None) if vertices else (None,)):
        parts = spans(arr, rows, closed, share)
        results = [_fit_one(j, part, parts, arr, closed, fit_span, max_segments)
                   for j, part in enumerate(parts)]
        measured = _measured(results, arr, closed)
        if max(max(m) for m in measured) <= tolerance:
            break
    caller = caller_rows(points, len(arr))
    return assemble(results, measured, [int(caller[r]) for r in rows], closed=closed,
                    continuity=continuity, hold_ends=hold_ends, max_segments=max_segments,
                    tolerance=tolerance)


def _fit_one(j, part, parts, arr, closed, fit_span, max_segments):
    """The ``fit_piecewise`` result of span ``j``; its refusal names the span."""
    a, b, pts = part
    ends = ("corner" if closed or j > 0 else "end",
            "corner" if closed or j < len(parts) - 1 else "end")
    budget = max_segments - (len(parts) - 1)
    try:
        return fit_span(_enough(pts), ends, budget)
    except ElasticaError as exc:
        wrap = len(arr) - 1 if closed else len(arr)
        raise ElasticaError("span %d of %d (samples %d to %d, cut at corners; %d of "
                            "max_segments = %d pieces left for it): %s"
                            % (j, len(parts), a % wrap, b % wrap, budget, max_segments,
                               exc)) from None


def assemble(results, measured, corner_indices, *, closed, continuity, hold_ends, max_segments,
             tolerance):
    """One :class:`PiecewiseResult` of the span results (pieces in order along the curve),
    each piece's deviation the one ``measured`` against the input samples of its span."""
    segments, rows, blade_checks, failed, kinds, joins_kind = [], [], [], [], [], []
    for j, res in enumerate(results):
        last_span = j == len(results) - 1
        for i, seg in enumerate(res.segments):
            k = len(segments)
            end = "corner" if i == len(res.segments) - 1 else continuity
            if end == "corner" and last_span and not closed:
                end = "end"
            dev = measured[j][i]
            ok = dev <= tolerance and all(res.blade[i].values())
            row = dict(res.table.rows[i], index=k, max_deviation=dev)
            row[JOIN_COLUMN] = end
            rows.append(row)
            segments.append(dataclasses.replace(seg, max_distance=dev,
                                                converged=bool(seg.converged and ok)))
            blade_checks.append(res.blade[i])
            kinds.append(end)
            if not ok:
                failed.append(k)
    pieces = [seg.elastica for seg in segments]
    joins = join_residuals(pieces, closed)
    for join in joins:
        join["kind"] = kinds[join["join"]]
    first = results[0]
    columns = [c for c in first.table.columns if not c.startswith("meets_")]
    limit_cols = [c for c in first.table.columns if c.startswith("meets_")]
    table = SegmentTable(rows, [JOIN_COLUMN] + limit_cols, columns=columns)
    max_distance = max(seg.max_distance for seg in segments)
    over = len(segments) > max_segments
    converged = all(r.converged for r in results) and not failed and not over
    spans_text = "%d corner%s, %d span%s" % (len(corner_indices), "" if len(corner_indices) == 1
                                              else "s", len(results), "" if len(results) == 1
                                              else "s")
    if converged:
        message = "%d pieces within %.3g (max deviation %.3g); %s" % (
            len(segments), tolerance, max_distance, spans_text)
    else:
        why = ["span %d: %s" % (j, r.message) for j, r in enumerate(results) if not r.converged]
        why += ["piece %d misses the tolerance against the input (deviation %.3g)"
                % (k, segments[k].max_distance) for k in failed
                if segments[k].max_distance > tolerance]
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
        corners=sorted(corner_indices),
        stable=[v for r in results for v in r.stable],
        stability_margins=[v for r in results for v in r.stability_margins])
