"""What the view providers of the three parametric features share: icon, edit on double-click.

Subclasses set ``ICON`` and ``MENU_TEXT`` and implement ``open_panel(obj)``;
a failed recompute's Status goes to the status bar (``report_status``).
State lives in the objects' properties, so the proxies pickle to nothing
(both spellings: ``__getstate__`` for 1.0, ``dumps`` for 0.20).
"""

import FreeCAD as App
import FreeCADGui as Gui

from . import resources


def source_link(obj):
    """(object, subnames) of a feature's Source link, or None (with a message)."""
    src = obj.Source
    if not src or src[0] is None:
        App.Console.PrintError("%s has no source to fit\n" % obj.Label)
        return None
    return src[0], list(src[1] or ())


def report_status(obj):
    """A failed recompute also says why in the status bar (the tree shows the error mark)."""
    status = str(getattr(obj, "Status", ""))
    if status.startswith("failed"):
        from PySide import QtCore
        text = "%s %s" % (obj.Label, status)
        # after the recompute: FreeCAD's own "Recompute failed!" would replace it
        QtCore.QTimer.singleShot(0, lambda: Gui.getMainWindow().statusBar().showMessage(text, 15000))


class EditableViewProvider:
    ICON = ""
    MENU_TEXT = "Edit"

    def attach(self, vobj):
        self.Object = vobj.Object

    def getIcon(self):
        return resources.icon(self.ICON)

    def updateData(self, obj, prop):
        if prop == "Status":
            report_status(obj)

    def onChanged(self, vobj, prop):
        return None

    def doubleClicked(self, vobj):
        Gui.ActiveDocument.setEdit(vobj.Object.Name, 0)
        return True

    def setupContextMenu(self, vobj, menu):
        action = menu.addAction(self.MENU_TEXT)
        action.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object.Name, 0))

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return False  # let FreeCAD handle transform and other modes
        return self.open_panel(vobj.Object)

    def open_panel(self, obj):
        return False

    def unsetEdit(self, vobj, mode=0):
        if mode != 0:
            return False
        Gui.Control.closeDialog()
        return True

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None
