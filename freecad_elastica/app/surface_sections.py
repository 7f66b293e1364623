"""A face cut by parallel planes -> the ordered 2-D sections ``rationalize_sections`` fits, and back.

The planes are p·n = d for a unit ``normal`` n and ``count`` offsets d
spread evenly over the face's extent along n, kept ``INSET`` of that extent
away from both extremes (a plane through an extreme touches the face at a
point or along a boundary edge, and its section is empty or degenerate).
The extent is read from points of the face (a uv grid and its boundary),
not from the bounding box, which is loose for a tilted normal.

Each plane is cut with FreeCAD's own ``shape.slice(normal, d)``.  A plane
that cuts the face in several wires (a face with a hole, a fold) gives its
*longest* wire, and the choice is reported in ``warnings`` (the feature puts
it in its Status): one wire per plane keeps the family consistent, and the
rest of the face still has its sections.  A plane that misses the face, or
closed sections (a tube cut across), are refused with the reason.

Coordinates: ONE in-plane basis (u, v) for every plane, u ⟂ n (the global
axis least aligned with n, made orthogonal to it), v = n × u, so (u, v, n)
is right-handed and a section's 2-D point (x, y) is p = d·n + x·u + y·v
(``to_3d``, ``placement``).  Orientation: the first section runs from its
smaller x to its larger, each next one is reversed when its start is nearer
the previous section's end than its own end is (so neighbouring sections run
the same way, as one blade sweeps them).
"""

import dataclasses
import math
from typing import List

import numpy as np
import FreeCAD as App
import Part

from .errors import FitInputError

#: fraction of the face's extent along the normal left free at each end
INSET = 0.02
#: uv grid used to find the face's extent along the normal
EXTENT_GRID = 41
MIN_SAMPLES = 10


def unit_normal(normal):
    """The normal as a unit numpy vector; FitInputError for a zero or non-finite one."""
    try:
        n = np.array([float(c) for c in tuple(normal)], dtype=float)
    except (TypeError, ValueError):
        raise FitInputError("the cutting direction must be a vector (x, y, z); got %r"
                            % (normal,)) from None
    if n.shape != (3,) or not np.all(np.isfinite(n)):
        raise FitInputError("the cutting direction must be a finite 3-D vector; got %r" % (normal,))
    length = float(np.linalg.norm(n))
    if length < 1e-12:
        raise FitInputError("the cutting direction (the planes' normal) is the zero vector: "
                            "give a direction such as (0, 1, 0)")
    return n / length


def plane_basis(normal):
    """(n, u, v): unit normal, u ⟂ n from the global axis least aligned with n (ties: X,
    then Y, then Z), v = n × u."""
    n = unit_normal(normal)
    axis = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = axis - axis.dot(n) * n
    u /= np.linalg.norm(u)
    return n, u, np.cross(n, u)


def default_normal(face):
    """The cutting direction a new feature starts with: a global axis.

    The axis the face mostly faces (largest mean |component| of its normal on
    a 5 x 5 uv grid) is left out, since planes across it would cut contour
    lines; of the other two, the one along which the face's bounding box is
    shorter is the normal, so that the planes cut the long sections (a roof
    long in X and waved along X is cut by planes normal to Y).  Ties: X, Y, Z.
    """
    u0, u1, v0, v1 = face.ParameterRange
    normals = [tuple(face.normalAt(float(a), float(b)))
               for a in np.linspace(u0, u1, 5) for b in np.linspace(v0, v1, 5)]
    facing = int(np.argmax(np.abs(np.array(normals)).mean(axis=0)))
    box = face.BoundBox
    sizes = [box.XLength, box.YLength, box.ZLength]
    others = [i for i in range(3) if i != facing]
    axis = min(others, key=lambda i: (sizes[i], i))
    return tuple(float(c) for c in np.eye(3)[axis])


def face_points(face, grid=EXTENT_GRID):
    """Points (m, 3) of ``face``: a uv grid kept inside the face, and its boundary."""
    u0, u1, v0, v1 = face.ParameterRange
    pts = []
    for a in np.linspace(u0, u1, grid):
        for b in np.linspace(v0, v1, grid):
            if face.isPartOfDomain(float(a), float(b)):  # trimmed faces: inside only
                pts.append(tuple(face.valueAt(float(a), float(b))))
    for edge in face.Edges:
        pts += [tuple(p) for p in edge.discretize(Number=grid)]
    return np.array(pts, dtype=float)


def extent(face, n):
    """(lowest, highest) p·n over the face's points."""
    s = face_points(face) @ n
    return float(s.min()), float(s.max())


def plane_offsets(lo, hi, count=None, spacing=None):
    """``count`` offsets (or one every ``spacing``, centred) within [lo, hi] less the inset."""
    span = hi - lo
    if not span > 1e-9:
        raise FitInputError("the face has no extent along the cutting direction (it lies in "
                            "one of the planes): choose another direction")
    a, b = lo + INSET * span, hi - INSET * span
    if spacing is not None:
        spacing = float(spacing)
        if not spacing > 0:
            raise FitInputError("the spacing of the planes must be positive; got %r" % spacing)
        count = int(math.floor((b - a) / spacing + 1e-9)) + 1
        if count < 2:
            raise FitInputError("a spacing of %g fits fewer than 2 planes across the face's "
                                "%.4g along the cutting direction" % (spacing, b - a))
        mid = 0.5 * (a + b)
        return [mid + (i - 0.5 * (count - 1)) * spacing for i in range(count)]
    try:
        count = int(count)
    except (TypeError, ValueError):
        raise FitInputError("the number of sections must be an integer; got %r" % (count,)) from None
    if count < 2:
        raise FitInputError("the number of sections must be at least 2 (a loft needs two); "
                            "got %d" % count)
    return [float(d) for d in np.linspace(a, b, count)]


@dataclasses.dataclass
class FaceSections:
    """The sections of one face: per plane its offset, wire, 3-D and 2-D points."""

    normal: np.ndarray
    u: np.ndarray
    v: np.ndarray
    offsets: List[float]
    wires: List[object]
    points3: List[np.ndarray]
    points2: List[np.ndarray]
    warnings: List[str]

    def __len__(self):
        return len(self.offsets)

    def to_3d(self, i, points2):
        """(m, 3) global points of 2-D points of section ``i``: d·n + x·u + y·v."""
        p = np.asarray(points2, dtype=float).reshape(-1, 2)
        return self.offsets[i] * self.normal + np.outer(p[:, 0], self.u) + np.outer(p[:, 1], self.v)

    def placement(self, i):
        """The Placement whose XY plane is plane ``i`` (x along u, y along v)."""
        u, v, n = (App.Vector(*map(float, w)) for w in (self.u, self.v, self.normal))
        m = App.Matrix(u.x, v.x, n.x, 0, u.y, v.y, n.y, 0, u.z, v.z, n.z, 0, 0, 0, 0, 1)
        pl = App.Placement(m)
        pl.Base = n * float(self.offsets[i])
        return pl

    def key(self):
        """What a fit of these sections depends on (rounded points, the planes)."""
        return (tuple(np.round(self.normal, 12)), tuple(np.round(self.offsets, 9)),
                tuple(tuple(np.round(p, 9).ravel()) for p in self.points2))


def _wire_of(face, n, d, i):
    wires = face.slice(App.Vector(*map(float, n)), float(d))
    if not wires:
        raise FitInputError("plane %d (offset %.6g along the normal) does not cut the face" % (i, d))
    if len(wires) == 1:
        return wires[0], None
    lengths = [w.Length for w in wires]
    best = int(np.argmax(lengths))
    return wires[best], ("plane %d cuts the face in %d wires: the longest (%.4g of %s) is used"
                         % (i, len(wires), lengths[best],
                            ", ".join("%.4g" % x for x in lengths)))


def cut(face, normal, count=None, samples=200, spacing=None):
    """Cut ``face`` by parallel planes (module doc); a :class:`FaceSections`."""
    if not isinstance(face, Part.Face) or face.isNull():
        raise FitInputError("Rationalize Surface needs a face; got %r" % (face,))
    samples = int(samples)
    if samples < MIN_SAMPLES:
        raise FitInputError("samples must be at least %d per section; got %d" % (MIN_SAMPLES, samples))
    n, u, v = plane_basis(normal)
    offsets = plane_offsets(*extent(face, n), count=count, spacing=spacing)
    wires, p3, p2, warnings = [], [], [], []
    for i, d in enumerate(offsets):
        wire, warning = _wire_of(face, n, d, i)
        if warning:
            warnings.append(warning)
        if wire.isClosed():
            raise FitInputError("plane %d cuts the face in a closed loop: closed sections are "
                                "not supported; cut across the other way" % i)
        pts = np.array([tuple(p) for p in wire.discretize(Number=samples)], dtype=float)
        xy = np.c_[pts @ u, pts @ v]
        if i == 0:
            flip = xy[0, 0] > xy[-1, 0]
        else:
            prev_end = p2[-1][-1]
            flip = np.hypot(*(xy[0] - prev_end)) < np.hypot(*(xy[-1] - prev_end))
        if flip:
            pts, xy = pts[::-1].copy(), xy[::-1].copy()
        wires.append(wire)
        p3.append(pts)
        p2.append(xy)
    return FaceSections(n, u, v, offsets, wires, p3, p2, warnings)
