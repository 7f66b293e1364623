"""The workbench's commands, its toolbars and its menu.

Each command is a small class with its resources as attributes; the lists at
the end decide where it appears.  New commands (Fit Piecewise Elastica,
Elastica Between Ends, Rationalize Surface) go into ``PIECEWISE_COMMANDS``,
``DESIGN_COMMANDS`` and ``SURFACE_COMMANDS``:
add the class to ``COMMANDS`` and its name to the list, nothing else changes.
"""

import FreeCAD as App
import FreeCADGui as Gui

from . import resources, selection


class _FitCommand:
    """Open the fit task panel for the selected sketch or edges."""

    model = "continuous"
    icon = "FitElastica"
    menu = "Fit Elastica"
    tip = ""

    def GetResources(self):
        return {"Pixmap": resources.icon(self.icon), "MenuText": self.menu, "ToolTip": self.tip}

    def IsActive(self):
        return App.ActiveDocument is not None and selection.usable()

    def Activated(self):
        from . import task_panel
        found = selection.items()
        if not selection.usable(found):
            App.Console.PrintWarning(
                "%s: select one sketch, or edges of one sketch or planar shape\n" % self.menu)
            return
        obj, subs = found[0]
        Gui.Control.showDialog(task_panel.FitTaskPanel(obj, subs, model=self.model))


class FitElastica(_FitCommand):
    model = "continuous"
    icon = "FitElastica"
    menu = "Fit Elastica"
    tip = ("Fit a continuous Euler elastica to the selected sketch or planar edges "
           "(B-splines, Béziers, lines, arcs, or a connected chain of them).\n"
           "Select one sketch, or edges of one sketch or planar shape.")


class FitDiscreteElastica(_FitCommand):
    model = "discrete"
    icon = "FitDiscreteElastica"
    menu = "Fit Discrete Elastica"
    tip = ("Fit a discrete elastica (a polyline of equal segments) to the selected "
           "sketch or planar edges.\nSelect one sketch, or edges of one sketch or planar shape.")


class ToggleComb:
    """Show or hide the curvature comb of the selected ElasticaFit features."""

    def GetResources(self):
        return {"Pixmap": resources.icon("CurvatureComb"), "MenuText": "Curvature Comb",
                "ToolTip": "Show or hide the curvature comb of the selected elastica fits "
                           "(and of their source, to compare)"}

    def IsActive(self):
        return bool(selection.fit_objects())

    def Activated(self):
        fits = selection.fit_objects()
        show = not all(getattr(o.ViewObject, "ShowComb", False) for o in fits)
        for obj in fits:
            Gui.doCommand("App.getDocument(%r).getObject(%r).ViewObject.ShowComb = %r"
                          % (obj.Document.Name, obj.Name, show))


class FitPiecewiseElastica:
    """Open the piecewise task panel for the selected sketch or edges (open or closed)."""

    def GetResources(self):
        return {"Pixmap": resources.icon("FitPiecewiseElastica"),
                "MenuText": "Fit Piecewise Elastica",
                "ToolTip": ("Fit a chain of elastica pieces, joined G0/G1/G2, within a tolerance "
                            "of the selected sketch or planar edges; open chains and closed loops. "
                            "Writes one B-spline per piece with join constraints, and a segment "
                            "table for fabrication.\nSelect one sketch, or edges of one sketch "
                            "or planar shape.")}

    def IsActive(self):
        return App.ActiveDocument is not None and selection.usable()

    def Activated(self):
        from . import piecewise_panel
        found = selection.items()
        if not selection.usable(found):
            App.Console.PrintWarning("Fit Piecewise Elastica: select one sketch, or edges of one "
                                     "sketch or planar shape\n")
            return
        obj, subs = found[0]
        Gui.Control.showDialog(piecewise_panel.PiecewiseTaskPanel(obj, subs))


class ElasticaBetweenEnds:
    """Open the design task panel between two picked edges or vertices."""

    def GetResources(self):
        return {"Pixmap": resources.icon("ElasticaBetweenEnds"),
                "MenuText": "Elastica Between Ends",
                "ToolTip": ("Design the elastica between two ends, continuing two edges "
                            "tangentially (or from two vertices with given directions).\n"
                            "Select two edges, or two vertices, of sketches or planar shapes.")}

    def IsActive(self):
        return App.ActiveDocument is not None and selection.end_picks() is not None

    def Activated(self):
        from . import design_panel
        picks = selection.end_picks()
        if picks is None:
            App.Console.PrintWarning("Elastica Between Ends: select two edges or two vertices\n")
            return
        Gui.Control.showDialog(design_panel.DesignTaskPanel(*picks))


class RationalizeSurface:
    """Open the Rationalize Surface task panel for the selected face (its OK fits the
    sections as one family in a background process and adds an ElasticaSurface)."""

    def GetResources(self):
        return {"Pixmap": resources.icon("RationalizeSurface"),
                "MenuText": "Rationalize Surface",
                "ToolTip": ("Cut the selected face by parallel planes and fit every section by a "
                            "chain of elastica with the same segmentation (piece i of every "
                            "section is one blade), lofting each piece through the sections.\n"
                            "Select one face.  The planes' normal starts as a global axis (see "
                            "the feature's Normal); 10 sections, tolerance 0.5 mm by default.")}

    def IsActive(self):
        return App.ActiveDocument is not None and selection.face_pick() is not None

    def Activated(self):
        from . import surface_panel
        pick = selection.face_pick()
        if pick is None:
            App.Console.PrintWarning("Rationalize Surface: select one face\n")
            return
        Gui.Control.showDialog(surface_panel.SurfaceTaskPanel(*pick))


#: command name -> class, registered once by :func:`register`
COMMANDS = {
    "Elastica_FitElastica": FitElastica,
    "Elastica_FitDiscreteElastica": FitDiscreteElastica,
    "Elastica_ToggleComb": ToggleComb,
    "Elastica_FitPiecewise": FitPiecewiseElastica,
    "Elastica_BetweenEnds": ElasticaBetweenEnds,
    "Elastica_RationalizeSurface": RationalizeSurface,
}
FIT_COMMANDS = ["Elastica_FitElastica", "Elastica_FitDiscreteElastica"]
PIECEWISE_COMMANDS = ["Elastica_FitPiecewise"]
SURFACE_COMMANDS = ["Elastica_RationalizeSurface"]
DESIGN_COMMANDS = ["Elastica_BetweenEnds"]
DISPLAY_COMMANDS = ["Elastica_ToggleComb"]

TOOLBARS = [("Elastica fit", FIT_COMMANDS + PIECEWISE_COMMANDS + SURFACE_COMMANDS),
            ("Elastica display", DISPLAY_COMMANDS)]
if DESIGN_COMMANDS:
    TOOLBARS.insert(1, ("Elastica design", DESIGN_COMMANDS))
MENU = (FIT_COMMANDS + PIECEWISE_COMMANDS + SURFACE_COMMANDS + (["Separator"] + DESIGN_COMMANDS if DESIGN_COMMANDS else [])
        + ["Separator"] + DISPLAY_COMMANDS)

_registered = False


def register():
    """Add every command to FreeCAD (idempotent)."""
    global _registered
    if not _registered:
        for name, cls in COMMANDS.items():
            Gui.addCommand(name, cls())
        _registered = True
