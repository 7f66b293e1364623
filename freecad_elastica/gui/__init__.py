"""GUI side of the workbench: commands, task panel, view provider.

Imported only when FreeCADGui is up; it calls the headless ``app`` package,
never the other way round (except the view provider attached by ``app.api``
when the GUI is up).
"""
