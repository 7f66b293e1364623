"""The piecewise recompute shared by ``ElasticaFit`` (Mode "piecewise") and ``ElasticaPiecewise``.

The two features hold the same piecewise options under partly different
property names (ElasticaFit's ``Tolerance`` is already the B-spline
tolerance, so there the chain's tolerance is ``FitTolerance``); a
:class:`PiecewiseProperties` maps option names to one feature's properties.
The results (``PIECEWISE_RESULTS``) have the same names in both.

All state lives in properties: the pieces' seven parameters (``PiecesData``,
JSON) and what they were fitted from (``InputsKey``: an options digest, the
samples and the plane).  A recompute runs the engine only when the source's
samples, its plane or an option changed, so a reopened document rebuilds its
shape from the stored pieces without fitting again.
"""

import hashlib
import json

import numpy as np

from . import piecewise_discrete, piecewise_fit, piecewise_input, property_layout
from .errors import FitInputError
from .feature_properties import add_missing_properties

#: (type, name, tooltip) of the read-only piecewise results, the same in both features
PIECEWISE_RESULTS = (
    ("App::PropertyInteger", "Pieces", "Number of elastica pieces (piecewise mode)"),
    ("App::PropertyBool", "Closed", "The source is a closed loop (piecewise mode)"),
    ("App::PropertyLength", "MaxDistance", "Largest distance of a piece from the source"),
    ("App::PropertyLength", "Deviation", "Largest distance of a B-spline from its piece"),
    ("App::PropertyBool", "Converged", "Every piece meets the tolerance and the limits"),
    ("App::PropertyString", "Status", "ok, or why the last fit failed"),
    ("App::PropertyString", "SegmentTable", "The segment table for fabrication (JSON)"),
    ("App::PropertyString", "PiecesData", "The pieces' parameters (JSON; rebuilt on reopen)"),
    ("App::PropertyString", "InputsKey", "The options (digest), samples and plane of the last fit"),
)
#: values of the piecewise results when there is no piecewise fit
CLEARED = {"Pieces": 0, "Closed": False, "MaxDistance": 0.0, "Deviation": 0.0,
           "Converged": False, "SegmentTable": "", "PiecesData": "", "InputsKey": ""}


class PiecewiseProperties:
    """The piecewise inputs of one feature class: (type, name, tooltip, option) rows."""

    def __init__(self, inputs):
        self.inputs = tuple(inputs)
        self.property_of = {opt: name for _, name, _, opt in self.inputs if opt}

    def ensure(self, obj):
        """Add the missing inputs and results (older documents gain them)."""
        add_missing_properties(obj, self.inputs, PIECEWISE_RESULTS, piecewise_fit.DEFAULTS, {
            "Continuity": (piecewise_fit.CONTINUITIES, "continuity"),
            "Model": (piecewise_fit.MODELS, "model")})
        property_layout.retype(obj, property_layout.unit_types(self.inputs + PIECEWISE_RESULTS))
        for name in ("PiecesData", "InputsKey"):
            obj.setEditorMode(name, 2)  # hidden: the proxy's memory

    def options_of(self, obj, **extra):
        given = {opt: getattr(obj, prop) for opt, prop in self.property_of.items()}
        given.update(extra)
        return piecewise_fit.options(**given)

    def set_options(self, obj, opts):
        for opt, prop in self.property_of.items():
            if opt in opts and getattr(obj, prop) != opts[opt]:
                setattr(obj, prop, opts[opt])


#: samples kept in a key, and how far a saved and reopened number may move (FCStd
#: keeps about 12 significant digits, so an exact digest would miss after reopening)
KEY_POINTS = 500
KEY_RTOL = 1e-9


def inputs_key(curve, opts):
    """What a fit depends on, as text: a digest of the options, then (JSON) the
    placement and the samples (every one, or KEY_POINTS of them evenly spread)."""
    h = hashlib.sha1()
    # the default model is left out, so documents saved before the option existed keep
    # their digest and are not refitted on the first recompute
    h.update(repr(sorted((k, v) for k, v in opts.items() if k != "construction"
                         and not (k == "model" and v == "continuous"))).encode())
    h.update(b"closed" if curve.closed else b"open")
    pts = np.asarray(curve.points, float)
    step = max(1, len(pts) // KEY_POINTS)
    numbers = {"n": len(pts), "points": pts[::step].tolist(),
               "placement": [float(v) for v in curve.placement.toMatrix().A]}
    return h.hexdigest() + " " + json.dumps(numbers)


def same_inputs(a, b):
    """True when two inputs_key texts name the same options and, to round-off, the same
    samples and plane."""
    if not (a and b and " " in a and " " in b):  # an older document's bare digest: refit
        return False
    (da, ja), (db, jb) = a.split(" ", 1), b.split(" ", 1)
    if da != db:
        return False
    na, nb = json.loads(ja), json.loads(jb)
    if na["n"] != nb["n"] or len(na["points"]) != len(nb["points"]):
        return False
    pa, pb = np.array(na["points"]), np.array(nb["points"])
    size = 1.0 + float(np.abs(pa).max())
    return (float(np.abs(pa - pb).max()) <= KEY_RTOL * size
            and float(np.abs(np.subtract(na["placement"], nb["placement"])).max())
            <= KEY_RTOL * (1.0 + float(np.abs(na["placement"]).max())))


class StoredResult:
    """Enough of a PiecewiseResult, rebuilt from ``PiecesData`` after reopening
    (``model`` absent in older documents: continuous)."""

    def __init__(self, data):
        from ..engine import Elastica
        self.model = data.get("model", "continuous")
        if self.model == "discrete":
            self.segments = [piecewise_discrete.StoredDiscreteSegment(d) for d in data["pieces"]]
        else:
            self.segments = [_StoredSegment(Elastica.from_dict(d)) for d in data["pieces"]]
        self.closed = bool(data["closed"])
        self.continuity = data["continuity"]
        self.max_distance = float(data["max_distance"])
        self.converged = bool(data["converged"])
        self.message = data["message"]


class _StoredSegment:
    def __init__(self, elastica):
        self.elastica = elastica


def pieces_data(fit):
    r = fit.result
    if piecewise_discrete.is_discrete(r):  # the vertices too: a DiscreteElastica needs N
        pieces = [piecewise_discrete.piece_data(seg) for seg in r.segments]
    else:
        pieces = [seg.elastica.to_dict() for seg in r.segments]
    return json.dumps({"pieces": pieces, "model": getattr(r, "model", "continuous"),
                       "closed": bool(r.closed), "continuity": r.continuity,
                       "max_distance": float(r.max_distance), "converged": bool(r.converged),
                       "message": str(r.message)})


def adopt(fit, obj, props):
    """Mark a finished PlanarPiecewise as the fit of ``obj``'s current options, so the
    next recompute reuses it instead of running the engine again."""
    fit.key = inputs_key(fit.sampled, props.options_of(obj))
    table = getattr(fit.result, "table", None)
    if table is not None:  # a fit rebuilt from stored pieces (StoredResult) keeps its JSON
        fit.table_json = piecewise_fit.table_json(table)
    return fit


def current_fit(memory, obj, props):
    """The PlanarPiecewise for ``obj``'s source and options.

    Reused from ``memory`` (the proxy's last fit) or from the stored pieces
    when the inputs' digest matches; fitted afresh otherwise.  Raises
    ValueError (FitInputError, ElasticaError) with the reason.
    """
    link = obj.Source
    if not link or link[0] is None:
        raise FitInputError("%s has no source: link a sketch or edges" % obj.Label)
    opts = props.options_of(obj)
    curve = piecewise_input.planar_curve(link[0], tuple(link[1] or ()), opts["samples"])
    key = inputs_key(curve, opts)
    if memory is not None and same_inputs(getattr(memory, "key", None), key):
        return memory
    if obj.PiecesData and same_inputs(obj.InputsKey, key):
        fit = piecewise_fit.PlanarPiecewise(curve, StoredResult(json.loads(obj.PiecesData)), opts)
        fit.table_json = obj.SegmentTable
    else:
        start = warm_start(memory, obj, key)
        fit = piecewise_fit.fit_planar(curve, opts, start=start)
        fit.table_json = piecewise_fit.table_json(fit.result.table)
    fit.key = key
    return fit


def warm_start(memory, obj, key):
    """The earlier chain's pieces to refit from when only the source's shape moved (the
    same options, open or closed, plane and sample count as ``key``), else None.

    The engine then refits those pieces with their joins (``fit_piecewise(start=...)``)
    and searches afresh only if they miss the tolerance: after a pole is dragged the
    recompute takes a fraction of a second instead of the whole search.  Options that
    changed (a looser tolerance may need fewer pieces) always search afresh.
    """
    if memory is not None and getattr(memory, "key", None):
        previous, result = memory.key, memory.result
    elif obj.PiecesData and obj.InputsKey:
        previous, result = obj.InputsKey, None
    else:
        return None
    if " " not in previous or previous.split(" ", 1)[0] != key.split(" ", 1)[0]:
        return None
    before, now = json.loads(previous.split(" ", 1)[1]), json.loads(key.split(" ", 1)[1])
    if before["n"] != now["n"] or before["placement"] != now["placement"]:
        return None
    if result is None:
        result = StoredResult(json.loads(obj.PiecesData))
    if getattr(result, "model", "continuous") != "continuous" \
            or piecewise_discrete.is_discrete(result):
        return None
    return [seg.elastica for seg in result.segments]


def result_values(fit):
    """The piecewise results of ``fit`` as the feature stores them."""
    r = fit.result
    return {"Pieces": len(r.segments), "Closed": bool(r.closed),
            "MaxDistance": float(r.max_distance), "Deviation": float(max(fit.deviations)),
            "Converged": bool(r.converged), "SegmentTable": fit.table_json,
            "PiecesData": pieces_data(fit), "InputsKey": fit.key,
            "Status": "ok: " + fit.summary()}


def write_values(obj, values):
    """Set the properties that changed (an unchanged one is not touched)."""
    for name, value in values.items():
        if name in obj.PropertiesList and getattr(obj, name) != value:
            setattr(obj, name, value)
