"""``ElasticaPiecewise``: the piecewise feature of documents made before ElasticaFit had a Mode.

Keep this module's path and the class name ``ElasticaPiecewise``: saved
documents name them.  New piecewise features are ``ElasticaFit`` objects with
Mode "piecewise"; this class is that feature fixed in piecewise mode, with
its own (older) property names: here ``Tolerance`` is the chain's tolerance
and ``SplineTolerance`` the B-splines'.  The recompute is ElasticaFit's
(piecewise_mode), so both kinds of object behave the same.
"""

from . import piecewise_mode
from .fit_feature import ElasticaFit
# re-exported: older callers import these from here
from .piecewise_mode import StoredResult as _StoredResult  # noqa: F401
from .piecewise_mode import inputs_key, pieces_data  # noqa: F401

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
PROPERTIES = piecewise_mode.PiecewiseProperties(INPUTS)
RESULTS = piecewise_mode.PIECEWISE_RESULTS
OPTION_OF = {name: opt for _, name, _, opt in INPUTS if opt}


def ensure_properties(obj):
    """Add missing properties only, so older documents gain new ones."""
    PROPERTIES.ensure(obj)


def options_of(obj, **extra):
    return PROPERTIES.options_of(obj, **extra)


def set_options(obj, opts):
    PROPERTIES.set_options(obj, opts)


class ElasticaPiecewise(ElasticaFit):
    """Proxy: ElasticaFit always in piecewise mode, under the older property names."""

    piecewise = PROPERTIES

    def ensure_properties(self, obj):
        ensure_properties(obj)

    def mode(self, obj):
        return "piecewise"

    def lay_out(self, obj):
        return None  # one mode, its own groups
