"""View provider of ``ElasticaPiecewise``: icon, double-click to edit.

Keep the module path and class name: saved documents name them.
"""

import FreeCADGui as Gui

from .view_base import EditableViewProvider, source_link

PIECES_COLOR = (0.1, 0.6, 0.3)


class ViewProviderElasticaPiecewise(EditableViewProvider):
    ICON = "ElasticaPiecewise"
    MENU_TEXT = "Edit piecewise elastica"

    def __init__(self, vobj):
        vobj.Proxy = self
        vobj.LineColor = PIECES_COLOR
        vobj.LineWidth = 3.0
        vobj.PointSize = 6.0  # the joins show as the wire's vertices

    def open_panel(self, obj):
        from . import piecewise_panel
        src = source_link(obj)
        if src is None:
            return False
        Gui.Control.showDialog(piecewise_panel.PiecewiseTaskPanel(src[0], src[1], feature=obj))
        return True
