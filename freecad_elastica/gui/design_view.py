"""View provider of ``ElasticaDesign``: icon, double-click to edit.

Keep the module path and class name: saved documents name them.
"""

import FreeCADGui as Gui

from . import resources

DESIGN_COLOR = (0.55, 0.2, 0.7)


class ViewProviderElasticaDesign:
    def __init__(self, vobj):
        vobj.Proxy = self
        vobj.LineColor = DESIGN_COLOR
        vobj.LineWidth = 3.0
        vobj.PointSize = 6.0  # the polyline vertices

    def attach(self, vobj):
        self.Object = vobj.Object

    def getIcon(self):
        return resources.icon("ElasticaDesign")

    def updateData(self, obj, prop):
        return None

    def onChanged(self, vobj, prop):
        return None

    def doubleClicked(self, vobj):
        Gui.ActiveDocument.setEdit(vobj.Object.Name, 0)
        return True

    def setupContextMenu(self, vobj, menu):
        action = menu.addAction("Edit elastica design")
        action.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object.Name, 0))

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return False
        from . import design_panel
        obj = vobj.Object
        Gui.Control.showDialog(design_panel.DesignTaskPanel(feature=obj))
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
