"""The console API: ``fit_edge``, ``fit_sketch``, ``make_fit``.

Each function works headless (``freecadcmd``).  Everything that can fail —
reading the edges, the engine's fit, the B-spline within tolerance — runs
before the document is touched; the document change itself is one undo
transaction, removed again if anything goes wrong, so a failed call leaves
the document as it was.

Options (all keywords, defaults in :data:`fitting.DEFAULTS`):
``model`` "continuous" | "discrete", ``samples`` (points by arc length),
``tolerance`` (mm, B-spline vs exact elastica), ``fix_endpoints``,
``fix_tangents``, ``segments`` (discrete N, 0 = automatic), ``max_iter``,
``output`` "bspline" | "polyline" | "both", ``construction``.
"""

import contextlib

import FreeCAD as App
import Part

from . import edges_in, fitting
from .errors import FitInputError

__all__ = ["fit_edge", "fit_sketch", "make_fit", "FitInputError",
           "fit_sketch_piecewise", "make_piecewise_fit", "export_segment_table",
           "design_between_edges", "make_design", "rationalize_face", "export_surface_table"]


#: document name -> depth of open document_change blocks
_OPEN = {}


@contextlib.contextmanager
def document_change(doc, title):
    """One undo transaction; on error abort it and remove what was added.

    Nested use joins the outer transaction, so that a task panel writing a
    sketch and a feature makes one undo step.
    """
    before = set(o.Name for o in doc.Objects)
    outer = _OPEN.get(doc.Name, 0)
    if not outer:
        doc.openTransaction(title)
    _OPEN[doc.Name] = outer + 1
    try:
        yield
    except BaseException:
        _OPEN[doc.Name] = outer
        if not outer:
            doc.abortTransaction()
        for name in set(o.Name for o in doc.Objects) - before:
            if doc.getObject(name) is not None:
                doc.removeObject(name)  # undo may be off (freecadcmd): clean up by hand
        raise
    _OPEN[doc.Name] = outer
    if not outer:
        doc.commitTransaction()


def _edges_of(edge):
    if isinstance(edge, Part.Shape):
        if edge.isNull() or not edge.Edges:
            raise FitInputError("the shape has no edges to fit")
        return edge.Edges
    try:
        edges = list(edge)
    except TypeError:
        raise FitInputError("fit_edge needs a Part edge, a wire, or a list of edges; got %r"
                            % (edge,)) from None
    if not all(isinstance(e, Part.Edge) for e in edges):
        raise FitInputError("fit_edge needs Part edges; got %r" % (edges,))
    return edges


def fit_edge(edge, placement=None, **options):
    """Fit an elastica to a planar edge, wire or chain of edges (global coordinates).

    ``placement`` fixes the plane (its XY plane must hold the edge); by
    default the edge's own plane is found.  The document is not changed.
    Returns a :class:`fitting.PlanarFit`: ``.result`` the engine's FitResult
    (plane coordinates), ``.curve`` the B-spline in global coordinates,
    ``.bspline`` the same in plane coordinates, ``.deviation``,
    ``.placement``; ``result, curve = fit_edge(e)`` also works.
    """
    opts = fitting.options(**options)
    curve = edges_in.planar_curve(None, (), opts["samples"], edges=_edges_of(edge),
                                  placement=placement)
    return fitting.fit_planar(curve, opts)


def _sketch_and_edges(sketch, edges):
    if not edges_in.is_sketch(sketch):
        raise FitInputError("fit_sketch needs a Sketcher sketch; got %r" % (sketch,))
    names = []
    for e in edges or ():
        names.append("Edge%d" % e if isinstance(e, int) else str(e))
    return names


def fit_sketch(sketch, edges=None, name="ElasticaSketch", **options):
    """Fit ``sketch`` (or its ``edges``: names "Edge2" or 1-based numbers) and
    write the result into a new sketch with the source's placement.

    Returns the new ``Sketcher::SketchObject``; the source is not changed.
    The output holds the B-spline and/or the polyline (``output``), as
    construction geometry if ``construction``.  For the fit's numbers use
    :func:`fit_edge` (no document change) or :func:`make_fit` (parametric).
    """
    names = _sketch_and_edges(sketch, edges)
    opts = fitting.options(**options)
    fit = fit_planar_selection(sketch, names, opts)
    return write_fit_sketch(sketch.Document, fit, name=name)


def fit_planar_selection(obj, subnames, opts):
    """Sample the selection and fit it (no document change)."""
    curve = edges_in.planar_curve(obj, subnames, opts["samples"])
    return fitting.fit_planar(curve, opts)


def write_fit_sketch(doc, fit, name="ElasticaSketch"):
    """Write a finished PlanarFit as a new sketch, in one transaction."""
    from . import geometry_out
    label = None
    if fit.sampled.source is not None:
        label = "%s_elastica" % fit.sampled.source.Label
    v = fit.values()
    if fit.options["model"] == "discrete":
        spline = ("smooth B-spline through its %d vertices, %.2g mm from the polyline"
                  % (len(fit.result.points), v["Deviation"]))
    else:
        spline = "B-spline within %.2g mm (tolerance %g)" % (v["Deviation"], fit.options["tolerance"])
    summary = ("%s elastica: %s; samples within %.3g mm of the fit, R4 %.3g"
               % (fit.options["model"], spline, v["FitDistance"], v["R4"]))
    with document_change(doc, "Fit Elastica sketch"):
        sketch = geometry_out.write_sketch(doc, fit.placement, fit.local_geometries(),
                                           fit.options["construction"], name, label)
        sketch.Label2 = summary  # the tree's Description column
        sketch.recompute()
    App.Console.PrintMessage("%s: %s\n" % (sketch.Label, summary))
    return sketch


def _source_of(source, subnames):
    if isinstance(source, (tuple, list)) and len(source) == 2 and hasattr(source[0], "Document"):
        source, subnames = source[0], source[1]
    if isinstance(subnames, str):
        subnames = [subnames]
    subnames = ["Edge%d" % s if isinstance(s, int) else str(s) for s in subnames or ()]
    if not hasattr(source, "Document"):
        raise FitInputError("make_fit needs a document object (a sketch or a shape); got %r"
                            % (source,))
    return source, subnames


def make_fit(source, subnames=(), name="ElasticaFit", mode="single", **options):
    """Create the parametric ``ElasticaFit`` for ``source`` and return it.

    ``source`` is a sketch, a document object with ``subnames`` (edge names),
    or an ``(object, [edge names])`` pair.  The fit is made (and any error
    raised) before the object is added; it recomputes whenever the source
    changes.  A view provider is attached only when the GUI is up.
    ``mode="piecewise"`` makes it a chain of elastica, with the options of
    :func:`make_piecewise_fit`.
    """
    if mode == "piecewise":
        return make_piecewise_fit(source, subnames, name, **options)
    if mode != "single":
        raise FitInputError("mode must be 'single' or 'piecewise'; got %r" % (mode,))
    source, subnames = _source_of(source, subnames)
    opts = fitting.options(**options)
    fit = fit_planar_selection(source, subnames, opts)
    return add_fit_feature(source, subnames, fit, name)


def add_fit_feature(source, subnames, fit, name="ElasticaFit"):
    """Add an ElasticaFit for a finished PlanarFit (no second engine run)."""
    from . import fit_feature
    doc = source.Document
    with document_change(doc, "Fit Elastica"):
        obj = doc.addObject("Part::FeaturePython", name)
        proxy = fit_feature.ElasticaFit(obj)
        obj.Label = "%s_fit" % source.Label
        obj.Source = (source, list(subnames))
        fit_feature.set_options(obj, fit.options)
        proxy.cache = (proxy.inputs_key(obj, fit.sampled, fit_feature.options_of(obj)), fit)
        if App.GuiUp:
            from ..gui import view_provider
            view_provider.ViewProviderElasticaFit(obj.ViewObject)
        obj.recompute()
        if obj.Kind == "failed":
            raise FitInputError(obj.Status)
    return obj


# the piecewise fit and Elastica Between Ends live in modules of their own
from .piecewise_api import (fit_sketch_piecewise, make_piecewise_fit,  # noqa: E402,F401
                            export_segment_table)
from .design_api import design_between_edges, make_design  # noqa: E402,F401
from .surface_api import rationalize_face, export_surface_table  # noqa: E402,F401
