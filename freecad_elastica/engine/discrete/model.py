"""The integrable discrete elastica of Graiff Zurita & Kajiwara §3 with its seven parameters (3.21).

p = (x0, y0, h, φ, z, q, k):

* θₙ from (3.20): sin((θₙ − φ)/2) = k·sn(q + z·h·n, k), branch as in :mod:`.potential`;
* ψₙ = (θₙ + θₙ₊₁)/2 (3.2), Tₙ = (cos ψₙ, sin ψₙ) (3.1);
* γ₀ = (x0, y0), γₙ = γₙ₋₁ + h·Tₙ₋₁;
* μ from (3.19), κₙ from (3.3), the conserved quantity A from (3.10).

The paper writes (3.4), (3.5) and (3.10) for φ = 0; with the rotation (3.20) they hold for
θₙ − φ, and that is how :meth:`DiscreteElastica.conserved_quantity` evaluates (3.10).
z may have either sign (z < 0 traverses the k > 1 curves clockwise); h must be positive.
"""

import math

import numpy as np

from ..continuous import elliptic
from ..errors import ElasticaError
from .shape import shape_frame

PARAM_NAMES = ("x0", "y0", "h", "phi", "z", "q", "k")


def _finite(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ElasticaError("discrete elastica parameter %s must be a number, got %.60r"
                            % (name, value)) from None
    if not math.isfinite(v):
        raise ElasticaError("discrete elastica parameter %s must be finite, got %r" % (name, v))
    return v


def _count(N, least=2):
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < least:
        raise ElasticaError("the number of points N must be an integer >= %d, got %r" % (least, N))
    return int(N)


class DiscreteElastica:
    """A discrete elastica segment; ``points(N)`` gives its N vertices γ₀ … γ_{N−1}."""

    kind = "discrete"

    def __init__(self, x0, y0, h, phi, z, q, k):
        vals = [_finite(n, v) for n, v in zip(PARAM_NAMES, (x0, y0, h, phi, z, q, k))]
        self.x0, self.y0, self.h, self.phi, self.z, self.q, self.k = vals
        if not self.h > 0.0:
            raise ElasticaError("the link length h must be positive, got %r" % self.h)
        if self.k < 0.0:
            raise ElasticaError("the modulus k must be >= 0, got %r" % self.k)

    # -- parameters -------------------------------------------------------------------
    @property
    def params(self):
        return np.array([self.x0, self.y0, self.h, self.phi, self.z, self.q, self.k])

    @property
    def omega(self):
        """z·h, the step of the elliptic argument per link."""
        return self.z * self.h

    @property
    def inflectional(self):
        return self.k < 1.0

    def _frame(self, N, derivatives=False):
        return shape_frame(self.omega, self.q, self.k, _count(N), derivatives)

    # -- the curve --------------------------------------------------------------------
    def theta(self, N):
        """θ₀ … θ_{N−1} of (3.20) (continuous branch)."""
        return self.phi + self._frame(N).theta

    def psi(self, N):
        """The N − 1 link angles ψₙ (3.2)."""
        return self.phi + self._frame(N).psi

    def points(self, N):
        """The N vertices γₙ as an (N, 2) array."""
        g = self._complex_points(self._frame(N).P)
        return np.column_stack([g.real, g.imag])

    def _complex_points(self, P):
        return complex(self.x0, self.y0) + self.h * np.exp(1j * self.phi) * P

    def length(self, N):
        return (_count(N) - 1) * self.h

    # -- invariants of §3 and §5 ------------------------------------------------------
    def epsilon(self):
        """ε = h²μ/4 = (1 − cn(zh, k)) / (1 + cn(zh, k)) from (3.19); inf when cn(zh) = −1."""
        cn = float(np.asarray(elliptic.jacobi(np.array([self.omega]), self.k)[1])[0])
        return math.inf if 1.0 + cn <= 0.0 else (1.0 - cn) / (1.0 + cn)

    def mu(self):
        """μ of (3.19)."""
        eps = self.epsilon()
        return math.inf if math.isinf(eps) else 4.0 * eps / self.h ** 2

    def curvature(self, N):
        """κₙ = (2/h)·tan((θₙ₊₁ − θₙ₋₁)/4) (3.3) at the inner vertices n = 1 … N−2."""
        th = self.theta(_count(N, 3))
        return 2.0 / self.h * np.tan(0.25 * (th[2:] - th[:-2]))

    def conserved_quantity(self, N):
        """A of (3.10) for each pair (θₙ, θₙ₊₁), n = 0 … N−2, written for θ − φ."""
        t = self._frame(N).theta
        eps = self.epsilon()
        if math.isinf(eps):
            raise ElasticaError("A (3.10) is undefined: cn(zh, k) = -1 makes mu (3.19) infinite")
        return np.cos(0.5 * (t[1:] - t[:-1])) + eps * np.cos(0.5 * (t[1:] + t[:-1]))

    def A(self):
        """The conserved quantity (3.10) (from θ₀, θ₁)."""
        return float(self.conserved_quantity(2)[0])

    # -- derivatives ------------------------------------------------------------------
    def jacobian(self, N):
        """∂γₙ/∂p as an (N, 2, 7) array, p in the order (x0, y0, h, φ, z, q, k); exact.

        γ = b + a·P(ω, q, k) with a = h·e^{iφ}, ω = z·h, so ∂γ/∂h = e^{iφ}P + a·z·∂P/∂ω,
        ∂γ/∂φ = i·a·P, ∂γ/∂z = a·h·∂P/∂ω, ∂γ/∂q = a·∂P/∂q, ∂γ/∂k = a·∂P/∂k.
        """
        f = self._frame(N, derivatives=True)
        rot = np.exp(1j * self.phi)
        a = self.h * rot
        cols = [np.ones_like(f.P), np.full_like(f.P, 1j),
                rot * f.P + a * self.z * f.dP[:, 0], 1j * a * f.P,
                a * self.h * f.dP[:, 0], a * f.dP[:, 1], a * f.dP[:, 2]]
        J = np.stack(cols, axis=1)
        return np.stack([J.real, J.imag], axis=1)

    # -- (de)serialization ------------------------------------------------------------
    def to_dict(self):
        d = {name: float(v) for name, v in zip(PARAM_NAMES, self.params)}
        d["kind"] = self.kind
        return d

    @classmethod
    def from_dict(cls, d):
        try:
            return cls(**{name: d[name] for name in PARAM_NAMES})
        except KeyError as exc:
            raise ElasticaError("discrete elastica dictionary lacks %s" % exc) from None

    @classmethod
    def from_similarity(cls, a, b, omega, q, k):
        """The elastica b + a·P(ω, q, k) for complex a = h·e^{iφ}, b = γ₀ (variable projection)."""
        h = abs(a)
        if not h > 0.0:
            raise ElasticaError("the fitted link length is zero")
        return cls(b.real, b.imag, h, math.atan2(a.imag, a.real), omega / h, q, k)

    def __repr__(self):
        return "DiscreteElastica(%s)" % ", ".join(
            "%s=%.12g" % (n, v) for n, v in zip(PARAM_NAMES, self.params))
