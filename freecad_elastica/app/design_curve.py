"""Elastica Between Ends: options, the engine's ``design`` call, Part geometry.

The designed curve is the engine's polyline of N + 1 equal links from the
start to the end; the smooth B-spline through its vertices has the end
directions imposed, so both forms leave the start and enter the end along
the given directions.
"""

import math

import numpy as np
import FreeCAD as App
import Part

from . import design_ends, geometry_out
from .errors import FitInputError, with_defaults

KINDS = ("classical", "similarity", "turn_limited", "similarity_turn_limited",
         "min_variation", "similarity_min_variation")
OUTPUTS = ("both", "polyline", "bspline")

#: defaults; beta < 0, K = 0 and m = 0 mean "the engine's default for the kind"
DEFAULTS = {
    "kind": "classical",
    "N": 24,
    "alpha": 1.0,
    "beta": -1.0,
    "K": 0.0,
    "m": 0,
    "start_angle": None,   # degrees in the plane; None = continue the picked edge
    "end_angle": None,
    "output": "both",
    "construction": False,
}


def options(**given):
    """Defaults updated by ``given``; FitInputError for unknown keys or bad values."""
    opts = with_defaults(DEFAULTS, given)
    if opts["kind"] not in KINDS:
        raise FitInputError("kind must be one of %s; got %r" % (", ".join(KINDS), opts["kind"]))
    if opts["output"] not in OUTPUTS:
        raise FitInputError("output must be one of %s; got %r" % (OUTPUTS, opts["output"]))
    opts["N"], opts["m"] = int(opts["N"]), int(opts["m"])
    for key in ("alpha", "beta", "K"):
        opts[key] = float(opts[key])
        if not math.isfinite(opts[key]):
            raise FitInputError("%s must be finite" % key)
    for key in ("start_angle", "end_angle"):
        if opts[key] is not None:
            opts[key] = float(opts[key])
    opts["construction"] = bool(opts["construction"])
    return opts


def run_engine(start, a0, end, a1, opts):
    """The engine's design between the end conditions (plane coordinates)."""
    from ..engine import design
    return design(start, a0, end, a1, opts["N"], kind=opts["kind"], alpha=opts["alpha"],
                  beta=None if opts["beta"] < 0 else opts["beta"],
                  K=opts["K"] or None, m=opts["m"] or None)


def _vec(p):
    return App.Vector(float(p[0]), float(p[1]), 0.0)


def smooth_bspline(points, a0, a1):
    """Cubic B-spline through ``points`` leaving along ``a0`` and arriving along ``a1``."""
    _, s = geometry_out.polyline_function(points)
    length = float(np.hypot(*np.diff(points, axis=0).T).sum())
    curve = Part.BSplineCurve()
    curve.interpolate(Points=[_vec(p) for p in points], Parameters=[float(u) for u in s],
                      InitialTangent=_vec((math.cos(a0) * length, math.sin(a0) * length)),
                      FinalTangent=_vec((math.cos(a1) * length, math.sin(a1) * length)),
                      Scale=False)
    return curve


class PlanarDesign:
    """A designed curve in its plane: ``result`` (the engine's DesignResult),
    ``placement``, ``start``/``end`` (plane points), ``angles`` (a0, a1),
    ``ends`` (the picks), ``bspline`` and ``options``."""

    def __init__(self, ends, placement, conditions, result, opts):
        self.ends = ends
        self.placement = placement
        self.start, self.a0, self.end, self.a1 = conditions
        self.result = result
        self.options = opts
        self.bspline = smooth_bspline(result.points, self.a0, self.a1)

    def local_geometries(self):
        out = []
        if self.options["output"] in ("both", "polyline"):
            out.extend(geometry_out.polyline_segments(self.result.points))
        if self.options["output"] in ("both", "bspline"):
            out.append(self.bspline)
        return out

    def global_shape(self):
        edges = [g.toShape() for g in self.local_geometries()]
        shape = edges[0] if len(edges) == 1 else Part.Compound(
            [Part.Wire(edges[:-1]), edges[-1]] if self.options["output"] == "both" else
            [Part.Wire(edges)])
        shape.Placement = self.placement
        return shape

    def values(self):
        r = self.result
        return {"Energy": float(r.energy), "LinkLength": float(r.link_length),
                "Length": float(r.length), "Converged": bool(r.converged),
                "Message": str(r.message), "ResidualNorm": float(r.residual_norm)}

    def summary(self):
        r = self.result
        return ("%s design, N = %d: %d links of %.4g mm, energy %.6g%s"
                % (r.kind, r.N, r.N + 1, r.link_length, r.energy,
                   "" if r.converged else "; not converged: " + r.message))


def design_planar(first, second, opts):
    """Design between picks ``first`` and ``second`` ((object, subname) each); no document change."""
    ends = design_ends.pick_ends(first, second, (opts["start_angle"] is not None,
                                                 opts["end_angle"] is not None))
    placement = design_ends.plane_of(ends)
    conditions = design_ends.end_conditions(ends, placement, opts["start_angle"], opts["end_angle"])
    start, a0, end, a1 = conditions
    result = run_engine(start, a0, end, a1, opts)
    return PlanarDesign(ends, placement, conditions, result, opts)
