"""The 7-parameter model (engine/continuous/elastica.py, engine/continuous/circular_arc.py).

Every check is against an independent computation: finite differences of the
points, the pendulum equation (2.2), mpmath's Jacobi functions and complete
integrals, quadrature, or the analytic circle and line.
"""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import quad

from freecad_elastica.engine import CircularArc, Elastica
from freecad_elastica.engine.continuous.elastica import PARAM_NAMES, basic_zeta, basic_zeta_partials
from freecad_elastica.engine.errors import ElasticaError

K_LIST = [0.2, 0.5, 0.7071, 0.9089, 0.99, 1.0, 1.01, 1.5, 3.0,
          1 - 1e-12, 1 + 1e-12, 1 - 1e-8, 1 + 1e-8]


def fd_derivatives(f, t, h):
    """First and second central differences of f at t (f returns (n, d) or (n,))."""
    fp, fm, f0 = f(t + h), f(t - h), f(t)
    return (fp - fm) / (2 * h), (fp - 2 * f0 + fm) / (h * h)


@pytest.mark.parametrize("k", K_LIST)
def test_unit_speed_curvature_and_pendulum(k):
    s = np.linspace(-4.0, 4.0, 81)
    h = 1e-4
    d1, d2 = fd_derivatives(lambda x: basic_zeta(x, k), s, h)
    # unit speed of ζ_k, from differences of the points alone
    assert np.max(np.abs(np.hypot(d1[:, 0], d1[:, 1]) - 1)) < 1e-7
    # curvature of the differenced points against (2.4) for a general placement
    for ell in (1.7, -1.3):
        e = Elastica(k, -0.4, ell, 0.8, 0.6, 2.0, -1.0)
        t = np.linspace(0.05, 0.95, 41)
        g1, g2 = fd_derivatives(e.points, t, 1e-4)
        kap_fd = (g1[:, 0] * g2[:, 1] - g1[:, 1] * g2[:, 0]) / np.hypot(g1[:, 0], g1[:, 1]) ** 3
        scale = max(1.0, np.max(np.abs(kap_fd)))
        assert np.max(np.abs(e.curvature(t) - kap_fd)) < 1e-5 * scale
        # tangent angle points along the velocity
        th = e.tangent_angle(t)
        v = e.velocity(t)
        assert np.allclose(np.cos(th), v[:, 0] / np.hypot(*v.T), atol=1e-12)
        assert np.allclose(np.sin(th), v[:, 1] / np.hypot(*v.T), atol=1e-12)
        assert np.allclose(np.hypot(*v.T), e.length, rtol=1e-12)
    # θ'' = -sin θ (2.2) for the basic curve, θ continuous (no 2π jumps)
    basic = Elastica(k, -4.0, 8.0, 1.0, 0.0, 0.0, 0.0)
    t = np.linspace(0.01, 0.99, 99)
    th = basic.tangent_angle(t)
    _, th2 = fd_derivatives(basic.tangent_angle, t, 2e-4)
    assert np.max(np.abs(th2 / 64.0 + np.sin(th))) < 1e-5
    assert np.max(np.abs(np.diff(basic.tangent_angle(np.linspace(0, 1, 2001))))) < 0.05
    # θ'(0) = 2k and θ(0) = 0 for ζ_k
    th0 = Elastica(k, 0.0, 1.0, 1.0, 0.0).tangent_angle(np.array([0.0, 1e-6]))
    assert abs(th0[0]) < 1e-15 and abs((th0[1] - th0[0]) / 1e-6 - 2 * k) < 1e-5


def mp_zeta(s, k):
    """ζ_k(s) from mpmath (m = k²; mpmath handles m > 1 itself).

    E(s) by quadrature of mpmath's dn²: mpmath's own quadrature for k < 1,
    scipy's (fewer nodes, each costlier for m > 1) for k >= 1.
    """
    m = mp.mpf(k) ** 2
    cn = mp.ellipfun("cn", s, m=m)
    if k < 1:
        e = mp.quad(lambda v: mp.ellipfun("dn", v, m=m) ** 2, mp.linspace(0, s, 6))
    else:
        e = quad(lambda v: float(mp.re(mp.ellipfun("dn", v, m=m))) ** 2, 0.0, float(s),
                 epsabs=1e-13, epsrel=1e-13, limit=100)[0]
    return np.array([float(mp.re(2 * e - s)), float(mp.re(2 * k * (1 - cn)))])


@pytest.mark.parametrize("k", [0.3, 0.9089, 1 - 1e-9, 1.0, 1 + 1e-9, 1.4, 2.5])
def test_basic_zeta_against_mpmath(k):
    # mpmath is slow for m > 1: fewer points there (test_elliptic covers more)
    s = np.array([-3.4, -0.8, 0.5, 2.6]) if k < 1 else np.array([-1.9, 2.6])
    got = basic_zeta(s, k)
    with mp.workdps(20):  # local: mpmath's precision is global state
        ref = np.array([mp_zeta(mp.mpf(x), k) for x in s])
    assert np.max(np.abs(got - ref)) < 1e-13


def test_continuity_across_k_equal_one():
    s = np.linspace(-3, 3, 121)
    z1, _, zk = basic_zeta_partials(s, 1.0)
    for delta in (1e-12, 1e-8):
        for sign in (-1, 1):
            z = basic_zeta(s, 1 + sign * delta)
            assert np.max(np.abs(z - z1)) < 1e-14 + 30 * delta
            # and the change is the first-order one, δ·∂ζ/∂k
            assert np.max(np.abs(z - z1 - sign * delta * zk)) < 1e-14 + 1e3 * delta ** 2
    z_lo, z_hi = basic_zeta(s, 1 - 1e-12), basic_zeta(s, 1 + 1e-12)
    assert np.max(np.abs(z_hi - z_lo)) < 1e-10


@pytest.mark.parametrize("k", [0.3, 0.9089, 0.999, 1.001, 1.3, 2.0])
def test_periodicity_of_zeta(k):
    mk = mp.mpf(k)
    if k < 1:
        four_k = float(4 * mp.ellipk(mk * mk))
        e4 = float(4 * mp.ellipe(mk * mk))
    else:  # E(4K) = 2kE(1/k) + 2K(1/k)(1 - k²)/k, from mpmath's complete integrals
        four_k = float(2 * mp.ellipk(1 / mk ** 2) / mk)
        e4 = float(2 * mk * mp.ellipe(1 / mk ** 2) + 2 * mp.ellipk(1 / mk ** 2) * (1 - mk ** 2) / mk)
    s = np.linspace(-5, 5, 101)
    shift = basic_zeta(s + four_k, k) - basic_zeta(s, k)
    assert np.max(np.abs(shift - [2 * e4 - four_k, 0.0])) < 1e-12 * (1 + four_k)


def random_elastica(rng, k):
    return Elastica(k, rng.uniform(-3, 3), rng.choice([-1, 1]) * rng.uniform(0.3, 3.0),
                    rng.uniform(0.3, 3.0), rng.uniform(-3, 3), rng.normal(), rng.normal())


def k_draws(rng):
    ks = list(10 ** rng.uniform(-6, -3, 4)) + list(rng.uniform(0.05, 0.7, 6))
    ks += [1 + sg * 10 ** rng.uniform(-12, -2) for sg in (-1, 1) for _ in range(6)]
    ks += list(rng.uniform(1.02, 1.4, 4)) + list(rng.uniform(1.5, 30, 5)) + [0.0, 1.0]
    return ks


def central(f, p, i, h):
    a, b = p.copy(), p.copy()
    a[i] += h
    b[i] -= h
    return (f(a) - f(b)) / (2 * h)


def relerr(got, ref):
    return np.max(np.abs(got - ref)) / max(1.0, np.max(np.abs(ref)))


def test_jacobians_against_central_differences():
    rng = np.random.default_rng(11)
    t = np.linspace(0, 1, 23)
    worst = 0.0
    for k in k_draws(rng):
        e = random_elastica(rng, k)
        p = e.params
        jac, cj, tj = e.jacobian(t), e.curvature_jacobian(t), e.tangent_angle_jacobian(t)
        for i in range(7):
            h = 1e-5 * max(1.0, abs(p[i]))
            if i == 0:
                h = min(h, 0.5 * k) if k > 0 else None
            if h is None:   # k = 0: one-sided, ζ is smooth at k = 0 from the right
                ks = np.array([1e-7, 2e-7])
                pts = [Elastica(kk, *p[1:]).points(t) for kk in ks]
                fd = (4 * (pts[0] - e.points(t)) - (pts[1] - e.points(t))) / (2 * 1e-7)
                assert relerr(jac[:, :, 0], fd) < 1e-6
                continue
            for got, f in ((jac[:, :, i], lambda q: Elastica(*q).points(t)),
                           (cj[:, i], lambda q: Elastica(*q).curvature(t)),
                           (tj[:, i], lambda q: Elastica(*q).tangent_angle(t))):
                err = relerr(got, central(f, p, i, h))
                worst = max(worst, err)
                assert err < 1e-6, (k, PARAM_NAMES[i], err)
    assert worst < 1e-6


def test_dzeta_dk_against_differences_and_k_zero_limit():
    rng = np.random.default_rng(5)
    s = np.linspace(-6, 6, 49)
    for k in k_draws(rng):
        if k == 0.0:
            continue
        _, _, zk = basic_zeta_partials(s, k)
        h = min(1e-6, 0.5 * k) if k < 1e-3 else 1e-6 * max(1, k)
        fd = (basic_zeta(s, k + h) - basic_zeta(s, k - h)) / (2 * h)
        assert relerr(zk, fd) < 1e-6, k
    # at k = 0: ∂ζ/∂k = (0, 2(1 - cos s)) exactly
    z, zs, zk = basic_zeta_partials(s, 0.0)
    assert np.allclose(z, np.stack([s, 0 * s], 1), atol=0)
    assert np.allclose(zk, np.stack([0 * s, 2 * (1 - np.cos(s))], 1), atol=1e-15)
    assert np.allclose(zs, np.stack([1 + 0 * s, 0 * s], 1), atol=0)


def test_appendix_b_formula_needs_k_prime_squared():
    """Appendix B's ∂ζ/∂k holds with 2/k'² in front (the printed 2/k² does not)."""
    s = np.linspace(-3, 3, 31)
    for k in (0.3, 0.8, 1.3, 2.0):
        from freecad_elastica.engine.continuous.elliptic import jacobi, ellip_e
        S, C, D = jacobi(s, k)
        E = ellip_e(s, k)
        kp2 = 1 - k * k
        bracket = np.stack([k * (S * C * D - E * C ** 2 - s * kp2 * S ** 2),
                            kp2 + C * (k * k - D ** 2) - S * D * (E - s * kp2)], 1)
        fd = (basic_zeta(s, k + 1e-6) - basic_zeta(s, k - 1e-6)) / 2e-6
        assert relerr(2 / kp2 * bracket, fd) < 1e-7
        assert relerr(2 / k ** 2 * bracket, fd) > 1e-2


def test_energy_and_curvature_derivative_by_quadrature():
    rng = np.random.default_rng(2)
    for k in (0.0, 0.4, 0.95, 1.0, 1.2, 4.0):
        e = random_elastica(rng, k)
        ref = quad(lambda t: 0.5 * e.curvature(t)[0] ** 2 * e.length, 0, 1,
                   epsabs=1e-13, limit=200)[0]
        assert abs(e.energy() - ref) < 1e-10 * (1 + ref)
        t = np.linspace(0.1, 0.9, 9)
        h = 1e-5
        fd = (e.curvature(t + h) - e.curvature(t - h)) / (2 * h) / e.length
        assert np.max(np.abs(e.curvature_derivative(t) - fd)) < 1e-6 * max(1, np.max(np.abs(fd)))


def test_inflectional_matches_sampled_curvature_sign():
    rng = np.random.default_rng(9)
    for _ in range(200):
        k = rng.choice([rng.uniform(0.01, 0.99), rng.uniform(1.0, 3.0), 0.0])
        e = random_elastica(rng, k)
        kap = e.curvature(np.linspace(1e-6, 1 - 1e-6, 4001))
        sampled = bool(np.any(kap > 0) and np.any(kap < 0))
        assert e.inflectional == sampled, e


def test_reversed_to_dict_repr_and_validation():
    e = Elastica(k=0.8, s0=0.3, ell=2.1, S=1.5, phi=-0.7, x0=3.0, y0=-2.0)
    t = np.linspace(0, 1, 17)
    r = e.reversed()
    assert isinstance(r, Elastica)
    assert np.allclose(r.points(t), e.points(1 - t), atol=1e-14)
    assert np.allclose(r.curvature(t), -e.curvature(1 - t), atol=1e-14)
    dth = np.mod(r.tangent_angle(t) - e.tangent_angle(1 - t) - math.pi + 1, 2 * math.pi) - 1
    assert np.max(np.abs(dth)) < 1e-12
    back = Elastica.from_dict(e.to_dict())
    assert back == e and np.array_equal(back.params, e.params)
    assert eval(repr(e), {"Elastica": Elastica}) == e
    assert e.points(5).shape == (5, 2) and e.points(0.5).shape == (1, 2)
    assert e.jacobian(t).shape == (17, 2, 7)
    assert e.kind == "elastica" and Elastica(0, 0, 1, 1, 0, 0, 0).kind == "line"
    bad = [dict(k=-1), dict(k=math.nan), dict(S=0.0), dict(S=-1.0), dict(ell=0.0),
           dict(phi=math.inf), dict(x0=math.nan), dict(k=math.inf)]
    for b in bad:
        kw = dict(k=0.5, s0=0.0, ell=1.0, S=1.0, phi=0.0, x0=0.0, y0=0.0)
        kw.update(b)
        with pytest.raises(ElasticaError):
            Elastica(**kw)


def test_line_is_exact():
    a, b = np.array([1.0, -2.0]), np.array([4.0, 2.0])
    line = Elastica.line(a, b)
    t = np.linspace(0, 1, 11)
    assert line.k == 0.0 and line.kind == "line"
    assert np.allclose(line.points(t), a + t[:, None] * (b - a), atol=1e-14, rtol=0)
    assert np.all(line.curvature(t) == 0.0) and line.energy() == 0.0
    assert np.allclose(line.tangent_angle(t), math.atan2(4, 3))
    assert line.length == pytest.approx(5.0) and not line.inflectional
    with pytest.raises(ElasticaError):
        Elastica.line(a, a)


def test_circular_arc_is_exact():
    arc = CircularArc.through((1.0, 2.0), 0.4, -0.5, 3.0)
    t = np.linspace(0, 1, 25)
    pts = arc.points(t)
    assert arc.k == math.inf and arc.kind == "arc" and not arc.inflectional
    # analytic circle: centre to the right of the start tangent (negative curvature)
    centre = np.array([1.0, 2.0]) + 2.0 * np.array([math.sin(0.4), -math.cos(0.4)])
    assert np.allclose(np.hypot(*(pts - centre).T), 2.0, atol=1e-14)
    assert np.allclose(arc.center, centre, atol=1e-14)
    ang = 0.4 + math.pi / 2 - 0.5 * 3.0 * t        # polar angle of the point about the centre
    assert np.allclose(pts, centre + 2.0 * np.stack([np.cos(ang), np.sin(ang)], 1), atol=1e-14)
    assert np.allclose(arc.curvature(t), -0.5) and np.allclose(arc.tangent_angle(t), 0.4 - 1.5 * t)
    assert arc.length == pytest.approx(3.0) and arc.energy() == pytest.approx(0.5 * 0.25 * 3.0)
    assert np.all(arc.curvature_derivative(t) == 0)
    jac = arc.jacobian(t)
    assert np.all(jac[:, :, 0] == 0)
    p = arc.params
    for i in range(1, 7):
        fd = central(lambda q: CircularArc(*q).points(t), p, i, 1e-6)
        assert relerr(jac[:, :, i], fd) < 1e-8
    for meth in ("curvature", "tangent_angle"):
        jj = getattr(arc, meth + "_jacobian")(t)
        for i in range(1, 7):
            fd = central(lambda q: getattr(CircularArc(*q), meth)(t), p, i, 1e-6)
            assert np.max(np.abs(jj[:, i] - fd)) < 1e-8
    back = Elastica.from_dict(arc.to_dict())
    assert isinstance(back, CircularArc) and back == arc
    rev = arc.reversed()
    assert isinstance(rev, CircularArc) and np.allclose(rev.points(t), arc.points(1 - t), atol=1e-14)
    with pytest.raises(ElasticaError):
        CircularArc.through((0, 0), 0.0, 0.0, 1.0)
    with pytest.raises(ElasticaError):
        CircularArc(k=2.0)


def test_fit_shape_partials_from_one_evaluation():
    """fit_reduced.shape_partials (ζ, ∂ζ/∂s, ∂ζ/∂k as complex numbers and θ at the
    ends, all from one evaluation) against central differences of basic_zeta and
    of the tangent angle, negative k (the mirror image) included."""
    from freecad_elastica.engine.continuous.fit_reduced import shape_partials
    s = np.linspace(-5, 7, 41)
    for k in (-1.3, -0.4, 0.0, 0.3, 0.95, 1.0, 1.2, 4.0):
        Z, Zs, Zk, (th, ths, thk) = shape_partials(s, k, 2)
        ka = abs(k)
        zeta = basic_zeta(s, ka) * [1.0, math.copysign(1.0, k)]
        assert np.allclose(Z.real, zeta[:, 0], atol=1e-14) and np.allclose(Z.imag, zeta[:, 1], atol=1e-14)

        def zc(ss, kk):
            z = basic_zeta(ss, abs(kk)) * [1.0, math.copysign(1.0, kk) if kk else 1.0]
            return z[:, 0] + 1j * z[:, 1]

        hs, hk = 1e-6, 1e-6 * max(1.0, ka)
        assert relerr(Zs, (zc(s + hs, k) - zc(s - hs, k)) / (2 * hs)) < 1e-6
        if k != 0.0:
            assert relerr(Zk, (zc(s, k + hk) - zc(s, k - hk)) / (2 * hk)) < 1e-6

        def theta(ss, kk):
            return math.copysign(1.0, kk) * Elastica(abs(kk), 0.0, 1.0, 1.0, 0.0).tangent_angle(ss)

        ends = s[-2:]
        assert np.allclose(th, theta(ends, k if k else 1e-300), atol=1e-13)
        assert relerr(ths, (theta(ends + hs, k) - theta(ends - hs, k)) / (2 * hs) if k else
                      np.zeros(2)) < 1e-6
        if k != 0.0:
            assert relerr(thk, (theta(ends, k + hk) - theta(ends, k - hk)) / (2 * hk)) < 1e-6


def test_reused_evaluation_follows_parameter_and_k_changes():
    """points/velocity/curvature share one Jacobi evaluation per (k, s); changing
    t in place or the modulus must give fresh values (compared with a new object)."""
    e = Elastica(0.7, 0.1, 2.0, 1.3, 0.2, 0.5, -0.4)
    t = np.linspace(0, 1, 11)
    first = e.points(t)
    t += 0.01
    assert np.array_equal(e.points(t), Elastica(*e.params).points(t))
    assert not np.allclose(first, e.points(t))
    e.k = 1.3
    fresh = Elastica(*e.params)
    for name in ("curvature", "velocity", "jacobian", "tangent_angle", "tangent_angle_jacobian",
                 "curvature_jacobian", "points"):
        assert np.array_equal(getattr(e, name)(t), getattr(fresh, name)(t)), name
