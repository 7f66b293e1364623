"""FreeCAD-facing, headless side of the workbench (works in ``freecadcmd``).

Rooms: ``edges_in`` (selection and edges -> planar samples), ``fitting``
(options, the engine call, results), ``geometry_out`` (fitted curve -> Part
geometry and sketches), ``fit_feature`` (the parametric ``ElasticaFit``,
single or piecewise), ``piecewise_*`` (the chain of elastica: input, fit,
the shared piecewise recompute ``piecewise_mode``, the older
``ElasticaPiecewise`` feature, its console API), ``surface_*`` (Rationalize
Surface: a face cut by parallel planes, its sections fitted as one family,
the ``ElasticaSurface`` feature, its console API), ``comb`` (curvature combs),
``api`` (the console functions).  Nothing here imports FreeCADGui.
"""
