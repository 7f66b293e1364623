"""Run the longest engine tests first, so that pytest-xdist (``-n 2`` in tools/test.sh) starts
them on both cores at once instead of leaving one core with a single long test at the end.

The names are the slowest tests of ``pytest -n 2 --durations=25 tests/engine`` (the piecewise
search on closed curves and under blade limits, 1–25 minutes each on the 2-core machine);
order only, nothing is skipped.
"""

LONGEST_FIRST = (
    "test_stadium_g2_with_transitions",
    "test_max_length_on_a_closed_curve",
    "test_closed_curve_last_join_as_smooth",
    "test_unreachable_curvature_limit_names_the_piece",
    "test_rounded_box_with_straight_edges",
    "test_no_inflection_holds_on_every_piece_or_is_reported",
    "test_max_length_holds_on_every_piece",
    "test_no_inflection_is_met_on_a_curve_with_inflections",
)


def _rank(item):
    for i, name in enumerate(LONGEST_FIRST):
        if item.name.startswith(name):
            return i
    return len(LONGEST_FIRST)


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=_rank)   # stable: the rest keep their order


# --------------------------------------------------------------------------- internal errors
# An entry point's last guard (engine/guard.py) turns an unexpected exception into an
# ElasticaError "internal error in …; please report".  Reaching it is a bug: every test
# fails when it happens, even if the test itself catches ElasticaError.  A test that
# provokes it on purpose asks for the ``internal_errors`` fixture and empties the list.

import pytest  # noqa: E402

from freecad_elastica.engine import guard  # noqa: E402


@pytest.fixture(autouse=True)
def internal_errors():
    seen = []

    def hook(entry, exc):
        seen.append("%s: %s: %s" % (entry, type(exc).__name__, exc))

    guard.INTERNAL_ERROR_HOOKS.append(hook)
    try:
        yield seen
    finally:
        guard.INTERNAL_ERROR_HOOKS.remove(hook)
    if seen:
        pytest.fail("the internal-error guard was reached: %s" % "; ".join(seen))
