"""What the user selected, read cheaply (IsActive runs on every GUI update)."""

import FreeCADGui as Gui

from ..app import edges_in


def items():
    """[(object, [edge names])] of the current selection, one entry per object."""
    out = []
    for sel in Gui.Selection.getSelectionEx():
        obj = sel.Object
        if obj is None:
            continue
        out.append((obj, [n for n in sel.SubElementNames if n]))
    return out


def usable(found=None):
    """True for one sketch, or edges of one object; no sampling, no engine."""
    found = items() if found is None else found
    if len(found) != 1:
        return False
    obj, subs = found[0]
    if subs:
        return all(n.startswith("Edge") for n in subs) and edges_in.has_edges(obj)
    return edges_in.is_sketch(obj) and edges_in.has_edges(obj)


def fit_objects(found=None):
    """Selected ElasticaFit features (for the comb toggle)."""
    found = items() if found is None else found
    return [obj for obj, _ in found
            if getattr(getattr(obj, "Proxy", None), "__class__", None).__name__ == "ElasticaFit"]


def end_picks(found=None):
    """Two ((object, "EdgeN" | "VertexN")) picks for Elastica Between Ends, or None."""
    found = items() if found is None else found
    picks = [(obj, sub) for obj, subs in found for sub in subs]
    if len(picks) != 2 or len(picks) != sum(len(subs) for _, subs in found):
        return None
    for obj, sub in picks:
        if not (sub.startswith("Edge") or sub.startswith("Vertex")) or not edges_in.has_edges(obj):
            return None
    return picks


def face_pick(found=None):
    """(object, "FaceN") when exactly one face of one object is selected, else None."""
    found = items() if found is None else found
    if len(found) != 1 or len(found[0][1]) != 1 or not found[0][1][0].startswith("Face"):
        return None
    obj, subs = found[0]
    shape = getattr(obj, "Shape", None)
    return (obj, subs[0]) if shape is not None and not shape.isNull() else None
