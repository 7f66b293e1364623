"""Run the longest engine tests first, so that pytest-xdist (``-n 2`` in tools/test.sh) starts
them on both cores at once instead of leaving one core with a single long test at the end.

The names are the slowest tests of ``pytest -n 2 --durations=25 tests/engine`` (the piecewise
search on closed curves and under blade limits, 0.5–2 minutes each on the 2-core machine);
order only, nothing is skipped.  At the end the summary gives the seconds the piecewise
tests took (files ``test_*piecewise*``), the figure issue 15 bounds.
"""

import collections
import os

LONGEST_FIRST = (
    "test_rounded_box_with_straight_edges",
    "test_closed_curve_last_join_as_smooth",
    "test_stadium_g2_with_transitions",
    "test_unreachable_curvature_limit_names_the_piece",
    "test_an_edit_the_old_joins_cannot_follow_runs_the_search",
    "test_max_length_holds_on_every_piece",
    "test_glyph_s_outer_contour",
    "test_no_inflection_is_met_on_a_curve_with_inflections",
    "test_max_length_on_a_closed_curve",
    "test_no_inflection_holds_on_every_piece_or_is_reported",
)

#: seconds (setup, call and teardown) per group of test files, summed over the workers
_SECONDS = collections.Counter()


def _rank(item):
    for i, name in enumerate(LONGEST_FIRST):
        if item.name.startswith(name):
            return i
    return len(LONGEST_FIRST)


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=_rank)   # stable: the rest keep their order


def _group(nodeid):
    name = os.path.basename(nodeid.split("::")[0])
    return "piecewise" if "piecewise" in name else "other"


def pytest_runtest_logreport(report):
    # under pytest-xdist this runs in the controlling process for every worker's report
    _SECONDS[_group(report.nodeid)] += float(getattr(report, "duration", 0.0) or 0.0)


def pytest_terminal_summary(terminalreporter):
    total = sum(_SECONDS.values())
    if total > 0:
        terminalreporter.write_line(
            "engine test seconds (all workers): piecewise files %.0f s, others %.0f s, total %.0f s"
            % (_SECONDS["piecewise"], _SECONDS["other"], total))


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
