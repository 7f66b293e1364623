"""The parametric ``ElasticaFit`` feature (a Part::FeaturePython proxy).

Keep this module's path and the class name ``ElasticaFit``: saved documents
name them.  All state lives in properties, so a reopened document needs
nothing from the proxy; the last fit is also kept in memory (``self.fit``) for
the curvature comb, and rebuilt on the next recompute.

Result conventions: values are in the source's plane coordinates (the
sketch's own coordinates for a sketch), mm and radians.  A continuous fit
fills k, s0, ell, S, phi, x0, y0; a discrete one (Kind "discrete") fills
x0, y0, h, phi, z, q, k; the others are 0.  ``k`` = -1 marks a
circular arc (k = inf, ``Kind`` = "arc"); after a failed fit ``Kind`` is
"failed", ``Status`` holds the reason, the numbers are 0 and the Shape is
empty — never inf or NaN — and ``execute`` raises, so that FreeCAD marks the
object Invalid (the tree's error mark) with the reason as its status.

``Mode`` "piecewise" fits a chain of elastica instead (issue 5: open chains
and closed loops, G0/G1/G2 joins, blade limits): the Shape is one wire of
B-splines, one per piece, ``Kind`` is "piecewise", the seven single-fit
parameters are 0 and the piecewise results (``Pieces``, ``MaxDistance``,
``SegmentTable``, ...) are filled; in single mode those are cleared.  The
recompute is the one ``ElasticaPiecewise`` runs (piecewise_mode).  ``Model``
serves both modes: piecewise "discrete" fits a chain of discrete elastica
(G0 or G1; G2 fails with the reason in Status), each piece's B-spline
interpolating its vertices (piecewise_discrete).
"""

import Part

from . import edges_in, fitting, piecewise_fit, piecewise_mode, property_layout, sketch_follow
from .errors import RecomputeError, StatelessProxy

MODES = ("single", "piecewise")

#: (type, name, group, tooltip) of the inputs
INPUTS = (
    ("App::PropertyLinkSub", "Source", "Fit",
     "Sketch or shape to fit, with the edges used (none = every edge of a sketch)"),
    ("App::PropertyEnumeration", "Mode", "Fit",
     "single: one elastica; piecewise: a chain of elastica joined G0/G1/G2 within "
     "FitTolerance (open chains and closed loops)"),
    ("App::PropertyEnumeration", "Model", "Fit",
     "continuous elastica (Brander et al.) or discrete elastica (Graiff Zurita-Kajiwara)"),
    ("App::PropertyBool", "FixEndpoints", "Fit", "The elastica passes through the source's end points"),
    ("App::PropertyBool", "FixTangents", "Fit", "The elastica keeps the source's end tangent directions"),
    ("App::PropertyInteger", "Samples", "Fit", "Points sampled by arc length along the source"),
    ("App::PropertyInteger", "Segments", "Fit", "Discrete model: number of segments (0 = automatic)"),
    ("App::PropertyInteger", "MaxIterations", "Fit", "Iteration limit of the optimiser (0 = default)"),
    ("App::PropertyLength", "Tolerance", "Fit",
     "Largest distance of the B-spline Shape (of each piece) from the exact elastica"),
)
#: the piecewise mode's inputs (Samples and Tolerance are shared with the single mode)
PIECEWISE = piecewise_mode.PiecewiseProperties((
    ("App::PropertyLength", "FitTolerance",
     "Piecewise: largest distance of the chain from the source", "tolerance"),
    ("App::PropertyEnumeration", "Continuity",
     "Piecewise: G0 shared points, G1 and tangents, G2 and curvature", "continuity"),
    ("App::PropertyBool", "HoldEnds",
     "Piecewise: an open chain keeps the source's end points and tangents", "hold_ends"),
    ("App::PropertyBool", "NoInflection",
     "Piecewise blade limit: no piece may change its bending side", "no_inflection"),
    ("App::PropertyFloat", "MaxCurvature",
     "Piecewise blade limit: largest |curvature| (1/mm), 0 = none", "max_curvature"),
    ("App::PropertyLength", "MaxLength", "Piecewise blade limit: longest piece, 0 = none",
     "max_length"),
    ("App::PropertyInteger", "MaxSegments", "Piecewise: most pieces the fit may use",
     "max_segments"),
    ("App::PropertyEnumeration", "Model",
     "continuous elastica (Brander et al.) or discrete elastica (Graiff Zurita-Kajiwara); "
     "piecewise discrete joins are G0 or G1", "model"),
    ("App::PropertyInteger", "Samples", "Points sampled by arc length along the source",
     "samples"),
    ("App::PropertyLength", "Tolerance",
     "Largest distance of each piece's B-spline from its elastica", "spline_tolerance"),
))
#: (type, name, tooltip) of the read-only results
RESULTS = (
    ("App::PropertyString", "Kind",
     "elastica, line, arc (k stored as -1), discrete, piecewise, or failed"),
    ("App::PropertyFloat", "k", "Elliptic modulus k (-1 for a circular arc)"),
    ("App::PropertyFloat", "s0", "Start of the parameter interval on the basic elastica"),
    ("App::PropertyFloat", "ell", "Length of the parameter interval"),
    ("App::PropertyFloat", "S", "Scale factor (mm)"),
    ("App::PropertyFloat", "phi", "Rotation angle (rad)"),
    ("App::PropertyFloat", "x0", "Translation x (mm, source plane)"),
    ("App::PropertyFloat", "y0", "Translation y (mm, source plane)"),
    ("App::PropertyFloat", "h", "Discrete model: link length (mm); 0 for a continuous fit"),
    ("App::PropertyFloat", "z", "Discrete model: elliptic step per unit length; 0 otherwise"),
    ("App::PropertyFloat", "q", "Discrete model: elliptic phase; 0 otherwise"),
    ("App::PropertyFloat", "Length", "Arc length of the fitted curve (mm)"),
    ("App::PropertyFloat", "R1", "Before fitting: how far the source's curvature is from an "
     "affine function of position (0 for an exact elastica; Brander et al. §4)"),
    ("App::PropertyFloat", "R2", "Before fitting: residual of the start's tangent relation "
     "(Brander et al. (3.3), (3.5))"),
    ("App::PropertyFloat", "R3", "Before fitting: residual of the start's phase s0, ell "
     "(Brander et al. (3.9))"),
    ("App::PropertyFloat", "R4", "The fit's normalised distance from the source, sqrt(2F/L^3): "
     "0.001 is about 0.1 % of the length"),
    ("App::PropertyLength", "Deviation", "Largest distance of the Shape from the fitted curve"),
    ("App::PropertyLength", "FitDistance", "Largest distance of the samples from the fitted "
     "curve: the distance to your curve"),
    ("App::PropertyInteger", "Iterations", "Iterations the optimiser used"),
    ("App::PropertyBool", "Converged", "The optimiser reported convergence"),
    ("App::PropertyString", "Status", "ok, or why the last fit failed"),
)
#: Tolerances and distances are lengths with a unit (the property editor shows "1.00 µm"
#: for 0.001); the curve's parameters and Length stay plain floats in mm, since scripts
#: compute with them (a length property reads as a Quantity, which refuses ``q - 1.0``).
#: what applies in which mode and model (the property editor hides the rest)
PIECEWISE_ONLY = ("FitTolerance", "Continuity", "HoldEnds", "NoInflection", "MaxCurvature",
                  "MaxLength", "MaxSegments", "Pieces", "Closed", "MaxDistance", "SegmentTable")
SINGLE_ONLY = ("FixEndpoints", "FixTangents", "MaxIterations", "k", "phi", "x0", "y0",
               "R1", "R2", "R3", "R4", "Iterations")
SINGLE_CONTINUOUS = ("s0", "ell", "S")
SINGLE_DISCRETE = ("Segments", "h", "z", "q")
RESULT_NAMES = tuple(name for _, name, _ in RESULTS) + tuple(
    name for _, name, _ in piecewise_mode.PIECEWISE_RESULTS)


def lay_out(obj):
    """Groups Fit, Piecewise and Result; hide what does not apply to the Mode and Model."""
    property_layout.regroup(obj, dict(
        [(name, "Fit") for _, name, _, _ in INPUTS]
        + [(name, "Piecewise") for _, name, _, _ in PIECEWISE.inputs
           if name not in ("Model", "Samples", "Tolerance")]
        + [(name, "Result") for name in RESULT_NAMES]))
    if "Mode" not in obj.PropertiesList or "Model" not in obj.PropertiesList:
        return  # still being built
    piecewise, discrete = obj.Mode == "piecewise", obj.Model == "discrete"
    shown = {name: piecewise for name in PIECEWISE_ONLY}
    shown.update((name, not piecewise) for name in SINGLE_ONLY)
    shown.update((name, not piecewise and not discrete) for name in SINGLE_CONTINUOUS)
    shown.update((name, not piecewise and discrete) for name in SINGLE_DISCRETE)
    property_layout.show(obj, shown, read_only=RESULT_NAMES)


#: property name -> fitting option name
OPTION_OF = {"Model": "model", "FixEndpoints": "fix_endpoints", "FixTangents": "fix_tangents",
             "Samples": "samples", "Segments": "segments", "MaxIterations": "max_iter",
             "Tolerance": "tolerance"}


def ensure_properties(obj):
    """Add missing properties only, so older documents gain new ones."""
    defaults = fitting.DEFAULTS
    for typ, name, group, tip in INPUTS:
        if name not in obj.PropertiesList:
            obj.addProperty(typ, name, group, tip)
            if name == "Model":
                obj.Model = list(fitting.MODELS)
                obj.Model = defaults["model"]
            elif name == "Mode":
                obj.Mode = list(MODES)
                obj.Mode = "single"
            elif name in OPTION_OF:
                setattr(obj, name, defaults[OPTION_OF[name]])
    for typ, name, tip in RESULTS:
        if name not in obj.PropertiesList:
            obj.addProperty(typ, name, "Result", tip)
        obj.setEditorMode(name, 1)  # read-only in the property editor
    PIECEWISE.ensure(obj)
    property_layout.retype(obj, property_layout.unit_types(INPUTS + RESULTS))
    lay_out(obj)


def options_of(obj, **extra):
    """The fitting options held by ``obj``'s properties (plus ``extra``)."""
    given = {opt: getattr(obj, prop) for prop, opt in OPTION_OF.items()}
    given.update(extra)
    return fitting.options(**given)


def set_options(obj, opts):
    """Write fitting options onto ``obj``'s input properties."""
    for prop, opt in OPTION_OF.items():
        if opt in opts and getattr(obj, prop) != opts[opt]:
            setattr(obj, prop, opts[opt])


def _zeros(results):
    return {name: (0 if typ.endswith("Integer") else False if typ.endswith("Bool") else 0.0)
            for typ, name, _ in results if not typ.endswith("String")}


class ElasticaFit(StatelessProxy):
    """Proxy: fits the linked source on every recompute, in its ``Mode``."""

    #: the piecewise options' property names (ElasticaPiecewise has its own)
    piecewise = PIECEWISE

    def __init__(self, obj):
        obj.Proxy = self
        self.ensure_properties(obj)
        self.fit = None
        self.cache = None

    def ensure_properties(self, obj):
        ensure_properties(obj)

    def onDocumentRestored(self, obj):
        self.ensure_properties(obj)
        self.fit = None
        self.cache = None

    def mode(self, obj):
        return obj.Mode

    def onChanged(self, obj, prop):
        if prop in ("Mode", "Model") and "Restore" not in obj.State:
            self.lay_out(obj)

    def lay_out(self, obj):
        lay_out(obj)

    def execute(self, obj):
        if self.mode(obj) == "piecewise":
            self.execute_piecewise(obj)
        else:
            self.execute_single(obj)

    def adopt_pieces(self, obj, fit):
        """Take a finished PlanarPiecewise (from a panel or the console API) as the fit
        of ``obj``'s current options: the next recompute shows it without refitting."""
        self.fit = self.last_pieces = piecewise_mode.adopt(fit, obj, self.piecewise)

    def execute_piecewise(self, obj):
        """Fit a chain of elastica (see piecewise_mode); reuse the last or the stored fit."""
        try:
            fit = piecewise_mode.current_fit(getattr(self, "last_pieces", None), obj,
                                             self.piecewise)
        except ValueError as exc:  # FitInputError and the engine's ElasticaError
            self.fail(obj, str(exc))
            return
        sketch_follow.refresh(obj, fit, lambda s: piecewise_fit.fill_sketch(s, fit))
        self.fit = self.last_pieces = fit  # kept across a switch to single mode and back
        obj.Shape = fit.global_shape()
        obj.Placement = fit.placement
        values = _zeros(RESULTS)
        values.update(Kind="piecewise", FitDistance=float(fit.result.max_distance),
                      Length=float(sum(fit.lengths())))
        values.update(piecewise_mode.result_values(fit))
        piecewise_mode.write_values(obj, values)

    def inputs_key(self, obj, curve, opts):
        """What a fit depends on; a cached fit is reused only for equal keys."""
        return (tuple(map(tuple, curve.points.round(12))), tuple(sorted(opts.items())),
                tuple(curve.placement.toMatrix().A))

    def execute_single(self, obj):
        try:
            source, subs = self.source(obj)
            opts = options_of(obj)
            curve = edges_in.planar_curve(source, subs, opts["samples"])
            key = self.inputs_key(obj, curve, opts)
            if self.cache is not None and self.cache[0] == key:
                fit = self.cache[1]
            else:
                fit = fitting.fit_planar(curve, opts)
        except ValueError as exc:  # FitInputError and the engine's ElasticaError
            self.fail(obj, str(exc))
            return
        self.cache = (key, fit)
        sketch_follow.refresh(obj, fit)
        self.fit = fit
        shape = fit.bspline.toShape()
        shape.Placement = fit.placement
        obj.Shape = shape
        obj.Placement = fit.placement  # Part::Feature keeps its own placement otherwise
        values = dict(piecewise_mode.CLEARED)
        values.update(fit.values())
        values["Status"] = "ok" + (": " + values["Message"] if values.get("Message") else "")
        piecewise_mode.write_values(obj, values)

    def source(self, obj):
        link = obj.Source
        if not link or link[0] is None:
            raise edges_in.FitInputError("%s has no source: link a sketch or edges" % obj.Label)
        return link[0], tuple(link[1] or ())

    def fail(self, obj, message):
        """Record a failed fit (empty shape, zero numbers, the reason in Status), then
        raise: FreeCAD marks the object Invalid and reports the message."""
        self.fit = None
        obj.Shape = Part.Shape()
        values = _zeros(RESULTS)
        values.update(piecewise_mode.CLEARED)
        values.update(Kind="failed", Status="failed: " + message)
        piecewise_mode.write_values(obj, values)
        raise RecomputeError("%s cannot fit: %s" % (obj.Label, message))

    def forget(self):
        self.fit = None
        self.cache = None
