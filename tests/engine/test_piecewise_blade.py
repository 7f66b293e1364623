"""Blade limits, the segment table and bad input of the piecewise fit.

Limits are checked on every piece by dense evaluation of the fitted
curves (curvature signs and magnitudes, lengths), independently of the
exact checks the code reports; the table is parsed back and compared
with the curves themselves.
"""

import csv
import io
import json
import math

import numpy as np
import pytest

from freecad_elastica.engine.errors import ElasticaError
from freecad_elastica.engine.examples_piecewise import closed_points, fig10_points
from freecad_elastica.engine.piecewise import fit_piecewise
from freecad_elastica.engine.piecewise import blade

T = np.linspace(0.0, 1.0, 2001)


def curvatures(curve):
    return np.asarray(curve.curvature(T), dtype=float)


def sign_changes_inside(kap, rel=1e-9):
    """True if the sampled curvature takes both signs clearly (away from zero)."""
    scale = max(np.max(np.abs(kap)), 1e-300)
    inner = kap[1:-1]
    return bool(np.any(inner > rel * scale) and np.any(inner < -rel * scale))


@pytest.fixture(scope="module")
def fig10():
    return fig10_points(300)


def test_no_inflection_holds_on_every_piece_or_is_reported(fig10):
    # the criterion: the limit holds on every piece, or the fit reports which
    # piece cannot meet it
    res = fit_piecewise(fig10, 1.0, no_inflection=True)
    for i, seg in enumerate(res.segments):
        inflected = sign_changes_inside(curvatures(seg.elastica))
        assert not inflected or i in res.failed_pieces
        assert res.table.rows[i]["meets_no_inflection"] or i in res.failed_pieces
    for i in res.failed_pieces:
        assert "piece %d" % i in res.message
    assert res.converged or res.failed_pieces or "join" in res.message


def test_no_inflection_is_met_on_a_curve_with_inflections(fig10):
    # an inflection can always sit at a join (curvature 0 on both sides), so the
    # limit is reachable: every piece keeps one curvature sign, and the fit converges
    free = fit_piecewise(fig10, 1.0)
    assert any(sign_changes_inside(curvatures(s.elastica)) for s in free.segments)
    res = fit_piecewise(fig10, 1.0, no_inflection=True)
    assert res.converged, res.message
    assert res.max_distance <= 1.0
    for seg in res.segments:
        assert not sign_changes_inside(curvatures(seg.elastica), rel=1e-6)
    ends = [np.asarray(s.elastica.points(np.array([0.0, 1.0]))) for s in res.segments]
    for a, b in zip(ends, ends[1:]):
        assert np.hypot(*(a[1] - b[0])) <= 1e-9


def test_max_curvature_holds_on_every_piece(fig10):
    free = fit_piecewise(fig10, 1.0)
    peak = max(np.max(np.abs(curvatures(s.elastica))) for s in free.segments)
    limit = 0.97 * peak  # binding somewhere, yet the input allows it
    res = fit_piecewise(fig10, 1.0, max_curvature=limit)
    for i, seg in enumerate(res.segments):
        ok = np.max(np.abs(curvatures(seg.elastica))) <= limit * (1 + 1e-6)
        assert ok or i in res.failed_pieces
    assert res.converged == (not res.failed_pieces)


def dense_length(curve):
    pts = np.asarray(curve.points(T))
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def test_max_length_holds_on_every_piece(fig10):
    res = fit_piecewise(fig10, 1.0, max_length=60.0)
    assert res.converged, res.message
    assert res.max_distance <= 1.0
    for seg in res.segments:
        assert dense_length(seg.elastica) <= 60.0 * (1 + 1e-6)
    # the chain still covers the whole curve: lengths add up to about the input's
    total = float(np.hypot(*np.diff(fig10, axis=0).T).sum())
    assert sum(dense_length(s.elastica) for s in res.segments) == pytest.approx(total, rel=1e-2)
    assert len(res.segments) >= math.ceil(total / 60.0)


def test_max_length_on_a_closed_curve():
    pts = closed_points(300)
    total = float(np.hypot(*np.diff(pts, axis=0).T).sum())  # about 330 mm
    res = fit_piecewise(pts, 0.5, max_length=45.0)
    assert res.converged, res.message
    assert res.max_distance <= 0.5
    for seg in res.segments:
        assert dense_length(seg.elastica) <= 45.0 * (1 + 1e-6)
    assert len(res.segments) >= math.ceil(total / 45.0)
    ends = [np.asarray(s.elastica.points(np.array([0.0, 1.0]))) for s in res.segments]
    for a, b in zip(ends, ends[1:] + ends[:1]):  # joins, the seam too
        assert np.hypot(*(a[1] - b[0])) <= 1e-9


def test_unreachable_curvature_limit_names_the_piece(fig10):
    # a bend radius far larger than the input's: pieces there cannot meet both
    res = fit_piecewise(fig10, 0.2, max_curvature=1e-3, max_segments=8)
    assert not res.converged
    assert res.failed_pieces
    assert "piece %d" % res.failed_pieces[0] in res.message


def test_exact_inflection_check_agrees_with_sampling():
    from freecad_elastica.engine.continuous.elastica import Elastica
    for k, s0, ell in [(0.6, 0.2, 1.0), (0.6, 0.2, 2.0), (0.9, -1.0, 0.5), (1.4, 0.0, 3.0),
                       (0.3, 1.5, 0.3)]:
        e = Elastica(k, s0, ell, 10.0, 0.3, 1.0, 2.0)
        assert blade.has_inflection(e) == sign_changes_inside(curvatures(e))
        assert blade.max_abs_curvature(e) == pytest.approx(np.max(np.abs(curvatures(e))),
                                                           rel=1e-6)


def test_segment_table_matches_the_curves(fig10):
    res = fit_piecewise(fig10, 2.0)
    rows = list(csv.DictReader(io.StringIO(res.table.to_csv())))
    assert len(rows) == len(res.segments)
    data = json.loads(res.table.to_json())
    assert len(data["rows"]) == len(res.segments)
    for i, (row, seg) in enumerate(zip(rows, res.segments)):
        e = seg.elastica
        p0, p1 = np.asarray(e.points(np.array([0.0, 1.0])))
        assert int(row["index"]) == i
        assert float(row["start_x"]) == pytest.approx(p0[0], abs=1e-9)
        assert float(row["end_y"]) == pytest.approx(p1[1], abs=1e-9)
        pts = np.asarray(e.points(T))
        assert float(row["length"]) == pytest.approx(np.hypot(*np.diff(pts, axis=0).T).sum(),
                                                     rel=1e-6)
        for name in ("k", "s0", "ell", "S", "phi", "x0", "y0"):
            assert float(row[name]) == pytest.approx(getattr(e, name), rel=1e-12, abs=1e-12)
        assert float(row["max_curvature"]) == pytest.approx(np.max(np.abs(curvatures(e))),
                                                            rel=1e-5)
        assert row["inflection"] == ("yes" if sign_changes_inside(curvatures(e)) else "no")
        start = math.atan2(*(pts[1] - pts[0])[::-1])
        assert math.remainder(float(row["start_angle"]) - start, 2 * math.pi) == \
            pytest.approx(0.0, abs=1e-3)
    assert json.loads(json.dumps(res.to_dict()))["count"] == len(res.segments)


@pytest.mark.parametrize("kwargs, word", [
    ({"tolerance": 0.0}, "tolerance"), ({"tolerance": float("nan")}, "tolerance"),
    ({"continuity": "G3"}, "continuity"), ({"max_curvature": -1.0}, "max_curvature"),
    ({"max_length": 0.0}, "max_length"), ({"max_segments": 0}, "max_segments"),
    ({"model": "spline"}, "model")])
def test_bad_arguments_raise_elastica_error(fig10, kwargs, word):
    args = {"tolerance": 1.0}
    args.update(kwargs)
    tol = args.pop("tolerance")
    with pytest.raises(ElasticaError, match=word):
        fit_piecewise(fig10, tol, **args)


def test_bad_points_raise_elastica_error():
    with pytest.raises(ElasticaError):
        fit_piecewise([[0, 0], [1, float("nan")], [2, 0], [3, 1]], 0.1)
    with pytest.raises(ElasticaError):
        fit_piecewise([[0, 0], [1, 1]], 0.1)
