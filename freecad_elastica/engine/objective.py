"""The L² objective F of Brander et al. §4 on a sampled input curve.

F(p) = ½ ∫₀¹ |γ_p(s(t)/L) − x(t)|² |x'(t)| dt, discretized on the input
samples x_i with chord arc length s_i, parameters τ_i = s_i / L and
trapezoid weights w_i (so Σ w_i f_i ≈ ∫ f ds).  R4 = sqrt(2F / L³) is the
normalized distance of §4 / Table 1 (the paper's caption writes √(2F)/L³; we
use the formula of the text, which is scale invariant).
"""

import dataclasses

import numpy as np

from .inputs import chord_arclength, trapezoid_weights


@dataclasses.dataclass
class Sample:
    """An ordered input sample with its arc-length parameterization."""

    points: np.ndarray   # (n, 2)
    s: np.ndarray        # chord arc length, s[0] = 0, s[-1] = L
    tau: np.ndarray      # s / L in [0, 1]
    weights: np.ndarray  # trapezoid weights for ∫ ds
    length: float        # L

    @classmethod
    def from_points(cls, points):
        pts = np.asarray(points, dtype=float)
        s = chord_arclength(pts)
        L = float(s[-1])
        return cls(points=pts, s=s, tau=s / L, weights=trapezoid_weights(s), length=L)

    def with_tau(self, tau):
        """The same sample matched to other curve parameters (parameter correction)."""
        return dataclasses.replace(self, tau=np.asarray(tau, dtype=float))


def objective(curve_points, sample):
    """F = ½ Σ w_i |γ(τ_i) − x_i|² for curve points γ(τ_i) given as (n, 2)."""
    d = np.asarray(curve_points) - sample.points
    return 0.5 * float(np.dot(sample.weights, np.einsum("ij,ij->i", d, d)))


def r4(F, length):
    """Brander et al.'s normalized residual R4 = sqrt(2F / L³) (§4)."""
    return float(np.sqrt(max(2.0 * F, 0.0) / length ** 3))


def elastica_objective(elastica, sample):
    """F of §4 for a curve object with ``points(t)`` against ``sample``."""
    return objective(elastica.points(sample.tau), sample)
