"""The affine initializer of Brander et al. §3–4 (``initial_guess``).

Exact elastica are generated here independently of the engine: ζ_k is
integrated from its defining pendulum equation (2.2), θ'' = −sin θ with
θ(0) = 0, θ'(0) = 2k, by a high-order ODE solver, and periods come from
SciPy's complete elliptic integral.  Recovered curves are compared with the
truth as curves (largest distance either way between dense polylines),
never as parameters.
"""

import math
import time

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.spatial import cKDTree
from scipy.special import ellipj, ellipk

from freecad_elastica.engine import ElasticaError, initial_guess
from freecad_elastica.engine.examples import BEZIERS, bezier_points
from freecad_elastica.engine.continuous.initializer_phase import monotone_turns, s_from_amplitude

KS = [0.2, 0.5, 0.7071, 0.9089, 0.99, 1.0, 1.01, 1.5, 3.0]
FRACTIONS = [0.3, 1.0, 2.0]      # length in periods (k = 1: in units of 4)


def zeta_ode(k, s, with_theta=False):
    """ζ_k(s) (and θ(s)) for an array s, by integrating (2.2) from s = 0 both ways."""
    s = np.asarray(s, dtype=float)

    def rhs(_, y):
        return [math.cos(y[2]), math.sin(y[2]), y[3], -math.sin(y[2])]

    out = np.zeros((len(s), 3))
    for side in (s >= 0, s < 0):
        if not side.any():
            continue
        end = s[side].max() if s[side][0] >= 0 else s[side].min()
        sol = solve_ivp(rhs, (0.0, end), [0.0, 0.0, 0.0, 2.0 * k], method="DOP853",
                        rtol=1e-12, atol=1e-13, dense_output=True)
        out[side] = sol.sol(s[side])[:3].T
    return out if with_theta else out[:, :2]


def period(k):
    """4K with the paper's K(k) = K(1/k)/(2k) for k > 1 (App. A); 4 for k = 1."""
    if k == 1.0:
        return 4.0
    return 4.0 * (ellipk(k * k) if k < 1 else ellipk(1.0 / k ** 2) / (2.0 * k))


def exact_points(k, s0, ell, S, phi, b, t):
    z = zeta_ode(k, s0 + ell * np.asarray(t))
    c, s = math.cos(phi), math.sin(phi)
    return S * np.stack([c * z[:, 0] - s * z[:, 1], s * z[:, 0] + c * z[:, 1]], axis=1) + b


def _to_polyline(points, polyline):
    """Largest distance from ``points`` to the polyline (nearest vertex, then its two segments)."""
    tree = cKDTree(polyline)
    _, idx = tree.query(points)
    best = np.full(len(points), np.inf)
    for j in (idx - 1, idx):
        j = np.clip(j, 0, len(polyline) - 2)
        a, b = polyline[j], polyline[j + 1]
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", points - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
        best = np.minimum(best, np.hypot(*(a + t[:, None] * ab - points).T))
    return float(best.max())


def curve_distance(p, q):
    """Symmetric largest distance between two dense polylines."""
    return max(_to_polyline(p, q), _to_polyline(q, p))


def _case(k, frac, sign, seed):
    rng = np.random.default_rng(seed)
    ell = sign * frac * period(k)
    s0 = rng.uniform(-0.5, 0.5) * period(k)
    S = rng.uniform(0.5, 20.0)
    phi = rng.uniform(-math.pi, math.pi)
    b = rng.uniform(-50, 50, size=2)
    return s0, ell, S, phi, b


def _sample_t(n, seed):
    """Nonuniform parameters: a power law plus jitter, ends included."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, n) ** 1.3
    t[1:-1] += rng.uniform(-0.3, 0.3, n - 2) * np.diff(t)[:-1]
    return t


def recovery_error(k, frac, sign, n, seed=0):
    s0, ell, S, phi, b = _case(k, frac, sign, seed + int(1000 * k) + int(10 * frac))
    pts = exact_points(k, s0, ell, S, phi, b, _sample_t(n, seed))
    guess = initial_guess(pts)
    dense = np.linspace(0, 1, 4001)
    truth = exact_points(k, s0, ell, S, phi, b, dense)
    fitted = guess.elastica.points(dense)
    L = abs(ell) * S
    # traversal direction: t = 0 at the first input point, t = 1 at the last
    ends = max(np.hypot(*(fitted[0] - pts[0])), np.hypot(*(fitted[-1] - pts[-1])))
    return curve_distance(truth, fitted) / L, ends / L, guess


@pytest.mark.parametrize("k", KS)
def test_exact_recovery_1000_samples(k):
    """§3 on exact elastica: within 1e-3·L (max distance), 1000 nonuniform samples."""
    for frac in FRACTIONS:
        for sign in (1, -1):
            err, ends, guess = recovery_error(k, frac, sign, 1000)
            assert err < 1e-3, (k, frac, sign, err, guess.candidate_labels[0])
            assert ends < 2e-3, (k, frac, sign, ends)
            assert all(np.isfinite(v) for v in guess.residuals.values())


@pytest.mark.parametrize("k", [0.5, 0.99, 1.0, 1.01, 3.0])
def test_exact_recovery_200_samples(k):
    """The same at 200 samples, with a looser bound (the measured worst is reported)."""
    for frac in FRACTIONS:
        for sign in (1, -1):
            err, ends, _ = recovery_error(k, frac, sign, 200)
            assert err < 2e-3, (k, frac, sign, err)
            assert ends < 4e-3, (k, frac, sign, ends)


@pytest.mark.parametrize("k,sign", [(0.7071, 1), (0.7071, -1), (1.5, 1), (3.0, 1)])
def test_affine_quantities_match_paper(k, sign):
    """λ₁, λ₂ by (2.3), α by (3.6), β by (3.7), k by (3.8), u_max = x₀ sin φ − y₀ cos φ.

    These hold for the orientation with ℓ > 0.  With ℓ < 0 (inflectional,
    sign −1) the curve is the same as the ℓ > 0 one rotated by π, so the
    formulas are checked with φ + π and the ζ origin of that description.
    """
    s0, ell, S, phi, b = 0.2, sign * 0.8 * period(k), 3.0, 0.7, np.array([4.0, -2.0])
    t = np.linspace(0, 1, 1000)
    pts = exact_points(k, s0, ell, S, phi, b, t)
    g = initial_guess(pts)
    if sign > 0:
        # γ = S R_φ ζ(s) + b: (x₀, y₀) is the ζ-origin, i.e. b
        x0, y0, ph = b[0], b[1], phi
    else:
        # reversed traversal = rotation by π about the midpoint of the pattern:
        # ζ(2K − σ) = R_π ζ(σ) + ζ(2K), so origin' = b + S R_φ ζ(2K), angle φ + π
        z2K = zeta_ode(k, np.array([0.5 * period(k)]))[0]
        c, s = math.cos(phi), math.sin(phi)
        x0, y0 = b + S * np.array([c * z2K[0] - s * z2K[1], s * z2K[0] + c * z2K[1]])
        ph = phi + math.pi
    assert g.lambda1 == pytest.approx(math.cos(ph) / S ** 2, abs=1e-4 / S ** 2)
    assert g.lambda2 == pytest.approx(math.sin(ph) / S ** 2, abs=1e-4 / S ** 2)
    c0 = x0 * math.sin(ph) - y0 * math.cos(ph)
    assert g.alpha == pytest.approx(2 * k / S - c0 / S ** 2, abs=1e-4 / S)
    assert g.beta == pytest.approx(1 + c0 / (2 * S ** 2) * (c0 - 4 * k * S), abs=1e-4)
    assert g.k == pytest.approx(k, rel=1e-4)
    assert g.u_max == pytest.approx(c0, abs=1e-4 * S)
    assert g.inflectional == (k < 1)
    assert g.residuals["R1"] < 1e-3 and g.residuals["R2"] < 1e-3
    assert g.residuals["R3"] < 1e-2      # an elastica stays inside [u_min, u_max]


def test_negative_noninflectional_lambda_flips():
    """Remark after (3.8): with ℓ < 0 the fitted λ₁, λ₂, α change sign, k and β do not."""
    k, S, phi, b = 1.5, 2.0, -0.4, np.array([1.0, 3.0])
    t = np.linspace(0, 1, 800)
    pos = initial_guess(exact_points(k, 0.3, 0.7 * period(k), S, phi, b, t))
    neg = initial_guess(exact_points(k, 0.3 + 0.7 * period(k), -0.7 * period(k), S, phi, b, t))
    assert neg.lambda1 == pytest.approx(-pos.lambda1, rel=1e-4)
    assert neg.lambda2 == pytest.approx(-pos.lambda2, rel=1e-4)
    assert neg.k == pytest.approx(pos.k, rel=1e-4)
    assert neg.beta == pytest.approx(pos.beta, abs=1e-4)
    assert neg.elastica.ell < 0 < pos.elastica.ell


@pytest.mark.parametrize("k", [1.2, 2.5])
def test_amplitude_convention_for_k_above_one(k):
    """s = F(am(ks, 1/k), 1/k)/k: the corrected reading of the paper's k ≥ 1 formulas.

    am(ks, 1/k) is taken from SciPy's ellipj (parameter m = 1/k²), and the
    tangent angle of the integrated ζ_k equals 2·am(ks, 1/k).
    """
    s = np.linspace(-3 * period(k), 3 * period(k), 301)
    am = ellipj(k * s, 1.0 / k ** 2)[3]
    assert np.allclose(s_from_amplitude(am, k), s, atol=1e-9)
    theta = zeta_ode(k, s, with_theta=True)[:, 2]
    assert np.allclose(theta, 2 * am, atol=1e-8)


def test_monotone_turns_minimal_height():
    """§4: a monotone piece counts only if it is at least as high as the threshold."""
    x = np.linspace(0, 3 * math.pi, 3000)
    u = np.cos(x) + 0.02 * np.sin(40 * x)        # three big half-waves, small wiggles
    turns, first = monotone_turns(u, 0.5 * 2.0)
    assert len(turns) == 2 and first < 0
    assert np.allclose(x[turns], [math.pi, 2 * math.pi], atol=0.1)
    many, _ = monotone_turns(u, 1e-6)
    assert len(many) > 20
    # a rise at the very start smaller than the threshold is ignored
    v = np.concatenate([[0.9, 0.95], np.cos(np.linspace(0.1, 2.0, 100))])
    turns, first = monotone_turns(v, 0.5)
    assert turns == [] and first < 0


def test_candidates_ranked_and_both_branches_near_one():
    """Candidates are ordered by R4; near k = 1 both branches are offered."""
    for k in (0.99, 1.01):
        s0, ell, S, phi, b = 0.1, 0.6 * period(k), 2.0, 0.3, np.zeros(2)
        pts = exact_points(k, s0, ell, S, phi, b, np.linspace(0, 1, 400))
        g = initial_guess(pts)
        assert g.candidates[0] is g.elastica
        assert g.candidate_R4 == sorted(g.candidate_R4)
        assert g.residuals["R4"] == pytest.approx(g.candidate_R4[0])
        kinds = {lab.split("/")[0] for lab in g.candidate_labels}
        assert {"inflectional", "non-inflectional"} <= kinds
        assert {c.k < 1 for c in g.candidates} == {True, False}


def _r4_exact_arclength(curve, control, t):
    """R4 = √(2F/L³), F = ½ Σ w |γ(τ) − x|² on the Bézier's exact arc length (quadrature)."""
    p = np.asarray(control, dtype=float)
    q = 3 * np.diff(p, axis=0)

    def speed(v):
        d = (1 - v) ** 2 * q[0] + 2 * (1 - v) * v * q[1] + v ** 2 * q[2]
        return math.hypot(*d)

    steps = [quad(speed, a, b, epsabs=1e-12, epsrel=1e-12)[0] for a, b in zip(t[:-1], t[1:])]
    s = np.concatenate([[0], np.cumsum(steps)])
    L = s[-1]
    w = np.zeros(len(t))
    w[:-1] += np.diff(s) / 2
    w[1:] += np.diff(s) / 2
    pts = bezier_points(control, len(t))
    r = curve.points(s / L) - pts
    return math.sqrt(np.dot(w, (r * r).sum(1)) / L ** 3)


@pytest.mark.parametrize("name", list(BEZIERS))
def test_beziers(name):
    """Every example Bézier: finite residuals, R4 as written in §4 (in arc length), direction kept."""
    pts = bezier_points(name, 300)
    g = initial_guess(pts)
    for key in ("R1", "R2", "R3", "R4"):
        assert np.isfinite(g.residuals[key])
    assert 0.0 <= g.residuals["R3"] <= 1.0
    exact = _r4_exact_arclength(g.elastica, BEZIERS[name], np.linspace(0, 1, 300))
    assert g.residuals["R4"] == pytest.approx(exact, rel=1e-5)
    assert g.residuals["R4"] < 0.05
    L = np.hypot(*np.diff(pts, axis=0).T).sum()
    start = g.elastica.points(np.array([0.0, 1.0]))
    assert np.hypot(*(start[0] - pts[0])) < 0.1 * L
    assert np.hypot(*(start[1] - pts[-1])) < 0.1 * L
    finite = g.elastica.params[1:] if g.elastica.kind == "arc" else g.elastica.params
    assert np.all(np.isfinite(finite))


def test_spacing_noise_does_not_bias():
    """Uniform, power-law and random spacing of the same elastica give the same curve."""
    k, s0, ell, S, phi, b = 0.9, 0.4, 1.3 * period(0.9), 5.0, 1.0, np.array([3.0, 4.0])
    dense = np.linspace(0, 1, 4001)
    truth = exact_points(k, s0, ell, S, phi, b, dense)
    rng = np.random.default_rng(7)
    spacings = {
        "uniform": np.linspace(0, 1, 500),
        "power": np.linspace(0, 1, 500) ** 2,
        "random": np.concatenate([[0], np.sort(rng.uniform(0, 1, 498)), [1]]),
    }
    for name, t in spacings.items():
        g = initial_guess(exact_points(k, s0, ell, S, phi, b, t))
        err = curve_distance(truth, g.elastica.points(dense)) / (abs(ell) * S)
        assert err < 1e-3, (name, err)


def test_position_noise_stays_close():
    """Noise of 1e-4·L on every coordinate: the start stays within 2e-3·L of the truth."""
    k, s0, ell, S, phi, b = 0.8, 0.2, 1.0 * period(0.8), 5.0, 0.3, np.zeros(2)
    L = abs(ell) * S
    t = np.linspace(0, 1, 1000)
    rng = np.random.default_rng(3)
    pts = exact_points(k, s0, ell, S, phi, b, t) + 1e-4 * L * rng.standard_normal((1000, 2))
    g = initial_guess(pts)
    dense = np.linspace(0, 1, 4001)
    err = curve_distance(exact_points(k, s0, ell, S, phi, b, dense), g.elastica.points(dense))
    assert err / L < 2e-3
    assert abs(g.k - k) < 0.02


def test_bad_input():
    with pytest.raises(ElasticaError):
        initial_guess([[0, 0], [1, float("nan")], [2, 0], [3, 1], [4, 0]])
    with pytest.raises(ElasticaError):
        initial_guess([[0, 0], [1, 1], [2, 0]])


def test_speed_1000_points():
    pts = bezier_points("S-asymmetric", 1000)
    initial_guess(pts)
    t0 = time.perf_counter()
    for _ in range(5):
        initial_guess(pts)
    assert (time.perf_counter() - t0) / 5 < 0.25


def test_end_pieces_count_with_end_threshold():
    """A low last piece (the curve ends just past an extremum of u) counts with end_threshold."""
    x = np.linspace(0.3, 2 * math.pi + 0.2, 2000)
    u = np.cos(x)                           # falls, rises, then falls a little at the end
    turns, first = monotone_turns(u, 1.0)
    assert len(turns) == 1 and first < 0     # the paper's rule ignores the last piece
    turns, first = monotone_turns(u, 1.0, end_threshold=1e-6)
    assert len(turns) == 2 and first < 0
    assert x[turns[-1]] == pytest.approx(2 * math.pi, abs=1e-2)
    # and a low first piece
    turns, first = monotone_turns(u[::-1], 1.0, end_threshold=1e-6)
    assert len(turns) == 2 and first > 0


@pytest.mark.parametrize("name,kind", [("nearly-straight", "line"), ("nearly-circular", "arc")])
def test_degenerate_candidates_offered(name, kind):
    """Nearly straight / nearly circular input: the line / arc is among the candidates."""
    g = initial_guess(bezier_points(name, 300))
    assert kind in g.candidate_labels
    assert any(c.kind == kind for c in g.candidates)
    assert len(g.candidates) == len(g.candidate_R4) == len(g.candidate_labels)


def _cn(s, k):
    """cn(s, k) from SciPy (m = k²), with cn(s, k) = dn(ks, 1/k) for k > 1 (App. A)."""
    if k < 1:
        return ellipj(s, k * k)[1]
    return ellipj(k * s, 1.0 / k ** 2)[2]


@pytest.mark.parametrize("k", [0.6, 1.0, 1.4])
@pytest.mark.parametrize("s0_frac", [0.1, 0.35, 0.6, 0.9])
def test_counting_branches_recover_s0_and_ell(k, s0_frac):
    """The segment formulas after (3.9), decreasing and increasing starts, on exact u.

    The recovered s₀ may differ from the truth by whole periods (same curve);
    ℓ must be exact.
    """
    from freecad_elastica.engine.continuous.initializer_phase import phase_by_counting
    P, S = period(k), 1.7
    s0, ell = (s0_frac - 0.75) * P, 1.3 * P     # k = 1: starts on both sides of s = 0
    s = s0 + ell * np.linspace(0, 1, 3000)
    u = -2 * k * S * (1 - _cn(s, k))            # u_max = 0
    cn_min = -1.0 if k < 1 else math.sqrt(1 - 1 / k ** 2)
    u_min = -2 * k * S * (1 - cn_min)
    r0, r1, _ = phase_by_counting(u, u_min, 0.0, k, S, 1e-9)
    assert r1 - r0 == pytest.approx(ell, abs=1e-6)
    shift = (r0 - s0) / P
    assert shift == pytest.approx(round(shift), abs=1e-6)


def test_crowded_noisy_samples_scored_in_arc_length():
    """700 of 1000 samples crowd into a tenth of the curve, noise 1e-4·L.

    The crowded chords are inflated by the noise (chord length +8 %), so
    scoring candidates with chord parameters would pull the start away
    (measured 2.1e-2·L over six seeds); on the fitted arc length it stays
    within 1.5e-2·L (measured 8.9e-3 to 9.6e-3·L; evenly spaced, the same
    noise gives about 5e-4·L).
    """
    k, s0, ell, S, phi, b = 0.8, 0.2, 1.0 * period(0.8), 5.0, 0.3, np.zeros(2)
    L = abs(ell) * S
    rng = np.random.default_rng(3)
    t = np.sort(np.r_[np.linspace(0, 1, 300), rng.uniform(0.4, 0.5, 700)])
    noise = 1e-4 * L * np.random.default_rng(5).standard_normal((len(t), 2))
    g = initial_guess(exact_points(k, s0, ell, S, phi, b, t) + noise)
    dense = np.linspace(0, 1, 4001)
    err = curve_distance(exact_points(k, s0, ell, S, phi, b, dense), g.elastica.points(dense))
    assert err / L < 1.5e-2


def test_similarity_equivariance():
    """Scaling, rotating and moving the input moves the start the same way (any units)."""
    pts = bezier_points("S-asymmetric", 400)
    g = initial_guess(pts)
    a, ang, shift = 1234.5, 2.1, np.array([-3e4, 7e3])
    R = np.array([[math.cos(ang), -math.sin(ang)], [math.sin(ang), math.cos(ang)]])
    h = initial_guess(a * pts @ R.T + shift)
    t = np.linspace(0, 1, 500)
    moved = a * g.elastica.points(t) @ R.T + shift
    L = a * np.hypot(*np.diff(pts, axis=0).T).sum()
    assert np.max(np.hypot(*(h.elastica.points(t) - moved).T)) < 1e-8 * L
    assert h.k == pytest.approx(g.k, rel=1e-8)
    assert h.residuals["R4"] == pytest.approx(g.residuals["R4"], rel=1e-6)
