"""Fitted curve -> Part geometry (B-spline within a tolerance, polyline) -> sketch.

The B-spline is checked, not trusted: OpenCascade's approximation meets its
tolerance only at the points it was given, so the deviation from the exact
elastica is measured densely between them and the approximation is refined
until the bound holds.
"""

import numpy as np
import FreeCAD as App
import Part

from .errors import FitInputError

#: approximation samples tried in turn, and checks per approximation sample
APPROX_SAMPLES = (64, 128, 256, 512, 1024, 2048)
CHECKS_PER_SAMPLE = 8


def _vectors(points2):
    return [App.Vector(float(x), float(y), 0.0) for x, y in points2]


def _values(curve, t):
    return np.array([tuple(curve.value(float(u)))[:2] for u in t])


def parametric_deviation(curve, func, t):
    """max |curve(t) - func(t)| over ``t``: an upper bound of their distance."""
    return float(np.max(np.hypot(*(_values(curve, t) - func(t)).T)))


def approximate_function(func, tolerance, length=1.0):
    """B-spline on [0, 1] with max |B(t) - func(t)| <= ``tolerance``.

    ``func`` maps an array of t in [0, 1] (proportional to arc length) to (n, 2)
    points.  Returns (curve, deviation); FitInputError if it cannot be reached.
    """
    deviation = float("inf")
    for m in APPROX_SAMPLES:
        t = np.linspace(0.0, 1.0, m)
        curve = Part.BSplineCurve()
        # keywords only: the positional order of approximate() is a trap
        curve.approximate(Points=_vectors(func(t)), Parameters=[float(u) for u in t],
                          DegMin=3, DegMax=5, Tolerance=0.25 * tolerance)
        check = np.linspace(0.0, 1.0, CHECKS_PER_SAMPLE * (m - 1) + 1)
        deviation = parametric_deviation(curve, func, check)
        if deviation <= tolerance:
            return curve, deviation
    raise FitInputError(
        "could not approximate the fitted curve within %.3g mm (best %.3g mm); "
        "use a larger tolerance" % (tolerance, deviation))


def polyline_function(points2):
    """Piecewise-linear t -> point through ``points2``, t proportional to length."""
    pts = np.asarray(points2, dtype=float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    s = s / s[-1]

    def func(t):
        t = np.asarray(t, dtype=float)
        return np.c_[np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])]
    return func, s


def interpolate_polyline(points2):
    """Cubic B-spline through the vertices, chord-length parameters on [0, 1]."""
    _, s = polyline_function(points2)
    curve = Part.BSplineCurve()
    curve.interpolate(Points=_vectors(points2), Parameters=[float(u) for u in s])
    return curve


def _curve_function(elastica):
    """t -> points of a continuous fitted curve, or None when it has none."""
    points = getattr(elastica, "points", None)
    if not callable(points) or getattr(elastica, "kind", "") == "discrete":
        return None

    def func(t):
        return np.asarray(points(np.asarray(t, dtype=float)), dtype=float).reshape(-1, 2)
    return func


def fitted_bspline(result, tolerance):
    """(B-spline in plane coordinates, deviation) for an engine FitResult.

    Continuous model: the B-spline follows the exact elastica within
    ``tolerance``.  Discrete model: its exact form is the polyline of
    ``result.points``; the B-spline is the smooth cubic through those vertices
    and the deviation reported is its largest distance from the polyline.
    """
    func = _curve_function(result.elastica)
    if func is not None:
        return approximate_function(func, tolerance)
    vertices = np.asarray(result.points, dtype=float)
    curve = interpolate_polyline(vertices)
    return curve, polyline_distance(curve, vertices)


def polyline_distance(curve, vertices, per_segment=16):
    """Largest distance from dense points of ``curve`` to the polyline ``vertices``."""
    n = (len(vertices) - 1) * per_segment + 1
    pts = _values(curve, np.linspace(curve.FirstParameter, curve.LastParameter, n))
    return float(np.max(points_to_polyline(pts, vertices)))


def points_to_polyline(points, vertices):
    """Distance of each of ``points`` (m, 2) to the polyline ``vertices`` (n, 2)."""
    a, b = vertices[:-1], vertices[1:]
    ab = b - a
    best = np.full(len(points), np.inf)
    denom = np.maximum((ab * ab).sum(axis=1), 1e-300)
    for start in range(0, len(points), 512):  # chunks bound the memory used
        p = points[start:start + 512, None, :]
        u = np.clip(((p - a) * ab).sum(axis=2) / denom, 0.0, 1.0)
        d = np.hypot(*(a + u[..., None] * ab - p).transpose(2, 0, 1))
        best[start:start + 512] = d.min(axis=1)
    return best


def polyline_segments(points2):
    """Line segments joining consecutive ``points2`` (plane coordinates)."""
    vs = _vectors(points2)
    return [Part.LineSegment(a, b) for a, b in zip(vs[:-1], vs[1:]) if (b - a).Length > 0]


def write_sketch(doc, placement, geometries, construction=False, name="ElasticaSketch",
                 label=None):
    """A new sketch at ``placement`` holding ``geometries`` (plane coordinates).

    Consecutive line segments are tied by coincident constraints so that the
    polyline stays one chain when the designer edits it.
    """
    import Sketcher  # noqa: F401  (registers the sketch type in plain Python)
    sketch = doc.addObject("Sketcher::SketchObject", name)
    if label:
        sketch.Label = label
    sketch.Placement = placement
    fill_sketch(sketch, geometries, construction)
    return sketch


def fill_sketch(sketch, geometries, construction=False):
    """Add ``geometries`` to ``sketch``, consecutive line segments tied by coincidences."""
    import Sketcher
    first = sketch.GeometryCount
    sketch.addGeometry(list(geometries), bool(construction))
    constraints = []
    for i in range(len(geometries) - 1):
        g, h = geometries[i], geometries[i + 1]
        if isinstance(g, Part.LineSegment) and isinstance(h, Part.LineSegment):
            constraints.append(Sketcher.Constraint("Coincident", first + i, 2, first + i + 1, 1))
    if constraints:
        sketch.addConstraint(constraints)
