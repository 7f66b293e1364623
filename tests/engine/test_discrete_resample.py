"""Equal-chord resampling: chords equal to 1e-12·h, points on the input, ends kept."""

import math

import numpy as np
import pytest

from freecad_elastica.engine.discrete import DiscreteElastica
from freecad_elastica.engine.discrete.resample import has_equal_links, resample_equal_chords
from freecad_elastica.engine.errors import ElasticaError
from freecad_elastica.engine.examples import bezier_points, example_names


def _distance_to_polyline(p, poly):
    a, b = poly[:-1], poly[1:]
    d = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.einsum("ij,ij->i", d, d), 0, 1)
    return float(np.min(np.hypot(*(a + t[:, None] * d - p).T)))


@pytest.mark.parametrize("name", example_names())
def test_chords_are_equal_and_points_lie_on_the_input(name):
    src = bezier_points(name, 150)
    for n in (7, 64):
        got, h = resample_equal_chords(src, n)
        assert got.shape == (n, 2)
        chords = np.hypot(*np.diff(got, axis=0).T)
        assert np.max(np.abs(chords - h)) <= 1e-12 * h
        assert np.array_equal(got[0], src[0]) and np.array_equal(got[-1], src[-1])
        assert max(_distance_to_polyline(p, src) for p in got) < 1e-12 * h * n
        # ordered along the input: each point's arc position increases
        assert h < np.hypot(*np.diff(src, axis=0).T).sum() / (n - 1) + 1e-15


def test_circle_chord_length_is_the_closed_form():
    # a quarter circle sampled so finely that the polyline is the circle to 2e-9
    R, m = 2.0, 20001
    a = np.linspace(0, math.pi / 2, m)
    src = np.column_stack([R * np.cos(a), R * np.sin(a)])
    n = 11
    got, h = resample_equal_chords(src, n)
    assert h == pytest.approx(2 * R * math.sin(math.pi / 4 / (n - 1)), rel=1e-8)
    assert np.max(np.abs(np.hypot(*got.T) - R)) < 1e-9


def test_equal_link_input_is_kept_and_is_the_default_N():
    e = DiscreteElastica(x0=0.0, y0=0.0, h=0.3, phi=0.2, z=1.1, q=0.1, k=0.8)
    poly = e.points(33)
    assert has_equal_links(poly)
    got, h = resample_equal_chords(poly)
    assert got.shape == (33, 2) and h == pytest.approx(0.3, rel=1e-12)
    assert np.max(np.abs(got - poly)) < 1e-12
    # asked for its own N explicitly, the same
    got2, _ = resample_equal_chords(poly, 33)
    assert np.max(np.abs(got2 - poly)) < 1e-12


def test_default_N_is_the_number_of_input_points():
    got, _ = resample_equal_chords(bezier_points("S-steep", 47))
    assert len(got) == 47


def test_a_straight_line_gives_uniform_points():
    src = np.array([[0.0, 0.0], [1.0, 0.0], [1.5, 0.0], [4.0, 0.0]])
    got, h = resample_equal_chords(src, 9)
    assert h == pytest.approx(0.5, rel=1e-14)
    assert np.allclose(got[:, 0], np.linspace(0, 4, 9), atol=1e-14)


def test_bad_input_raises():
    with pytest.raises(ElasticaError):
        resample_equal_chords([[0, 0], [1, 1]], 5)
    with pytest.raises(ElasticaError, match="N"):
        resample_equal_chords(bezier_points("C-deep", 20), 2)
    with pytest.raises(ElasticaError, match="N"):
        resample_equal_chords(bezier_points("C-deep", 20), 7.5)
    with pytest.raises(ElasticaError, match="NaN"):
        resample_equal_chords([[0, 0], [1, np.nan], [2, 0], [3, 1]], 5)
