"""Bad input gets an ElasticaError naming the problem (issue 2, item 6), from every entry point."""

import numpy as np
import pytest

from freecad_elastica.engine import ElasticaError, fit, initial_guess
from freecad_elastica.engine.inputs import clean_points


def _arc(n=50):
    t = np.linspace(0.0, 2.0, n)
    return np.column_stack([np.cos(t), np.sin(t)])


BAD = [
    ("nan", lambda: np.vstack([_arc(), [[np.nan, 1.0]]]), "NaN"),
    ("inf", lambda: np.vstack([[[np.inf, 0.0]], _arc()]), "infinite"),
    ("three points", lambda: _arc(3), "at least 4 distinct points"),
    ("repeated point", lambda: np.tile([[1.0, 2.0]], (20, 1)), "at least 4 distinct points"),
    ("closed", lambda: np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 80)),
                                        np.sin(np.linspace(0, 2 * np.pi, 80))]),
     "closed"),
    ("wrong shape", lambda: np.zeros((10, 3)), "shape (n, 2)"),
    ("not numbers", lambda: [["a", "b"]] * 5, "number pairs"),
]


@pytest.mark.parametrize("name,make,needle", BAD, ids=[b[0] for b in BAD])
@pytest.mark.parametrize("entry", [clean_points, initial_guess, fit],
                         ids=["clean_points", "initial_guess", "fit"])
def test_bad_input_message(name, make, needle, entry):
    with pytest.raises(ElasticaError) as info:
        entry(make())
    assert needle in str(info.value)
    assert isinstance(info.value, ValueError)


def test_closed_message_points_to_piecewise():
    t = np.linspace(0, 2 * np.pi, 60)
    with pytest.raises(ElasticaError, match="piecewise"):
        fit(np.column_stack([np.cos(t), np.sin(t)]))


def test_exact_duplicates_are_dropped():
    pts = _arc(30)
    doubled = np.repeat(pts, 2, axis=0)
    cleaned = clean_points(doubled)
    assert np.array_equal(cleaned, pts)
