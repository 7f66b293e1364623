"""Console API of the piecewise fit: ``fit_sketch_piecewise``, ``make_piecewise_fit``,
``export_segment_table`` (re-exported by :mod:`.api`).

As for the single fits, everything that can fail runs before the document
is touched, and the change itself is one undo transaction that is removed
again if anything goes wrong.  Closed loops are accepted here.

Options (keywords, defaults in :data:`piecewise_fit.DEFAULTS`):
``tolerance`` (mm, chain vs source), ``continuity`` "G0" | "G1" | "G2",
``model`` "continuous" | "discrete" (discrete elastica pieces, G0 or G1), ``samples``, ``hold_ends``, ``no_inflection``, ``max_curvature`` (1/mm,
0 = none), ``max_length`` (mm, 0 = none), ``max_segments``,
``spline_tolerance`` (mm, each B-spline vs its elastica), ``construction``.
"""

import json
import os

import FreeCAD as App

from . import edges_in, piecewise_fit, piecewise_input
from .errors import FitInputError


def fit_selection(obj, subnames, opts):
    """Sample the selection (open chain or closed loop) and fit it; no document change."""
    curve = piecewise_input.planar_curve(obj, subnames, opts["samples"])
    return piecewise_fit.fit_planar(curve, opts)


def _edge_names(edges):
    return ["Edge%d" % e if isinstance(e, int) else str(e) for e in edges or ()]


def fit_sketch_piecewise(sketch, edges=None, name="ElasticaPiecewiseSketch", **options):
    """Fit ``sketch`` (or its ``edges``) by a chain of elastica and write a new sketch.

    The new sketch has the source's placement and holds one B-spline per
    piece, tied at every join (the closing one of a loop too) by a
    coincident (G0) or endpoint tangent (G1, G2) constraint.  Returns the
    sketch; the source is not changed.
    """
    if not edges_in.is_sketch(sketch):
        raise FitInputError("fit_sketch_piecewise needs a Sketcher sketch; got %r" % (sketch,))
    opts = piecewise_fit.options(**options)
    fit = fit_selection(sketch, _edge_names(edges), opts)
    return write_piecewise_sketch(sketch.Document, fit, name=name)


def write_piecewise_sketch(doc, fit, name="ElasticaPiecewiseSketch"):
    """Write a finished PlanarPiecewise as a new sketch, in one transaction."""
    from .api import document_change
    label = "%s_pieces" % fit.sampled.source.Label if fit.sampled.source is not None else None
    summary = fit.summary()
    with document_change(doc, "Fit Piecewise Elastica sketch"):
        sketch = piecewise_fit.write_sketch(doc, fit, name, label)
        sketch.Label2 = summary
        sketch.recompute()
    App.Console.PrintMessage("%s: %s\n" % (sketch.Label, summary))
    return sketch


def make_piecewise_fit(source, subnames=(), name="ElasticaFit", **options):
    """Create the parametric ``ElasticaFit`` in piecewise mode for ``source``; return it.

    ``source`` is a sketch, a document object with ``subnames`` (edge
    names), or an ``(object, [edge names])`` pair.  The fit runs (and any
    error is raised) before the object is added; it refits whenever the
    source or an option changes.  The options land on the feature's
    properties: ``tolerance`` on ``FitTolerance``, ``spline_tolerance`` on
    ``Tolerance``, the others on their namesakes (``Continuity``, ...).
    """
    from .api import _source_of
    source, subnames = _source_of(source, subnames)
    opts = piecewise_fit.options(**options)
    fit = fit_selection(source, subnames, opts)
    return add_piecewise_feature(source, subnames, fit, name)


def add_piecewise_feature(source, subnames, fit, name="ElasticaFit"):
    """Add an ElasticaFit (Mode piecewise) for a finished PlanarPiecewise (no second
    engine run)."""
    from . import fit_feature
    from .api import document_change
    doc = source.Document
    with document_change(doc, "Fit Piecewise Elastica"):
        obj = doc.addObject("Part::FeaturePython", name)
        proxy = fit_feature.ElasticaFit(obj)
        obj.Label = "%s_pieces" % source.Label
        obj.Source = (source, list(subnames))
        obj.Mode = "piecewise"
        proxy.piecewise.set_options(obj, fit.options)
        proxy.adopt_pieces(obj, fit)
        if App.GuiUp:
            from ..gui import view_provider
            view_provider.ViewProviderElasticaFit(obj.ViewObject)
        obj.recompute()
        if obj.Status.startswith("failed"):
            raise FitInputError(obj.Status)
    return obj


def segment_table(source):
    """The engine's SegmentTable of a PlanarPiecewise, a PiecewiseResult, or a
    feature in piecewise mode (ElasticaFit, ElasticaPiecewise)."""
    from ..engine.piecewise import SegmentTable
    result = getattr(source, "result", source)
    table = getattr(result, "table", None)
    if table is not None:
        return table
    # a fit rebuilt from a saved feature, or the feature itself: the stored JSON
    text = getattr(source, "table_json", None) or getattr(source, "SegmentTable", "")
    if not text:
        raise FitInputError("%s has no segment table: recompute it first"
                            % getattr(source, "Label", source))
    data = json.loads(text)
    # the stored columns as they are: a discrete chain's differ from a continuous one's
    return SegmentTable(data["rows"], (), columns=data["columns"])


def export_segment_table(source, path, fmt=None):
    """Write the segment table of ``source`` to ``path`` as CSV or JSON.

    ``fmt`` "csv" | "json"; by default the file's extension decides.
    Returns the path written.
    """
    fmt = (fmt or os.path.splitext(str(path))[1].lstrip(".") or "csv").lower()
    if fmt not in ("csv", "json"):
        raise FitInputError("the segment table is written as csv or json; got %r" % fmt)
    table = segment_table(source)
    text = table.to_csv() if fmt == "csv" else piecewise_fit.table_json(table)
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    App.Console.PrintMessage("segment table (%d pieces) written to %s\n" % (len(table), path))
    return path
