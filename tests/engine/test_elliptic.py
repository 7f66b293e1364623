"""Jacobi functions and integrals (engine/continuous/elliptic.py) against independent references.

References: mpmath at 25 digits (mpmath.ellipfun takes m = k² and handles m > 1
itself, so it checks the Appendix A extension independently), scipy.integrate.quad
of mpmath's dn², and the identities (A.1) and periodicities of Appendix A.
"""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import quad

from freecad_elastica.engine.continuous import elliptic
from freecad_elastica.engine.errors import ElasticaError



@pytest.fixture(autouse=True)
def _mpmath_precision():
    """25 digits for every reference here (mpmath's precision is global state)."""
    with mp.workdps(25):
        yield

K_VALUES = [0.0, 1e-6, 0.2, 0.5, 0.7071, 0.75, 0.9089, 0.99, 1 - 1e-8, 1 - 1e-12,
            1.0, 1 + 1e-12, 1 + 1e-8, 1.01, 1.3, 1.5, 3.0, 10.0, 50.0]


def mp_period(k):
    """4K for k < 1, the paper's 4K = 2K(1/k)/k for k > 1, from mpmath."""
    k = mp.mpf(k)
    if k < 1:
        return float(4 * mp.ellipk(k * k))
    return float(2 * mp.ellipk(1 / (k * k)) / k)


def u_samples(k, rng):
    """Dense over two periods plus points out to about fifty periods."""
    period = 8.0 if k == 1.0 else mp_period(k)
    dense = np.linspace(-2 * period, 2 * period, 73)
    far = rng.uniform(-50 * period, 50 * period, 32)
    return np.concatenate([dense, far])


def mp_jacobi(u, k):
    m = mp.mpf(k) ** 2
    return [float(mp.re(mp.ellipfun(f, mp.mpf(u), m=m))) for f in ("sn", "cn", "dn")]


@pytest.mark.parametrize("k", K_VALUES)
def test_sn_cn_dn_match_mpmath(k):
    rng = np.random.default_rng(int(1e6 * k) % 1000 + 1)
    u = u_samples(k, rng)
    sn, cn, dn = elliptic.jacobi(u, k)
    ref = np.array([mp_jacobi(x, k) for x in u])
    period = 8.0 if k == 1.0 else mp_period(k)
    # rounding of the period count times the period: the error grows with |u|/period
    tol = 2e-14 * (1.0 + np.abs(u) / period) * max(1.0, k)
    for got, col in zip((sn, cn, dn), ref.T):
        assert np.all(np.abs(got - col) <= tol), (k, np.max(np.abs(got - col) / tol))


def mp_e_legendre(u, k, exact=False):
    """E(u) = E(am u | m) + 2jE(m), am from mpmath's sn, cn and an mpmath period count.

    ``exact`` returns the mpmath number instead of a float.
    """
    m = mp.mpf(k) ** 2
    u = mp.mpf(u)
    if k == 0:
        return float(u)
    big_k = mp.ellipk(m)
    j = mp.nint(u / (2 * big_k))
    r = u - 2 * j * big_k
    phi = mp.atan2(mp.ellipfun("sn", r, m=m), mp.ellipfun("cn", r, m=m))
    val = mp.ellipe(phi, m) + 2 * j * mp.ellipe(m)
    return val if exact else float(val)


@pytest.mark.parametrize("k", [0.0, 0.3, 0.7071, 0.9089, 0.99, 1 - 1e-8, 1 - 1e-12])
def test_e_matches_legendre_form_below_one(k):
    rng = np.random.default_rng(7)
    u = u_samples(k, rng)[::2]
    got = elliptic.ellip_e(u, k)
    ref = np.array([mp_e_legendre(x, k) for x in u])
    tol = 3e-14 * (1.0 + np.abs(u))
    assert np.all(np.abs(got - ref) <= tol), np.max(np.abs(got - ref) / tol)


@pytest.mark.parametrize("k", [0.4, 0.95, 1.0, 1 + 1e-9, 1.05, 1.3, 2.0, 6.0])
def test_e_matches_quadrature_of_mpmath_dn_squared(k):
    m = mp.mpf(k) ** 2

    def dn2(v):
        return float(mp.re(mp.ellipfun("dn", v, m=m))) ** 2

    us = np.array([-2.7, -0.9, 0.35, 1.6, 3.3, 5.2])
    if k >= 2:          # many oscillations of dn: quad needs many slow mpmath calls
        us = us[[0, 2, 3]]
    got = elliptic.ellip_e(us, k)
    for u, g in zip(us, got):
        # split at quarter periods so quad sees smooth pieces
        ref, err = quad(dn2, 0.0, u, limit=200, epsabs=1e-13, epsrel=1e-13)
        assert abs(g - ref) < 1e-12 * (1 + abs(u)), (k, u, g, ref)


def test_large_k_cancellation_of_appendix_a_e_formula():
    """E(u,k) = kE(ku,1/k) + u(1-k²) cancels ~k²u: documented loss ~log10(2k²) digits.

    Reference: the same identity carried out in mpmath at 25 digits (the
    identity itself is checked independently by the quadrature test above),
    so this measures only the floating-point cancellation.
    """
    worst = {}
    for k in (5.0, 20.0, 50.0):
        us = np.linspace(0.01, 3.0, 40)
        got = elliptic.ellip_e(us, k)
        kk = mp.mpf(k)
        ref = np.array([float(kk * mp_e_legendre(kk * mp.mpf(u), 1 / kk, exact=True)
                              + mp.mpf(u) * (1 - kk * kk)) for u in us])
        rel = np.max(np.abs(got - ref) / np.abs(ref))
        worst[k] = rel
        assert rel < 1e-15 * 2 * k * k, (k, rel)
    assert worst[50.0] < 5e-12


@pytest.mark.parametrize("k", [0.0, 0.3, 0.8, 0.999, 1.0, 1.001, 1.2, 2.0, 25.0])
def test_identities_a1(k):
    u = np.random.default_rng(3).uniform(-60, 60, 3000)
    sn, cn, dn = elliptic.jacobi(u, k)
    kp2 = (1 - k) * (1 + k)
    assert np.max(np.abs(sn ** 2 + cn ** 2 - 1)) < 1e-14
    assert np.max(np.abs(dn ** 2 + k * k * sn ** 2 - 1)) < 1e-14 * max(1, k * k)
    assert np.max(np.abs(dn ** 2 - k * k * cn ** 2 - kp2)) < 1e-14 * max(1, k * k)


@pytest.mark.parametrize("k", [0.3, 0.9089, 0.99, 1 - 1e-10, 1 + 1e-10, 1.2, 3.0])
def test_periods_and_e_shift(k):
    u = np.linspace(-7, 7, 301)
    big_k = float(elliptic.quarter_period(k))
    s0, c0, d0 = elliptic.jacobi(u, k)
    s4, c4, d4 = elliptic.jacobi(u + 4 * big_k, k)
    s8, c8, d8 = elliptic.jacobi(u + 8 * big_k, k)
    tol = 1e-13 * (1 + big_k)
    assert np.max(np.abs(c4 - c0)) < tol                  # cn: period 4K always
    assert np.max(np.abs(d4 ** 2 - d0 ** 2)) < tol       # dn²: period 4K always
    assert np.max(np.abs(s8 - s0)) < tol and np.max(np.abs(d8 - d0)) < tol
    if k < 1:
        s2, c2, d2 = elliptic.jacobi(u + 2 * big_k, k)
        assert np.max(np.abs(s2 + s0)) < tol and np.max(np.abs(c2 + c0)) < tol
        assert np.max(np.abs(d2 - d0)) < tol
        e_shift = elliptic.ellip_e(u + 2 * big_k, k) - elliptic.ellip_e(u, k)
        assert np.max(np.abs(e_shift - 2 * float(mp.ellipe(mp.mpf(k) ** 2)))) < tol
    else:
        # Appendix A: 4K is half a period of sn and dn for k > 1
        assert np.max(np.abs(s4 + s0)) < tol and np.max(np.abs(d4 + d0)) < tol


def test_quarter_period_and_complete_e():
    for k in (0.0, 0.1, 0.5, 0.9, 1 - 1e-12, 1 + 1e-12, 1.5, 40.0):
        kk = mp.mpf(k)
        ref = mp.ellipk(kk * kk) if k < 1 else mp.ellipk(1 / (kk * kk)) / (2 * kk)
        assert abs(float(elliptic.quarter_period(k)) - float(ref)) < 1e-14 * float(ref)
        if k < 1:
            # E = K(1 - Σ2^(n-1)c_n²) cancels K ~ ln(4/k') down to E ~ 1
            assert abs(float(elliptic.complete_e(k)) - float(mp.ellipe(kk * kk))) < 1e-14
    assert elliptic.quarter_period(1.0) == math.inf
    assert float(elliptic.complete_e(1.0)) == 1.0
    got = elliptic.quarter_period(np.array([0.3, 1.0, 2.0]))
    assert got.shape == (3,) and got[1] == math.inf


def test_ellip_f_and_amplitude_below_one():
    for k in (0.0, 0.4, 0.9089, 0.999999):
        phi = np.linspace(-20, 20, 161)
        got = elliptic.ellip_f(phi, k)
        ref = np.array([float(mp.ellipf(p, mp.mpf(k) ** 2)) for p in phi])
        assert np.max(np.abs(got - ref)) < 1e-13 * (1 + np.abs(ref)).max()
        # am is the inverse of F, continuous and unbounded
        assert np.max(np.abs(elliptic.amplitude(got, k) - phi)) < 1e-12
        big_k = float(elliptic.quarter_period(k))
        u = np.linspace(-9, 9, 500)
        am = elliptic.amplitude(u, k)
        sn, cn, _ = elliptic.jacobi(u, k)
        assert np.max(np.abs(np.sin(am) - sn)) < 1e-14
        assert np.max(np.abs(np.cos(am) - cn)) < 1e-14
        assert np.max(np.abs(elliptic.amplitude(u + 2 * big_k, k) - am - math.pi)) < 1e-13
        assert np.max(np.abs(np.diff(am))) < 0.05        # no 2π jumps
    phi = np.array([-1.2, 0.3, 1.5])
    assert np.allclose(elliptic.ellip_f(phi, 1.0), np.arctanh(np.sin(phi)))
    assert elliptic.ellip_f(2.0, 1.0) == math.inf
    with pytest.raises(ElasticaError):
        elliptic.ellip_f(0.5, 1.5)


def test_amplitude_above_one_convention():
    """k > 1: am(u, k) = am(ku, 1/k), continuous, +π every 4K (module docstring)."""
    for k in (1 + 1e-9, 1.2, 1.6, 7.0):
        u = np.linspace(-12, 12, 2001)
        am = elliptic.amplitude(u, k)
        sn, _, dn = elliptic.jacobi(u, k)
        assert np.max(np.abs(np.sin(am) - k * sn)) < 1e-13 * k
        assert np.max(np.abs(np.cos(am) - dn)) < 1e-13 * k
        assert np.max(np.abs(np.diff(am))) < 0.2
        big_k = float(elliptic.quarter_period(k))
        assert np.max(np.abs(elliptic.amplitude(u + 4 * big_k, k) - am - math.pi)) < 1e-12
        ref = elliptic.amplitude(k * u, 1.0 / k)
        assert np.max(np.abs(am - ref)) < 1e-12


@pytest.mark.parametrize("k", [1e-7, 0.3, 0.72, 0.97, 1 - 1e-11, 1.0, 1 + 1e-11, 1.1, 1.45, 4.0])
def test_k_derivatives_match_mpmath(k):
    """∂/∂k of sn, cn, dn, E at fixed u against mpmath's numerical derivative."""
    # mpmath is slow for m > 1: fewer points there
    us = [-4.3, -1.1, 0.6, 2.2, 7.9] if k <= 1.0 else [-4.3, 0.6, 7.9]
    ev = elliptic.evaluate(np.array(us), k, want_dk=True)
    m_of = lambda t: t * t  # noqa: E731
    for i, u in enumerate(us):
        u_m = mp.mpf(u)
        for name, got in (("sn", ev.sn_k), ("cn", ev.cn_k), ("dn", ev.dn_k)):
            ref = mp.diff(lambda t: mp.re(mp.ellipfun(name, u_m, m=m_of(t))), mp.mpf(k))
            assert abs(got[i] - float(ref)) < 1e-11 * (1 + abs(float(ref))), (name, u)
        if abs(u) < (3 if k <= 1.0 else 1):
            ref = mp.diff(lambda t: mp.re(mp.quad(
                lambda v: mp.ellipfun("dn", v, m=m_of(t)) ** 2, [0, u_m])), mp.mpf(k))
            assert abs(ev.e_k[i] - float(ref)) < 1e-11 * (1 + abs(float(ref))), ("E", u)


def test_smooth_across_k_equal_one():
    """Values move by δ·∂/∂k across k = 1, and ∂/∂k is continuous there."""
    u = np.linspace(-6, 6, 241)
    at_one = elliptic.evaluate(u, 1.0, True)
    assert np.allclose(at_one.sn, np.tanh(u), atol=4e-16, rtol=0)
    assert np.allclose(at_one.cn, 1 / np.cosh(u), atol=4e-16, rtol=0)
    assert np.allclose(at_one.e, np.tanh(u), atol=1e-15, rtol=0)
    # far out (sech underflows) the values stay finite: sn -> ±1, cn, dn -> 0
    far = elliptic.evaluate(np.array([-2000.0, 800.0, 5000.0]), 1.0, True)
    assert np.array_equal(far.sn, [-1.0, 1.0, 1.0]) and np.all(np.abs(far.cn) < 1e-150)
    assert all(np.all(np.isfinite(f)) for f in far if f is not None)
    for delta in (1e-12, 1e-8, 1e-6):
        for sign in (-1, 1):
            ev = elliptic.evaluate(u, 1 + sign * delta, True)
            for f in ("sn", "cn", "dn", "e"):
                lin = getattr(at_one, f) + sign * delta * getattr(at_one, f + "_k")
                # second-order remainder, ∂²/∂k² grows like e^{2|u|}
                bound = 2e-15 * (1 + np.abs(u)) + 0.1 * delta ** 2 * np.exp(2 * np.abs(u))
                assert np.all(np.abs(getattr(ev, f) - lin) <= bound), (f, delta, sign)
                jump = getattr(ev, f + "_k") - getattr(at_one, f + "_k")
                assert np.all(np.abs(jump) <= 1e-13 + delta * np.exp(2 * np.abs(u))), (f, delta)


def test_broadcasting_and_array_k():
    u = np.linspace(-3, 3, 7)[:, None]
    k = np.array([0.0, 0.5, 0.9, 1.0, 1.2, 3.0])[None, :]
    sn, cn, dn = elliptic.jacobi(u, k)
    assert sn.shape == (7, 6)
    for j in range(k.shape[1]):
        s1, c1, d1 = elliptic.jacobi(u[:, 0], float(k[0, j]))
        assert np.allclose(sn[:, j], s1, atol=1e-15) and np.allclose(dn[:, j], d1, atol=1e-15)
    ev = elliptic.evaluate(u, k, True)
    ev1 = elliptic.evaluate(u[:, 0], 1.2, True)
    assert np.allclose(ev.e_k[:, 4], ev1.e_k, atol=1e-14)
    assert np.shape(elliptic.ellip_e(0.5, 0.3)) == ()


def test_bad_modulus_is_refused():
    for k in (-0.1, math.nan, math.inf):
        with pytest.raises(ElasticaError):
            elliptic.jacobi(0.3, k)
    with pytest.raises(ElasticaError):
        elliptic.complete_e(1.5)


@pytest.mark.parametrize("k", [elliptic.CLOSED_LO, elliptic.CLOSED_MID, elliptic.CLOSED_HI])
def test_k_derivatives_at_the_scheme_switches(k):
    """∂/∂k switches from the chain's forward derivatives to the closed forms at
    k = 0.1, 0.9, 1.1: just below and just above, both agree with mpmath."""
    us = np.array([-7.9, -2.2, 0.6, 4.3, 61.0])
    h = 1e-6
    for kk in (k * (1 - 1e-13), k * (1 + 1e-13)):
        ev = elliptic.evaluate(us, kk, want_dk=True)
        for name in ("sn", "cn", "dn"):
            ref = np.array([float(mp.re(mp.diff(
                lambda t: mp.ellipfun(name, mp.mpf(u), m=t * t), mp.mpf(kk)))) for u in us])
            err = np.abs(getattr(ev, name + "_k") - ref)
            assert np.all(err < 1e-11 * (1 + np.abs(ref))), (name, kk, err)
        # E_k against differences of E itself (E is checked against quadrature above)
        fd = (elliptic.ellip_e(us, kk + h) - elliptic.ellip_e(us, kk - h)) / (2 * h)
        assert np.all(np.abs(ev.e_k - fd) < 1e-7 * (1 + np.abs(fd))), kk


@pytest.mark.parametrize("k", [0.05, 0.1, 0.3, 0.69, 0.72, 0.9, 0.95, 1.0 - 1e-9, 1.0, 1.0 + 1e-9,
                               1.1, 1.2, 1.5, 4.0])
def test_one_argument_in_floats_is_the_array_path_bit_for_bit(k):
    """One argument goes through the chain as Python floats (``_evaluate_one``); its
    values and k-derivatives are those of the array path on a one-element array to the
    last bit (signed zeros included), across every reduction, and agree with mpmath."""
    us = [-77.3, -7.3, -0.3, -0.0, 0.0, 1e-300, 0.4, 2.9, 41.0, 1e4]
    for x in us:
        for want in (False, True):
            one = elliptic.evaluate(np.array([x]), k, want_dk=want)
            ref = elliptic._evaluate_scalar(np.array([x]), k, want)
            for name, a, b in zip(elliptic.Evaluation._fields, one, ref):
                if b is None:
                    assert a is None, name
                    continue
                assert a.shape == (1,) and np.asarray(b).shape == (1,), name
                assert a.view(np.int64)[0] == np.asarray(b, dtype=float).view(np.int64)[0], \
                    (name, x, a, b)
    sn, cn, dn = (float(v[0]) for v in elliptic.jacobi(np.array([0.4]), k))
    if k <= 1.0:
        ref = [float(mp.ellipfun(f, 0.4, m=k * k)) for f in ("sn", "cn", "dn")]
    else:           # Appendix A: sn(u,k) = sn(ku,1/k)/k, cn = dn(ku,1/k), dn = cn(ku,1/k)
        m = 1.0 / (k * k)
        ref = [float(mp.ellipfun("sn", 0.4 * k, m=m)) / k, float(mp.ellipfun("dn", 0.4 * k, m=m)),
               float(mp.ellipfun("cn", 0.4 * k, m=m))]
    np.testing.assert_allclose([sn, cn, dn], ref, rtol=0, atol=3e-15)
