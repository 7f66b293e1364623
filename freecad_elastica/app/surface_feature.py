"""The parametric ``ElasticaSurface`` feature: a face rationalized by planar elastica sections.

Keep this module's path and the class name ``ElasticaSurface``: saved
documents name them.  Every recompute reads the linked face, cuts it by
``Sections`` parallel planes normal to ``Normal`` (surface_sections), fits
the sections as one family, piece i of every section the same blade (engine
``rationalize_sections``), and shows (surface_fit) a compound of the pieces
placed back on their planes and, when every section has the same number of
pieces, one lofted face per piece index.  The engine runs again only when
the sections or the options changed (the last answer is kept in memory); a
reopened document shows its saved Shape and fits again on its next
recompute.

After a failure ``Status`` says why, the numbers are 0, the Shape is empty
and ``execute`` raises, so FreeCAD marks the object Invalid (as ElasticaFit).
A family whose sections could not all be given the same piece count is not a
failure: its pieces are shown without lofts, ``Converged`` is false and
``Status`` starts "not converged:" with the engine's reason.
"""

import FreeCAD as App
import Part

from . import surface_fit
from .errors import FitInputError, RecomputeError, StatelessProxy
from .feature_properties import add_missing_properties

#: (type, name, tooltip, option) of the inputs
INPUTS = (
    ("App::PropertyLinkSub", "Source", "The face to rationalize (an object and one FaceN, or an "
     "object whose shape is one face)", None),
    ("App::PropertyVector", "Normal", "Normal of the cutting planes (the direction they are "
     "stacked along)", None),
    ("App::PropertyInteger", "Sections", "Number of parallel planes across the face's extent "
     "along Normal (at least 2)", "count"),
    ("App::PropertyLength", "Spacing", "Distance between neighbouring planes; 0 = use Sections "
     "(when > 0 the planes are centred on the face and Sections is not used)", "spacing"),
    ("App::PropertyInteger", "Samples", "Points per section given to the fit", "samples"),
    ("App::PropertyLength", "Tolerance", "Largest distance of every section from its chain of "
     "elastica", "tolerance"),
    ("App::PropertyEnumeration", "Continuity", "Joins: G0 shared points, G1 and tangents, G2 "
     "and curvature", "continuity"),
)
#: (type, name, tooltip) of the read-only results
RESULTS = (
    ("App::PropertyInteger", "Pieces", "Pieces of every section (0 if their counts differ)"),
    ("App::PropertyInteger", "SectionCount", "Sections fitted"),
    ("App::PropertyLength", "MaxDistance", "Largest distance of a section from its chain"),
    ("App::PropertyLength", "LoftDeviation", "Largest distance between the lofted faces and the "
     "source face, sampled both ways (0 without lofts)"),
    ("App::PropertyBool", "Converged", "Every section has the same piece count and meets the "
     "tolerance"),
    ("App::PropertyString", "Status", "ok, not converged, or why the last recompute failed"),
    ("App::PropertyString", "Table", "The blade table (CSV): one row per section and piece"),
)
OPTION_OF = {name: opt for _, name, _, opt in INPUTS if opt}
DEFAULT_NORMAL = (0.0, 1.0, 0.0)


def ensure_properties(obj):
    """Add missing properties only, so older documents gain new ones."""
    fresh = "Normal" not in obj.PropertiesList
    add_missing_properties(obj, INPUTS, RESULTS, surface_fit.DEFAULTS,
                           {"Continuity": (surface_fit.CONTINUITIES, "continuity")})
    if fresh:
        obj.Normal = App.Vector(*DEFAULT_NORMAL)


def options_of(obj):
    return surface_fit.options(**{opt: getattr(obj, prop) for prop, opt in OPTION_OF.items()})


def set_options(obj, opts):
    for prop, opt in OPTION_OF.items():
        if opt in opts:
            setattr(obj, prop, opts[opt])


def linked_face(obj):
    """The face of ``obj``'s Source link (global coordinates)."""
    link = obj.Source
    if not link or link[0] is None:
        raise FitInputError("%s has no source: link a face" % obj.Label)
    return source_face(link[0], tuple(link[1] or ()))


def source_face(src, subnames=()):
    """The face named by ``subnames`` (one "FaceN") of ``src``, or its only face."""
    shape = getattr(src, "Shape", None)
    if shape is None or shape.isNull():
        raise FitInputError("%s has no shape with a face" % getattr(src, "Label", src))
    subs = [s for s in subnames if s]
    if len(subs) > 1 or (subs and not subs[0].startswith("Face")):
        raise FitInputError("link one face of %s (a FaceN); got %s" % (src.Label, ", ".join(subs)))
    if subs:
        try:
            face = shape.getElement(subs[0])
        except Exception:  # Part raises its own error types for a missing element
            raise FitInputError("%s has no %s" % (src.Label, subs[0])) from None
        return face
    if len(shape.Faces) != 1:
        raise FitInputError("%s has %d faces: link one of them (a FaceN)"
                            % (src.Label, len(shape.Faces)))
    return shape.Faces[0]


def inputs_key(sections, opts):
    return (sections.key(), opts["tolerance"], opts["continuity"])


def _earlier(cache, key):
    """The cached result to refit from when only the sections moved (the same options and
    section count: a small edit of the face), else None (a cold fit)."""
    if cache is None:
        return None
    (old, *old_opts), (new, *new_opts) = cache[0], key
    # key: ((normal, offsets, points per section), tolerance, continuity)
    if old_opts != new_opts or old[0] != new[0] or len(old[2]) != len(new[2]):
        return None
    return cache[1]


class ElasticaSurface(StatelessProxy):
    """Proxy: cuts and fits the linked face on every recompute (module doc)."""

    def __init__(self, obj):
        obj.Proxy = self
        ensure_properties(obj)
        self.fit = None
        self.cache = None

    def onDocumentRestored(self, obj):
        ensure_properties(obj)
        self.fit = None
        self.cache = None

    def adopt(self, fit):
        """Take a finished SurfaceFit as the answer for its sections (no second engine run)."""
        self.cache = (inputs_key(fit.sections, fit.opts), fit.result)
        self.fit = fit

    def execute(self, obj):
        try:
            opts = options_of(obj)
            face = linked_face(obj)
            sections = surface_fit.cut(face, obj.Normal, opts)
            key = inputs_key(sections, opts)
            cache = getattr(self, "cache", None)
            if cache is not None and cache[0] == key:
                result = cache[1]
            else:
                result = surface_fit.run_engine(sections, opts, start=_earlier(cache, key))
            fit = surface_fit.SurfaceFit(face, sections, result, opts)
            values = fit.values()
        except ValueError as exc:  # FitInputError and the engine's ElasticaError
            self.fail(obj, str(exc))
            return
        except Part.OCCError as exc:  # slicing, lofting or measuring in OpenCascade
            self.fail(obj, "OpenCascade: %s" % exc)
            return
        self.cache = (key, result)
        self.fit = fit
        obj.Shape = fit.shape()
        obj.Placement = App.Placement()  # the compound is built in global coordinates
        for warning in sections.warnings:
            App.Console.PrintWarning("%s: %s\n" % (obj.Label, warning))
        write_values(obj, values)

    def fail(self, obj, message):
        """Record the failure (empty shape, zero numbers, the reason in Status), then
        raise: FreeCAD marks the object Invalid and reports the message."""
        self.fit = None
        obj.Shape = Part.Shape()
        write_values(obj, {"Pieces": 0, "SectionCount": 0, "MaxDistance": 0.0,
                           "LoftDeviation": 0.0, "Converged": False, "Table": "",
                           "Status": "failed: " + message})
        raise RecomputeError("%s cannot rationalize: %s" % (obj.Label, message))

    def forget(self):
        self.fit = None
        self.cache = None


def write_values(obj, values):
    """Set the properties that changed (an unchanged one is not touched)."""
    for name, value in values.items():
        if name in obj.PropertiesList and getattr(obj, name) != value:
            setattr(obj, name, value)
