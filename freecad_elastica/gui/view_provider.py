"""View provider of ``ElasticaFit``: icon, curvature combs, double-click to edit.

Keep the module path and class name: saved documents name them.
"""

import FreeCAD as App
import FreeCADGui as Gui

from ..app import comb, edges_in, piecewise_input
from . import coin_lines
from .view_base import EditableViewProvider, report_status, source_link

FIT_COLOR = (0.1, 0.4, 0.85)
COMB_COLOR = (0.85, 0.4, 0.1)
SOURCE_COMB_COLOR = (0.45, 0.45, 0.45)

#: (type, name, tooltip, default) of the display properties
DISPLAY = (
    ("App::PropertyBool", "ShowComb", "Show the curvature comb of the fitted elastica", False),
    ("App::PropertyBool", "ShowSourceComb", "Show the source's curvature comb, to compare", False),
    ("App::PropertyFloat", "CombScale", "Tooth length per unit curvature (mm²); 0 = automatic", 0.0),
    ("App::PropertyInteger", "CombTeeth", "Number of comb teeth", 64),
)


def ensure_properties(vobj):
    from . import preferences
    scale, teeth = preferences.comb_defaults()  # Edit > Preferences > Elastica
    chosen = {"CombScale": scale, "CombTeeth": teeth}
    for typ, name, tip, default in DISPLAY:
        if name not in vobj.PropertiesList:
            vobj.addProperty(typ, name, "Curvature comb", tip)
            setattr(vobj, name, chosen.get(name, default))


class ViewProviderElasticaFit(EditableViewProvider):
    ICON = "ElasticaFit"
    MENU_TEXT = "Edit elastica fit"

    def __init__(self, vobj):
        vobj.Proxy = self
        ensure_properties(vobj)
        # stand apart from the source and output sketches drawn on the same path
        vobj.LineColor = FIT_COLOR
        vobj.LineWidth = 3.0

    def attach(self, vobj):
        from pivy import coin
        ensure_properties(vobj)
        self.Object = vobj.Object
        self.comb_root = coin.SoSeparator()
        vobj.RootNode.addChild(self.comb_root)  # under the object's placement

    def updateData(self, obj, prop):
        if prop in ("Shape", "Status"):
            self.redraw_combs(obj)
        if prop == "Status":
            report_status(obj)

    def onChanged(self, vobj, prop):
        if prop in ("ShowComb", "ShowSourceComb", "CombScale", "CombTeeth", "Visibility"):
            self.redraw_combs(vobj.Object)

    def redraw_combs(self, obj):
        root = getattr(self, "comb_root", None)
        vobj = getattr(obj, "ViewObject", None)
        if root is None or vobj is None or "ShowComb" not in vobj.PropertiesList:
            return
        root.removeAllChildren()
        if not vobj.Visibility or obj.Shape.isNull():
            return
        fit = getattr(obj.Proxy, "fit", None)
        teeth = max(2, int(vobj.CombTeeth))
        try:
            if vobj.ShowComb:
                c = comb.fit_comb(fit, teeth, vobj.CombScale) if fit else \
                    comb.shape_comb(obj.Shape, teeth, vobj.CombScale)
                root.addChild(coin_lines.polylines_node(c.polylines(), COMB_COLOR, 1.2))
            if vobj.ShowSourceComb:
                # after reopening there is no fit in memory yet: read the source's edges
                sampled = fit.sampled if fit else piecewise_input.planar_curve(
                    obj.Source[0], tuple(obj.Source[1] or ()), edges_in.MIN_SAMPLES)
                c = comb.edges_comb(sampled.chain, obj.Placement, teeth, vobj.CombScale)
                root.addChild(coin_lines.polylines_node(c.polylines(), SOURCE_COMB_COLOR, 1.0))
        except (ValueError, ArithmeticError, TypeError) as exc:  # display only: never fail the view
            App.Console.PrintWarning("%s: no curvature comb: %s\n" % (obj.Label, exc))

    def open_panel(self, obj):
        from . import task_panel
        src = source_link(obj)
        if src is None:
            return False
        Gui.Control.showDialog(task_panel.FitTaskPanel(src[0], src[1], feature=obj))
        return True
