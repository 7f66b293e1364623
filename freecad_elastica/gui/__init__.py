"""GUI side of the workbench: commands, task panels, view providers.

The fit task panel (``task_panel``) holds a mode box over two pages:
``fit_page`` (one elastica) and ``piecewise_panel`` (a chain of elastica).
Rationalize Surface: ``surface_panel`` takes the inputs, ``surface_job`` fits
the face's sections in a background process and adds or updates the feature
(view provider ``surface_view``).

Imported only when FreeCADGui is up; it calls the headless ``app`` package,
never the other way round (except the view provider attached by ``app.api``
when the GUI is up).
"""
