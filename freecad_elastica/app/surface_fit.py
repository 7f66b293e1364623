"""A face's sections fitted as one family (engine ``rationalize_sections``) -> Part geometry.

``fit_face`` cuts the face (surface_sections), runs the engine and returns a
:class:`SurfaceFit`: per section and piece a B-spline edge placed back on its
plane (the piece's exact elastica approximated in the plane's 2-D coordinates
within ``SPLINE_FRACTION`` of the tolerance, checked densely by
geometry_out, then moved by the plane's placement), and, when every section
has the same number of pieces, one lofted face per piece index through piece
i of every section in section order (``Part.makeLoft``, not ruled, not
closed: a smooth skin, the surface a blade i sweeps).

``loft_deviation``: how far the lofts are from the source face, measured
both ways on grids: points of every loft face to the source face, and points
of the source face between the first and the last plane (where the lofts
are) to the lofts; the larger of the two largest distances.
"""

import math

import numpy as np
import FreeCAD as App
import Part

from . import geometry_out, surface_sections
from .errors import FitInputError, with_defaults

CONTINUITIES = ("G0", "G1", "G2")
#: default options of a new surface feature (tolerance in mm)
#: (``spacing`` > 0 replaces ``count``: one plane every ``spacing`` mm, centred on the face)
DEFAULTS = {"count": 10, "samples": 200, "tolerance": 0.5, "continuity": "G1", "spacing": 0.0}
#: each piece's B-spline stays within this fraction of the tolerance from its elastica
SPLINE_FRACTION = 0.05
#: grid (per direction) of the loft deviation's sample points
LOFT_GRID = 9
SOURCE_GRID = 15


def options(**given):
    """Checked options: ``count``, ``samples``, ``tolerance``, ``continuity``, ``spacing``."""
    opts = with_defaults(DEFAULTS, given)
    if opts["continuity"] not in CONTINUITIES:
        raise FitInputError("continuity must be one of %s; got %r"
                            % (", ".join(CONTINUITIES), opts["continuity"]))
    try:
        tol = float(getattr(opts["tolerance"], "Value", opts["tolerance"]))
    except (TypeError, ValueError):
        tol = math.nan
    if not (math.isfinite(tol) and tol > 0):
        raise FitInputError("the tolerance must be a positive length (mm); got %r"
                            % (opts["tolerance"],))
    opts["tolerance"] = tol
    try:
        spacing = float(getattr(opts["spacing"], "Value", opts["spacing"]) or 0.0)
    except (TypeError, ValueError):
        spacing = math.nan
    if not (math.isfinite(spacing) and spacing >= 0):
        raise FitInputError("the spacing must be a length >= 0 (0: use the count); got %r"
                            % (opts["spacing"],))
    opts["spacing"] = spacing
    for key in ("count", "samples"):
        try:
            opts[key] = int(opts[key])
        except (TypeError, ValueError):
            raise FitInputError("%s must be an integer; got %r" % (key, opts[key])) from None
    return opts


def engine_request(sections, opts):
    """The engine call as plain data (app/engine_job.py runs it in another process)."""
    return {"call": "sections", "args": ([np.asarray(p, float) for p in sections.points2],
                                         opts["tolerance"]),
            "kwargs": {"continuity": opts["continuity"]}}


def run_engine(sections, opts, start=None):
    """``rationalize_sections`` of the 2-D sections, in this process; ``start``: the
    family's earlier result (same options and section count) to refit from."""
    from ..engine import rationalize_sections
    request = engine_request(sections, opts)
    return rationalize_sections(*request["args"], start=start, **request["kwargs"])


def _piece_function(elastica):
    def func(t):
        return np.asarray(elastica.points(np.asarray(t, dtype=float)), dtype=float).reshape(-1, 2)
    return func


class SurfaceFit:
    """The family ``result`` (engine SectionsResult) of ``sections`` (FaceSections)."""

    def __init__(self, face, sections, result, opts):
        self.face, self.sections, self.result, self.opts = face, sections, result, opts
        self.spline_tolerance = SPLINE_FRACTION * opts["tolerance"]
        self.edges = [[self._edge(j, seg.elastica) for seg in res.segments]
                      for j, res in enumerate(result.sections)]
        self.lofts = self._lofts() if result.pieces else []
        self._loft_deviation = None

    def _edge(self, j, elastica):
        curve, _ = geometry_out.approximate_function(_piece_function(elastica),
                                                     self.spline_tolerance)
        curve.transform(self.sections.placement(j).toMatrix())
        return curve.toShape()

    def _lofts(self):
        faces = []
        for i in range(self.result.pieces):
            wires = [Part.Wire([edges[i]]) for edges in self.edges]
            loft = Part.makeLoft(wires, False, False)
            if loft.isNull() or not loft.Faces:
                raise FitInputError("the loft through piece %d of every section failed" % i)
            faces += loft.Faces
        return faces

    def shape(self):
        """Compound: every section's piece edges, then the loft faces."""
        return Part.Compound([e for edges in self.edges for e in edges] + list(self.lofts))

    def loft_deviation(self):
        """Largest distance between the lofts and the source face, both ways (module doc)."""
        if self._loft_deviation is None:
            self._loft_deviation = self._measure() if self.lofts else 0.0
        return self._loft_deviation

    def _measure(self):
        worst = 0.0
        for loft in self.lofts:
            for p in _grid(loft, LOFT_GRID):
                worst = max(worst, self.face.distToShape(Part.Vertex(App.Vector(*p)))[0])
        skin = Part.Compound(self.lofts)
        n, offsets = self.sections.normal, self.sections.offsets
        for p in _grid(self.face, SOURCE_GRID):
            if offsets[0] <= float(np.dot(p, n)) <= offsets[-1]:
                worst = max(worst, skin.distToShape(Part.Vertex(App.Vector(*p)))[0])
        return float(worst)

    def summary(self):
        r = self.result
        text = r.message
        if self.lofts:
            text += "; lofts within %.3g of the face" % self.loft_deviation()
        else:
            text += "; no lofts (the sections' piece counts differ)"
        if self.sections.warnings:
            text += "; " + "; ".join(self.sections.warnings)
        return text

    def values(self):
        """The feature's result properties."""
        r = self.result
        return {"Pieces": int(r.pieces or 0), "SectionCount": len(r.sections),
                "MaxDistance": float(r.max_distance), "LoftDeviation": self.loft_deviation(),
                "Converged": bool(r.converged), "Table": r.table.to_csv(),
                "Status": ("ok: " if r.converged else "not converged: ") + self.summary()}


def _grid(face, m):
    """(m·m, 3) points of ``face`` on a uv grid (points outside a trimmed face left out)."""
    u0, u1, v0, v1 = face.ParameterRange
    out = []
    for a in np.linspace(u0, u1, m):
        for b in np.linspace(v0, v1, m):
            if face.isPartOfDomain(float(a), float(b)):
                out.append(tuple(face.valueAt(float(a), float(b))))
    return np.array(out, dtype=float).reshape(-1, 3)


def cut(face, normal, opts):
    """The face's sections for ``opts`` (by count, or by spacing when it is > 0)."""
    return surface_sections.cut(face, normal, count=opts["count"], samples=opts["samples"],
                                spacing=opts["spacing"] or None)


def fit_face(face, normal, opts, result=None):
    """Cut ``face``, fit its sections (or take ``result``, a SectionsResult of these very
    sections) and return the SurfaceFit; no document change."""
    sections = cut(face, normal, opts)
    if result is None:
        result = run_engine(sections, opts)
    return SurfaceFit(face, sections, result, opts)
