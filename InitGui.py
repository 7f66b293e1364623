# Elastica Workbench: GUI start-up.  The workbench class only names things;
# commands and their modules load when the workbench is first activated.
import FreeCADGui as Gui


class ElasticaWorkbench(Gui.Workbench):
    """Fair planar curves by Euler elastica (continuous and discrete)."""

    MenuText = "Elastica"
    ToolTip = "Fair planar curves by Euler elastica"

    def __init__(self):
        # FreeCAD runs this file with separate globals and locals, so helpers
        # defined at its top level are not visible here: import in place.
        # find_spec locates the package without importing it (no numpy at start-up).
        import os
        import importlib.util
        root = os.path.dirname(os.path.dirname(importlib.util.find_spec("freecad_elastica").origin))
        self.__class__.Icon = os.path.join(root, "resources", "icons", "ElasticaWorkbench.svg")

    def Initialize(self):
        from freecad_elastica.gui import commands
        commands.register()
        for title, names in commands.TOOLBARS:
            self.appendToolbar(title, names)
        self.appendMenu("&Elastica", commands.MENU)

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def ContextMenu(self, recipient):
        from freecad_elastica.gui import commands
        if recipient == "View":
            self.appendContextMenu("Elastica", commands.MENU)

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(ElasticaWorkbench())

# Edit > Preferences > Elastica, there from start-up (the page is a .ui file: no numpy loaded)
try:
    import os as _os
    import importlib.util as _util
    _root = _os.path.dirname(_os.path.dirname(_util.find_spec("freecad_elastica").origin))
    Gui.addPreferencePage(_os.path.join(_root, "resources", "ui", "preferences.ui"), "Elastica")
except Exception as _exc:  # never keep FreeCAD from starting
    import FreeCAD as _App
    _App.Console.PrintWarning("Elastica: no preferences page: %s\n" % _exc)
