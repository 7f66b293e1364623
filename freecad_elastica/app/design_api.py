"""Console API of Elastica Between Ends: ``design_between_edges``, ``make_design``
(re-exported by :mod:`.api`).

Each end is picked as ``(object, "EdgeN")`` — the edge's free end, the curve
continuing it tangentially — or ``(object, "VertexN")`` — a vertex, the
direction continuing the edge that ends there, or given as ``start_angle``
/ ``end_angle`` (degrees, in the plane).  The design runs before the
document is touched; the change is one undo transaction.

Options (keywords, defaults in :data:`design_curve.DEFAULTS`): ``kind``,
``N`` (interior joints), ``alpha``, ``beta`` (< 0 = the kind's default),
``K`` and ``m`` (0 = default), ``start_angle``, ``end_angle``, ``output``
"both" | "polyline" | "bspline", ``construction``.
"""

import FreeCAD as App

from . import design_curve, geometry_out
from .errors import FitInputError


def _pick(pick, what):
    try:
        obj, sub = pick
    except (TypeError, ValueError):
        raise FitInputError("%s must be an (object, 'EdgeN' or 'VertexN') pair; got %r"
                            % (what, pick)) from None
    if isinstance(sub, (list, tuple)):
        if len(sub) != 1:
            raise FitInputError("%s must name one edge or vertex; got %r" % (what, sub))
        sub = sub[0]
    if not hasattr(obj, "Document"):
        raise FitInputError("%s must be a document object with an edge or vertex; got %r"
                            % (what, obj))
    return obj, str(sub)


def design_between_edges(start, end, name="ElasticaDesignSketch", **options):
    """Design the curve between two picks and write it into a new sketch.

    The sketch lies in the picks' plane (the source sketch's placement when
    both come from one sketch) and holds the polyline (consecutive links
    coincident) and/or the B-spline through its vertices.  Returns the
    sketch; the picked geometry is not changed.
    """
    first, second = _pick(start, "start"), _pick(end, "end")
    opts = design_curve.options(**options)
    design = design_curve.design_planar(first, second, opts)
    return write_design_sketch(first[0].Document, design, name)


def write_design_sketch(doc, design, name="ElasticaDesignSketch"):
    """Write a finished PlanarDesign as a new sketch, in one transaction."""
    from .api import document_change
    summary = design.summary()
    with document_change(doc, "Elastica Between Ends sketch"):
        sketch = geometry_out.write_sketch(doc, design.placement, design.local_geometries(),
                                           design.options["construction"], name,
                                           "%s_design" % design.ends[0].obj.Label)
        sketch.Label2 = summary
        sketch.recompute()
    App.Console.PrintMessage("%s: %s\n" % (sketch.Label, summary))
    return sketch


def make_design(start, end, name="ElasticaDesign", **options):
    """Create the parametric ``ElasticaDesign`` between two picks and return it.

    It designs again whenever the picked geometry or an option changes.
    """
    first, second = _pick(start, "start"), _pick(end, "end")
    opts = design_curve.options(**options)
    design = design_curve.design_planar(first, second, opts)
    return add_design_feature(first, second, design, name)


def add_design_feature(first, second, design, name="ElasticaDesign"):
    """Add an ElasticaDesign for a finished PlanarDesign (no second engine run)."""
    from . import design_feature
    from .api import document_change
    doc = first[0].Document
    with document_change(doc, "Elastica Between Ends"):
        obj = doc.addObject("Part::FeaturePython", name)
        proxy = design_feature.ElasticaDesign(obj)
        obj.Label = "%s_design" % first[0].Label
        obj.Start = (first[0], [first[1]])
        obj.End = (second[0], [second[1]])
        opts = design.options
        design_feature.set_options(obj, opts)
        if opts["start_angle"] is not None or opts["end_angle"] is not None:
            import math
            obj.StartAngle = math.degrees(design.a0)
            obj.EndAngle = math.degrees(design.a1)
        proxy.pending = design
        if App.GuiUp:
            from ..gui import design_view
            design_view.ViewProviderElasticaDesign(obj.ViewObject)
        obj.recompute()
        if obj.Status.startswith("failed"):
            raise FitInputError(obj.Status)
    return obj
