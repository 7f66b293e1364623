"""Output sketches kept in step with their parametric feature (issue 13, Deliver 7).

When a panel writes "sketch and parametric feature", the sketch gets a link
property ``FollowsFit`` to the feature.  The link makes the sketch depend on
the feature, so a recompute runs the feature first; whenever the feature has
computed a new curve it rewrites the geometry (and placement) of every sketch
that follows it, and the same recompute then solves that sketch.  So an edit
of the source never leaves a stale copy on screen.  A feature that fails
leaves its followers as they were; a feature that reuses its stored curve
does not touch them.  Clearing the link (property editor) keeps the sketch as
it is from then on: the sketch is the designer's again.
"""

from . import geometry_out

PROPERTY = "FollowsFit"
TOOLTIP = ("The Elastica feature whose curve this sketch shows: its geometry is rewritten "
           "whenever that feature fits anew. Clear it to keep the sketch as it is.")


def attach(sketch, feature):
    """Make ``sketch`` follow ``feature`` (idempotent)."""
    if PROPERTY not in sketch.PropertiesList:
        sketch.addProperty("App::PropertyLink", PROPERTY, "Elastica", TOOLTIP)
    setattr(sketch, PROPERTY, feature)


def followers(feature):
    """The sketches whose ``FollowsFit`` is ``feature``."""
    out = []
    for obj in feature.InList:
        link = getattr(obj, PROPERTY, None) if PROPERTY in obj.PropertiesList else None
        if link is not None and link.Name == feature.Name and obj.Document == feature.Document:
            out.append(obj)
    return out


def refresh(feature, result, fill=None):
    """After ``feature`` computed ``result`` (a fit or design with a ``placement``):
    unless its followers already show that result, empty each and ``fill(sketch)``
    it with the new geometry and constraints (default: ``result.local_geometries()``,
    as the single fit and the design write their sketches)."""
    proxy = feature.Proxy
    if getattr(proxy, "followed", None) is result:
        return
    proxy.followed = result      # not saved: after a reopen the first recompute rewrites
    if fill is None:
        def fill(sketch):
            geometry_out.fill_sketch(sketch, result.local_geometries(),
                                     result.options["construction"])
    for sketch in followers(feature):
        sketch.deleteAllGeometry()
        fill(sketch)
        sketch.Placement = result.placement
