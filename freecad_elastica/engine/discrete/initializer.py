"""The discrete initializer (Graiff Zurita & Kajiwara §4.2 and §5, after Brander et al. §3–4).

Input: a polyline Gₙ (n = 0 … N−1) with equal links h.  Steps and their residuals:

1. Link angles ψₙ (unwrapped) and the discrete curvature κₙ = (2/h)·tan((ψₙ − ψₙ₋₁)/2)
   (3.3) at the inner vertices.  The affine relation (4.11)/(5.13),
   κₙ = (μ/A)·uₙ + α with uₙ = (sin φ, −cos φ)·Gₙ (4.9), i.e. κₙ = λ₂xₙ − λ₁yₙ + α,
   is solved by least squares over the inner vertices (κₙ paired with uₙ at the same
   vertex, the alignment for which (5.13) is exact).  λ = |(λ₁, λ₂)| = μ/A, φ = atan2(λ₂, λ₁).
   R1 = ‖residual‖ / ‖κ‖.
2. β from (4.12), sin ψ_{uₙ} = cos(ψₙ − φ) (4.10) ≈ ½λū² + αū + β, by least squares over
   the links, with ū the u of the link midpoint and λ = μ/A in place of μ (both O(h²)
   decisions: (4.12) is itself only first order).  R2 = RMS of that residual.
3. k from Brander's (3.8), k = √(α² − 2λ(β − 1)) / (2√λ), and z ≈ √λ (μ → z² as h → 0).
4. The elliptic arguments of the links: for k > 1, ψ̃ₙ/2 = am(k·u, 1/k) with ψ̃ = ψ − φ gives
   u = F(ψ̃/2, 1/k)/k directly; for k ≤ 1, sn = sin(ψ̃/2)/k and, from the positions,
   cn = 1 − z·(u_max − ū)/(2k) (Brander's (3.9)), am = atan2(sn, cn) unwrapped, u = F(am, k).
   Values outside [−1, 1] are clipped; R3 is the fraction of links clipped (k ≤ 1) or whose
   ū leaves Brander's admissible interval (k > 1).  A straight line through uₙ ≈ q + ω(n + ½)
   gives q and ω = z·h.
5. The translation by (3.10) (mean offset) and R4 = √(2F/L³) with F = h·ℒ (4.1).

Degenerate input (λ·L² tiny: κ nearly constant) starts from a straight line (κ ≈ 0) or from
a near-circle k = ``K_CIRCLE`` whose turn per link matches the mean turn.
"""

import dataclasses
import math

import numpy as np

from ..continuous import elliptic
from ..errors import ElasticaError
from ..inputs import clean_points
from .model import DiscreteElastica
from .shape import shape_frame

#: modulus used for a start on nearly constant curvature (am(w, 1/k) ≈ w there)
K_CIRCLE = 20.0
#: λ·L² below which κ counts as constant
FLAT_LAMBDA = 1e-6


@dataclasses.dataclass
class DiscreteStart:
    """What the initializer found: the start elastica (input units), R1–R4, its shape, and
    the affine fit (5.13): φ, λ = μ/A and α (input units: 1/length², 1/length)."""

    elastica: DiscreteElastica
    residuals: dict
    omega: float
    q: float
    k: float
    phi: float
    mu_over_A: float = 0.0
    alpha: float = 0.0


def discrete_objective(points, target, h):
    """F = h·ℒ with ℒ = Σ ½‖ζₙ − γₙ‖² of (4.1); h·ℒ approximates Brander's ∫ ds form."""
    d = np.asarray(points) - np.asarray(target)
    return 0.5 * h * float(np.einsum("ij,ij->", d, d))


def _frame_of(pts):
    c = pts.mean(axis=0)
    L = float(np.hypot(*np.diff(pts, axis=0).T).sum())
    return c, L


def discrete_initial_guess(points, *, k_override=None):
    """Run §4.2 on an equal-link polyline; returns a :class:`DiscreteStart` in input units.

    ``k_override`` skips step 3 and recovers (q, ω) for the given modulus (extra fit starts).
    """
    pts = clean_points(points)
    c, L = _frame_of(pts)
    X = (pts - c) / L  # unit length, centred: every quantity below is O(1)
    N = len(X)
    links = np.diff(X, axis=0)
    h = float(np.hypot(*links.T).mean())
    psi = np.unwrap(np.arctan2(links[:, 1], links[:, 0]))
    turn = np.diff(psi)
    if np.any(np.abs(turn) >= math.pi * (1 - 1e-12)):
        raise ElasticaError("the polyline turns back on itself at a vertex (turn of pi)")
    kappa = 2.0 / h * np.tan(0.5 * turn)
    inner = X[1:-1]
    M = np.column_stack([-inner[:, 1], inner[:, 0], np.ones(len(inner))])
    sol, *_ = np.linalg.lstsq(M, kappa, rcond=None)
    lam1, lam2, alpha = (float(v) for v in sol)
    res1 = kappa - M @ sol
    knorm = float(np.linalg.norm(kappa))
    R1 = float(np.linalg.norm(res1) / knorm) if knorm > 0 else 0.0
    lam = math.hypot(lam1, lam2)
    if lam < FLAT_LAMBDA:
        shape, R2, R3, phi = _flat_start(psi, turn)
    else:
        phi = math.atan2(lam2, lam1)
        shape, R2, R3 = _elliptic_start(X, psi, h, lam, alpha, phi, k_override)
    omega, q, k = shape
    P = shape_frame(omega, q, k, N, derivatives=False).P
    model = h * np.exp(1j * phi) * P
    b = complex(*(X - np.column_stack([model.real, model.imag])).mean(axis=0))  # (3.10)
    start_n = DiscreteElastica.from_similarity(h * np.exp(1j * phi), b, omega, q, k)
    F = discrete_objective(start_n.points(N), X, h)
    R4 = math.sqrt(max(2.0 * F, 0.0))  # L = 1 in the normalized frame
    start = DiscreteElastica(c[0] + L * start_n.x0, c[1] + L * start_n.y0, L * h, phi,
                             start_n.z / L, q, k)
    return DiscreteStart(elastica=start, residuals={"R1": R1, "R2": R2, "R3": R3, "R4": R4},
                         omega=omega, q=q, k=k, phi=phi, mu_over_A=lam / L ** 2,
                         alpha=(alpha - lam * _u(c, phi) / L) / L)


def _u(point, phi):
    """u of (4.9) for one point."""
    return math.sin(phi) * point[0] - math.cos(phi) * point[1]


def _flat_start(psi, turn):
    """Line (k = 0) or near-circle start when the curvature is nearly constant."""
    mean_turn = float(turn.mean()) if len(turn) else 0.0
    if abs(mean_turn) < 1e-9:
        return (0.0, 0.0, 0.0), 0.0, 0.0, float(psi.mean())
    k = K_CIRCLE
    omega = mean_turn / (2.0 * k)
    # θ̃ₙ ≈ 2k(q + ωn): put θ̃ = 0 at vertex 0 and let φ carry the first direction
    phi = float(psi[0] - k * omega)
    return (omega, 0.0, k), 0.0, 0.0, phi


def _elliptic_start(X, psi, h, lam, alpha, phi, k_override):
    u = math.sin(phi) * X[:, 0] - math.cos(phi) * X[:, 1]  # (4.9)
    ubar = 0.5 * (u[1:] + u[:-1])
    sin_psi_u = np.cos(psi - phi)  # (4.10)
    beta = float(np.mean(sin_psi_u - 0.5 * lam * ubar ** 2 - alpha * ubar))  # (4.12)
    R2 = float(np.sqrt(np.mean((sin_psi_u - 0.5 * lam * ubar ** 2 - alpha * ubar - beta) ** 2)))
    d_minus = math.sqrt(max(alpha ** 2 - 2.0 * lam * (beta - 1.0), 0.0))
    z = math.sqrt(lam)
    k = d_minus / (2.0 * z) if k_override is None else float(k_override)
    if abs(k - 1.0) < 1e-6:
        k = 1.0 + 1e-6  # F(·, 1) is unbounded: step just across
    k = max(k, 1e-6)
    rel = np.unwrap(psi - phi)
    if k > 1.0:
        arg = np.asarray(elliptic.ellip_f(0.5 * rel, 1.0 / k), dtype=float) / k
        d_plus = math.sqrt(max(alpha ** 2 - 2.0 * lam * (beta + 1.0), 0.0))
        outside = [np.mean((ubar < lo) | (ubar > hi)) for lo, hi in
                   (((-alpha - d_minus) / lam, (-alpha - d_plus) / lam),
                    ((-alpha + d_plus) / lam, (-alpha + d_minus) / lam))]
        R3 = float(min(outside))
    else:
        sn_raw = np.sin(0.5 * rel) / k
        u_max = (-alpha + d_minus) / lam
        cn_raw = 1.0 - z * (u_max - ubar) / (2.0 * k)
        clipped = (np.abs(sn_raw) > 1.0) | (np.abs(cn_raw) > 1.0)
        am = np.unwrap(np.arctan2(np.clip(sn_raw, -1, 1), np.clip(cn_raw, -1, 1)))
        arg = np.asarray(elliptic.ellip_f(am, k), dtype=float)
        R3 = float(np.mean(clipped))
    n_mid = np.arange(len(arg)) + 0.5
    omega, q = np.polyfit(n_mid, arg, 1)
    return (float(omega), float(q), float(k)), R2, R3
