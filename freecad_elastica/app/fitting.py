"""Options, the engine call, and the fit's results as plain numbers.

The one place where FreeCAD-side options become engine arguments, so the
console API, the feature and the task panel cannot drift apart.
"""

import math

import numpy as np

from .. import engine
from . import geometry_out
from .errors import FitInputError, with_defaults

MODELS = ("continuous", "discrete")
OUTPUTS = ("bspline", "polyline", "both")

#: default option values; every caller starts from these
DEFAULTS = {
    "model": "continuous",
    "samples": 100,
    "tolerance": 1e-3,
    "fix_endpoints": False,
    "fix_tangents": False,
    "segments": 0,        # discrete model: number of segments N, 0 = the engine's choice
    "max_iter": 0,        # 0 = the engine's default
    "output": "bspline",
    "construction": False,
}

#: ``k`` stored for a circular arc (k = inf), since float properties never hold inf
ARC_K = -1.0


def options(**given):
    """Defaults updated by ``given``; FitInputError for unknown keys or bad values."""
    opts = with_defaults(DEFAULTS, given)
    if opts["model"] not in MODELS:
        raise FitInputError("model must be one of %s; got %r" % (MODELS, opts["model"]))
    if opts["output"] not in OUTPUTS:
        raise FitInputError("output must be one of %s; got %r" % (OUTPUTS, opts["output"]))
    tol = float(opts["tolerance"])
    if not (math.isfinite(tol) and tol > 0):
        raise FitInputError("tolerance must be a positive length in mm; got %r" % opts["tolerance"])
    opts["tolerance"] = tol
    for key in ("samples", "segments", "max_iter"):
        opts[key] = int(opts[key])
        if opts[key] < 0:
            raise FitInputError("%s must not be negative" % key)
    for key in ("fix_endpoints", "fix_tangents", "construction"):
        opts[key] = bool(opts[key])
    return opts


def _engine_function(name, module):
    """engine.<name>, or the submodule's while the package does not export it yet."""
    func = getattr(engine, name, None)
    if not callable(func):  # absent, or the submodule of the same name
        import importlib
        func = getattr(importlib.import_module(module, __package__), name)
    return func


def run_engine(points, opts):
    """Call the engine's fit for ``opts['model']`` on (n, 2) ``points``."""
    kw = {"fix_endpoints": opts["fix_endpoints"], "fix_tangents": opts["fix_tangents"]}
    if opts["model"] == "discrete":
        fit_discrete = _engine_function("fit_discrete", "..engine.discrete.fit")
        return fit_discrete(points, opts["segments"] or None, **kw)
    fit = _engine_function("fit", "..engine.fit")
    return fit(points, max_iter=opts["max_iter"] or None, **kw)


class PlanarFit:
    """A fit in the curve's plane: the engine result and its Part geometry.

    ``result`` is the engine's FitResult (plane coordinates, mm),
    ``bspline`` the B-spline within ``tolerance`` of the fitted curve in plane
    coordinates (z = 0) and ``deviation`` the distance bound achieved,
    ``placement`` maps the plane to global coordinates.
    """

    def __init__(self, curve, result, bspline, deviation, opts):
        self.sampled = curve
        self.result = result
        self.bspline = bspline
        self.deviation = deviation
        self.options = opts
        self.placement = curve.placement

    def local_geometries(self):
        """Part geometries for the output sketch (plane coordinates)."""
        out = []
        if self.options["output"] in ("bspline", "both"):
            out.append(self.bspline)
        if self.options["output"] in ("polyline", "both"):
            out.extend(geometry_out.polyline_segments(polyline_of(self.result)))
        return out

    def global_curve(self):
        """The B-spline moved into global coordinates (a copy)."""
        curve = self.bspline.copy()
        curve.transform(self.placement.toMatrix())
        return curve

    @property
    def curve(self):
        """The fitted B-spline in global coordinates."""
        return self.global_curve()

    def __iter__(self):
        # ``result, curve = fit_edge(edge)`` unpacks the two things asked for most
        return iter((self.result, self.global_curve()))

    def values(self):
        """The result as the numbers the ElasticaFit feature stores."""
        return result_values(self.result, self.deviation)


def polyline_of(result):
    """The fitted polyline: the discrete curve's vertices, or the fit's samples."""
    return np.asarray(result.points, dtype=float)


def fit_planar(curve, opts):
    """Fit ``curve`` (edges_in.PlanarCurve) with ``opts`` (from :func:`options`)."""
    result = run_engine(curve.points, opts)
    bspline, deviation = geometry_out.fitted_bspline(result, opts["tolerance"])
    return PlanarFit(curve, result, bspline, deviation, opts)


def _finite(value, fallback=0.0):
    value = float(value)
    return value if math.isfinite(value) else fallback


#: total turning (rad) below which a fitted elastica is reported as the straight line it is
LINE_TURN = 1e-9


def is_straight(el):
    """True for an elastica whose whole turning is below LINE_TURN.

    The samples of a sketch line can lie off it by round-off (1e-16 mm under
    OCCT 7.8, FreeCAD 1.0); then the fit may end at k = 3.9e-16 rather than at
    the exact line k = 0, and would be reported as an "elastica".  Curvature
    times length is scale-free, so one relative epsilon serves every size.
    """
    try:
        length = float(el.length)
        bend = float(np.max(np.abs(np.asarray(el.curvature(np.linspace(0.0, 1.0, 65)), float))))
    except (AttributeError, TypeError, ValueError, ArithmeticError):
        return False
    return math.isfinite(bend) and bend * length <= LINE_TURN


def result_values(result, deviation):
    """Dict of plain finite numbers: the seven parameters, length, residuals, ...

    Conventions: a circular arc (``k`` = inf) is stored with ``k`` = ARC_K and
    ``Kind`` = "arc".  A continuous fit fills k, s0, ell, S, phi, x0, y0 and
    leaves h, z, q at 0; a discrete fit (Kind "discrete") fills its own seven
    x0, y0, h, phi, z, q, k and leaves s0, ell, S at 0.  R1-R3 are the
    initializer's residuals, R4 that of the fitted curve.
    """
    el = result.elastica
    kind = str(getattr(el, "kind", "elastica"))
    k = getattr(el, "k", 0.0)
    k = ARC_K if (k is not None and math.isinf(float(k))) else _finite(k or 0.0)
    if kind == "elastica" and is_straight(el):
        kind, k = "line", 0.0  # k = 0 is the line; round-off left it a hair above
    res = getattr(result, "residuals", None) or {}
    length = getattr(el, "length", 0.0)  # the fitted curve's, not the input's
    if callable(length):  # the discrete model's length(N)
        length = length(len(result.points))
    vals = {
        "Kind": kind, "k": k,
        "Length": _finite(length),
        "Deviation": _finite(deviation),
        "FitDistance": _finite(getattr(result, "max_distance", 0.0)),
        "Iterations": int(getattr(result, "iterations", 0) or 0),
        "Converged": bool(getattr(result, "converged", False)),
        "Message": str(getattr(result, "message", "")),
    }
    for name in ("s0", "ell", "S", "phi", "x0", "y0", "h", "z", "q"):
        vals[name] = _finite(getattr(el, name, 0.0) or 0.0)
    for name in ("R1", "R2", "R3"):
        vals[name] = _finite(res.get(name, 0.0) or 0.0)
    vals["R4"] = _finite(getattr(result, "R4", res.get("R4", 0.0)) or 0.0)
    return vals
