"""View provider of ``ElasticaDesign``: icon, double-click to edit.

Keep the module path and class name: saved documents name them.
"""

import FreeCADGui as Gui

from .view_base import EditableViewProvider

DESIGN_COLOR = (0.55, 0.2, 0.7)


class ViewProviderElasticaDesign(EditableViewProvider):
    ICON = "ElasticaDesign"
    MENU_TEXT = "Edit elastica design"

    def __init__(self, vobj):
        vobj.Proxy = self
        vobj.LineColor = DESIGN_COLOR
        vobj.LineWidth = 3.0
        vobj.PointSize = 6.0  # the polyline vertices

    def open_panel(self, obj):
        from . import design_panel
        Gui.Control.showDialog(design_panel.DesignTaskPanel(feature=obj))
        return True
