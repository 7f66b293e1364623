"""The blade table of a fitted family of sections, and how each blade moves between sections.

Piece i of section j is blade i at position j.  The table stacks the
sections' segment tables with the section index in front.  A blade's
change between neighbouring sections is measured two ways: per parameter
(φ wrapped to (−π, π]; k left out where either piece is a circular arc,
whose k is ∞) and by shape — the largest distance between the two pieces
at the same fraction t of their length (``max_shift``, in the planes' 2-D
coordinates) and the largest difference of their curvature there
(``max_bend_change``), which does not depend on how the parameters happen
to be written.  A join's move is the distance between the corresponding
join points of neighbouring sections (the start of piece i for i ≥ 1; for
closed sections the seam too); a move beyond ``JUMP`` of the shortest piece is a
jump (the segmentation changed: no blade follows it).
"""

import math

import numpy as np

from ..piecewise.table import SegmentTable

COLUMNS = ("section", "piece", "kind", "k", "s0", "ell", "S", "phi", "x0", "y0", "length",
           "start_x", "start_y", "end_x", "end_y", "start_angle", "end_angle",
           "max_curvature", "min_bend_radius", "stable", "stability_margin", "max_deviation")
PARAMETERS = ("k", "s0", "ell", "S", "phi", "x0", "y0", "length")
#: fractions of a piece's length where two positions of a blade are compared
T_COMPARE = np.linspace(0.0, 1.0, 65)
#: a join that moves by more than this fraction of the shortest piece of the two sections
#: between neighbours has jumped: the segmentation changed there
JUMP = 0.25


def blade_table(results):
    """SegmentTable with one row per (section, piece)."""
    rows = []
    for j, res in enumerate(results):
        for row in res.table.rows:
            out = {"section": j, "piece": row["index"]}
            out.update({c: row.get(c) for c in COLUMNS[2:]})
            rows.append(out)
    return SegmentTable(rows, columns=COLUMNS)


def _parameter(piece, name):
    value = piece.length if name == "length" else float(getattr(piece, name))
    return value if math.isfinite(value) else math.nan


def _delta(a, b, name):
    d = _parameter(b, name) - _parameter(a, name)
    if name == "phi" and math.isfinite(d):
        d = math.remainder(d, 2.0 * math.pi)
    return abs(d)


def blade_changes(results):
    """Per piece: the largest change between neighbouring sections (see module doc)."""
    if not results:
        return []
    out = []
    for i in range(len(results[0].segments)):
        change = {"piece": i}
        worst = {name: math.nan for name in PARAMETERS}
        shift = bend = 0.0
        for res_a, res_b in zip(results, results[1:]):
            a, b = res_a.segments[i].elastica, res_b.segments[i].elastica
            for name in PARAMETERS:
                d = _delta(a, b, name)
                if math.isfinite(d):
                    worst[name] = d if math.isnan(worst[name]) else max(worst[name], d)
            shift = max(shift, float(np.hypot(*(a.points(T_COMPARE)
                                                 - b.points(T_COMPARE)).T).max()))
            bend = max(bend, float(np.abs(np.asarray(a.curvature(T_COMPARE))
                                          - np.asarray(b.curvature(T_COMPARE))).max()))
        for name in PARAMETERS:
            change[name] = None if math.isnan(worst[name]) else worst[name]
        change["max_shift"], change["max_bend_change"] = shift, bend
        out.append(change)
    return out


def _join_points(res):
    first = 0 if res.closed else 1
    return np.array([seg.elastica.points(np.array([0.0]))[0] for seg in res.segments[first:]])


def join_jumps(results):
    """The sections j after which a join jumps (see ``JUMP``)."""
    out = []
    for j, move in enumerate(join_moves(results)):
        shortest = min(seg.elastica.length for r in results[j:j + 2] for seg in r.segments)
        if move > JUMP * shortest:
            out.append(j)
    return out


def join_moves(results):
    """Per neighbouring pair of sections, the largest distance a join moved (0 without joins)."""
    out = []
    for a, b in zip(results, results[1:]):
        pa, pb = _join_points(a), _join_points(b)
        out.append(float(np.hypot(*(pa - pb).T).max()) if len(pa) else 0.0)
    return out
