"""The seven-parameter elastica of Brander, Gravesen & Nørbjerg (2017), §2.2.

Basic elastica (§2.2): ζ_k(s) = (2E(s,k) - s, 2k(1 - cn(s,k))), unit speed in
s, tangent angle θ(s) with θ(0) = 0, θ'(0) = 2k, solving θ'' = -sin θ (2.2).
k < 1 gives inflectional curves, k >= 1 (Appendix A's extension) curves
without inflection, k = 0 the straight line ζ_0(s) = (s, 0).

General elastica: γ(t) = S·R_φ·ζ_k(s0 + ℓt) + (x0, y0), t ∈ [0, 1], with
parameters ordered (k, s0, ell, S, phi, x0, y0) everywhere (``params`` and the
last axis of every Jacobian).

Decisions where the paper is silent or ambiguous (each is tested):
* Curvature (2.4) is stated for ℓ > 0.  Here κ is signed, positive when the
  curve turns counter-clockwise as t increases: κ(t) = sign(ℓ)(2k/S) cn(s).
* Tangent angle: θ_γ(t) = φ + θ(s) (+ π when ℓ < 0), with the basic angle
  θ(s) = 2·atan2(k sn, dn) for k <= 1 (inside (-π, π), continuous because
  dn > 0) and θ(s) = 2·am(ks, 1/k) for k > 1, the unbounded continuous branch
  with θ(0) = 0 that gains 2π every period 4K.
* Appendix B prints ∂ζ/∂k with the factor 2/k²; the correct factor is 2/k'²
  (k'² = 1 - k²): with 2/k² the k -> 0 limit diverges while ζ is smooth
  there, and only 2/k'² agrees with finite differences.  That formula is
  used for k < 1/√2 and k > √2; near k = 1, where it is 0/0, ∂ζ/∂k comes
  from differentiating the Landen chain instead (see :mod:`.elliptic`), so it
  is exact at k = 0, smooth across k = 1 and needs no series.
* ``inflectional``: the curvature changes sign strictly inside the segment,
  i.e. 0 < k < 1 and an odd multiple of K lies strictly between s0 and
  s0 + ℓ.  A zero of the curvature at an end point does not count.
* Bending energy ½∫κ² dσ = (2/S)·|[E(s) - k'²s]| between the two ends, from
  ∫cn² = (E - k'²u)/k², which holds for every k by continuation.
"""

import math

import numpy as np

from .elliptic import _parity, evaluate, quarter_period
from ..errors import ElasticaError
from ..guard import inside_engine
from ..inputs import show

__all__ = ["basic_zeta", "basic_zeta_partials", "basic_theta", "Elastica", "PARAM_NAMES"]

#: order of the seven control parameters
PARAM_NAMES = ("k", "s0", "ell", "S", "phi", "x0", "y0")
#: the largest k a user may construct (fits stay below 30; at k ~ 1e155 the evaluation,
#: which multiplies by k more than once, overflows)
K_LIMIT = 1e100
#: the largest |s| at the ends (the fits' own trial curves reach 1e10; from 1e19 on the
#: period count of the Jacobi functions for k < 1 overflows)
S_LIMIT = 1e15
#: the most samples ``points(n)`` makes
MAX_SAMPLES = 10_000_000
#: within k <= PROBE_FREE_K and |s| <= PROBE_FREE_S the analytic size bounds of
#: ``_check_evaluable`` suffice (the Jacobi functions are finite there: tested on random
#: parameters in test_reliability); beyond, a 5-point probe evaluation is made too
PROBE_FREE_K = 1e6
PROBE_FREE_S = 1e6


def _flat(s):
    return np.atleast_1d(np.asarray(s, dtype=float)).reshape(-1)


def _stack(x, y):
    """Columns x, y as an (n, 2) array (cheaper than np.stack for short rows)."""
    out = np.empty((x.shape[0], 2))
    out[:, 0] = x
    out[:, 1] = y
    return out


def basic_zeta(s, k):
    """ζ_k(s) = (2E(s,k) - s, 2k(1 - cn(s,k))) as an (n, 2) array."""
    s = _flat(s)
    ev = evaluate(s, k)
    return _stack(2.0 * ev.e - s, 2.0 * k * (1.0 - ev.cn))


def basic_zeta_partials(s, k):
    """(ζ, ∂ζ/∂s, ∂ζ/∂k), each (n, 2), for scalar k >= 0.

    ∂ζ/∂s = (2dn² - 1, 2k sn dn) (Appendix B); ∂ζ/∂k = (2∂E/∂k,
    2(1 - cn) - 2k ∂cn/∂k), with the partials from :func:`.elliptic.evaluate`.
    """
    s = _flat(s)
    return _zeta_partials_from(evaluate(s, k, True), s, k)


def _zeta_partials_from(ev, s, k):
    """:func:`basic_zeta_partials` from an Evaluation with k-derivatives."""
    one_cn = 1.0 - ev.cn
    zeta = _stack(2.0 * ev.e - s, (2.0 * k) * one_cn)
    dn = ev.dn
    dzeta_ds = _stack(2.0 * (dn * dn) - 1.0, (2.0 * k) * (ev.sn * dn))
    dzeta_dk = _stack(2.0 * ev.e_k, 2.0 * one_cn - (2.0 * k) * ev.cn_k)
    return zeta, dzeta_ds, dzeta_dk


def _basic_half_angle(ev, k):
    """θ(s)/2 of the basic elastica (module docstring) from an Evaluation."""
    if k <= 1.0:
        return np.arctan2(k * ev.sn, ev.dn)
    sig = _parity(ev.turns)
    return np.arctan2(sig * k * ev.sn, sig * ev.dn) + math.pi * ev.turns


def basic_theta(ev, k):
    """θ(s), ∂θ/∂k and θ'(s) = 2k cn of the basic elastica from an Evaluation
    with k-derivatives (scalar k >= 0)."""
    theta = 2.0 * _basic_half_angle(ev, k)
    # θ/2 = angle of (dn, k sn), a unit vector: d(θ/2) = dn·d(k sn) - k sn·d(dn)
    theta_k = 2.0 * (ev.dn * (ev.sn + k * ev.sn_k) - k * ev.sn * ev.dn_k)
    return theta, theta_k, 2.0 * k * ev.cn


def _finite(name, value):
    if isinstance(value, (bytes, bytearray)):      # float(b"1") would read it
        raise ElasticaError("%s must be a finite number, got %s" % (name, show(value)))
    try:
        value = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ElasticaError("%s must be a finite number, got %s" % (name, show(value))) from None
    if not math.isfinite(value):
        raise ElasticaError("%s must be finite, got %r" % (name, value))
    return value


def _user_parameters(t):
    """Curve parameters from a user: finite real numbers (a scalar or an array), else ElasticaError."""
    if t is None or isinstance(t, (str, bytes, bool, np.bool_)):
        raise ElasticaError("t must be a number or an array of numbers in [0, 1], got %r" % (t,))
    try:
        arr = np.asarray(t, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ElasticaError("t must be a number or an array of numbers in [0, 1], got %.60r"
                            % (t,)) from None
    if arr.size > MAX_SAMPLES:
        raise ElasticaError("t has %d values; at most %d are evaluated at once"
                            % (arr.size, MAX_SAMPLES))
    if not np.all(np.isfinite(arr)):
        raise ElasticaError("t must be finite (NaN or inf found at position %d)"
                            % int(np.flatnonzero(~np.isfinite(arr.reshape(-1)))[0]))
    return arr


class Elastica:
    """γ(t) = S·R_φ·ζ_k(s0 + ℓt) + (x0, y0) for t in [0, 1] (§2.2).

    ``Elastica(k, s0, ell, S, phi, x0, y0)``; keywords are accepted.  k >= 0,
    S > 0, ell != 0, everything finite, else :class:`ElasticaError`.  Built
    outside the engine (by a user) it must also be evaluable: k <= ``K_LIMIT``,
    |s0|, |s0 + ell| <= ``S_LIMIT``, and its points, speed and curvature
    bounded by 1e300; its methods then refuse t that is not finite numbers.
    """

    kind_name = "elastica"

    def __init__(self, k, s0, ell, S, phi, x0=0.0, y0=0.0):
        self.k = self._check_k(k)
        self.s0 = _finite("s0", s0)
        self.ell = _finite("ell", ell)
        self.S = _finite("S", S)
        self.phi = _finite("phi", phi)
        self.x0 = _finite("x0", x0)
        self.y0 = _finite("y0", y0)
        if self.S <= 0.0:
            raise ElasticaError("scale S must be > 0, got %r" % (self.S,))
        if self.ell == 0.0:
            raise ElasticaError("ell must be non-zero (a segment of zero length)")
        if not inside_engine():
            self._check_evaluable()

    def _check_evaluable(self):
        """Refuse parameters whose curve cannot be evaluated finitely (user construction only;
        the fitters' trial steps are judged by their objective instead)."""
        k = self.k
        if math.isfinite(k) and k > K_LIMIT:
            raise ElasticaError("k must be at most %g, got %r" % (K_LIMIT, k))
        if not max(abs(self.s0), abs(self.s0 + self.ell)) <= S_LIMIT:
            raise ElasticaError("s0 and s0 + ell must lie within %g of 0, got s0 = %r, ell = %r"
                                % (S_LIMIT, self.s0, self.ell))
        if not math.isfinite(self.length):
            raise ElasticaError("the length |ell|·S overflows: ell = %r, S = %r"
                                % (self.ell, self.S))
        # bounds of |ζ| <= 2·max(1, k)²·|s| + 4k, |ζ'| <= 2·max(1, k)² + 2k + 1 (dn² lies in
        # [1 - k², 1]), κ = 2k cn / S, κ' = -2k sn dn / S² and θ ~ 2ks: all must stay finite
        kk = 1.0 if not math.isfinite(k) else max(1.0, k)
        kb = 0.0 if not math.isfinite(k) else k
        s_max = max(abs(self.s0), abs(self.s0 + self.ell))
        offset = max(abs(self.x0), abs(self.y0))
        sizes = (self.S * (2.0 * kk * kk * s_max + 4.0 * kb + 1.0) + offset,
                 self.length * (2.0 * kk * kk + 2.0 * kb + 1.0), 2.0 * kb / self.S, kk * s_max,
                 2.0 * kb * kk / self.S / self.S)
        if not max(sizes) <= 1e300:
            raise ElasticaError("these parameters give a curve that cannot be evaluated in "
                                "floating point (its coordinates, speed or curvature overflow): %s"
                                % self._text())
        if kb <= PROBE_FREE_K and s_max <= PROBE_FREE_S:
            return             # a user's everyday curve: no evaluation needed to know it
        with np.errstate(all="ignore"):
            probe = self.points(np.linspace(0.0, 1.0, 5))
        if not (np.all(np.isfinite(probe)) and np.abs(probe).max() <= 1e300):
            raise ElasticaError("these parameters give a curve that cannot be evaluated in "
                                "floating point (coordinates overflow): %s" % self._text())

    def _text(self):
        return ", ".join("%s=%.6g" % (n, getattr(self, n)) for n in PARAM_NAMES)

    @staticmethod
    def _check_k(k):
        k = _finite("k", k)
        if k < 0.0:
            raise ElasticaError("k must be >= 0, got %r" % (k,))
        return k

    # ----------------------------------------------------------- construction
    @classmethod
    def line(cls, start, end):
        """The straight segment from ``start`` to ``end``: exactly k = 0."""
        (xa, ya), (xb, yb) = [(_finite("x", p[0]), _finite("y", p[1]))
                              for p in (start, end)]
        length = math.hypot(xb - xa, yb - ya)
        if length == 0.0:
            raise ElasticaError("a line needs two distinct points")
        return Elastica(0.0, 0.0, 1.0, length, math.atan2(yb - ya, xb - xa), xa, ya)

    @property
    def params(self):
        """The seven parameters as an array in the order of PARAM_NAMES."""
        return np.array([getattr(self, n) for n in PARAM_NAMES], dtype=float)

    @property
    def kind(self):
        """"line" when k == 0, else "elastica" ("arc" for CircularArc)."""
        return "line" if self.k == 0.0 else self.kind_name

    @property
    def length(self):
        """Arc length |ℓ|·S."""
        return abs(self.ell) * self.S

    def to_dict(self):
        """Plain dict (JSON-friendly apart from k = inf for an arc)."""
        d = {n: float(getattr(self, n)) for n in PARAM_NAMES}
        d["kind"] = self.kind
        return d

    @classmethod
    def from_dict(cls, d):
        """Inverse of :meth:`to_dict`; kind "arc" (or k = inf) gives a CircularArc."""
        try:
            values = {n: d[n] for n in PARAM_NAMES}
        except (KeyError, TypeError) as exc:
            raise ElasticaError("elastica dict lacks %s" % (exc,)) from None
        k = values["k"]
        is_arc = d.get("kind") == "arc" or (
            isinstance(k, (int, float, str)) and float(k) == math.inf)
        if is_arc:
            from .circular_arc import CircularArc
            values["k"] = math.inf
            return CircularArc(**values)
        return Elastica(**values)

    def reversed(self):
        """The same curve traversed backwards: γ_rev(t) = γ(1 - t)."""
        return type(self)(self.k, self.s0 + self.ell, -self.ell, self.S, self.phi,
                          self.x0, self.y0)

    def canonical(self):
        """The same curve, same direction, in canonical parameters (see :mod:`.canonical`)."""
        from .canonical import canonical
        return canonical(self)

    def __repr__(self):
        inner = ", ".join("%s=%.17g" % (n, getattr(self, n)) for n in PARAM_NAMES)
        return "%s(%s)" % (type(self).__name__, inner)

    def __eq__(self, other):
        return type(self) is type(other) and np.array_equal(self.params, other.params)

    def __hash__(self):
        return hash((type(self).__name__,) + tuple(self.params))

    # ------------------------------------------------------- the basic curve
    # CircularArc overrides these five; everything below is written in them.
    def _evaluation(self, s, want_dk):
        """evaluate(s, k), reusing the last result for the same k and s.

        Callers ask for points, velocity and curvature (or the three
        Jacobians) at the same parameters in turn; one Jacobi evaluation
        serves them all.  A result with k-derivatives serves a request
        without.  The key is compared by value, so mutating t is harmless.
        """
        last = getattr(self, "_last_evaluation", None)
        if (last is not None and last[0] == self.k and (last[2] or not want_dk)
                and last[1].shape == s.shape and np.array_equal(last[1], s)):
            return last[3]
        ev = evaluate(s, self.k, want_dk)
        self._last_evaluation = (self.k, s.copy(), want_dk, ev)
        return ev

    def lend_evaluation(self, other):
        """Give ``other`` this curve's last Jacobi evaluation (a curve that differs in φ,
        x0, y0 only evaluates the same k at the same arguments; the cache compares both
        by value, so one that differs more just evaluates afresh)."""
        last = getattr(self, "_last_evaluation", None)
        if last is not None and type(other) is type(self):
            other._last_evaluation = last

    def remember_evaluation(self, s, ev):
        """Take ``ev`` = evaluate(s, k, True) as the evaluation at basic arguments ``s``
        (a caller that evaluated there already saves the next request its cost)."""
        self._last_evaluation = (self.k, np.array(s, dtype=float), ev.e_k is not None, ev)

    def _zeta(self, s):
        ev = self._evaluation(s, False)
        return _stack(2.0 * ev.e - s, (2.0 * self.k) * (1.0 - ev.cn))

    def _zeta_partials(self, s):
        return _zeta_partials_from(self._evaluation(s, True), s, self.k)

    def _zeta_velocity(self, s):
        """ζ'(s) = (2dn² - 1, 2k sn dn) (Appendix B), without the k-derivatives."""
        ev = self._evaluation(s, False)
        return _stack(2.0 * (ev.dn * ev.dn) - 1.0, (2.0 * self.k) * (ev.sn * ev.dn))

    def _curvature_parts(self, s, want_dk):
        """Basic curvature 2k·cn, its s-derivative, and (if asked) ∂/∂k."""
        k = self.k
        ev = self._evaluation(s, want_dk)
        kap = 2.0 * k * ev.cn
        kap_s = -2.0 * k * ev.sn * ev.dn
        kap_k = 2.0 * ev.cn + 2.0 * k * ev.cn_k if want_dk else None
        return kap, kap_s, kap_k

    def _angle_parts(self, s, want_dk):
        """Basic tangent angle θ(s), and (if asked) ∂θ/∂k and θ'(s)."""
        k = self.k
        ev = self._evaluation(s, want_dk)
        if not want_dk:
            return 2.0 * _basic_half_angle(ev, k), None, None
        return basic_theta(ev, k)

    # -------------------------------------------------------------- the curve
    def _s(self, t):
        if not inside_engine():
            t = _user_parameters(t)
        t = _flat(t)
        return t, self.s0 + self.ell * t

    def _rotate(self, v):
        """Rows of v rotated by φ (one small matrix product)."""
        c, s = math.cos(self.phi), math.sin(self.phi)
        return v @ np.array([[c, s], [-s, c]])

    def points(self, t):
        """γ(t) as (n, 2); an int t means that many uniform samples of [0, 1]."""
        if isinstance(t, (int, np.integer)) and not isinstance(t, bool):
            if not 1 <= t <= MAX_SAMPLES:
                raise ElasticaError("number of samples must be from 1 to %d, got %d"
                                    % (MAX_SAMPLES, t))
            t = np.linspace(0.0, 1.0, int(t))
        _, s = self._s(t)
        return self.S * self._rotate(self._zeta(s)) + np.array([self.x0, self.y0])

    def velocity(self, t):
        """dγ/dt = S·ℓ·R_φ·ζ'(s), (n, 2); its norm is the length."""
        _, s = self._s(t)
        return (self.S * self.ell) * self._rotate(self._zeta_velocity(s))

    def curvature(self, t):
        """Signed curvature (2.4): sign(ℓ)·(2k/S)·cn(s0 + ℓt), (n,)."""
        _, s = self._s(t)
        return math.copysign(1.0, self.ell) * self._curvature_parts(s, False)[0] / self.S

    def curvature_derivative(self, t):
        """dκ/dσ along increasing t (σ the arc length): -2k sn dn / S², (n,)."""
        _, s = self._s(t)
        return self._curvature_parts(s, False)[1] / (self.S * self.S)

    def tangent_angle(self, t):
        """Continuous tangent angle φ + θ(s) (+ π for ℓ < 0), (n,)."""
        _, s = self._s(t)
        theta = self._angle_parts(s, False)[0]
        return theta + (self.phi + (math.pi if self.ell < 0.0 else 0.0))

    def jacobian(self, t):
        """∂γ/∂(k, s0, ell, S, phi, x0, y0), analytic, shape (n, 2, 7)."""
        t, s = self._s(t)
        zeta, zeta_s, zeta_k = self._zeta_partials(s)
        c, sn = math.cos(self.phi), math.sin(self.phi)
        rot = np.array([[c, sn], [-sn, c]])          # rows times rot = rows rotated by φ
        jac = np.empty((t.size, 2, 7))
        rz = zeta @ rot
        rzs = zeta_s @ (self.S * rot)
        jac[:, :, 0] = zeta_k @ (self.S * rot)
        jac[:, :, 1] = rzs
        jac[:, :, 2] = t[:, None] * rzs
        jac[:, :, 3] = rz
        jac[:, 0, 4] = -self.S * rz[:, 1]          # ∂R_φ/∂φ = R_φ rotated by 90°
        jac[:, 1, 4] = self.S * rz[:, 0]
        jac[:, :, 5:] = np.eye(2)
        return jac

    def curvature_jacobian(self, t):
        """∂κ/∂(k, s0, ell, S, phi, x0, y0), shape (n, 7)."""
        t, s = self._s(t)
        kap, kap_s, kap_k = self._curvature_parts(s, True)
        sg = math.copysign(1.0, self.ell) / self.S
        jac = np.zeros((t.size, 7))
        jac[:, 0] = sg * kap_k
        jac[:, 1] = sg * kap_s
        jac[:, 2] = sg * kap_s * t
        jac[:, 3] = -sg * kap / self.S
        return jac

    def tangent_angle_jacobian(self, t):
        """∂θ_γ/∂(k, s0, ell, S, phi, x0, y0), shape (n, 7)."""
        t, s = self._s(t)
        _, theta_k, theta_s = self._angle_parts(s, True)
        jac = np.zeros((t.size, 7))
        jac[:, 0] = theta_k
        jac[:, 1] = theta_s
        jac[:, 2] = theta_s * t
        jac[:, 4] = 1.0
        return jac

    # ------------------------------------------------------------ properties
    @property
    def inflectional(self):
        """True when the curvature changes sign strictly inside the segment."""
        k = self.k
        if not 0.0 < k < 1.0:
            return False
        big_k = float(quarter_period(k))
        a, b = sorted((self.s0, self.s0 + self.ell))
        # zeros of cn are at (2j+1)K; is there one with a < (2j+1)K < b?
        j = math.floor((b / big_k - 1.0) / 2.0)
        z = (2 * j + 1) * big_k
        if z >= b:
            z -= 2.0 * big_k
        return z > a

    def energy(self):
        """Bending energy ½∫κ² dσ in closed form (module docstring)."""
        ev = evaluate(np.array([self.s0, self.s0 + self.ell]), self.k)
        m1 = (1.0 - self.k) * (1.0 + self.k)
        w = ev.e - m1 * np.array([self.s0, self.s0 + self.ell])
        return 2.0 * abs(w[1] - w[0]) / self.S
