"""Issue 12, piecewise: no piece is reported without samples; impossible limits are refused
before any fit runs; input the search cannot meet ends in a refusal naming the argument, or
in a correct chain, within a counted budget of fits (deliverable 3, bounded work)."""

import types

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, ElasticaError, fit_piecewise
from freecad_elastica.engine.piecewise.blade import BladeLimits
from freecad_elastica.engine.piecewise.result import assemble


def _bridge_chain():
    """Samples on (0,0)-(1,0) and on (1,3)-(2,3); the middle piece (1,0)-(1,3) owns none,
    as a piece bridging the gap to an outlier does."""
    left = np.column_stack([np.linspace(0.0, 1.0, 11), np.zeros(11)])
    right = np.column_stack([np.linspace(1.0, 2.0, 11), np.full(11, 3.0)])
    pts = np.vstack([left, right])
    pieces = [Elastica.line((0, 0), (1, 0)), Elastica.line((1, 0), (1, 3)),
              Elastica.line((1, 3), (2, 3))]
    owner = np.array([0] * 11 + [2] * 11)
    dist = np.zeros(len(pts))
    dev = np.array([0.0, 1.5, 0.0])       # the bridge strays 1.5 from every sample
    outcome = types.SimpleNamespace(pieces=pieces, evaluations=1, converged=True, message="",
                                    violation=0.0)
    cands = [types.SimpleNamespace(elastica=p) for p in pieces]
    return pts, outcome, cands, owner, dist, dev


def test_a_piece_owning_no_sample_is_reported_with_the_samples_at_its_ends():
    pts, outcome, cands, owner, dist, dev = _bridge_chain()
    res = assemble(outcome, cands, pts, owner, dist, dev, closed=False, continuity="G0",
                   limits=BladeLimits(), tolerance=0.1, centre=np.array([10.0, 20.0]),
                   scale=2.0, greedy_count=3, bisection_count=3, fits=3, hold_ends=True)
    bridge = res.segments[1]
    # the samples at its two ends, (1, 0) and (1, 3) (the first sample of the right part)
    want = np.array([10.0, 20.0]) + 2.0 * np.array([[1.0, 0.0], [1.0, 3.0]])
    assert len(bridge.points) == 2
    assert np.allclose(np.sort(bridge.points, axis=0), np.sort(want, axis=0))
    # both lie on the bridge: their distances are 0, and so its rms; its deviation is the
    # two-sided 1.5 (x 2 in input units), so it misses the tolerance and says so
    assert bridge.rms_distance == pytest.approx(0.0, abs=1e-12)
    assert bridge.max_distance == pytest.approx(3.0)
    assert not res.converged and 1 in res.failed_pieces
    assert all(len(s.points) > 0 for s in res.segments)


@pytest.mark.parametrize("kwargs, words", [
    ({"max_length": 0.01}, ("max_length", "max_segments = 50")),
    ({"max_segments": 201}, ("max_segments", "from 1 to 200")),
    ({"closed": "yes"}, ("closed", "True or False")),
    ({"single_fit": 3}, ("single_fit", "function")),
    ({"max_curvature": float("inf")}, ("max_curvature", "positive finite")),
    ({"tolerance": 1e-12}, ("tolerance 1e-12", "at least")),
])
def test_impossible_or_bad_options_are_refused_at_once(kwargs, words):
    t = np.linspace(0.0, 1.0, 50)
    pts = np.column_stack([t, 0.2 * np.sin(3 * t)])
    kwargs = dict(kwargs)
    tol = kwargs.pop("tolerance", 0.01)
    with pytest.raises(ElasticaError) as info:
        fit_piecewise(pts, tol, **kwargs)
    for word in words:
        assert word in str(info.value)


# --- bounded work (issue 12, deliverable 3) -------------------------------------------------
# Inputs that once ran for minutes.  Each must end in a refusal that names the argument or
# the tolerance, or in a correct chain; and the work is counted (not timed): the fits the
# search makes never exceed the budget of ``bounds``, which the spy below checks from the
# calls themselves rather than from the budget's own counter.

def _c_curve(n=60):
    from freecad_elastica.engine.examples import bezier_points
    return bezier_points("C-deep", n)


def _length(pts):
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


@pytest.fixture
def work(monkeypatch):
    """Counts of the search's span verdicts, full single fits and chain fits."""
    from freecad_elastica.engine.piecewise import refine, segmentation
    counts = {"span": 0, "cold": 0, "chain": 0}

    def counted(kind, fn):
        def wrapper(*args, **kwargs):
            counts[kind] += 1
            return fn(*args, **kwargs)
        return wrapper

    monkeypatch.setattr(segmentation.SpanFitter, "_fit",
                        counted("span", segmentation.SpanFitter._fit))
    monkeypatch.setattr(segmentation.SpanFitter, "_cold",
                        counted("cold", segmentation.SpanFitter._cold))
    monkeypatch.setattr(refine, "fit_chain", counted("chain", refine.fit_chain))
    return counts


def _within_budget(counts, max_segments):
    from freecad_elastica.engine.piecewise import bounds
    assert counts["span"] <= bounds.SPAN_FITS * max_segments + 1
    assert counts["cold"] <= bounds.COLD_FITS * max_segments + 1
    assert counts["chain"] <= bounds.CHAIN_FITS * max_segments + 1


def _refused_or_correct(call, pts, tol, words):
    """The ElasticaError (its message holding every one of ``words``) or the checked result."""
    try:
        res = call()
    except ElasticaError as exc:
        for word in words:
            assert word in str(exc), str(exc)
        return exc
    assert all(len(seg.points) > 0 for seg in res.segments)
    if res.converged:
        dense = np.vstack([seg.elastica.points(np.linspace(0.0, 1.0, 2001))
                           for seg in res.segments])
        gap = np.min(np.hypot(*(np.asarray(pts)[:, None, :] - dense[None, :, :]).T), axis=0)
        assert np.max(gap) <= tol * (1 + 1e-6) + 1e-3 * tol
    else:
        assert "tolerance" in res.message   # a chain that misses says so, and where
    return res


def test_noise_far_above_the_tolerance_is_refused_before_any_fit(work):
    P = _c_curve()
    L = _length(P)
    noisy = P + np.random.default_rng(2).normal(scale=0.1 * L, size=P.shape)
    out = _refused_or_correct(lambda: fit_piecewise(noisy, 2.0), noisy, 2.0,
                              ("tolerance 2 ", "scatter of the samples"))
    assert isinstance(out, ElasticaError)
    assert work == {"span": 0, "cold": 0, "chain": 0}


def test_smooth_curves_and_a_zigzag_sampled_at_its_corners_pass_the_scatter_check():
    # valid input is not refused: the C itself, sparse samples of every example Bézier,
    # and a G0 zigzag whose edges hold 6 samples each (20 straight pieces meet it exactly)
    from freecad_elastica.engine.examples import bezier_points, example_names
    from freecad_elastica.engine.piecewise import scatter
    assert scatter.estimate(_c_curve(), False) < 1e-3
    for name in example_names():
        # 12 samples: circles and cubics through 6 of them miss by up to ~0.1 here, but
        # the turn does not change sign as on noise, so even a tolerance of 1e-3 passes
        scatter.check(bezier_points(name, 12), 1e-3, False)
    corners = np.array([(5.0 * k, 10.0 * (k % 2)) for k in range(21)])
    zigzag = np.vstack([np.linspace(a, b, 6)[:-1] for a, b in zip(corners[:-1], corners[1:])]
                       + [corners[-1:]])
    assert scatter.estimate(zigzag, False) < 1e-9


def _zigzag(teeth=10, n=60):
    corners = np.array([(5.0 * k, 10.0 * (k % 2)) for k in range(2 * teeth + 1)])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(corners, axis=0).T))])
    u = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(u, s, corners[:, 0]), np.interp(u, s, corners[:, 1])])


def test_g0_zigzag_below_its_sample_scatter_is_bounded(work):
    pts = _zigzag()
    _refused_or_correct(lambda: fit_piecewise(pts, 0.5, continuity="G0"), pts, 0.5,
                        ("tolerance 0.5 ",))
    _within_budget(work, 50)


def test_max_length_shorter_than_any_piece_is_refused_naming_the_least(work):
    P = _c_curve()
    L = _length(P)
    with pytest.raises(ElasticaError) as info:
        fit_piecewise(P, 2.0, max_length=L / 200, max_segments=200)
    text = str(info.value)
    assert "max_length" in text and "must be at least" in text
    assert work == {"span": 0, "cold": 0, "chain": 0}
    # the least length it names is allowed: no refusal there
    least = float(text.rsplit("at least", 2)[1].split()[0].rstrip(";"))
    assert 0 < least < L


@pytest.fixture
def small_budget(monkeypatch):
    """The budget of max_segments alone (no LEAST_SEGMENTS floor): short enough for a test."""
    from freecad_elastica.engine.piecewise import bounds
    monkeypatch.setattr(bounds, "LEAST_SEGMENTS", 1)


def test_random_walk_at_tolerance_2_is_bounded(work, small_budget):
    # rough at every scale but not noise (its scatter is ~0.15): circles and cubics cover
    # it with ~9 pieces, so it is fitted or the budget stops it; at the default
    # max_segments = 50 the same budget rule takes minutes (bench/piecewise_bounds.py)
    pts = np.cumsum(np.random.default_rng(1).normal(size=(301, 2)), axis=0)
    out = _refused_or_correct(lambda: fit_piecewise(pts, 2.0, max_segments=3), pts, 2.0,
                              ("tolerance 2 ", "max_segments = 3"))
    _within_budget(work, 3)
    if not isinstance(out, ElasticaError):
        assert len(out.segments) <= 3


def test_closed_on_an_open_curve_is_bounded_and_no_piece_is_empty(work, small_budget):
    # closing the C with a straight return makes two corners a G1 chain must round
    P = _c_curve()
    out = _refused_or_correct(lambda: fit_piecewise(P, 2.0, closed=True, max_segments=4), P,
                              2.0, ("tolerance 2 ", "max_segments = 4"))
    _within_budget(work, 4)
    if not isinstance(out, ElasticaError):
        assert out.closed and len(out.segments) <= 4


# --- bounded work, measured in model evaluations (work_meter) ----------------------------------
# Fits differ in cost by 10x and more, so the budget also bounds the work itself, per piece
# the search is expected to need (``bounds.expected_pieces``).

def _random_walk(steps=300, seed=1):
    return np.cumsum(np.random.default_rng(seed).normal(size=(steps + 1, 2)), axis=0)


def test_work_meter_counts_evaluations_by_their_size():
    from freecad_elastica.engine import work_meter
    e = Elastica(0.7, 0.1, 1.5, 2.0, 0.3, 0.0, 0.0)
    before = work_meter.done()
    e.points(200)
    small = work_meter.done() - before
    before = work_meter.done()
    e.points(20000)
    large = work_meter.done() - before
    # a call costs 1 + n / SAMPLES_PER_CALL units: 200 samples about 2, 20,000 about 101
    assert 1.0 <= small <= 4.0 * (1.0 + 200 / work_meter.SAMPLES_PER_CALL)
    assert large == pytest.approx(small - 200 / work_meter.SAMPLES_PER_CALL
                                  + 20000 / work_meter.SAMPLES_PER_CALL, rel=0.05)


def test_expected_pieces_follow_circles_and_cubics_unless_a_blade_limit_is_set():
    from freecad_elastica.engine.piecewise import bounds
    t = np.linspace(0.0, 1.0, 201)
    arc = np.column_stack([np.cos(2.0 * t), np.sin(2.0 * t)]) / 2.0   # length 1
    assert bounds.expected_pieces(arc, 1e-3, False, BladeLimits()) == 1
    # an S of two such arcs turning opposite ways (point symmetric about the join): two
    s_curve = np.vstack([arc, arc[-1] + (arc[-1] - arc[::-1])[1:]])
    assert bounds.expected_pieces(s_curve / 2.0, 1e-4, False, BladeLimits()) == 2
    # blade limits leave the work to max_segments
    assert bounds.expected_pieces(arc, 1e-3, False, BladeLimits(max_length=0.2)) is None
    assert bounds.expected_pieces(arc, 1e-3, False, BladeLimits(no_inflection=True)) is None
    assert bounds.expected_pieces(arc, 1e-3, False, BladeLimits(max_curvature=9.0)) is None
    budget = bounds.Budget(50, 1, "G1")
    assert budget.work_limit == bounds.WORK_PER_PIECE * bounds.LEAST_PIECES
    assert bounds.Budget(50, 10, "G2").work_limit == \
        bounds.WORK_PER_PIECE * 10 * bounds.G2_WORK
    assert bounds.Budget(3, 10, "G1").work_limit == bounds.WORK_PER_PIECE * 3
    assert bounds.Budget(50, None, "G1").work_limit == bounds.WORK_PER_PIECE * 50


def test_random_walk_stops_at_its_work_budget(work, monkeypatch):
    # the 300-step random walk at tolerance 2 with the default max_segments: rough at every
    # scale, its verdicts and chain fits run to their limits; with a tenth of the work budget
    # the search stops at it (by the meter, read here independently of the budget) and
    # returns a correct chain or refuses naming the tolerance and max_segments
    from freecad_elastica.engine import work_meter
    from freecad_elastica.engine.piecewise import bounds
    monkeypatch.setattr(bounds, "WORK_PER_PIECE", bounds.WORK_PER_PIECE / 10)
    limits = []
    budget = bounds.Budget

    def recorded(*args):
        b = budget(*args)
        limits.append(b.work_limit)
        return b

    monkeypatch.setattr(bounds, "Budget", recorded)
    pts = _random_walk()
    before = work_meter.done()
    out = _refused_or_correct(lambda: fit_piecewise(pts, 2.0), pts, 2.0,
                              ("tolerance 2 ", "max_segments = 50", "units of work"))
    used = work_meter.done() - before
    # sized for the ~10 pieces circles and cubics need (not max_segments = 50) ...
    limit, = limits
    assert bounds.WORK_PER_PIECE * 8 <= limit <= bounds.WORK_PER_PIECE * 12
    # ... and met: the check comes before each fit, so at most one fit's work beyond it
    assert limit < used <= 1.5 * limit
    text = str(out) if isinstance(out, ElasticaError) else out.message
    assert "units of work" in text
