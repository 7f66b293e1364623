"""A G0/G1 chain continuous by construction: its pieces fitted one after another.

The joint fit starts from the span verdicts' pieces.  Those meet only
approximately: each was fitted to the input's point and one-sided tangent
estimate at its breakpoints (at a line-to-arc join of a rounded box the two
estimates differ by ~0.02 rad), and a few Gauss-Newton steps leave its end
conditions ~1e-4 of the length off.  Projected onto the join constraints,
such a chain can move by several times those gaps (the rounded box: pieces
within 0.024 mm came out 0.1-0.2 mm off at tolerance 0.1), and the joint fit
from there need not find its way back.

Here piece p is fitted by the full single fitter with its start held at the
end point and (G1) end tangent of piece p - 1 *as fitted*, and its end at the
input's breakpoint with the input's tangent there; the last piece of a closed
chain ends at the first piece's start.  The chain is then continuous to the
single fit's constraint accuracy (1e-9 of a piece's length, or better), and a
projection (``joint_fit(rounds=0)``) closes the rest without moving anything
visibly.  G2 is not built this way: the single fit cannot hold a curvature.
"""

import math

import numpy as np

from ..errors import ElasticaError


def sequential_chain(cands, fitter, *, closed, continuity):
    """The pieces of ``cands`` (segmentation candidates) refitted in order, continuous.

    ``fitter`` is the segmentation's ``SpanFitter`` (its samples, one-sided
    input angles and single fitter).  Raises ``ElasticaError`` for G2 or when a
    piece cannot be fitted.
    """
    if continuity == "G2":
        raise ElasticaError("a sequential chain holds points and tangents only (G0, G1)")
    tangents = continuity != "G0"
    pieces = []
    point = angle = None
    first = None
    for p, c in enumerate(cands):
        pts = np.array(fitter.span_points(c.i, c.j), dtype=float)
        a0 = float(fitter.start_angles[c.i % fitter.n])
        a1 = float(fitter.end_angles[c.j % fitter.n])
        if point is not None:
            pts[0] = point
            a0 = a0 + math.remainder(angle - a0, 2 * math.pi)
        if closed and p == len(cands) - 1 and first is not None:
            pts[-1] = first[0]
            a1 = a1 + math.remainder(first[1] - a1, 2 * math.pi)
        try:
            curve = fitter.single_fit(pts, fix_endpoints=True, fix_tangents=tangents,
                                      tangents=(a0, a1) if tangents else None).elastica
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            raise ElasticaError("piece %d could not be refitted in sequence: %s" % (p, exc)) \
                from None
        ends = np.asarray(curve.points(np.array([0.0, 1.0])), dtype=float)
        if first is None:
            first = (ends[0].copy(), float(curve.tangent_angle(0.0)[0]))
        point, angle = ends[1].copy(), float(curve.tangent_angle(1.0)[0])
        pieces.append(curve)
    return pieces
