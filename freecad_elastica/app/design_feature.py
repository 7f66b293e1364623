"""The parametric ``ElasticaDesign`` feature (a Part::FeaturePython proxy).

Keep this module's path and the class name ``ElasticaDesign``: saved
documents name them.  State lives in properties; the design is cheap, so
every recompute designs again from the linked picks (it follows the edges
when they move).  After a failed design ``Status`` says why, the numbers
are 0, the Shape is empty and execute raises (FreeCAD marks the object Invalid).
"""

import Part

from . import design_curve, sketch_follow
from .feature_properties import add_missing_properties
from .errors import FitInputError, RecomputeError, StatelessProxy

#: (type, name, tooltip, option) of the inputs
INPUTS = (
    ("App::PropertyLinkSub", "Start", "Start pick: an edge (its free end) or a vertex", None),
    ("App::PropertyLinkSub", "End", "End pick: an edge (its free end) or a vertex", None),
    ("App::PropertyEnumeration", "Kind", "Energy minimised (Bruckstein, Holt & Netravali 2001)",
     "kind"),
    ("App::PropertyInteger", "N", "Interior joints: the curve has N + 1 equal links", "N"),
    ("App::PropertyFloat", "Alpha", "Weight of bending (> 0)", "alpha"),
    ("App::PropertyFloat", "Beta", "Weight of length or reach (>= 0); negative = the kind's default",
     "beta"),
    ("App::PropertyFloat", "K", "Turn-limited kinds: curvature limit (1/mm) or turn per joint "
     "(rad); 0 = default", "K"),
    ("App::PropertyInteger", "M", "Turn-limited kinds: penalty exponent m; 0 = default", "m"),
    ("App::PropertyBool", "GivenAngles", "Use StartAngle and EndAngle instead of continuing the "
     "picked edges", None),
    ("App::PropertyFloat", "StartAngle", "Start direction (degrees, in the plane) when GivenAngles",
     None),
    ("App::PropertyFloat", "EndAngle", "End direction (degrees, in the plane) when GivenAngles",
     None),
    ("App::PropertyEnumeration", "Output", "Shape: the polyline, the B-spline through it, or both",
     "output"),
)
RESULTS = (
    ("App::PropertyFloat", "Energy", "The kind's energy at the design"),
    ("App::PropertyFloat", "LinkLength", "Length of each link (mm)"),
    ("App::PropertyFloat", "Length", "Length of the polyline (mm)"),
    ("App::PropertyFloat", "ResidualNorm", "Largest residual of the optimality system"),
    ("App::PropertyBool", "Converged", "Newton's method converged"),
    ("App::PropertyString", "Message", "The engine's message"),
    ("App::PropertyString", "Status", "ok, or why the last design failed"),
)
OPTION_OF = {name: opt for _, name, _, opt in INPUTS if opt}


def ensure_properties(obj):
    """Add missing properties only, so older documents gain new ones."""
    add_missing_properties(obj, INPUTS, RESULTS, design_curve.DEFAULTS, {
        "Kind": (design_curve.KINDS, "kind"), "Output": (design_curve.OUTPUTS, "output")})


def options_of(obj):
    given = {opt: getattr(obj, prop) for prop, opt in OPTION_OF.items()}
    if obj.GivenAngles:
        given["start_angle"], given["end_angle"] = obj.StartAngle, obj.EndAngle
    return design_curve.options(**given)


def set_options(obj, opts):
    for prop, opt in OPTION_OF.items():
        if getattr(obj, prop) != opts[opt]:
            setattr(obj, prop, opts[opt])
    given = opts["start_angle"] is not None or opts["end_angle"] is not None
    obj.GivenAngles = given


def picks(obj):
    out = []
    for name in ("Start", "End"):
        link = getattr(obj, name)
        if not link or link[0] is None or not link[1]:
            raise FitInputError("%s has no %s pick: link an edge or a vertex" % (obj.Label, name))
        out.append((link[0], link[1][0]))
    return out


class ElasticaDesign(StatelessProxy):
    """Proxy: designs the curve between the linked ends on every recompute."""

    def __init__(self, obj):
        obj.Proxy = self
        ensure_properties(obj)
        self.design = None

    def onDocumentRestored(self, obj):
        ensure_properties(obj)
        self.design = None

    def execute(self, obj):
        try:
            opts = options_of(obj)
            first, second = picks(obj)
            design = self.pending if getattr(self, "pending", None) is not None else \
                design_curve.design_planar(first, second, opts)
            self.pending = None
        except ValueError as exc:  # FitInputError and the engine's ElasticaError
            self.fail(obj, str(exc))
            return
        sketch_follow.refresh(obj, design)
        self.design = design
        obj.Shape = design.global_shape()
        obj.Placement = design.placement
        values = design.values()
        values["Status"] = "ok: " + design.summary()
        for name, value in values.items():
            if getattr(obj, name) != value:
                setattr(obj, name, value)

    def fail(self, obj, message):
        self.design = None
        self.pending = None
        obj.Shape = Part.Shape()
        for name, value in (("Energy", 0.0), ("LinkLength", 0.0), ("Length", 0.0),
                            ("ResidualNorm", 0.0), ("Converged", False), ("Message", ""),
                            ("Status", "failed: " + message)):
            if getattr(obj, name) != value:
                setattr(obj, name, value)
        # FreeCAD marks the object Invalid and reports the message
        raise RecomputeError("%s cannot design: %s" % (obj.Label, message))

    def forget(self):
        self.design = None
        self.pending = None
