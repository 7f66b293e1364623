"""View provider of ``ElasticaPiecewise``: icon, double-click to edit.

Keep the module path and class name: saved documents name them.
"""

import FreeCAD as App
import FreeCADGui as Gui

from . import resources

PIECES_COLOR = (0.1, 0.6, 0.3)


class ViewProviderElasticaPiecewise:
    def __init__(self, vobj):
        vobj.Proxy = self
        vobj.LineColor = PIECES_COLOR
        vobj.LineWidth = 3.0
        vobj.PointSize = 6.0  # the joins show as the wire's vertices

    def attach(self, vobj):
        self.Object = vobj.Object

    def getIcon(self):
        return resources.icon("ElasticaPiecewise")

    def updateData(self, obj, prop):
        return None

    def onChanged(self, vobj, prop):
        return None

    def doubleClicked(self, vobj):
        Gui.ActiveDocument.setEdit(vobj.Object.Name, 0)
        return True

    def setupContextMenu(self, vobj, menu):
        action = menu.addAction("Edit piecewise elastica")
        action.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object.Name, 0))

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return False
        from . import piecewise_panel
        obj = vobj.Object
        src = obj.Source
        if not src or src[0] is None:
            App.Console.PrintError("%s has no source to fit\n" % obj.Label)
            return False
        Gui.Control.showDialog(piecewise_panel.PiecewiseTaskPanel(src[0], list(src[1] or ()),
                                                                  feature=obj))
        return True

    def unsetEdit(self, vobj, mode=0):
        if mode != 0:
            return False
        Gui.Control.closeDialog()
        return True

    # state lives in properties (both spellings, 0.20 and 1.0)
    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None
