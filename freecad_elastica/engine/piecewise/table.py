"""The segment table for fabrication: one row per piece, as CSV and JSON.

Columns: index, start/end point, start/end tangent angle (radians and
degrees, the end angle unwrapped relative to the start so that the turning
of the piece reads off directly), length, the seven parameters
(k, s0, ℓ, S, φ, x0, y0) of §2.2, the maximum |curvature| and its bend
radius, whether the piece has an inflection inside, its maximum deviation
from the input, whether the piece with its ends, end tangents and length
held is a stable equilibrium (``stable``, §6) and the dimensionless margin
of that verdict (``stability_margin``, the smallest eigenvalue of the second
variation times L²/π²: see ``engine.continuous.stability``), and one
``meets_*`` column per blade limit that was set.

Strict JSON (no NaN / Infinity tokens): the ``kind`` column says what the
piece is — "elastica" (0 < k < ∞), "line" (k = 0) or "arc" (a circular
arc, the k → ∞ member of the family, where S is the radius and |ℓ| the
swept angle: see ``engine.circular_arc``).  For an arc ``k`` is written
as ``null`` (an empty CSV cell) rather than ∞; ``min_bend_radius`` is
``null`` for a line (no bend).  Any other non-finite number would be a bug
and is also written as ``null`` by :func:`strict`, so ``to_json`` always
gives valid JSON that ``Elastica.from_dict`` reads back (kind "arc" with
k null gives the arc).

A chain of discrete elastica (``discrete_chain``) has its own columns,
``DISCRETE_COLUMNS``: kind "discrete", the vertex count N, the seven
parameters (x0, y0, h, φ, z, q, k) of (3.21), and for the angles the
vertex tangents θ₀, θ_{N−1} of (3.20) (see :func:`discrete_segment_row`).
Its ``stable`` and ``stability_margin`` are null: the criterion is the
continuous one's, a discrete chain's own second variation is not computed.
"""

import csv
import io
import json
import math

import numpy as np

from ..continuous import stability

COLUMNS = ("index", "kind", "start_x", "start_y", "end_x", "end_y", "start_angle", "end_angle",
           "start_angle_deg", "end_angle_deg", "length", "k", "s0", "ell", "S", "phi", "x0",
           "y0", "max_curvature", "min_bend_radius", "inflection", "max_deviation", "stable",
           "stability_margin")
DISCRETE_COLUMNS = ("index", "kind", "N", "start_x", "start_y", "end_x", "end_y", "start_angle",
                    "end_angle", "start_angle_deg", "end_angle_deg", "length", "x0", "y0", "h",
                    "phi", "z", "q", "k", "max_curvature", "min_bend_radius", "inflection",
                    "max_deviation", "stable", "stability_margin")


class SegmentTable:
    """Rows (dicts) of the segment table with CSV and JSON writers."""

    def __init__(self, rows, limit_columns=(), columns=COLUMNS):
        self.rows = list(rows)
        self.columns = tuple(columns) + tuple(limit_columns)

    def to_dict(self):
        return strict({"columns": list(self.columns), "rows": [dict(r) for r in self.rows]})

    def to_json(self, indent=2):
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def to_csv(self):
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=self.columns, lineterminator="\n")
        writer.writeheader()
        for row in self.rows:
            writer.writerow({c: _cell(row.get(c)) for c in self.columns})
        return buf.getvalue()

    def __len__(self):
        return len(self.rows)


def strict(value):
    """``value`` (dicts, lists, scalars) with every non-finite float replaced by None."""
    if isinstance(value, dict):
        return {k: strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def curve_dict(curve):
    """``curve.to_dict()`` for strict JSON: an arc's k = ∞ as None (its kind says "arc")."""
    if curve is None:
        return None
    d = dict(curve.to_dict())
    d.setdefault("kind", getattr(curve, "kind", "elastica"))
    if d["kind"] == "arc":
        d["k"] = None
    return strict(d)


def _cell(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return repr(value)
    return "" if value is None else value


def segment_row(index, piece, max_curvature, inflection, deviation, checks, margin=None):
    """One table row for ``piece`` (an Elastica in the input's units).

    ``margin``: its ``stability.margin`` if the caller has it (else computed here).
    """
    if margin is None:
        margin = stability.margin(piece)
    p0, p1 = piece.points([0.0, 1.0])
    turning = np.unwrap(np.asarray(piece.tangent_angle(np.linspace(0.0, 1.0, 257)), dtype=float))
    a0 = float(piece.tangent_angle(0.0)[0])
    a1 = a0 + float(turning[-1] - turning[0])
    row = {
        "index": int(index),
        "kind": piece.kind,
        "start_x": float(p0[0]), "start_y": float(p0[1]),
        "end_x": float(p1[0]), "end_y": float(p1[1]),
        "start_angle": a0, "end_angle": a1,
        "start_angle_deg": math.degrees(a0), "end_angle_deg": math.degrees(a1),
        "length": float(piece.length),
        "max_curvature": float(max_curvature),
        "min_bend_radius": (1.0 / max_curvature) if max_curvature > 0 else None,
        "inflection": bool(inflection),
        "max_deviation": float(deviation),
        "stable": bool(margin > stability.STABLE_MARGIN),
        "stability_margin": float(margin),
    }
    for name in ("k", "s0", "ell", "S", "phi", "x0", "y0"):
        row[name] = float(getattr(piece, name))
    if piece.kind == "arc":
        row["k"] = None  # k = ∞: the kind column says "arc" (strict JSON has no Infinity)
    for name, ok in checks.items():
        row["meets_" + name] = bool(ok)
    return row


def discrete_segment_row(index, piece, N, max_curvature, inflection, deviation, checks):
    """One table row for a :class:`DiscreteElastica` ``piece`` of ``N`` vertices (input units).

    Angles are the vertex tangents θ₀ and θ_{N−1} of (3.20): the start reduced
    to (−π, π], the end the start plus the piece's turning θ_{N−1} − θ₀ (θ is
    continuous along the piece).  Length (N − 1)·h, the polyline's.
    """
    gamma = piece.points(N)
    theta = piece.theta(N)
    a0 = float(math.pi - (math.pi - theta[0]) % (2.0 * math.pi))
    a1 = a0 + float(theta[-1] - theta[0])
    row = {
        "index": int(index), "kind": piece.kind, "N": int(N),
        "start_x": float(gamma[0, 0]), "start_y": float(gamma[0, 1]),
        "end_x": float(gamma[-1, 0]), "end_y": float(gamma[-1, 1]),
        "start_angle": a0, "end_angle": a1,
        "start_angle_deg": math.degrees(a0), "end_angle_deg": math.degrees(a1),
        "length": float(piece.length(N)),
        "max_curvature": float(max_curvature),
        "min_bend_radius": (1.0 / max_curvature) if max_curvature > 0 else None,
        "inflection": bool(inflection),
        "max_deviation": float(deviation),
        "stable": None, "stability_margin": None,   # not computed for a discrete chain
    }
    for name, value in piece.to_dict().items():
        if name != "kind":
            row[name] = float(value)
    for name, ok in checks.items():
        row["meets_" + name] = bool(ok)
    return row
