"""The paper's frame: P₀ at the origin, the end point on the positive x-axis.

Bruckstein, Holt & Netravali (2001, §1) pose every problem with the first
link starting at (0, 0) and the last link ending at (L, 0).  A design asked
for anywhere in the plane is solved there and mapped back by a rigid motion
(Euclidean kinds) or a similarity (similarity-invariant kinds, where the
paper fixes l = 1 and lets L float).

Decisions:

* Angles are *not* reduced modulo 2π.  ``end_angle - start_angle`` is the
  total turn Ψ_N − Ψ₀ of the design, exactly as in the paper's figures, where
  Ψ_N = −180° and Ψ_N = +180° give different curves (Fig. 3).
* The frame rotation φ is the direction of end − start.  When start and end
  coincide (L = 0) φ = 0, i.e. the paper's x-axis is the world x-axis.
"""

import math

import numpy as np


class PaperFrame:
    """Rigid motion (plus a scale) between the world and the paper's frame.

    ``world = origin + scale · R(rotation) · paper``.
    """

    def __init__(self, origin, rotation, scale=1.0):
        self.origin = np.asarray(origin, dtype=float).reshape(2)
        self.rotation = float(rotation)
        self.scale = float(scale)

    @classmethod
    def between(cls, start, end):
        """The frame with P₀ = ``start`` and ``end`` on the positive x-axis.

        Returns ``(frame, L)`` with L = |end − start| (unit scale).
        """
        start = np.asarray(start, dtype=float).reshape(2)
        end = np.asarray(end, dtype=float).reshape(2)
        d = end - start
        L = math.hypot(d[0], d[1])
        rotation = math.atan2(d[1], d[0]) if L > 0.0 else 0.0
        return cls(start, rotation), L

    def scaled(self, scale):
        """The same frame with paper lengths multiplied by ``scale`` in the world."""
        return PaperFrame(self.origin, self.rotation, scale)

    def angle_to_paper(self, angle):
        return np.asarray(angle, dtype=float) - self.rotation

    def angle_to_world(self, psi):
        return np.asarray(psi, dtype=float) + self.rotation

    def to_world(self, pts):
        pts = np.asarray(pts, dtype=float)
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        rot = np.array([[c, -s], [s, c]])
        return self.origin + self.scale * pts @ rot.T

    def to_paper(self, pts):
        pts = np.asarray(pts, dtype=float)
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        rot = np.array([[c, -s], [s, c]])
        return ((pts - self.origin) @ rot) / self.scale

    def to_dict(self):
        return {"origin": self.origin.tolist(), "rotation": self.rotation,
                "scale": self.scale}


def polyline(psi, l):
    """Vertices P₀ … P_{N+1} of links of length ``l`` at angles Ψ₀ … Ψ_N from the origin."""
    psi = np.asarray(psi, dtype=float)
    steps = l * np.column_stack((np.cos(psi), np.sin(psi)))
    return np.vstack((np.zeros((1, 2)), np.cumsum(steps, axis=0)))
