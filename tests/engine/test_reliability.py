"""Issue 12: each reproducer of the fuzz run gives a clear ElasticaError naming the argument,
its value and what is allowed, or the correct result.  (The conftest fails any test in which
an entry point's internal-error guard is reached.)"""

import math

import numpy as np
import pytest

from freecad_elastica.engine import (CircularArc, Elastica, ElasticaError, design, fit,
                                     fit_discrete, fit_many, fit_piecewise, initial_guess)
from freecad_elastica.engine.examples import bezier_points

P = bezier_points("C-deep", 60)
HUGE = 10 ** 400
BIG_INT_POINTS = [[HUGE, 0], [1, 2], [3, 4], [5, 6], [7, 9]]


def refused(call, *words):
    """The ElasticaError of ``call()``; every word must be in its message."""
    with pytest.raises(ElasticaError) as info:
        call()
    message = str(info.value)
    for word in words:
        assert word in message, (word, message)
    assert "internal error" not in message
    assert len(message) < 400 and "\n" not in message
    return message


# ----------------------------------------------------------------- numbers beyond a float
@pytest.mark.parametrize("entry", [fit, initial_guess, fit_discrete,
                                   lambda p: fit_piecewise(p, 1.0)],
                         ids=["fit", "initial_guess", "fit_discrete", "fit_piecewise"])
def test_an_integer_beyond_a_float_in_the_points_names_the_row(entry):
    refused(lambda: entry(BIG_INT_POINTS), "row 0", "too large", "1000")


@pytest.mark.parametrize("call, words", [
    (lambda: Elastica(HUGE, 0, 1, 1, 0), ("k", "finite number")),
    (lambda: design((HUGE, 0), 0.5, (1, 0), -0.5, 16), ("start", "(x, y) pair")),
    (lambda: design((0, 0), 0.5, (1, 0), -0.5, 16, alpha=HUGE), ("alpha", "finite")),
    (lambda: fit(P, fix_tangents=True, tangents=(HUGE, 0)), ("tangents", "finite angles")),
    (lambda: fit_piecewise(P, HUGE), ("tolerance", "positive finite")),
    (lambda: fit_piecewise(P, 1.0, max_segments=float("inf")), ("max_segments", "inf")),
    (lambda: fit_piecewise(P, 1.0, max_segments=HUGE), ("max_segments", "from 1 to 200")),
    (lambda: fit_discrete(P, HUGE), ("N", "from 4 to 2000")),
])
def test_huge_arguments_are_refused_by_name(call, words):
    refused(call, *words)


# ------------------------------------------------------------------ fit's own arguments
@pytest.mark.parametrize("value", ["abc", 10 ** 20, -1, 0, 1.5, float("nan")])
def test_max_iter_is_checked(value):
    refused(lambda: fit(P, max_iter=value), "max_iter", "from 1 to", repr(value)[:10])


@pytest.mark.parametrize("entry", [fit, fit_discrete], ids=["fit", "fit_discrete"])
@pytest.mark.parametrize("value", [(0.0,), (float("nan"), 0), (float("inf"), 0), ("a", "b"),
                                   3.0, "ab", (0.0, 1.0, 2.0), (1e300, 0.0)])
def test_bad_tangents_name_the_argument_and_value(entry, value):
    refused(lambda: entry(P, fix_tangents=True, tangents=value), "tangents",
            "two finite angles in radians")


@pytest.mark.parametrize("entry", [fit, fit_discrete], ids=["fit", "fit_discrete"])
@pytest.mark.parametrize("option", ["fix_endpoints", "fix_tangents"])
def test_flags_must_be_booleans(entry, option):
    refused(lambda: entry(P, **{option: "yes"}), option, "True or False", "'yes'")


def test_discrete_fit_with_held_tangents_of_zero_returns_a_result():
    """NLopt's ForcedStop (an Exception, not a RuntimeError, in NLopt 2.7.1) no longer escapes."""
    res = fit_discrete(P, fix_tangents=True, tangents=(0.0, 0.0))
    assert np.all(np.isfinite(res.points))
    assert math.isfinite(res.R4) and res.length > 0
    # the start tangent is the asked 0 rad (the C turns by about -pi, so the end's whole
    # turn is kept from the sample: 0 - 2*pi*round(...) modulo 2 pi)
    assert res.constraint_residuals["start_tangent"] <= 1e-6 or not res.converged


# ------------------------------------------------------------- outliers, bunched samples
def test_one_far_outlier_gives_a_finite_fit():
    Q = bezier_points("C-deep", 200).copy()
    Q[100] += 120000.0              # ~1,000 curve lengths away
    res = fit(Q)
    assert np.all(np.isfinite(res.elastica.params)) and math.isfinite(res.R4)
    dist = np.hypot(*(res.points - Q).T)        # sample to its foot point
    assert np.all(np.isfinite(dist))
    # the outlier is left out and named (issue 12, robust.py); the distances reported are
    # those of the samples kept, and the fit is that of the clean curve
    assert res.outliers == (100,)
    kept = np.ones(len(Q), dtype=bool)
    kept[100] = False
    assert res.max_distance == pytest.approx(dist[kept].max(), rel=1e-9)
    clean = fit(np.delete(Q, 100, axis=0))
    assert res.R4 == pytest.approx(clean.R4, rel=1e-9)


def test_samples_bunched_at_one_end_are_fitted():
    t = np.linspace(0.0, 1.0, 300) ** 8
    truth = Elastica(0.7, 0.4, 3.0, 20.0, 0.3, 5.0, -2.0)
    res = fit(truth.points(t))
    tt = np.linspace(0.0, 1.0, 500)
    gap = np.hypot(*(res.elastica.points(tt) - truth.points(tt)).T).max()
    assert gap <= 1e-4 * truth.length


# ----------------------------------------------------------------------- scale-free fits
TRUTH = Elastica(0.8, 0.3, 3.0, 15.0, 0.2, 1.0, 2.0)
T_SAMPLES = np.linspace(0.0, 1.0, 120) ** 1.3


@pytest.mark.parametrize("scale, offset", [(1e-100, 0.0), (1.0, 0.0), (1e100, 0.0),
                                           (1.0, 1e12), (1e-30, 0.0), (1e30, 0.0)])
def test_fit_recovers_an_exact_elastica_at_any_scale(scale, offset):
    pts = TRUTH.points(T_SAMPLES) * scale + offset
    res = fit(pts)
    L = TRUTH.length * scale
    tt = np.linspace(0.0, 1.0, 400)
    # back in the unit frame of the truth
    got = (res.elastica.points(tt) - offset) / scale
    gap = np.hypot(*(got - TRUTH.points(tt)).T).max()
    # at an offset of 1e12 the samples themselves carry 1e12·2⁻⁵² ≈ 2e-4 of rounding
    assert gap <= (1e-7 if offset == 0.0 else 1e-4) * TRUTH.length
    assert res.length == pytest.approx(L, rel=1e-6 if offset == 0.0 else 1e-5)
    assert res.max_distance <= (1e-7 if offset == 0.0 else 1e-4) * L
    assert res.elastica.k == pytest.approx(TRUTH.k, rel=1e-5 if offset == 0.0 else 1e-3)
    assert math.isfinite(res.objective) and math.isfinite(res.gradient_norm)
    assert res.converged


@pytest.mark.parametrize("scale, offset", [(1e-100, 0.0), (1e100, 0.0), (1.0, 1e12)])
def test_discrete_fit_is_the_same_shape_at_any_scale(scale, offset):
    pts = TRUTH.points(T_SAMPLES)
    ref = fit_discrete(pts, 40)
    res = fit_discrete(pts * scale + offset, 40)
    got = (res.points - offset) / scale
    # at an offset of 1e12 the samples carry ~1e-4 of rounding (their last bit)
    assert np.hypot(*(got - ref.points).T).max() <= (1e-6 if offset == 0.0 else 1e-5) * ref.length
    assert res.R4 == pytest.approx(ref.R4, rel=1e-3 if offset == 0.0 else 5e-2)
    assert res.length == pytest.approx(ref.length * scale, rel=1e-9 if offset == 0.0 else 1e-5)


@pytest.mark.parametrize("scale", [1e-100, 1e100])
def test_initial_guess_at_extreme_scales(scale):
    ref = initial_guess(TRUTH.points(T_SAMPLES))
    got = initial_guess(TRUTH.points(T_SAMPLES) * scale)
    assert got.elastica.k == pytest.approx(ref.elastica.k, rel=1e-6)
    assert got.elastica.S == pytest.approx(ref.elastica.S * scale, rel=1e-6)
    assert got.residuals["R4"] == pytest.approx(ref.residuals["R4"], rel=1e-4, abs=1e-12)


@pytest.mark.parametrize("scale, words", [(1e306, ("magnitude", "at most 1e+150")),
                                          (1e152, ("magnitude", "at most 1e+150")),
                                          (1e-160, ("too short", "length"))])
def test_coordinates_beyond_the_float_range_are_refused(scale, words):
    for entry in (fit, initial_guess, fit_discrete):
        refused(lambda: entry(P * scale), *words)


def test_design_far_from_unit_size():
    ref = design((0, 0), 0.5, (1, 0), -0.5, 16)
    for scale in (1e-50, 1e50):
        got = design((0, 0), 0.5, (scale, 0), -0.5, 16)
        assert np.abs(got.points / scale - ref.points).max() <= 1e-9
    refused(lambda: design((0, 0), 0.5, (1e300, 0), -0.5, 16), "end", "at most 1e+150")
    refused(lambda: design((0, 0), 0.5, (1e100, 0), -0.5, 16), "distance between start and end",
            "1e+60")


# --------------------------------------------------------------- Elastica's own limits
@pytest.mark.parametrize("params, words", [
    ((1e300, 0, 1, 1, 0), ("k must be at most",)),
    ((1e155, 0, 1, 1, 0), ("k must be at most",)),
    ((0.8, 0.1, 2, 1e308, 0.2), ("length", "overflows")),
    ((0.5, 0.0, 1e16, 1.0, 0.0), ("s0 and s0 + ell",)),
    ((1e100, 0.0, 1e3, 1e200, 0.0), ("cannot be evaluated",)),
    ((0.5, 0.0, 1.0, 1e-300, 0.0), ("cannot be evaluated",)),
    ((0.5, 0.0, 1.0, 1e300, 0.0, 1e300, 0.0), ("overflow",)),
])
def test_elastica_refuses_what_it_cannot_evaluate(params, words):
    refused(lambda: Elastica(*params), *words)


def test_every_accepted_elastica_is_finite():
    rng = np.random.default_rng(12)
    t = np.linspace(0.0, 1.0, 33)
    for _ in range(200):
        k = float(10 ** rng.uniform(-3, 160))
        s0, ell = (float(v) for v in rng.uniform(-1, 1, 2) * 10 ** rng.uniform(0, 17, 2))
        S = float(10 ** rng.uniform(-100, 100))
        try:
            el = Elastica(k, s0, ell or 1.0, S, 0.3)
        except ElasticaError:
            continue
        for values in (el.points(t), el.tangent_angle(t), el.curvature(t)):
            assert np.all(np.isfinite(values)), el


def test_the_probe_free_regime_is_finite():
    """Below PROBE_FREE_K and PROBE_FREE_S a user's Elastica is accepted without a probe
    evaluation: every accepted one must evaluate finitely everywhere (points, speed,
    curvature, angle and the Jacobians), k log-uniform over 1e-12 … 1e6 and near 1."""
    from freecad_elastica.engine.continuous.elastica import PROBE_FREE_K, PROBE_FREE_S
    rng = np.random.default_rng(31)
    t = np.linspace(0.0, 1.0, 129)
    checked = 0
    for i in range(1500):
        k = (float(10 ** rng.uniform(-12, np.log10(PROBE_FREE_K))) if i % 3
             else float(1.0 + rng.choice([-1, 1]) * 10 ** rng.uniform(-16, -1)))
        s0 = float(rng.uniform(-1, 1) * 10 ** rng.uniform(-3, np.log10(PROBE_FREE_S)))
        end = float(rng.uniform(-1, 1) * 10 ** rng.uniform(-3, np.log10(PROBE_FREE_S)))
        S = float(10 ** rng.uniform(-100, 100))
        try:
            el = Elastica(k, s0, (end - s0) or 1.0, S, float(rng.uniform(-4, 4)),
                          float(rng.normal() * S), float(rng.normal() * S))
        except ElasticaError:
            continue
        checked += 1
        for values in (el.points(t), el.velocity(t), el.curvature(t), el.tangent_angle(t),
                       el.jacobian(t), el.tangent_angle_jacobian(t)):
            assert np.all(np.isfinite(values)), el
    assert checked >= 1000


@pytest.mark.parametrize("t", [float("nan"), None, [0.5, float("inf")], "abc", [[0.1, None]]])
def test_points_refuses_parameters_that_are_not_finite_numbers(t):
    el = Elastica(0.5, 0.0, 1.0, 1.0, 0.0)
    refused(lambda: el.points(t), "t must be")
    refused(lambda: el.curvature(t), "t must be")


def test_points_sample_count_is_bounded():
    refused(lambda: CircularArc(ell=1.0).points(10 ** 9), "number of samples", "10000000")


# ----------------------------------------------------------------------- bounded work
def test_discrete_vertex_count_is_bounded():
    refused(lambda: fit_discrete(P, 10 ** 6), "N", "from 4 to 2000", "1000000")


def test_many_samples_are_resampled_to_the_vertex_limit():
    pts = bezier_points("C-deep", 5000)
    res = fit_discrete(pts)
    assert len(res.points) == 2000
    assert res.max_distance <= 0.02 * res.length


def test_a_max_length_that_needs_too_many_pieces_is_refused_at_once():
    L = float(np.hypot(*np.diff(P, axis=0).T).sum())
    refused(lambda: fit_piecewise(P, 1.0, max_length=L / 200), "max_length", "max_segments")


def test_too_many_points_are_refused_before_any_work():
    refused(lambda: fit(np.zeros((2_000_001, 2))), "too many points", "2000000")


# ------------------------------------------------------------------- messages that mislead
@pytest.mark.parametrize("points, words", [
    ([], ("no points were given",)),
    (np.zeros((0, 2)), ("no points were given",)),
    ([[1, 2], [3]], ("row 1", "1 values")),
    ([[1, 2], [None, 3], [4, 5], [6, 7], [8, 9]], ("row 1", "None")),
    (np.zeros(5, dtype=[("x", float), ("y", float)]), ("structured", "'x', 'y'")),
    (None, ("sequence of (x, y)",)),
    ("1,2;3,4", ("sequence of (x, y)",)),
    ([[1, 2], [3, "b"], [4, 5], [6, 7]], ("row 1", "'b'")),
    (np.array([[1 + 2j, 0]] * 5), ("real numbers", "complex")),
])
def test_bad_points_messages_say_what_is_wrong(points, words):
    for entry in (fit, initial_guess, fit_discrete):
        refused(lambda: entry(points), *words)


def test_a_curve_at_1e12_is_fitted_by_the_discrete_fit():
    res = fit_discrete(bezier_points("C-deep", 80) + 1e12)
    ref = fit_discrete(bezier_points("C-deep", 80))
    assert np.abs(res.points - 1e12 - ref.points).max() <= 1e-3


def test_fit_many_keeps_refusals_in_place():
    out = fit_many([P, BIG_INT_POINTS, P[:3]])
    assert out[0].converged
    assert isinstance(out[1], ElasticaError) and "too large" in str(out[1])
    assert isinstance(out[2], ElasticaError) and "at least 4" in str(out[2])


# ------------------------------------------------------------------------- the last guard
def test_an_unexpected_exception_becomes_an_internal_error(monkeypatch, internal_errors):
    from freecad_elastica.engine.continuous import fit as fit_module

    def broken(*args, **kwargs):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(fit_module, "make_problem", broken)
    with pytest.raises(ElasticaError, match=r"internal error in fit; please report") as info:
        fit(P)
    assert isinstance(info.value.__cause__, ZeroDivisionError)
    assert internal_errors and "ZeroDivisionError" in internal_errors[0]
    internal_errors.clear()     # provoked on purpose: not a failure of this test


@pytest.mark.parametrize("scale, offset", [(1e-100, 0.0), (1e100, 0.0), (1.0, 1e9)])
def test_initial_guess_quantities_map_back_to_the_input_units(scale, offset):
    """κ ≈ λ₂x − λ₁y + α (3.1) and u = (λ₂x − λ₁y)/λ in [u_min, u_max], in the input's units."""
    pts = bezier_points("S-asymmetric", 80)
    ref = initial_guess(pts)
    got = initial_guess(pts * scale + offset)
    x, y = (pts * scale + offset).T
    lam_ref = math.hypot(ref.lambda1, ref.lambda2)
    # the affine curvature model, evaluated at the moved points, is the reference's / scale
    kappa_ref = ref.lambda2 * pts[:, 0] - ref.lambda1 * pts[:, 1] + ref.alpha
    kappa = got.lambda2 * x - got.lambda1 * y + got.alpha
    assert np.allclose(kappa * scale, kappa_ref, rtol=1e-6, atol=1e-6 * np.abs(kappa_ref).max())
    u_ref = (ref.lambda2 * pts[:, 0] - ref.lambda1 * pts[:, 1]) / lam_ref
    u = (got.lambda2 * x - got.lambda1 * y) / math.hypot(got.lambda1, got.lambda2)
    span = ref.u_max - ref.u_min
    assert (got.u_min - u.min()) / scale == pytest.approx(ref.u_min - u_ref.min(), abs=1e-6 * span)
    assert got.S == pytest.approx(ref.S * scale, rel=1e-6)
    assert got.k == pytest.approx(ref.k, rel=1e-6)
    if offset:
        return      # P below cancels u² ~ 1e18 against β in the test's own arithmetic
    # P(u) = ½λu² + αu + β is dimensionless: the same at corresponding points
    P_ref = 0.5 * lam_ref * u_ref ** 2 + ref.alpha * u_ref + ref.beta
    lam = math.hypot(got.lambda1, got.lambda2)
    P = 0.5 * lam * u ** 2 + got.alpha * u + got.beta
    assert np.allclose(P, P_ref, atol=1e-6)


def test_fit_many_checks_the_options_of_every_fit():
    out = fit_many([P, P * 1e100], fix_tangents=True, tangents=(float("nan"), 0.0))
    assert all(isinstance(r, ElasticaError) and "tangents must be two finite angles" in str(r)
               for r in out)
    far = fit_many([TRUTH.points(T_SAMPLES) * 1e100])[0]     # the unit frame applies too
    assert far.length == pytest.approx(TRUTH.length * 1e100, rel=1e-6)


def test_a_line_whose_rounding_makes_it_slightly_curved():
    """A short line far from the origin (length 7.5e-5 at 1000): its samples' rounding (1e-13)
    bends it by 1e-9 of its length, λ > 0 but no elliptic branch — the initializer used to
    unpack a missing branch (fuzz case)."""
    pts = Elastica.line((0.0, 0.0), (6.33555758, -4.07293683)).points(400) * 1e-5 + 1000.0
    guess = initial_guess(pts)
    assert np.all(np.isfinite([guess.u_min, guess.u_max, guess.alpha, guess.beta, guess.S]))
    L = float(np.hypot(*np.diff(pts, axis=0).T).sum())
    res = fit(pts)
    assert res.max_distance <= 1e-6 * L and res.length == pytest.approx(L, rel=1e-6)


def test_an_outlier_between_repeated_points_is_left_out():
    """Fuzz seed 2027, case 3789: with the outlier left out, its two neighbours are the same
    point, which the fit drops as repeated; the outlier layer then paired the fit's points
    with the wrong samples (internal error).  Now: the outlier named, one row per sample."""
    Q = bezier_points("C-deep", 200).copy()
    Q[101] = Q[99]
    Q[100] += 120.0
    res = fit(Q)
    assert res.outliers == (100,) and len(res.points) == len(Q)
    clean = fit(np.delete(Q, [100, 101], axis=0))
    assert res.R4 == pytest.approx(clean.R4, rel=1e-6)


def test_design_refuses_an_angle_beyond_its_limit():
    """Fuzz seed 2027, case 1416: start_angle = -1e300 overflowed inside design."""
    refused(lambda: design((4.86, 0.0), -1e300, (7.34, -3.97), 0.257, 14, kind="min_variation"),
            "start_angle", "at most 1e+06")
    refused(lambda: design((0, 0), 0.5, (1, 0), 2e6, 16), "end_angle", "at most 1e+06")
