"""The shape polyline of a discrete elastica and its exact derivatives in the shape parameters.

A discrete elastica (3.21) is γₙ = γ₀ + h·e^{iφ}·Pₙ (points as complex numbers), where the
*shape polyline* Pₙ depends only on the shape parameters (ω, q, k) with ω = z·h, the
elliptic step per link:

    θ̃ₙ = 2Θ(q + ω·n, k)          (3.20) with φ = 0, Θ from :mod:`.potential`
    ψ̃ₙ = (θ̃ₙ + θ̃ₙ₊₁)/2           (3.2)
    P₀ = 0,  Pₙ = Σ_{m<n} e^{iψ̃ₘ}  (3.1) and γₙ = γₙ₋₁ + h·Tₙ₋₁ with unit links.

The similarity part a = h·e^{iφ}, b = γ₀ enters linearly (variable projection), so every
model quantity and derivative is built from this one frame.
"""

import dataclasses

import numpy as np

from .potential import theta_partials

#: order of the shape parameters in every derivative array below
SHAPE_NAMES = ("omega", "q", "k")


@dataclasses.dataclass
class ShapeFrame:
    """θ̃ (N,), ψ̃ (N−1,), P (N,) complex; with derivatives dθ̃ (N, 3), dP (N, 3) complex."""

    theta: np.ndarray
    psi: np.ndarray
    P: np.ndarray
    dtheta: np.ndarray = None
    dP: np.ndarray = None


def shape_frame(omega, q, k, N, derivatives=True):
    """The shape polyline of N vertices for (ω, q, k), optionally with ∂/∂(ω, q, k)."""
    n = np.arange(int(N), dtype=float)
    u = q + omega * n
    big_theta, theta_u, theta_k = theta_partials(u, k)
    theta = 2.0 * big_theta
    psi = 0.5 * (theta[1:] + theta[:-1])
    links = np.exp(1j * psi)
    P = np.zeros(len(n), dtype=complex)
    P[1:] = np.cumsum(links)
    frame = ShapeFrame(theta=theta, psi=psi, P=P)
    if derivatives:
        dtheta = np.empty((len(n), 3))
        dtheta[:, 0] = 2.0 * theta_u * n
        dtheta[:, 1] = 2.0 * theta_u
        dtheta[:, 2] = 2.0 * theta_k
        dpsi = 0.5 * (dtheta[1:] + dtheta[:-1])
        dP = np.zeros((len(n), 3), dtype=complex)
        dP[1:] = np.cumsum(1j * links[:, None] * dpsi, axis=0)
        frame.dtheta, frame.dP = dtheta, dP
    return frame
