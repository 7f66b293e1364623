"""A better-conditioned chart for the joint fit: each piece seen from its midpoint.

In the paper's parameters (k, s0, ℓ, S, φ, x0, y0) the rotation φ turns
the piece about the origin of the basic elastica ζ_k, which may lie far
from the piece, so φ, x0 and y0 move together in long curved valleys and
Gauss–Newton creeps (measured: 60 iterations without converging on a
chain of exact elastica).  The joint fit therefore steps in

    y = (k, s_m, ℓ, S, ψ, c_x, c_y),   s_m = s0 + ℓ/2,

with ψ the tangent angle and c the point at t = ½: shape changes then
keep the middle of the piece in place, as they should.  x(y) is exact
(two evaluations), dy/dx comes from the analytic Jacobians at t = ½ and
dx/dy is its inverse.  Gauss–Newton steps are taken in y and mapped back
through x(y), which is what straightens the valleys.
"""

import math

import numpy as np

from . import pieces as pc


def to_chart(piece, mask):
    """y of ``piece`` and the 7×7 derivative dy/dx at it."""
    x = pc.params_of(piece)
    half = np.array([0.5])
    c, jc = pc.points_and_jac(piece, half, mask)
    psi, jpsi = pc.angle_and_jac(piece, half, mask)
    y = x.copy()
    y[1] = x[1] + 0.5 * x[2]
    y[4] = psi[0]
    y[5:7] = c[0]
    D = np.eye(7)
    D[1, 2] = 0.5
    D[4] = jpsi[0]
    D[5:7] = jc[0]
    D[~mask] = 0.0
    D[~mask, ~mask] = 1.0
    return y, D


def from_chart(template, y):
    """The piece (of ``template``'s class) with chart coordinates ``y``."""
    x = np.asarray(y, dtype=float).copy()
    x[1] = y[1] - 0.5 * y[2]
    x[4], x[5], x[6] = 0.0, 0.0, 0.0
    half = np.array([0.5])
    base = pc.rebuild(template, x)
    # one evaluation with k-derivatives at t = ½ serves the three pieces here and the
    # Jacobians of ``to_chart`` (the same k and arguments: the same numbers)
    base.tangent_angle_jacobian(half)
    x[4] = y[4] - float(np.asarray(base.tangent_angle(half))[0])
    turned = pc.rebuild(template, x)
    base.lend_evaluation(turned)
    mid = np.asarray(turned.points(half))[0]
    x[5], x[6] = y[5] - mid[0], y[6] - mid[1]
    piece = pc.rebuild(template, x)
    turned.lend_evaluation(piece)
    return piece


def inverse(D):
    """dx/dy = D⁻¹ by blocks, without a LAPACK call per piece and evaluation.

    D = [[A, 0], [B, C]]: y₀..y₃ (k, s_m, ℓ, S) depend on k, s0, ℓ, S only,
    with A = I + ½·e₁e₂ᵀ, so A⁻¹ = I − ½·e₁e₂ᵀ; C is the 3×3 block of
    (ψ, c) in (φ, x0, y0), inverted by its adjugate (columns: cross
    products of its rows).  Then D⁻¹ = [[A⁻¹, 0], [−C⁻¹·B·A⁻¹, C⁻¹]].
    (numpy's 7×7 inverse takes ~40 µs alone, but cProfile measured ~6 ms
    per call inside the fit on the loaded 2-core machine, presumably
    LAPACK's threads contending; this one is plain arithmetic.)
    """
    A_inv = np.eye(4)
    A_inv[1, 2] = -D[1, 2]
    (a, b, c), (d, e, f), (g, h, i) = D[4:, 4:].tolist()
    adj = np.array([[e * i - f * h, c * h - b * i, b * f - c * e],
                    [f * g - d * i, a * i - c * g, c * d - a * f],
                    [d * h - e * g, b * g - a * h, a * e - b * d]])
    det = a * adj[0, 0] + b * adj[1, 0] + c * adj[2, 0]
    if not (math.isfinite(det) and abs(det) > 1e-300):
        raise ArithmeticError("singular chart derivative")
    C_inv = adj / det
    out = np.zeros((7, 7))
    out[:4, :4] = A_inv
    out[4:, 4:] = C_inv
    out[4:, :4] = -np.dot(C_inv, np.dot(D[4:, :4], A_inv))
    return out


class ChartedProblem:
    """Residuals and constraints of the chain as functions of all pieces' y.

    ``res_x`` / ``eq_x`` take the native parameter vector; the Jacobians
    are multiplied by the block-diagonal dx/dy.
    """

    def __init__(self, chain, res_x):
        self.chain = chain
        self.res_x = res_x
        self._last = (None, None, None)

    def x_of(self, y):
        key = y.tobytes()
        if self._last[0] != key:
            parts, blocks = [], []
            for i, tmpl in enumerate(self.chain.templates):
                piece = from_chart(tmpl, y[7 * i:7 * i + 7])
                _, D = to_chart(piece, self.chain.masks[i])
                parts.append(pc.params_of(piece))
                blocks.append(inverse(D))
            self._last = (key, np.concatenate(parts), blocks)
        return self._last[1], self._last[2]

    def _times(self, jac, blocks):
        out = np.zeros_like(jac)
        for i, B in enumerate(blocks):
            out[:, 7 * i:7 * i + 7] = jac[:, 7 * i:7 * i + 7] @ B
        return out

    def residuals(self, y):
        x, blocks = self.x_of(y)
        r, J = self.res_x(x)
        return r, self._times(J, blocks)

    def eq(self, y):
        x, blocks = self.x_of(y)
        c, C = self.chain.eq(x)
        return c, self._times(C, blocks)

    def y0(self, x):
        ys = []
        for i, tmpl in enumerate(self.chain.templates):
            piece = pc.rebuild(tmpl, x[7 * i:7 * i + 7])
            ys.append(to_chart(piece, self.chain.masks[i])[0])
        return np.concatenate(ys)
