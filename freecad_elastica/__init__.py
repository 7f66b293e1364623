"""Elastica Workbench: fair planar curves by Euler elastica.

``import freecad_elastica`` works in any Python.  The engine
(:mod:`freecad_elastica.engine`) needs only numpy, scipy and nlopt.  The
FreeCAD console API — ``fit_edge``, ``fit_sketch``, ``make_fit`` and friends —
is loaded on first use and needs FreeCAD (``freecadcmd`` or the GUI).
"""

__version__ = "0.1.0"

from . import engine  # noqa: F401  (pure Python, always there)

# names served lazily from the FreeCAD-facing package (PEP 562)
_FREECAD_API = ("fit_edge", "fit_sketch", "make_fit", "make_piecewise_fit",
                "fit_sketch_piecewise", "export_segment_table", "make_design",
                "design_between_edges", "rationalize_face", "export_surface_table")


def __getattr__(name):
    if name in _FREECAD_API:
        try:
            from .app import api
        except ImportError as exc:  # FreeCAD is not importable here
            raise AttributeError(
                "freecad_elastica.%s needs FreeCAD (run it in freecadcmd or the "
                "FreeCAD Python console): %s" % (name, exc)) from None
        return getattr(api, name)
    raise AttributeError("module 'freecad_elastica' has no attribute %r" % name)
