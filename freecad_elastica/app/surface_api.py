"""Console API of Rationalize Surface: ``rationalize_face``, ``add_surface_feature``,
``export_surface_table`` (re-exported by :mod:`.api`).

As for the fits, everything that can fail (the face, the planes, the
engine) runs before the document is touched; the change is one undo
transaction, removed again if anything goes wrong.
"""

import FreeCAD as App
import Part

from . import surface_feature, surface_fit, surface_sections
from .errors import FitInputError


def _face_source(face, doc):
    """(object, subnames, doc) for ``face``: an (object, "FaceN") pair, an object whose shape
    is one face, or a bare Part.Face (added to ``doc`` as a Part::Feature by the caller)."""
    if isinstance(face, (tuple, list)) and len(face) == 2 and hasattr(face[0], "Document"):
        obj, subs = face
        subs = [subs] if isinstance(subs, str) else list(subs or ())
        return obj, subs, obj.Document
    if hasattr(face, "Document") and hasattr(face, "Shape"):
        return face, [], face.Document
    if isinstance(face, Part.Shape):
        if face.isNull() or face.ShapeType != "Face":
            raise FitInputError("rationalize_face needs a face; got a %s"
                                % ("null shape" if face.isNull() else face.ShapeType))
        doc = doc or App.ActiveDocument
        if doc is None:
            raise FitInputError("rationalize_face: a bare Part.Face needs a document (doc=...)")
        return None, [], doc
    raise FitInputError("rationalize_face needs a face: an (object, 'FaceN') pair, an object "
                        "whose shape is one face, or a Part.Face; got %r" % (face,))


def rationalize_face(face, normal, count, tolerance, continuity="G1", samples=200, doc=None,
                     name="ElasticaSurface", spacing=None):
    """Create the parametric ``ElasticaSurface`` for ``face``; return it.

    ``normal``: the cutting planes' normal (a vector or 3 numbers); ``count``
    planes spread over the face's extent along it; ``tolerance`` (mm) the
    largest distance of each section from its chain; ``continuity`` "G0",
    "G1" or "G2"; ``samples`` points per section; ``spacing`` (mm), if given,
    replaces ``count``: one plane every ``spacing``, centred on the face.  A bare ``Part.Face`` is
    first added to ``doc`` (default: the active document) as a Part::Feature
    "SurfaceSource", in the same undo step.  The fit runs before the
    document is touched; the feature then recomputes whenever the face
    changes.
    """
    src, subs, doc = _face_source(face, doc)
    part_face = face if src is None else surface_feature.source_face(src, subs)
    normal = App.Vector(*surface_sections.unit_normal(normal).tolist())
    opts = surface_fit.options(count=count, tolerance=tolerance, continuity=continuity,
                               samples=samples, spacing=spacing or 0.0)
    fit = surface_fit.fit_face(part_face, normal, opts)
    return add_surface_feature(doc, src, subs, normal, fit, name, bare_face=part_face)


def add_surface_feature(doc, src, subs, normal, fit, name="ElasticaSurface", bare_face=None):
    """Add an ElasticaSurface for a finished SurfaceFit (no second engine run), in one
    transaction; ``src`` None adds ``bare_face`` as a Part::Feature first."""
    from .api import document_change
    with document_change(doc, "Rationalize Surface"):
        if src is None:
            src = doc.addObject("Part::Feature", "SurfaceSource")
            src.Shape = bare_face
        obj = doc.addObject("Part::FeaturePython", name)
        proxy = surface_feature.ElasticaSurface(obj)
        obj.Label = "%s_rationalized" % src.Label
        obj.Source = (src, list(subs))
        obj.Normal = App.Vector(normal)
        surface_feature.set_options(obj, fit.opts)
        proxy.adopt(fit)
        if App.GuiUp:
            from ..gui import surface_view
            surface_view.ViewProviderElasticaSurface(obj.ViewObject)
        obj.recompute()
        if obj.Status.startswith("failed"):
            raise FitInputError(obj.Status)
    App.Console.PrintMessage("%s: %s\n" % (obj.Label, obj.Status))
    return obj


def update_surface_feature(obj, normal, fit):
    """Give an ElasticaSurface new inputs and their finished SurfaceFit (no second engine
    run), in one transaction."""
    from .api import document_change
    with document_change(obj.Document, "Edit %s" % obj.Label):
        obj.Normal = App.Vector(*tuple(normal))
        surface_feature.set_options(obj, fit.opts)
        obj.Proxy.adopt(fit)
        obj.Document.recompute()
        if obj.Status.startswith("failed"):
            raise FitInputError(obj.Status)
    return obj


def export_surface_table(obj, path):
    """Write the blade table (CSV, one row per section and piece) of an ElasticaSurface."""
    text = getattr(obj, "Table", "")
    if not text:
        raise FitInputError("%s has no blade table: recompute it first" % getattr(obj, "Label", obj))
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    App.Console.PrintMessage("blade table (%d rows) written to %s\n"
                             % (len(text.splitlines()) - 1, path))
    return path
