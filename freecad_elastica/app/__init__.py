"""FreeCAD-facing, headless side of the workbench (works in ``freecadcmd``).

Rooms: ``edges_in`` (selection and edges -> planar samples), ``fitting``
(options, the engine call, results), ``geometry_out`` (fitted curve -> Part
geometry and sketches), ``fit_feature`` (the parametric ``ElasticaFit``),
``comb`` (curvature combs), ``api`` (the console functions).  Nothing here
imports FreeCADGui.
"""
