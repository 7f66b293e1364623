"""Edit → Preferences → Elastica: what new fits and features start with.

The page (resources/ui/preferences.ui, added by InitGui.py at start-up) is
made of FreeCAD's preference widgets, which store their values under
``PATH`` themselves; this module only reads them back, falling back to the app layer's defaults for anything
never set.  Combo boxes store their index.
"""

import FreeCAD as App

from ..app import fitting, piecewise_fit

PATH = "User parameter:BaseApp/Preferences/Mod/Elastica"
#: comb defaults of a new feature's view provider (view_provider.DISPLAY holds the same)
COMB_SCALE, COMB_TEETH = 0.0, 64


def _group():
    return App.ParamGet(PATH)


def _choice(name, choices, default):
    i = _group().GetInt(name, choices.index(default))
    return choices[i] if 0 <= i < len(choices) else default


def _positive(value, default):
    return value if value > 0 else default


def fit_defaults():
    """Options of a new single fit: samples, B-spline tolerance, what the sketch holds."""
    d = fitting.DEFAULTS
    g = _group()
    return {"samples": _positive(g.GetInt("Samples", d["samples"]), d["samples"]),
            "tolerance": _positive(g.GetFloat("Tolerance", d["tolerance"]), d["tolerance"]),
            "output": _choice("Output", fitting.OUTPUTS, d["output"])}


def piecewise_defaults():
    """Options of a new piecewise fit: samples, the chain's and the B-splines' tolerance,
    continuity."""
    d = piecewise_fit.DEFAULTS
    g = _group()
    return {"samples": _positive(g.GetInt("PiecewiseSamples", d["samples"]), d["samples"]),
            "tolerance": _positive(g.GetFloat("PiecewiseTolerance", d["tolerance"]),
                                   d["tolerance"]),
            "spline_tolerance": fit_defaults()["tolerance"],
            "continuity": _choice("Continuity", piecewise_fit.CONTINUITIES, d["continuity"])}


def comb_defaults():
    """(scale, teeth) of a new feature's curvature comb."""
    g = _group()
    return max(g.GetFloat("CombScale", COMB_SCALE), 0.0), max(g.GetInt("CombTeeth", COMB_TEETH), 2)



#: Rationalize Surface's defaults, read from the same parameter group (no page widgets yet:
#: set them with App.ParamGet(PATH).SetFloat("SurfaceTolerance", ...) and friends)
SURFACE_DEFAULTS = {"count": 10, "samples": 200, "tolerance": 0.5}


def surface_defaults():
    """Options of a new Rationalize Surface: sections, samples per section, tolerance (mm),
    continuity (the piecewise fit's preference)."""
    g = _group()
    d = SURFACE_DEFAULTS
    count = g.GetInt("SurfaceSections", d["count"])
    return {"count": count if count >= 2 else d["count"],
            "samples": _positive(g.GetInt("SurfaceSamples", d["samples"]), d["samples"]),
            "tolerance": _positive(g.GetFloat("SurfaceTolerance", d["tolerance"]), d["tolerance"]),
            "continuity": piecewise_defaults()["continuity"]}
