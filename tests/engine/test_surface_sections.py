"""rationalize_sections (issue 14): one segmentation for a family of sections, blades that move smoothly."""

import concurrent.futures
import json

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, ElasticaError, rationalize_sections
from freecad_elastica.engine.surface import sections as sweep

T = np.linspace(0.0, 1.0, 2001)


def exact_family(count, n=400):
    """Sections that are exact elastica, every parameter moving linearly along the sweep."""
    truth = []
    for j in range(count):
        u = j / max(count - 1, 1)
        truth.append(Elastica(0.6 + 0.15 * u, 0.3 + 0.2 * u, 2.0 + 0.5 * u, 30.0 - 5.0 * u,
                              0.1 * u, 1.0 * u, -0.5 * u))
    return [e.points(np.linspace(0.0, 1.0, n)) for e in truth], truth


def wave_family(count, a0, a1, n=100):
    """Sections of a wave roof z = a(y) sin(2πx/120), x in [0, 150], the amplitude moving
    along y (at 0.1 mm: two pieces at amplitude 6, one when nearly flat)."""
    x = np.linspace(0.0, 150.0, n)
    amps = np.linspace(a0, a1, count)
    return [np.column_stack([x, a * np.sin(2.0 * np.pi * x / 120.0)]) for a in amps]


def dense_distance(curve, truth):
    """Largest distance from the dense points of ``curve`` to ``truth`` (both ways, by index)."""
    return float(np.hypot(*(curve.points(T) - truth.points(T)).T).max())


def test_exact_family_is_one_piece_per_section_recovered_and_smooth():
    secs, truth = exact_family(8)
    res = rationalize_sections(secs, 1e-3, hold_ends=False)
    assert res.converged, res.message
    assert res.pieces == 1 and len(res.sections) == 8
    for r, e in zip(res.sections, truth):
        assert dense_distance(r.segments[0].elastica, e) <= 1e-8 * e.length
    # the blade table's parameters move as the truth's do: no jumps
    true_step = {name: max(abs(getattr(b, name) - getattr(a, name))
                           for a, b in zip(truth, truth[1:]))
                 for name in ("k", "s0", "ell", "S", "phi", "x0", "y0")}
    change = res.blade_changes[0]
    for name, step in true_step.items():
        assert change[name] <= 2.0 * step + 1e-9, (name, change[name], step)
    assert res.warm[1:] == [True] * 7         # every section after the first warm-started


def test_wave_roof_sections_share_one_segmentation_with_continuous_joins():
    secs = wave_family(4, 5.5, 6.5)
    res = rationalize_sections(secs, 0.1)
    assert res.converged, res.message
    counts = [len(r) for r in res.sections]
    assert counts == [res.pieces] * 4 and res.pieces >= 2
    assert res.max_distance <= 0.1
    # a join moves about as far as the section itself does, not a piece length
    step = max(float(np.abs(a - b).max()) for a, b in zip(secs, secs[1:]))
    shortest = min(seg.elastica.length for r in res.sections for seg in r.segments)
    assert len(res.join_moves) == 3
    assert max(res.join_moves) <= 3.0 * step < 0.2 * shortest
    for r in res.sections:                     # G1 at every join
        assert max(abs(j["angle_difference"]) for j in r.joins) <= 1e-6


def test_a_section_needing_more_pieces_sets_the_count_of_all():
    # the amplitude grows from nearly flat to full: the flat first section alone is one piece
    secs = wave_family(4, 1.8, 6.0)
    first = sweep._fit(secs[0], 0.1, "G1", {"compare_bisection": False}, None)[0]
    res = rationalize_sections(secs, 0.1)
    assert res.converged, res.message
    assert len(first) < res.pieces             # the family did need reconciling
    assert [len(r) for r in res.sections] == [res.pieces] * 4
    assert all(r.max_distance <= 0.1 for r in res.sections)
    assert res.warm[:3] == [True] * 3          # swept again from the last section


def test_blade_table_rows_csv_and_strict_json():
    secs = wave_family(3, 5.5, 6.0)
    res = rationalize_sections(secs, 0.1)
    rows = res.table.rows
    assert len(rows) == 3 * res.pieces
    assert [(r["section"], r["piece"]) for r in rows] == [
        (j, i) for j in range(3) for i in range(res.pieces)]
    for r in rows:                             # the row is the section's own piece
        piece = res.sections[r["section"]].segments[r["piece"]].elastica
        assert r["length"] == pytest.approx(piece.length, rel=1e-12)
        assert r["k"] == pytest.approx(piece.k, rel=1e-12)
    data = json.loads(res.table.to_json())
    assert data["columns"][:2] == ["section", "piece"] and len(data["rows"]) == len(rows)
    csv_lines = res.table.to_csv().strip().splitlines()
    assert csv_lines[0].startswith("section,piece,kind,k,s0,ell,S,phi")
    assert len(csv_lines) == 1 + len(rows)


def test_process_pool_gives_the_serial_answer(monkeypatch):
    # blocks of 3 (the parent cuts them): 6 sections are two tasks, each starting cold
    monkeypatch.setattr(sweep, "BLOCK", 3)
    secs = wave_family(6, 5.5, 6.5)
    assert len(sweep.blocks(6)) == 2
    serial = rationalize_sections(secs, 0.1)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        parallel = rationalize_sections(secs, 0.1, executor=pool)
    assert serial.converged and parallel.converged
    assert parallel.pieces == serial.pieces
    for a, b in zip(serial.sections, parallel.sections):
        for pa, pb in zip(a.elastica, b.elastica):
            assert np.allclose(pa.params, pb.params, rtol=1e-9, atol=1e-9)
    assert serial.warm == parallel.warm and serial.join_jumps == parallel.join_jumps == []


def test_blocks_cover_every_section_once_in_order():
    for n in (1, 2, 24, 25, 26, 100, 999, 5000):
        parts = sweep.blocks(n)
        assert [i for b in parts for i in b] == list(range(n))
        assert len(parts) <= sweep.MAX_BLOCKS


@pytest.mark.parametrize("sections, message", [
    ([], "at least one section"),
    (np.zeros((5, 2)), "sequence of point arrays"),
    (42, "sequence of point arrays"),
    ([np.zeros((5, 3))], r"sections\[0\]"),
    ([np.ones((5, 2)), np.array([[0.0, 0.0], [1.0, np.nan], [2.0, 0.0]])], r"sections\[1\]"),
    ([[[0.0, 0.0], [1.0, 1.0]]], r"sections\[0\].*n >= 3"),
])
def test_bad_sections_are_refused_by_name(sections, message):
    with pytest.raises(ElasticaError, match=message):
        rationalize_sections(sections, 0.1)


def test_bad_arguments_are_refused():
    secs = wave_family(2, 5.5, 6.0)
    with pytest.raises(ElasticaError, match="tolerance"):
        rationalize_sections(secs, -1.0)
    with pytest.raises(ElasticaError, match="tolerance"):
        rationalize_sections(secs, float("nan"))
    with pytest.raises(ElasticaError, match="continuity"):
        rationalize_sections(secs, 0.1, continuity="G3")
    with pytest.raises(ElasticaError, match="unknown option 'corners'"):
        rationalize_sections(secs, 0.1, corners=None)
    with pytest.raises(ElasticaError, match="start must be an earlier"):
        rationalize_sections(secs, 0.1, start=42)
    with pytest.raises(ElasticaError, match="executor"):
        rationalize_sections(secs, 0.1, executor=object())


def test_a_section_the_piecewise_fit_refuses_is_named():
    secs = wave_family(3, 5.5, 6.0)
    secs[2] = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 0.0]])  # one distinct span
    with pytest.raises(ElasticaError, match=r"sections\[2\]"):
        rationalize_sections(secs, 0.1)


def test_split_worst_is_the_same_curve_with_one_piece_more():
    from types import SimpleNamespace
    a = Elastica(0.7, 0.2, 1.5, 20.0, 0.3, 1.0, 2.0)
    b = Elastica(0.5, -0.4, 0.8, 15.0, 1.0, 3.0, -1.0)
    res = SimpleNamespace(elastica=[a, b], segments=[SimpleNamespace(max_distance=0.01),
                                                     SimpleNamespace(max_distance=0.04)])
    pieces = sweep.split_worst(res)
    assert len(pieces) == 3 and pieces[0] is a
    t = np.linspace(0.0, 1.0, 101)
    assert np.allclose(pieces[1].points(t), b.points(0.5 * t), atol=1e-12)
    assert np.allclose(pieces[2].points(t), b.points(0.5 + 0.5 * t), atol=1e-12)


def test_a_join_that_jumps_is_found():
    from types import SimpleNamespace
    from freecad_elastica.engine.surface import blades

    def chain(cut):        # a straight 100 mm section cut into two pieces at x = cut
        return SimpleNamespace(closed=False, segments=[
            SimpleNamespace(elastica=Elastica.line([0.0, 0.0], [cut, 0.0])),
            SimpleNamespace(elastica=Elastica.line([cut, 0.0], [100.0, 0.0]))])

    family = [chain(40.0), chain(41.0), chain(42.0), chain(60.0), chain(61.0)]
    assert blades.join_moves(family) == pytest.approx([1.0, 1.0, 18.0, 1.0])
    assert blades.join_jumps(family) == [2]       # 18 mm > a quarter of the 39 mm piece


def test_a_refit_after_a_small_change_starts_from_the_earlier_chains():
    secs = wave_family(4, 5.5, 6.5)
    first = rationalize_sections(secs, 0.1)
    moved = [np.column_stack([p[:, 0], 1.004 * p[:, 1]]) for p in secs]   # 0.4 % taller
    again = rationalize_sections(moved, 0.1, start=first)
    assert again.converged, again.message
    assert again.pieces == first.pieces and again.warm == [True] * 4   # no cold fit
    assert again.max_distance <= 0.1 and again.join_jumps == []
    cold = rationalize_sections(moved, 0.1)
    assert again.pieces == cold.pieces
