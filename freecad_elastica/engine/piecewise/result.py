"""``PiecewiseResult``: the fitted chain, per piece ``FitResult`` objects and the segment table."""

import dataclasses
from typing import Any, Dict, List, Optional

import numpy as np

from ..continuous import stability
from ..objective import r4
from ..results import FitResult
from . import blade
from .geometry import wrap_angle
from .table import SegmentTable, curve_dict, segment_row, strict


@dataclasses.dataclass
class PiecewiseResult:
    """A chain of elastica fitted within ``tolerance``.

    ``segments``: one :class:`FitResult` per piece, in order along the
    curve (``.elastica`` in input units; ``max_distance`` its two-sided
    deviation from the input points it covers).  ``max_distance``: the
    largest of them.  ``joins``: per join the point gap, the tangent angle
    difference (wrapped) and the curvature difference.  ``blade``: per
    piece the blade checks that were asked for; ``failed_pieces``: indices
    of pieces that miss the tolerance or a blade limit.
    ``stable``: per piece, True when it is a stable equilibrium with its end
    points, end tangents and length held (§6, ``engine.continuous.stability``);
    ``stability_margins`` the dimensionless margins behind it (> 0 stable).
    Both are None per piece for a discrete chain (not computed).
    ``bisection_segments``: the piece count of §5's plain bisection (None
    if not computed); ``search_segments``: the count the greedy search and
    merging gave before the joint fit.  ``model``: "continuous", or
    "discrete" for the chain of discrete elastica that ``discrete_chain``
    makes of a continuous one (its segments' ``.elastica`` are
    ``DiscreteElastica``, their ``.points`` the N vertices).  ``corners``: the
    sample indices (into the caller's points) where the chain has a corner, a G0
    join (:mod:`.corner_chain`); empty for a curve fitted without corners.
    """

    segments: List[FitResult]
    max_distance: float
    tolerance: float
    continuity: str
    closed: bool
    converged: bool
    message: str
    table: SegmentTable
    joins: List[Dict[str, float]]
    blade: List[Dict[str, bool]]
    failed_pieces: List[int]
    bisection_segments: Optional[int]
    search_segments: int
    single_fits: int
    hold_ends: bool
    limits: Any = None
    model: str = "continuous"
    stable: List[Optional[bool]] = dataclasses.field(default_factory=list)
    stability_margins: List[Optional[float]] = dataclasses.field(default_factory=list)
    corners: List[int] = dataclasses.field(default_factory=list)

    @property
    def elastica(self):
        return [seg.elastica for seg in self.segments]

    def __len__(self):
        return len(self.segments)

    def to_dict(self, *, with_points=False):
        """Strict-JSON-ready: arcs carry k = None with kind "arc" (see ``table``)."""
        segments = []
        for seg in self.segments:
            d = seg.to_dict(with_points=with_points)
            d["elastica"] = curve_dict(seg.elastica)
            d["start"] = curve_dict(seg.start)
            segments.append(d)
        return strict({
            "model": self.model,
            "segments": segments,
            "count": len(self.segments),
            "max_distance": float(self.max_distance),
            "tolerance": float(self.tolerance),
            "continuity": self.continuity,
            "closed": bool(self.closed),
            "converged": bool(self.converged),
            "message": self.message,
            "table": self.table.to_dict(),
            "joins": self.joins,
            "blade": self.blade,
            "failed_pieces": list(self.failed_pieces),
            "bisection_segments": self.bisection_segments,
            "search_segments": int(self.search_segments),
            "single_fits": int(self.single_fits),
            "hold_ends": bool(self.hold_ends),
            "stable": list(self.stable),
            "stability_margins": list(self.stability_margins),
            "corners": [int(i) for i in self.corners],
        })


def to_input_units(curve, centre, scale):
    """The curve x ↦ centre + scale·x of a normalized ``curve``."""
    d = curve.to_dict()
    d["S"] = float(d["S"]) * scale
    d["x0"] = float(centre[0]) + scale * float(d["x0"])
    d["y0"] = float(centre[1]) + scale * float(d["y0"])
    return type(curve).from_dict(d)


def join_residuals(pieces, closed):
    """Point gap, wrapped tangent angle difference and curvature difference at each join."""
    out = []
    m = len(pieces)
    for i in range(m if closed else m - 1):
        a, b = pieces[i], pieces[(i + 1) % m]
        gap = float(np.hypot(*(np.asarray(a.points([1.0]))[0] - np.asarray(b.points([0.0]))[0])))
        dth = float(wrap_angle(float(a.tangent_angle(1.0)[0]) - float(b.tangent_angle(0.0)[0])))
        dk = float(a.curvature(1.0)[0]) - float(b.curvature(0.0)[0])
        out.append({"join": i, "point_gap": gap, "angle_difference": dth,
                    "curvature_difference": float(dk)})
    return out


def _nearest_to_ends(piece, pts):
    """A mask of the samples nearest to the two ends of a piece that owns none.

    A piece can bridge a gap between samples (an outlier far from the curve)
    and be nearest to none of them; it is reported with the samples at its
    ends, so that its distances and R4 describe it instead of reading 0.
    """
    ends = np.asarray(piece.points(np.array([0.0, 1.0])))
    mask = np.zeros(len(pts), dtype=bool)
    for end in ends:
        mask[int(np.argmin(np.hypot(*(pts - end).T)))] = True
    return mask


def _distance_to_piece(piece, pts, samples=512):
    """Distances of ``pts`` to a dense polyline of ``piece`` (a piece's own foot points)."""
    from ..discrete.fit import polyline_distances
    return polyline_distances(pts, np.asarray(piece.points(np.linspace(0.0, 1.0, samples))))


def assemble(outcome, cands, pts, owner, dist, dev, *, closed, continuity, limits, tolerance,
             centre, scale, greedy_count, bisection_count, fits, hold_ends):
    """Build the result in input units from the normalized joint-fit ``outcome``."""
    # canonical parameters at output only; the joint fit's own pieces stay as they are
    pieces = [to_input_units(p, centre, scale).canonical() for p in outcome.pieces]
    real_pts = centre + scale * pts
    segments, rows, checks_all, failed, margins = [], [], [], [], []
    for i, piece in enumerate(pieces):
        mine = owner == i
        if not mine.any():
            mine = _nearest_to_ends(outcome.pieces[i], pts)
            d = _distance_to_piece(outcome.pieces[i], pts[mine]) * scale
        else:
            d = dist[mine] * scale
        length = float(piece.length)
        # F of §4 with the samples' spacing as weights: ½ Σ w d², R4 = sqrt(2F/L³)
        w = length / max(int(np.sum(mine)), 1)
        F = 0.5 * w * float(np.sum(d ** 2))
        checks = blade.check(piece, limits)
        kmax = blade.max_abs_curvature(piece)
        inflect = blade.has_inflection(piece)
        deviation = float(dev[i] * scale)
        ok = deviation <= tolerance and all(checks.values())
        if not ok:
            failed.append(i)
        start = cands[i].elastica if i < len(cands) else None
        segments.append(FitResult(
            elastica=piece, points=real_pts[mine], R4=r4(F, length), objective=F,
            max_distance=deviation, rms_distance=float(np.sqrt(np.mean(d ** 2))) if len(d) else 0.0,
            iterations=0, evaluations=int(outcome.evaluations), gradient_norm=0.0,
            converged=bool(outcome.converged and ok), message=outcome.message,
            constraint_violation=float(outcome.violation),
            constraint_residuals={"joint_fit_violation": float(outcome.violation)},
            residuals={}, start=None if start is None else to_input_units(start, centre, scale),
            model="continuous", length=length, fix_endpoints=True, fix_tangents=continuity != "G0"))
        margins.append(stability.margin(piece))
        rows.append(segment_row(i, piece, kmax, inflect, deviation, checks, margins[-1]))
        checks_all.append(checks)
    limit_cols = ["meets_" + k for k in (checks_all[0] if checks_all else {})]
    table = SegmentTable(rows, limit_cols)
    max_distance = float(np.max(dev) * scale)
    joins = join_residuals(pieces, closed)
    converged = bool(not failed and outcome.violation < 1e-8)
    if converged:
        message = "%d pieces within %.3g (max deviation %.3g)" % (len(pieces), tolerance,
                                                                  max_distance)
    else:
        reasons = []
        for i in failed:
            why = [n for n, ok in checks_all[i].items() if not ok]
            if segments[i].max_distance > tolerance:
                why.insert(0, "tolerance (deviation %.3g)" % segments[i].max_distance)
            reasons.append("piece %d misses %s" % (i, ", ".join(why)))
        if outcome.violation >= 1e-8:
            reasons.append("join constraints violated by %.3g" % outcome.violation)
        message = "; ".join(reasons)
    return PiecewiseResult(
        segments=segments, max_distance=max_distance, tolerance=float(tolerance),
        continuity=continuity, closed=bool(closed), converged=converged, message=message,
        table=table, joins=joins, blade=checks_all, failed_pieces=failed,
        bisection_segments=bisection_count, search_segments=int(greedy_count),
        single_fits=int(fits), hold_ends=bool(hold_ends), limits=limits,
        stable=[m > stability.STABLE_MARGIN for m in margins], stability_margins=margins)

