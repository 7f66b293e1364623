"""Selection -> planar samples for the piecewise fit, closed loops included.

The single fits refuse a closed curve (one elastica cannot close up); a
chain of elastica can, so here a closed loop of edges (or one closed edge,
a circle or a closed B-spline) is ordered and sampled too.  The last sample
of a closed loop equals the first, which is how the engine recognises it.
"""

import numpy as np

from . import edges_in
from .errors import FitInputError


def _ends(edge):
    return (edge.valueAt(edge.FirstParameter), edge.valueAt(edge.LastParameter))


def _tolerance(edges):
    size = max(max(e.BoundBox.DiagonalLength for e in edges), 1.0)
    return edges_in.JOIN_TOL + edges_in.JOIN_RTOL * size


def closed_loop(edges):
    """Order and orient ``edges`` into one closed loop: list of (edge, reversed).

    Raises FitInputError when they do not form exactly one loop.
    """
    tol = _tolerance(edges)
    if any(e.Length <= tol for e in edges):
        raise FitInputError("an edge has (almost) zero length")
    ends = [_ends(e) for e in edges]
    chain = [(edges[0], False)]
    remaining = set(range(1, len(edges)))
    first, tip = ends[0][0], ends[0][1]
    while remaining:
        nxt = [(j, side) for j in remaining for side in (0, 1)
               if (ends[j][side] - tip).Length <= tol]
        if len(nxt) != 1:
            raise FitInputError("the selected edges do not form one chain or one closed loop "
                                "(they branch or leave gaps)")
        j, side = nxt[0]
        chain.append((edges[j], side == 1))
        remaining.discard(j)
        tip = ends[j][1 - side]
    if (tip - first).Length > tol:
        raise FitInputError("the selected edges do not form one chain or one closed loop")
    return chain


def is_closed_loop(edges):
    """True when ``edges`` join up into one closed loop."""
    try:
        closed_loop(list(edges))
    except FitInputError:
        return False
    return True


def planar_curve(obj, subnames=(), samples=200):
    """A :class:`edges_in.PlanarCurve` of an open chain or a closed loop.

    ``curve.closed`` tells which; for a closed loop the last sample repeats
    the first exactly.
    """
    try:
        curve = edges_in.planar_curve(obj, subnames, samples)
        curve.closed = False
        return curve
    except FitInputError as exc:
        if "closed" not in str(exc):
            raise
    samples = int(samples)
    edges, used = edges_in.selection_edges(obj, subnames)
    edges = edges_in.to_global(obj, edges)
    chain = closed_loop(list(edges))
    placement = (obj.getGlobalPlacement() if edges_in.is_sketch(obj)
                 else edges_in.plane_of_chain(chain))
    curve = edges_in.PlanarCurve(None, placement, chain, obj, used)
    local = curve.to_plane(edges_in.sample_chain(chain, samples))
    size = max(float(np.ptp(local[:, :2], axis=0).max()), 1e-9)
    off = float(np.abs(local[:, 2]).max())
    if off > edges_in.PLANE_TOL + edges_in.PLANE_RTOL * size:
        raise FitInputError("the curve leaves its plane by %.3g mm: only planar curves can be "
                            "fitted" % off)
    pts = np.ascontiguousarray(local[:, :2])
    pts[-1] = pts[0]
    curve.points = pts
    curve.closed = True
    return curve
