"""A temporary picture of the current fit in the 3D view (not in the document)."""

import FreeCADGui as Gui

from ..app import comb
from . import coin_lines

FIT_COLOR = (0.1, 0.4, 0.85)
COMB_COLOR = (0.85, 0.4, 0.1)
SOURCE_COMB_COLOR = (0.45, 0.45, 0.45)


class Preview:
    """Draws a PlanarFit (curve, optional combs) until :meth:`clear`."""

    def __init__(self):
        self.node = None
        self.graph = None

    def show(self, fit, show_comb=False, show_source_comb=False, teeth=64):
        self.clear()
        view = getattr(Gui.ActiveDocument, "ActiveView", None) if Gui.ActiveDocument else None
        if fit is None or view is None or not hasattr(view, "getSceneGraph"):
            return
        from pivy import coin
        sep = coin.SoSeparator()
        curve = fit.bspline
        n = 400
        pts = [tuple(curve.value(curve.FirstParameter + (curve.LastParameter - curve.FirstParameter) * i / (n - 1)))[:2]
               for i in range(n)]
        matrix = fit.placement.toMatrix()
        sep.addChild(coin_lines.polylines_node([pts], FIT_COLOR, 3.0, matrix))
        if show_comb:
            c = comb.fit_comb(fit, teeth)
            sep.addChild(coin_lines.polylines_node(c.polylines(), COMB_COLOR, 1.2, matrix))
        if show_source_comb:
            c = comb.edges_comb(fit.sampled.chain, fit.placement, teeth)
            sep.addChild(coin_lines.polylines_node(c.polylines(), SOURCE_COMB_COLOR, 1.0, matrix))
        self.graph = view.getSceneGraph()
        self.graph.addChild(sep)
        self.node = sep

    def clear(self):
        if self.node is not None and self.graph is not None:
            self.graph.removeChild(self.node)
        self.node = None
        self.graph = None
