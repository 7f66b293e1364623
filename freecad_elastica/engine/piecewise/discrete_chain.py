"""``model="discrete"``: a continuous elastica chain turned into a chain of discrete elastica.

``discretize(result, points, tolerance=, continuity=)`` takes the continuous
:class:`PiecewiseResult` of ``points`` and replaces every piece by an
integrable discrete elastica of Graiff Zurita & Kajiwara (3.18)–(3.21),
fitted by ``engine.discrete.fit_discrete`` (L² of (4.1)) to the input
samples that piece owns.  The segmentation (how many pieces, where the
joins are) is the continuous chain's.

Decisions:

* **Samples of a piece.**  Every input sample goes to the continuous piece
  nearest to it (``geometry.assign_to_chain``) and is ordered along it by
  its foot parameter.  The target of piece i is the polyline
  [join i, its samples, join i+1], the joins being the continuous chain's
  join points.  A piece that owns fewer than two samples (only on very
  sparse input) gets points of its continuous elastica in their place.
  Samples whose foot point falls beyond the piece's ends (clamped foot
  parameter 0 or 1) are left out of the target, so that it runs forward.
  Closed input is read as ``fit_piecewise`` reads it (``clean_points``,
  closing point appended/normalized, the seam a join like the others).
* **Shared joins.**  ``fix_endpoints=True``: the first and last vertices of
  piece i are the continuous joins i and i+1; the discrete fit then gets
  the similarity (a, b) from the two end points exactly (``varpro``), so
  neighbours share their join vertex to rounding.
* **Tangent convention (G1).**  ``fix_tangents=True`` with the continuous
  chain's join tangent angles.  ``fit_discrete`` holds the *vertex*
  tangents θ₀ and θ_{N−1}, the potential of (3.20), not the directions of
  the end links: the end link's direction is ψ₀ = (θ₀ + θ₁)/2 (3.2), half a
  link's turning away.  So at a G1 join the two pieces have the same θ at
  their shared vertex: the joined polyline has one potential there, as an
  inner vertex of one discrete curve has, and its turning at the join
  vertex, ψ₀(right) − ψ_{N−2}(left) = (θ₁(right) − θ_{N−2}(left))/2, is the
  same expression as at any inner vertex (3.3).  Links at a join do *not*
  line up (a polyline has a corner at every vertex).
* **G2 is refused.**  The discrete curvature (3.3) lives at inner vertices
  and needs θ on both sides; at a join vertex each piece has θ on one side
  only, and ``fit_discrete`` cannot hold a curvature, so "curvature
  continuous at the join" has no meaning we could honour for polylines.
  G0 holds the join points only.
* **Vertex count N.**  A chord of length h on a curve of curvature κ stands
  off the curve by the sagitta κh²/8; N is chosen so that this is at most
  ``SAGITTA_SHARE`` of the tolerance at the continuous piece's maximum
  curvature: h = √(8·share·tol/κ_max), N = ⌈length/h⌉ + 1, clamped to
  [``MIN_N``, ``MAX_N``].  A piece that then misses the tolerance is fitted
  again with N doubled (up to ``REFINE`` times, not past ``MAX_N``), and
  the best fit kept.
* **Deviation** (two-sided, input units): every input sample to its nearest
  discrete polyline (links included, exact foot points), and every vertex
  to the input polyline (with the closing segment when closed).  Per
  piece: its own samples' (nearest polyline) and its vertices' worst.
* **Curvature in the table**: κₙ of (3.3) at the inner vertices
  n = 1 … N−2, κₙ = (2/h)·tan((θₙ₊₁ − θₙ₋₁)/4) = (2/h)·tan(Δψₙ/2) with
  Δψₙ the turning between the links at vertex n; ``max_curvature`` is the
  largest |κₙ|, "inflection" a sign change of κₙ (|κₙ|·length ≤ 1e-9
  counts as 0).  Blade limits of the continuous run are checked on these
  numbers and on the polyline length (N − 1)·h.
* Each segment is ``fit_discrete``'s ``FitResult`` (``.points`` the N
  vertices, which a ``DiscreteElastica`` needs to be evaluated) with
  ``max_distance``/``rms_distance`` replaced by the chain's two-sided ones.
"""

import dataclasses
import math

import numpy as np

from ..discrete import fit_discrete
from ..discrete.fit import polyline_distances
from ..errors import ElasticaError
from ..inputs import MIN_POINTS, clean_points, is_closed
from . import blade
from .geometry import assign_to_chain, wrap_angle
from .result import PiecewiseResult
from .table import DISCRETE_COLUMNS, SegmentTable, discrete_segment_row

#: part of the tolerance the chord sagitta κ_max·h²/8 may use
SAGITTA_SHARE = 0.25
#: vertex count bounds per piece (MAX_N bounds the cost of one discrete fit)
MIN_N = 8
MAX_N = 400
#: refits with N doubled for a piece that misses the tolerance
REFINE = 2
#: join point gap (relative to the chain length) / angle gap (rad) that counts as continuous
JOIN_TOL = 1e-9
#: |κ|·length below which a discrete curvature counts as zero for the inflection test
ZERO_CURVATURE = 1e-9


def check_continuity(continuity):
    """Raise :class:`ElasticaError` unless ``continuity`` has a meaning for discrete chains."""
    if continuity == "G2":
        raise ElasticaError(
            "continuity 'G2' is not available with model='discrete': a polyline has no "
            "curvature at a join vertex (the discrete curvature (3.3) needs the potential on "
            "both sides, and the discrete fit cannot hold a curvature); use 'G1' or 'G0'")
    if continuity not in ("G0", "G1"):
        raise ElasticaError("continuity must be 'G0' or 'G1' for model='discrete'; got %r"
                            % (continuity,))


def discretize(result, points, *, tolerance, continuity):
    """The discrete-elastica chain of the continuous chain ``result`` of ``points``.

    ``points``, ``tolerance`` and ``continuity`` as given to ``fit_piecewise``.
    Returns a :class:`PiecewiseResult` with ``model="discrete"``.
    """
    check_continuity(continuity)
    tol = _tolerance(tolerance)
    if getattr(result, "model", "continuous") != "continuous" or not result.segments:
        raise ElasticaError("discretize needs the continuous chain fitted to the same points")
    if continuity == "G1" and result.continuity == "G0":
        raise ElasticaError("a G1 discrete chain needs a G1 (or G2) continuous chain; got G0")
    closed = bool(result.closed)
    data = _input_samples(points, closed)
    poly = np.vstack([data, data[:1]]) if closed else data
    pieces = [seg.elastica for seg in result.segments]
    joints, angles, turnings = _joins(pieces, closed)
    owner, t, _ = assign_to_chain(pieces, data, closed)

    fits = []
    for i, piece in enumerate(pieces):
        # samples whose foot point is clamped to an end lie beyond the join: left out of
        # the target (so it runs forward from join to join), still counted in the deviation
        mine = np.flatnonzero((owner == i) & (t > 0.0) & (t < 1.0))
        target = _target(piece, joints[i], joints[i + 1], data[mine[np.argsort(t[mine])]])
        tangents = None
        if continuity == "G1":
            # the end angle with the piece's own turning: its number of whole turns is kept
            end = angles[i + 1] + 2 * math.pi * round(
                (angles[i] + turnings[i] - angles[i + 1]) / (2 * math.pi))
            tangents = (angles[i], end)
        try:
            fits.append(_fit_piece(piece, target, poly, tol, tangents))
        except ElasticaError as exc:
            raise ElasticaError("piece %d: no discrete elastica could be fitted: %s"
                                % (i, exc)) from None

    polylines = [f.points for f in fits]
    dist_all = np.array([polyline_distances(data, g) for g in polylines])
    near = np.argmin(dist_all, axis=0)
    dist = dist_all[near, np.arange(len(data))]
    dev = np.zeros(len(fits))
    for i, g in enumerate(polylines):
        mine = dist[near == i]
        dev[i] = max(float(mine.max()) if len(mine) else 0.0,
                     float(polyline_distances(g, poly).max()))
    return _assemble(result, fits, dev, near, dist, data, tol, continuity, closed)


def _tolerance(value):
    try:
        tol = float(value)
    except (TypeError, ValueError):
        raise ElasticaError("tolerance must be a positive number; got %r" % (value,)) from None
    if not (math.isfinite(tol) and tol > 0):
        raise ElasticaError("tolerance must be a positive finite number; got %r" % (value,))
    return tol


def _input_samples(points, closed):
    """The distinct input samples, read as ``fit_piecewise`` reads them (closing point dropped)."""
    arr = clean_points(points, allow_closed=True)
    if closed:
        if not is_closed(arr):
            arr = np.vstack([arr, arr[:1]])  # a straight return to the start, as the driver
        return arr[:-1]
    return arr


def _joins(pieces, closed):
    """Join points (m + 1), join tangent angles (m + 1) and each piece's turning."""
    joints = [np.asarray(p.points(np.array([0.0])))[0] for p in pieces]
    angles = [float(p.tangent_angle(0.0)[0]) for p in pieces]
    if closed:
        joints.append(joints[0])
        angles.append(angles[0])
    else:
        joints.append(np.asarray(pieces[-1].points(np.array([1.0])))[0])
        angles.append(float(pieces[-1].tangent_angle(1.0)[0]))
    turnings = []
    for p in pieces:
        a = np.unwrap(np.asarray(p.tangent_angle(np.linspace(0.0, 1.0, 513)), dtype=float))
        turnings.append(float(a[-1] - a[0]))
    return joints, angles, turnings


def _target(piece, start, end, samples):
    """[start, samples…, end]; too few samples are replaced by points of the continuous piece.

    A sample much nearer a join than the samples are to each other is left out: a join
    that sits beside the samples (within the tolerance, 0.04 mm off a 3.2 mm spacing on a
    circle fitted by an elastica and an arc) would make the polyline turn back there
    within one chord, and no equal chords then reach its end.
    """
    if len(samples) > 2:
        spacing = float(np.median(np.hypot(*np.diff(samples, axis=0).T)))
        far = ((np.hypot(*(samples - start).T) > NEAR_JOIN * spacing)
               & (np.hypot(*(samples - end).T) > NEAR_JOIN * spacing))
        samples = samples[far]
    if len(samples) < MIN_POINTS - 2:
        samples = np.asarray(piece.points(np.linspace(0.0, 1.0, MIN_POINTS + 1)[1:-1]))
    return np.vstack([start, samples, end])


#: a sample nearer a join than this part of the sample spacing is left out of a target
NEAR_JOIN = 0.25


def _vertex_count(piece, tol):
    """N from the sagitta κ_max·h²/8 ≤ SAGITTA_SHARE·tol (see the module docstring)."""
    kmax = blade.max_abs_curvature(piece)
    length = float(piece.length)
    if not (kmax > 0 and math.isfinite(kmax)):
        return MIN_N
    h = math.sqrt(8.0 * SAGITTA_SHARE * tol / kmax)
    return int(min(max(math.ceil(length / h) + 1, MIN_N), MAX_N))


def _fit_piece(piece, target, poly, tol, tangents):
    """The best discrete fit of one piece, refined by doubling N while it misses ``tol``."""
    N = _vertex_count(piece, tol)
    own = target[1:-1]
    best = None
    for attempt in range(REFINE + 1):
        fit = fit_discrete(target, N, fix_endpoints=True, fix_tangents=tangents is not None,
                           tangents=tangents)
        dev = max(float(polyline_distances(own, fit.points).max()),
                  float(polyline_distances(fit.points, poly).max()))
        if best is None or dev < best[1]:
            best = (fit, dev)
        if dev <= tol or N >= MAX_N:
            break
        N = min(2 * N, MAX_N)
    return best[0]


def discrete_curvature(piece, N):
    """κₙ (3.3) at the inner vertices n = 1 … N−2."""
    return np.asarray(piece.curvature(N), dtype=float)


def has_sign_change(kappa, length):
    """True when the discrete curvatures change sign (values |κ|·length ≤ 1e-9 count as 0)."""
    k = kappa[np.abs(kappa) * length > ZERO_CURVATURE]
    return bool(np.any(k[1:] * k[:-1] < 0))


def _checks(limits, kmax, inflection, length):
    out = {}
    if limits is None:
        return out
    if limits.no_inflection:
        out["no_inflection"] = not inflection
    if limits.max_curvature is not None:
        out["max_curvature"] = kmax <= limits.max_curvature * (1 + 1e-9)
    if limits.max_length is not None:
        out["max_length"] = length <= limits.max_length * (1 + 1e-9)
    return out


def _join_report(fits, closed):
    """Per join: point gap, vertex tangent difference θ₀(right) − θ_{N−1}(left) (wrapped),
    and the polyline's turning at the join vertex ψ₀(right) − ψ_{N−2}(left)."""
    out = []
    m = len(fits)
    for i in range(m if closed else m - 1):
        a, b = fits[i], fits[(i + 1) % m]
        Na, Nb = len(a.points), len(b.points)
        gap = float(np.hypot(*(a.points[-1] - b.points[0])))
        dth = float(wrap_angle(float(a.elastica.theta(Na)[-1]) - float(b.elastica.theta(Nb)[0])))
        turn = float(wrap_angle(float(b.elastica.psi(Nb)[0]) - float(a.elastica.psi(Na)[-1])))
        out.append({"join": i, "point_gap": gap, "angle_difference": dth,
                    "curvature_difference": None, "link_turning": turn})
    return out


def _assemble(result, fits, dev, near, dist, data, tol, continuity, closed):
    segments, rows, checks_all, failed, reasons = [], [], [], [], []
    for i, fit in enumerate(fits):
        el, N = fit.elastica, len(fit.points)
        kappa = discrete_curvature(el, N)
        length = float(el.length(N))
        kmax = float(np.max(np.abs(kappa))) if len(kappa) else 0.0
        inflection = has_sign_change(kappa, length)
        checks = _checks(result.limits, kmax, inflection, length)
        d = dist[near == i]
        ok = dev[i] <= tol and all(checks.values())
        why = [n for n, good in checks.items() if not good]
        if dev[i] > tol:
            why.insert(0, "tolerance (deviation %.3g)" % dev[i])
        if not fit.converged:
            why.append("a converged discrete fit (%s)" % fit.message)
        if why:
            failed.append(i)
            reasons.append("piece %d misses %s" % (i, ", ".join(why)))
        segments.append(dataclasses.replace(
            fit, max_distance=float(dev[i]),
            rms_distance=float(np.sqrt(np.mean(d ** 2))) if len(d) else 0.0,
            converged=bool(fit.converged and ok)))
        rows.append(discrete_segment_row(i, el, N, kmax, inflection, float(dev[i]), checks))
        checks_all.append(checks)
    joins = _join_report(fits, closed)
    scale = float(np.hypot(*np.diff(np.vstack([data, data[:1]]) if closed else data,
                                    axis=0).T).sum())
    gaps = max([j["point_gap"] / scale for j in joins], default=0.0)
    bends = max([abs(j["angle_difference"]) for j in joins], default=0.0)
    if gaps > JOIN_TOL:
        reasons.append("join points apart by %.3g of the length" % gaps)
    if continuity == "G1" and bends > JOIN_TOL:
        reasons.append("join tangents differ by %.3g rad" % bends)
    converged = not reasons
    max_distance = float(np.max(dev))
    if converged:
        message = "%d discrete pieces within %.3g (max deviation %.3g)" % (len(fits), tol,
                                                                           max_distance)
    else:
        message = "; ".join(reasons)
    limit_cols = ["meets_" + k for k in (checks_all[0] if checks_all else {})]
    return PiecewiseResult(
        segments=segments, max_distance=max_distance, tolerance=tol, continuity=continuity,
        closed=closed, converged=converged, message=message,
        table=SegmentTable(rows, limit_cols, columns=DISCRETE_COLUMNS), joins=joins,
        blade=checks_all, failed_pieces=failed, bisection_segments=result.bisection_segments,
        search_segments=result.search_segments, single_fits=result.single_fits,
        hold_ends=result.hold_ends, limits=result.limits, model="discrete",
        stable=[None] * len(fits), stability_margins=[None] * len(fits))
