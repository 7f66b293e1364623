"""View provider of ``ElasticaSurface``: icon, colours, double-click opens its task panel.

Keep the module path and class name: saved documents name them.
"""

from .view_base import EditableViewProvider

PIECE_COLOR = (0.1, 0.4, 0.85)
LOFT_COLOR = (0.75, 0.8, 0.9)


class ViewProviderElasticaSurface(EditableViewProvider):
    ICON = "RationalizeSurface"
    MENU_TEXT = "Edit rationalized surface"

    def __init__(self, vobj):
        vobj.Proxy = self
        # the pieces stand out from the source face, the lofts see-through over it
        vobj.LineColor = PIECE_COLOR
        vobj.LineWidth = 3.0
        vobj.ShapeColor = LOFT_COLOR
        vobj.Transparency = 40

    def open_panel(self, obj):
        from . import surface_panel
        return surface_panel.open_for(obj)
