"""Piecewise fit: options, the engine call, one B-spline per piece, join constraints.

Each piece's B-spline interpolates dense points of its elastica with the
piece's end tangents imposed, so its ends are the engine's join points and
its end directions the engine's join tangents (one shared point and, for G1
and G2, one shared direction per join).  The deviation from each elastica is
measured densely, not assumed.  ``model="discrete"`` pieces (polylines of
discrete elastica) are written by :mod:`.piecewise_discrete`: a cubic
through each piece's vertices, the engine's vertex tangents at G1 joins.
"""

import math

import numpy as np
import FreeCAD as App
import Part

from .. import engine
from . import geometry_out, piecewise_discrete
from .errors import FitInputError, with_defaults

CONTINUITIES = ("G0", "G1", "G2")
MODELS = ("continuous", "discrete")

#: default option values of the piecewise fit
DEFAULTS = {
    "tolerance": 0.05,          # mm, the chain against the input samples
    "continuity": "G1",
    "model": "continuous",      # or "discrete": Graiff Zurita-Kajiwara pieces (G0, G1 only)
    "samples": 200,
    "hold_ends": True,
    "no_inflection": False,
    "max_curvature": 0.0,       # 1/mm, 0 = no limit
    "max_length": 0.0,          # mm, 0 = no limit
    "max_segments": 50,
    "spline_tolerance": 1e-3,   # mm, each B-spline against its elastica
    "construction": False,
}

#: interpolation points tried per piece, and checks per interval
SPLINE_POINTS = (9, 17, 33, 65, 129, 257, 513)
CHECKS = 8


def options(**given):
    """Defaults updated by ``given``; FitInputError for unknown keys or bad values."""
    opts = with_defaults(DEFAULTS, given)
    if opts["continuity"] not in CONTINUITIES:
        raise FitInputError("continuity must be one of %s; got %r"
                            % (CONTINUITIES, opts["continuity"]))
    if opts["model"] not in MODELS:
        raise FitInputError("model must be one of %s; got %r" % (MODELS, opts["model"]))
    if opts["model"] == "discrete" and opts["continuity"] == "G2":
        # said before any sampling or fitting; the engine refuses it too (discrete_chain)
        raise FitInputError("continuity G2 is not available with the discrete model: a "
                            "polyline has no curvature at a join vertex; use G1 or G0")
    for key in ("tolerance", "spline_tolerance"):
        v = float(opts[key])
        if not (math.isfinite(v) and v > 0):
            raise FitInputError("%s must be a positive length in mm; got %r" % (key, opts[key]))
        opts[key] = v
    for key in ("max_curvature", "max_length"):
        v = float(opts[key] or 0.0)
        if not (math.isfinite(v) and v >= 0):
            raise FitInputError("%s must be positive, or 0 for no limit; got %r" % (key, opts[key]))
        opts[key] = v
    for key in ("samples", "max_segments"):
        opts[key] = int(opts[key])
    if opts["max_segments"] < 1:
        raise FitInputError("max_segments must be at least 1")
    for key in ("hold_ends", "no_inflection", "construction"):
        opts[key] = bool(opts[key])
    return opts


def _fit_piecewise():
    func = getattr(engine, "fit_piecewise", None)
    if not callable(func):  # the package does not export it (yet)
        from ..engine.piecewise import fit_piecewise as func
    return func


def engine_request(points, opts, closed, start=None):
    """The engine call for (n, 2) ``points`` with ``opts``, as plain data:
    ``{"call": "piecewise", "args": ..., "kwargs": ...}`` (app/engine_job.py runs it
    in another process)."""
    import inspect
    kwargs = dict(continuity=opts["continuity"], closed=closed, hold_ends=opts["hold_ends"],
                  no_inflection=opts["no_inflection"], max_curvature=opts["max_curvature"] or None,
                  max_length=opts["max_length"] or None, max_segments=opts["max_segments"])
    if "compare_bisection" in inspect.signature(_fit_piecewise()).parameters:
        kwargs["compare_bisection"] = False  # §5's bisection is for the bench, not for users
    if opts["model"] != "continuous":  # only then, so an engine without ``model`` still runs
        kwargs["model"] = opts["model"]
    if start is not None and "start" in inspect.signature(_fit_piecewise()).parameters:
        kwargs["start"] = list(start)  # the earlier chain: refitted at once after a small edit
    return {"call": "piecewise", "args": (np.asarray(points, float), opts["tolerance"]),
            "kwargs": kwargs}


def run_engine(points, opts, closed, start=None):
    """The engine's piecewise fit of (n, 2) ``points`` with ``opts``, in this process
    (``start``: the pieces of an earlier fit of this curve, see :func:`engine_request`)."""
    request = engine_request(points, opts, closed, start)
    return _fit_piecewise()(*request["args"], **request["kwargs"])


def _vec(p):
    return App.Vector(float(p[0]), float(p[1]), 0.0)


def _unit(angle):
    return np.array([math.cos(angle), math.sin(angle)])


def _angle(el, t):
    """Tangent angle at one ``t`` as a float (the engine may return a 1-element array)."""
    return float(np.asarray(el.tangent_angle(float(t)), dtype=float).reshape(-1)[0])


def _mean_direction(a, b):
    d = _unit(a) + _unit(b)
    n = float(np.hypot(*d))
    return d / n if n > 1e-12 else _unit(b)


def join_frames(pieces, closed, continuity):
    """Per piece (start point, start direction, end point, end direction).

    At a join both pieces get the later piece's start point; for G1/G2 both
    get the mean of their two tangents (they agree to round-off).
    """
    m = len(pieces)
    ends = []
    for el in pieces:
        p0, p1 = np.asarray(el.points(np.array([0.0, 1.0])), float)
        a0, a1 = _angle(el, 0.0), _angle(el, 1.0)
        ends.append([p0, _unit(a0), p1, _unit(a1)])
    for i in range(m if closed else m - 1):
        j = (i + 1) % m
        ends[i][2] = ends[j][0]
        if continuity != "G0":
            d = _mean_direction(_angle(pieces[i], 1.0), _angle(pieces[j], 0.0))
            ends[i][3] = d
            ends[j][1] = d
    return ends


def piece_bspline(elastica, frame, tolerance):
    """(B-spline on [0, 1], deviation) through the elastica, ends and end tangents exact."""
    p0, d0, p1, d1 = frame
    length = float(elastica.length)
    deviation = float("inf")
    for n in SPLINE_POINTS:
        t = np.linspace(0.0, 1.0, n)
        pts = np.asarray(elastica.points(t), float)
        pts[0], pts[-1] = p0, p1
        curve = Part.BSplineCurve()
        curve.interpolate(Points=[_vec(p) for p in pts], Parameters=[float(u) for u in t],
                          InitialTangent=_vec(d0 * length), FinalTangent=_vec(d1 * length),
                          Scale=False)  # tangents as given: d(point)/dt = length x direction
        check = np.linspace(0.0, 1.0, CHECKS * (n - 1) + 1)
        deviation = geometry_out.parametric_deviation(
            curve, lambda u: np.asarray(elastica.points(u), float), check)
        if deviation <= tolerance:
            return curve, deviation
    raise FitInputError("could not write a piece as a B-spline within %.3g mm of its elastica "
                        "(best %.3g mm); use a larger spline tolerance" % (tolerance, deviation))


class PlanarPiecewise:
    """A piecewise fit in the curve's plane: the engine result and its B-splines.

    ``result`` the engine's PiecewiseResult (plane coordinates, mm),
    ``bsplines`` one Part B-spline per piece (plane coordinates, z = 0),
    ``deviations`` their distance bounds from the pieces (for discrete
    pieces: from each piece's polyline), ``placement`` plane -> global,
    ``closed``, ``options``, ``discrete``.
    """

    def __init__(self, curve, result, opts):
        self.sampled = curve
        self.result = result
        self.options = opts
        self.placement = curve.placement
        self.closed = bool(result.closed)
        self.discrete = piecewise_discrete.is_discrete(result)
        if self.discrete:
            self.frames = piecewise_discrete.join_frames(result.segments, self.closed,
                                                         result.continuity)
            made = [piecewise_discrete.piece_bspline(seg.points, fr)
                    for seg, fr in zip(result.segments, self.frames)]
        else:
            pieces = [seg.elastica for seg in result.segments]
            self.frames = join_frames(pieces, self.closed, result.continuity)
            made = [piece_bspline(el, fr, opts["spline_tolerance"])
                    for el, fr in zip(pieces, self.frames)]
        self.bsplines = [c for c, _ in made]
        self.deviations = [d for _, d in made]

    @property
    def pieces(self):
        return [seg.elastica for seg in self.result.segments]

    def lengths(self):
        """Each piece's length (mm): the elastica's, or a discrete piece's polyline."""
        if self.discrete:
            return [piecewise_discrete.polyline_length(piecewise_discrete.vertices(seg))
                    for seg in self.result.segments]
        return [float(el.length) for el in self.pieces]

    def joins(self):
        """(piece, next piece) index pairs of every join, the closing one included."""
        m = len(self.bsplines)
        return [(i, (i + 1) % m) for i in range(m if self.closed else m - 1)]

    def constraints(self, first):
        """Sketcher constraints tying the pieces written from geometry index ``first``.

        G0: a coincident constraint per join.  G1, G2: Sketcher's endpoint-to-
        endpoint tangent constraint, which makes the two ends coincident *and*
        tangent (an extra coincident constraint would be redundant and the
        sketch solver would report it).  Sketcher has no curvature constraint.
        """
        import Sketcher
        kind = "Coincident" if self.result.continuity == "G0" else "Tangent"
        return [Sketcher.Constraint(kind, first + i, 2, first + j, 1) for i, j in self.joins()]

    def global_shape(self):
        """The pieces as one wire (global coordinates)."""
        edges = [c.toShape() for c in self.bsplines]
        try:
            shape = Part.Wire(edges)
        except Part.OCCError:
            shape = Part.Compound(edges)
        shape.Placement = self.placement
        return shape

    def summary(self):
        r = self.result
        return ("%d %selastica piece%s (%s%s), max deviation %.3g mm (tolerance %g)%s"
                % (len(r.segments), "discrete " if self.discrete else "",
                   "" if len(r.segments) == 1 else "s", r.continuity,
                   ", closed" if self.closed else "", r.max_distance, self.options["tolerance"],
                   "" if r.converged else "; not converged: " + r.message))


def _finite_or_none(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite_or_none(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite_or_none(v) for v in value]
    return value


def table_json(table, indent=2):
    """The segment table as strict JSON: a circular arc's k = inf is written as null
    (the table's own to_json refuses non-finite numbers)."""
    import json
    return json.dumps(_finite_or_none(table.to_dict()), indent=indent, allow_nan=False)


def fit_planar(curve, opts, start=None):
    """Fit ``curve`` (piecewise_input.planar_curve) with ``opts`` (from :func:`options`);
    ``start``: the pieces of an earlier fit of the same curve before a small edit."""
    result = run_engine(curve.points, opts, curve.closed, start)
    return PlanarPiecewise(curve, result, opts)


def write_sketch(doc, fit, name="ElasticaPiecewise", label=None):
    """A new sketch holding one B-spline per piece and the join constraints."""
    import Sketcher  # noqa: F401  (registers the sketch type in plain Python)
    sketch = doc.addObject("Sketcher::SketchObject", name)
    if label:
        sketch.Label = label
    sketch.Placement = fit.placement
    fill_sketch(sketch, fit)
    return sketch


def fill_sketch(sketch, fit):
    """Add the pieces' B-splines and the join constraints to ``sketch``."""
    first = sketch.GeometryCount
    sketch.addGeometry(list(fit.bsplines), bool(fit.options["construction"]))
    constraints = fit.constraints(first)
    if constraints:
        sketch.addConstraint(constraints)
