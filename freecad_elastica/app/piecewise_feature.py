"""The parametric ``ElasticaPiecewise`` feature (a Part::FeaturePython proxy).

Keep this module's path and the class name ``ElasticaPiecewise``: saved
documents name them.  All state lives in properties: the pieces' seven
parameters (``PiecesData``, JSON) and a digest of what they were fitted
from (``InputsKey``).  A recompute runs the engine only when the source's
samples, its plane or an option changed, so a reopened document rebuilds
its shape from the stored pieces without fitting again.
"""

import hashlib
import json

import numpy as np
import FreeCAD as App
import Part

from . import piecewise_fit, piecewise_input
from .errors import FitInputError
from .feature_properties import add_missing_properties

#: (type, name, tooltip, option) of the inputs; option None = not an option
INPUTS = (
    ("App::PropertyLinkSub", "Source", "Sketch or shape to fit, with the edges used "
     "(none = every edge of a sketch); an open chain or a closed loop", None),
    ("App::PropertyFloat", "Tolerance", "Largest distance (mm) of the chain from the source",
     "tolerance"),
    ("App::PropertyEnumeration", "Continuity", "G0 shared points, G1 and tangents, "
     "G2 and curvature", "continuity"),
    ("App::PropertyInteger", "Samples", "Points sampled by arc length along the source", "samples"),
    ("App::PropertyBool", "HoldEnds", "An open chain keeps the source's end points and tangents",
     "hold_ends"),
    ("App::PropertyBool", "NoInflection", "Blade limit: no piece may change its bending side",
     "no_inflection"),
    ("App::PropertyFloat", "MaxCurvature", "Blade limit: largest |curvature| (1/mm), 0 = none",
     "max_curvature"),
    ("App::PropertyFloat", "MaxLength", "Blade limit: longest piece (mm), 0 = none", "max_length"),
    ("App::PropertyInteger", "MaxSegments", "Most pieces the fit may use", "max_segments"),
    ("App::PropertyFloat", "SplineTolerance",
     "Largest distance (mm) of each B-spline from its exact elastica", "spline_tolerance"),
)
RESULTS = (
    ("App::PropertyInteger", "Pieces", "Number of elastica pieces"),
    ("App::PropertyBool", "Closed", "The source is a closed loop"),
    ("App::PropertyFloat", "MaxDistance", "Largest distance (mm) of a piece from the source"),
    ("App::PropertyFloat", "Deviation", "Largest distance (mm) of a B-spline from its piece"),
    ("App::PropertyBool", "Converged", "Every piece meets the tolerance and the limits"),
    ("App::PropertyString", "Status", "ok, or why the last fit failed"),
    ("App::PropertyString", "SegmentTable", "The segment table for fabrication (JSON)"),
    ("App::PropertyString", "PiecesData", "The pieces' parameters (JSON; rebuilt on reopen)"),
    ("App::PropertyString", "InputsKey", "Digest of the samples and options of the last fit"),
)
OPTION_OF = {name: opt for _, name, _, opt in INPUTS if opt}


def ensure_properties(obj):
    """Add missing properties only, so older documents gain new ones."""
    add_missing_properties(obj, INPUTS, RESULTS, piecewise_fit.DEFAULTS, {
        "Continuity": (piecewise_fit.CONTINUITIES, "continuity")})
    for name in ("PiecesData", "InputsKey"):
        obj.setEditorMode(name, 2)  # hidden: the proxy's memory


def options_of(obj, **extra):
    given = {opt: getattr(obj, prop) for prop, opt in OPTION_OF.items()}
    given.update(extra)
    return piecewise_fit.options(**given)


def set_options(obj, opts):
    for prop, opt in OPTION_OF.items():
        if opt in opts and getattr(obj, prop) != opts[opt]:
            setattr(obj, prop, opts[opt])


def inputs_key(curve, opts):
    """A digest of everything a fit depends on."""
    h = hashlib.sha1()
    h.update(np.round(np.asarray(curve.points, float), 10).tobytes())
    h.update(repr(sorted((k, v) for k, v in opts.items() if k != "construction")).encode())
    h.update(repr([round(v, 12) for v in curve.placement.toMatrix().A]).encode())
    h.update(b"closed" if curve.closed else b"open")
    return h.hexdigest()


class _StoredResult:
    """Enough of a PiecewiseResult, rebuilt from ``PiecesData`` after reopening."""

    def __init__(self, data):
        from ..engine import Elastica
        self.segments = [_StoredSegment(Elastica.from_dict(d)) for d in data["pieces"]]
        self.closed = bool(data["closed"])
        self.continuity = data["continuity"]
        self.max_distance = float(data["max_distance"])
        self.converged = bool(data["converged"])
        self.message = data["message"]


class _StoredSegment:
    def __init__(self, elastica):
        self.elastica = elastica


def pieces_data(fit):
    r = fit.result
    return json.dumps({"pieces": [seg.elastica.to_dict() for seg in r.segments],
                       "closed": bool(r.closed), "continuity": r.continuity,
                       "max_distance": float(r.max_distance), "converged": bool(r.converged),
                       "message": str(r.message)})


class ElasticaPiecewise:
    """Proxy: fits the linked source piecewise on every recompute that needs it."""

    def __init__(self, obj):
        obj.Proxy = self
        ensure_properties(obj)
        self.fit = None

    def onDocumentRestored(self, obj):
        ensure_properties(obj)
        self.fit = None

    def execute(self, obj):
        try:
            link = obj.Source
            if not link or link[0] is None:
                raise FitInputError("%s has no source: link a sketch or edges" % obj.Label)
            opts = options_of(obj)
            curve = piecewise_input.planar_curve(link[0], tuple(link[1] or ()), opts["samples"])
            key = inputs_key(curve, opts)
            if self.fit is not None and getattr(self.fit, "key", None) == key:
                fit = self.fit
            elif obj.InputsKey == key and obj.PiecesData:
                fit = piecewise_fit.PlanarPiecewise(curve, _StoredResult(json.loads(obj.PiecesData)),
                                                    opts)
                fit.table_json = obj.SegmentTable
            else:
                fit = piecewise_fit.fit_planar(curve, opts)
                fit.table_json = piecewise_fit.table_json(fit.result.table)
            fit.key = key
        except ValueError as exc:  # FitInputError and the engine's ElasticaError
            self.fail(obj, str(exc))
            return
        self.fit = fit
        obj.Shape = fit.global_shape()
        obj.Placement = fit.placement
        r = fit.result
        values = {"Pieces": len(r.segments), "Closed": bool(r.closed),
                  "MaxDistance": float(r.max_distance), "Deviation": float(max(fit.deviations)),
                  "Converged": bool(r.converged), "SegmentTable": fit.table_json,
                  "PiecesData": pieces_data(fit), "InputsKey": fit.key,
                  "Status": "ok: " + fit.summary()}
        for name, value in values.items():
            if getattr(obj, name) != value:
                setattr(obj, name, value)

    def fail(self, obj, message):
        self.fit = None
        obj.Shape = Part.Shape()
        for name, value in (("Pieces", 0), ("MaxDistance", 0.0), ("Deviation", 0.0),
                            ("Converged", False), ("SegmentTable", ""), ("PiecesData", ""),
                            ("InputsKey", ""), ("Status", "failed: " + message)):
            if getattr(obj, name) != value:
                setattr(obj, name, value)
        App.Console.PrintError("%s: %s\n" % (obj.Label, message))

    # state lives in properties (both spellings, 0.20 and 1.0)
    def __getstate__(self):
        return None

    def __setstate__(self, state):
        self.fit = None

    def dumps(self):
        return None

    def loads(self, state):
        self.__setstate__(state)
