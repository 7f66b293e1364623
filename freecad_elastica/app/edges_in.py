"""Selection and edges -> planar samples in the curve's own plane.

A sketch is fitted in its own coordinates: the samples are the global points
mapped back by the sketch's global placement, and the output goes out again
through that placement.  An edge of any other Part shape gets a plane of its
own (fitted through dense samples) and a placement built from it.

Several edges are taken as one curve when they form a single open chain; they
are ordered and oriented here, whatever order the user clicked them in.
"""

import math

import numpy as np
import FreeCAD as App
import Part

from .errors import FitInputError

#: absolute gap (mm) below which two edge ends count as joined; relative part below
JOIN_TOL = 1e-4
JOIN_RTOL = 1e-6
#: distance (mm, plus a part relative to the size) an edge may leave its plane
PLANE_TOL = 1e-5
PLANE_RTOL = 1e-7
#: fewest and most samples a user may ask for
MIN_SAMPLES = 8
#: why a single fit refuses a closed curve (piecewise_input recognises "closed" in it)
CLOSED_MESSAGE = ("the curve is closed: a single elastica cannot close up; select an open chain "
                  "of edges, or fit it piecewise (Mode piecewise, Fit Piecewise Elastica)")
MAX_SAMPLES = 20000


class PlanarCurve:
    """One open planar curve sampled uniformly by arc length.

    ``points`` is an (n, 2) array in the plane's coordinates (mm),
    ``placement`` maps plane coordinates to global ones, ``edges`` are the
    ordered global edges with their ``reversed`` flags, ``source`` the
    document object (or None) and ``subnames`` the edges used of it.
    """

    def __init__(self, points, placement, chain, source=None, subnames=()):
        self.points = points
        self.placement = placement
        self.chain = chain
        self.source = source
        self.subnames = tuple(subnames)

    @property
    def length(self):
        return sum(edge.Length for edge, _ in self.chain)

    def to_plane(self, vectors):
        """Global FreeCAD vectors -> (n, 3) array in plane coordinates."""
        inv = self.placement.inverse()
        return np.array([tuple(inv.multVec(v)) for v in vectors])


def is_sketch(obj):
    return obj is not None and getattr(obj, "TypeId", "") == "Sketcher::SketchObject"


def has_edges(obj):
    shape = getattr(obj, "Shape", None)
    return isinstance(shape, Part.Shape) and not shape.isNull() and len(shape.Edges) > 0


def _label(obj):
    return getattr(obj, "Label", getattr(obj, "Name", "?"))


def selection_edges(obj, subnames=()):
    """Global edges of ``obj`` named in ``subnames`` (all of a sketch when empty)."""
    if obj is None:
        raise FitInputError("nothing is selected: select a sketch, or edges of a sketch or shape")
    if not has_edges(obj):
        raise FitInputError("%s has no edges to fit" % _label(obj))
    edge_names = [s for s in subnames if s]
    if not edge_names:
        if not is_sketch(obj):
            raise FitInputError(
                "select one or more edges of %s (a whole object is accepted only for a sketch)"
                % _label(obj))
        return Part.getShape(obj).Edges, ()
    edges = []
    for name in edge_names:
        if not name.startswith("Edge"):
            raise FitInputError("%s.%s is not an edge: select edges only" % (_label(obj), name))
        try:
            edge = Part.getShape(obj, name, needSubElement=True)
        except Exception:  # FreeCAD raises several types for a bad name
            edge = None
        if edge is None or edge.isNull() or edge.ShapeType != "Edge":
            raise FitInputError("%s has no %s" % (_label(obj), name))
        edges.append(edge)
    return edges, tuple(edge_names)


def to_global(obj, edges):
    """``obj``'s edges (given in its container's frame) moved to global coordinates.

    Inside an App::Part or a Body an object's shape is in the container's
    frame; the output goes to the document root, so everything is global.
    """
    parent = obj.getGlobalPlacement().multiply(obj.Placement.inverse())
    if parent.isIdentity():
        return list(edges)
    moved = []
    for edge in edges:
        edge = edge.copy()
        edge.Placement = parent.multiply(edge.Placement)
        moved.append(edge)
    return moved


def _ends(edge):
    return (edge.valueAt(edge.FirstParameter), edge.valueAt(edge.LastParameter))


def chain_edges(edges):
    """Order and orient ``edges`` into one open chain: list of (edge, reversed).

    Raises FitInputError for a closed curve, a gap, or a branch.
    """
    if not edges:
        raise FitInputError("no edges were given")
    size = max(max(e.BoundBox.DiagonalLength for e in edges), 1.0)
    tol = JOIN_TOL + JOIN_RTOL * size
    if any(e.Length <= tol for e in edges):
        raise FitInputError("an edge has (almost) zero length")
    ends = [_ends(e) for e in edges]
    remaining = set(range(len(edges)))

    def neighbours(point, skip):
        return [(j, side) for j in remaining if j != skip
                for side in (0, 1) if (ends[j][side] - point).Length <= tol]

    # start at an edge end that touches nothing: a chain end
    start = None
    for i in range(len(edges)):
        for side in (0, 1):
            if not any((ends[j][s] - ends[i][side]).Length <= tol
                       for j in range(len(edges)) for s in (0, 1) if j != i):
                start = (i, side)
                break
        if start:
            break
    if start is None or (len(edges) == 1 and (ends[0][0] - ends[0][1]).Length <= tol):
        raise FitInputError(CLOSED_MESSAGE)
    i, side = start
    chain = [(edges[i], side == 1)]
    remaining.discard(i)
    tip = ends[i][1 - side]
    while remaining:
        nxt = neighbours(tip, i)
        if len(nxt) > 1:
            raise FitInputError("the selected edges branch: select one chain without forks")
        if not nxt:
            raise FitInputError(
                "the selected edges are not connected into one chain (%d of %d edges left over)"
                % (len(remaining), len(edges)))
        i, side = nxt[0]
        chain.append((edges[i], side == 1))
        remaining.discard(i)
        tip = ends[i][1 - side]
    if (tip - (ends[start[0]][start[1]])).Length <= tol:
        raise FitInputError(CLOSED_MESSAGE)
    return chain


def sample_chain(chain, n):
    """``n`` global points uniform in arc length along the oriented chain."""
    lengths = np.array([e.Length for e, _ in chain])
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    out = []
    for s in np.linspace(0.0, cum[-1], int(n)):
        j = min(int(np.searchsorted(cum, s, side="right")) - 1, len(chain) - 1)
        edge, rev = chain[j]
        local = min(max(s - cum[j], 0.0), lengths[j])
        if rev:
            local = lengths[j] - local
        out.append(edge.valueAt(edge.getParameterByLength(local)))
    return out


def _dense(chain, per_edge=64):
    pts = []
    for edge, _ in chain:
        pts.extend(edge.discretize(Number=per_edge))
    return np.array([tuple(p) for p in pts])


def _placement_from_axes(origin, xdir, zdir):
    x = np.asarray(xdir, float) / np.linalg.norm(xdir)
    z = np.asarray(zdir, float) / np.linalg.norm(zdir)
    y = np.cross(z, x)
    m = App.Matrix(x[0], y[0], z[0], origin[0],
                   x[1], y[1], z[1], origin[1],
                   x[2], y[2], z[2], origin[2],
                   0.0, 0.0, 0.0, 1.0)
    return App.Placement(m)


def plane_of_chain(chain):
    """A placement whose XY plane holds the chain; FitInputError if none does."""
    pts = _dense(chain)
    size = max(float(np.ptp(pts, axis=0).max()), 1e-9)
    tol = PLANE_TOL + PLANE_RTOL * size
    centre = pts.mean(axis=0)
    _, sv, vt = np.linalg.svd(pts - centre)
    start = np.asarray(tuple(sample_chain(chain[:1], 2)[0]))
    end = np.asarray(tuple(sample_chain(chain[-1:], 2)[-1]))
    if sv[1] <= tol * math.sqrt(len(pts)):
        # straight: any plane through the line; prefer one facing global Z
        d = vt[0]
        z = np.array([0.0, 0.0, 1.0])
        if abs(d @ z) > 0.9:
            z = np.array([1.0, 0.0, 0.0])
        normal = z - (z @ d) * d
    else:
        normal = vt[2]
        off = np.abs((pts - centre) @ normal).max()
        if off > tol:
            raise FitInputError(
                "the edge is not planar (it leaves its best plane by %.3g mm): "
                "only planar curves can be fitted" % off)
    normal = normal / np.linalg.norm(normal)
    for axis in (2, 1, 0):  # orient the normal towards a positive global axis
        if abs(normal[axis]) > 1e-9:
            normal = normal * math.copysign(1.0, normal[axis])
            break
    chord = end - start
    chord = chord - (chord @ normal) * normal
    if np.linalg.norm(chord) <= 1e-9 * size:
        chord = vt[0] - (vt[0] @ normal) * normal
    return _placement_from_axes(start, chord, normal)


def planar_curve(obj, subnames=(), samples=100, edges=None, placement=None):
    """Build a :class:`PlanarCurve` from a document object or from edges.

    ``obj``/``subnames`` is a selection; alternatively pass ``edges`` (global
    Part edges) with ``obj`` None.  ``placement`` overrides the plane (for a
    sketch its global placement is used).
    """
    samples = int(samples)
    if not MIN_SAMPLES <= samples <= MAX_SAMPLES:
        raise FitInputError("the sample count must lie in %d..%d; got %d"
                            % (MIN_SAMPLES, MAX_SAMPLES, samples))
    used = ()
    if edges is None:
        edges, used = selection_edges(obj, subnames)
        edges = to_global(obj, edges)
    chain = chain_edges(list(edges))
    if placement is None:
        placement = obj.getGlobalPlacement() if is_sketch(obj) else plane_of_chain(chain)
    curve = PlanarCurve(None, placement, chain, obj, used)
    local = curve.to_plane(sample_chain(chain, samples))
    size = max(float(np.ptp(local[:, :2], axis=0).max()), 1e-9)
    tol = PLANE_TOL + PLANE_RTOL * size
    dense_z = np.abs(curve.to_plane([App.Vector(*p) for p in _dense(chain)])[:, 2]).max()
    off = max(float(np.abs(local[:, 2]).max()), float(dense_z))
    if off > tol:
        where = "the sketch plane" if is_sketch(obj) else "the given plane"
        raise FitInputError("the curve leaves %s by %.3g mm: only planar curves can be fitted"
                            % (where, off))
    curve.points = np.ascontiguousarray(local[:, :2])
    return curve
