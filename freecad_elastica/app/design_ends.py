"""End conditions for Elastica Between Ends: points and directions from a selection.

An end is picked as an edge (its free end: the end nearest the other pick)
or as a vertex (of a sketch or shape).  Its direction continues the edge
tangentially: at the start the curve leaves the first edge's end going on
in the edge's direction; at the end it runs into the second edge along
that edge's direction.  For a vertex the edge is the one that ends there;
a direction can also be given explicitly (degrees, in the plane).
"""

import math

import numpy as np
import FreeCAD as App
import Part

from . import edges_in
from .errors import FitInputError


class End:
    """A picked end: global ``point``, global unit ``outward`` (out of its edge)."""

    def __init__(self, obj, sub, point, outward, edge):
        self.obj, self.sub = obj, sub
        self.point, self.outward, self.edge = point, outward, edge


def _sub_shape(obj, sub):
    if not sub or not (sub.startswith("Edge") or sub.startswith("Vertex")):
        raise FitInputError("pick an edge or a vertex for each end; got %s.%s"
                            % (getattr(obj, "Label", obj), sub or "(whole object)"))
    if not edges_in.has_edges(obj):
        raise FitInputError("%s has no edges" % getattr(obj, "Label", obj))
    try:
        shape = Part.getShape(obj, sub, needSubElement=True)
    except Exception:  # FreeCAD raises several types for a bad name
        shape = None
    if shape is None or shape.isNull():
        raise FitInputError("%s has no %s" % (obj.Label, sub))
    return edges_in.to_global(obj, [shape])[0]


def _outward(edge, point):
    """Unit tangent of ``edge`` at its end nearest ``point``, pointing out of the edge."""
    u0, u1 = edge.FirstParameter, edge.LastParameter
    at_start = (edge.valueAt(u0) - point).Length <= (edge.valueAt(u1) - point).Length
    d = edge.tangentAt(u0 if at_start else u1)
    if at_start:
        d = -d
    return d.normalize(), edge.valueAt(u0 if at_start else u1)


def _edge_at_vertex(obj, vertex, given=False):
    """The single global edge of ``obj`` that ends at ``vertex`` (with ``given``, the
    direction is given and any edge there will do)."""
    edges = edges_in.to_global(obj, Part.getShape(obj).Edges)
    p = vertex.Point
    tol = 1e-7 * max(1.0, obj.Shape.BoundBox.DiagonalLength)
    found = [e for e in edges if not e.isClosed()
             and min((e.valueAt(e.FirstParameter) - p).Length,
                     (e.valueAt(e.LastParameter) - p).Length) <= tol]
    if found and given:
        return found[0]
    if len(found) != 1:
        raise FitInputError(
            "%s: %d edges end at the picked vertex; pick an edge, or give the direction"
            % (obj.Label, len(found)))
    return found[0]


def pick_ends(first, second, given=(False, False)):
    """Two :class:`End` objects from picks ``(object, "EdgeN" | "VertexN")``.

    ``given``: per end, whether its direction is given (then a vertex where
    several edges meet is accepted).
    """
    shapes = [_sub_shape(obj, sub) for obj, sub in (first, second)]
    ends = []
    for k, ((obj, sub), shape) in enumerate(zip((first, second), shapes)):
        other = shapes[1 - k]
        if shape.ShapeType == "Edge":
            if shape.isClosed():
                raise FitInputError("%s.%s is closed: it has no free end" % (obj.Label, sub))
            u0, u1 = shape.FirstParameter, shape.LastParameter
            cand = [shape.valueAt(u0), shape.valueAt(u1)]
            dist = [other.distToShape(Part.Vertex(c))[0] for c in cand]
            near = cand[int(np.argmin(dist))]
            outward, point = _outward(shape, near)
            ends.append(End(obj, sub, point, outward, shape))
        elif shape.ShapeType == "Vertex":
            edge = _edge_at_vertex(obj, shape, given[k])
            outward, point = _outward(edge, shape.Point)
            ends.append(End(obj, sub, point, outward, edge))
        else:
            raise FitInputError("pick an edge or a vertex for each end")
    if (ends[0].point - ends[1].point).Length <= 1e-9 * max(1.0, ends[0].point.Length):
        raise FitInputError("the two ends are the same point: pick ends apart")
    return ends


def plane_of(ends):
    """A placement whose XY plane holds both picks (the sketch's own if they share one)."""
    a, b = ends
    if a.obj is b.obj and edges_in.is_sketch(a.obj):
        return a.obj.getGlobalPlacement()
    if edges_in.is_sketch(a.obj) and edges_in.is_sketch(b.obj) and \
            a.obj.getGlobalPlacement().isSame(b.obj.getGlobalPlacement(), 1e-9):
        return a.obj.getGlobalPlacement()
    try:
        return edges_in.plane_of_chain([(a.edge, False), (b.edge, False)])
    except FitInputError as exc:
        raise FitInputError("the two picks do not lie in one plane (%s)" % exc) from None


def _wrap(angle):
    return math.remainder(angle, 2.0 * math.pi)


def end_conditions(ends, placement, start_angle=None, end_angle=None):
    """(start (x, y), start angle, end (x, y), end angle) in the plane, radians.

    Angles given (degrees) replace the continued tangents.  The end angle is
    taken within half a turn of the start angle (the total turn is what the
    design uses).
    """
    inv = placement.inverse()
    pts, dirs = [], []
    for end, sign in zip(ends, (1.0, -1.0)):
        p = inv.multVec(end.point)
        d = inv.Rotation.multVec(end.outward * sign)
        tol = edges_in.PLANE_TOL + edges_in.PLANE_RTOL * max(1.0, abs(p.x) + abs(p.y))
        if abs(p.z) > tol or abs(d.z) > 1e-7:
            raise FitInputError("the two picks do not lie in one plane")
        pts.append((p.x, p.y))
        dirs.append(math.atan2(d.y, d.x))
    if start_angle is not None:
        dirs[0] = math.radians(float(start_angle))
    if end_angle is not None:
        dirs[1] = math.radians(float(end_angle))
    a0 = dirs[0]
    a1 = a0 + _wrap(dirs[1] - a0)
    return np.array(pts[0]), a0, np.array(pts[1]), a1


def global_direction(placement, angle):
    """Unit global vector of plane direction ``angle`` (radians)."""
    return placement.Rotation.multVec(App.Vector(math.cos(angle), math.sin(angle), 0.0))
