"""The segment table for fabrication: one row per piece, as CSV and JSON.

Columns: index, start/end point, start/end tangent angle (radians and
degrees, the end angle unwrapped relative to the start so that the turning
of the piece reads off directly), length, the seven parameters
(k, s0, ℓ, S, φ, x0, y0) of §2.2, the maximum |curvature| and its bend
radius, whether the piece has an inflection inside, its maximum deviation
from the input, and one ``meets_*`` column per blade limit that was set.
"""

import csv
import io
import json
import math

import numpy as np

COLUMNS = ("index", "start_x", "start_y", "end_x", "end_y", "start_angle", "end_angle",
           "start_angle_deg", "end_angle_deg", "length", "k", "s0", "ell", "S", "phi", "x0",
           "y0", "max_curvature", "min_bend_radius", "inflection", "max_deviation")


class SegmentTable:
    """Rows (dicts) of the segment table with CSV and JSON writers."""

    def __init__(self, rows, limit_columns=()):
        self.rows = list(rows)
        self.columns = COLUMNS + tuple(limit_columns)

    def to_dict(self):
        return {"columns": list(self.columns), "rows": [dict(r) for r in self.rows]}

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


def _cell(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return repr(value)
    return "" if value is None else value


def segment_row(index, piece, max_curvature, inflection, deviation, checks):
    """One table row for ``piece`` (an Elastica in the input's units)."""
    p0, p1 = piece.points([0.0, 1.0])
    turning = np.unwrap(np.asarray(piece.tangent_angle(np.linspace(0.0, 1.0, 257)), dtype=float))
    a0 = float(piece.tangent_angle(0.0))
    a1 = a0 + float(turning[-1] - turning[0])
    row = {
        "index": int(index),
        "start_x": float(p0[0]), "start_y": float(p0[1]),
        "end_x": float(p1[0]), "end_y": float(p1[1]),
        "start_angle": a0, "end_angle": a1,
        "start_angle_deg": math.degrees(a0), "end_angle_deg": math.degrees(a1),
        "length": float(piece.length),
        "max_curvature": float(max_curvature),
        "min_bend_radius": (1.0 / max_curvature) if max_curvature > 0 else None,
        "inflection": bool(inflection),
        "max_deviation": float(deviation),
    }
    for name in ("k", "s0", "ell", "S", "phi", "x0", "y0"):
        row[name] = float(getattr(piece, name))
    for name, ok in checks.items():
        row["meets_" + name] = bool(ok)
    return row
