"""The exact circular arc, the k -> inf member of the elastica family.

Same form as :class:`.elastica.Elastica`, γ(t) = S·R_φ·ζ_∞(s0 + ℓt) + (x0, y0),
with the basic circle ζ_∞(s) = (sin s, 1 - cos s): unit speed, curvature 1,
tangent angle θ(s) = s.  So S is the radius, |ℓ| the swept angle, the signed
curvature sign(ℓ)/S and the length |ℓ|S.  k is ``math.inf``; the k column of
every Jacobian is 0 (the circle does not move with k).

(Scaling ζ_k by 1/(2k) makes it tend to a unit circle as k -> inf, so this is
the limit up to the choice of scale; keeping S = radius is simpler for users.)
"""

import math

import numpy as np

from .elastica import Elastica, _finite, _stack
from ..errors import ElasticaError

__all__ = ["CircularArc"]


class CircularArc(Elastica):
    """An exact circular arc with the seven elastica parameter names."""

    kind_name = "arc"

    @staticmethod
    def _check_k(k):
        if k is None or (isinstance(k, (int, float)) and k == math.inf):
            return math.inf
        raise ElasticaError("a CircularArc has k = inf, got %r" % (k,))

    def __init__(self, k=math.inf, s0=0.0, ell=1.0, S=1.0, phi=0.0, x0=0.0, y0=0.0):
        super().__init__(k, s0, ell, S, phi, x0, y0)

    @classmethod
    def through(cls, start, start_angle, curvature, length):
        """Arc from ``start`` leaving at ``start_angle`` with signed ``curvature``.

        Positive curvature turns counter-clockwise.  Zero curvature is a line:
        use :meth:`Elastica.line` for that.
        """
        x0, y0 = _finite("start x", start[0]), _finite("start y", start[1])
        angle = _finite("start_angle", start_angle)
        kappa = _finite("curvature", curvature)
        length = _finite("length", length)
        if kappa == 0.0:
            raise ElasticaError("curvature 0 is a straight line, not an arc")
        if length <= 0.0:
            raise ElasticaError("arc length must be > 0, got %r" % (length,))
        ell = kappa * length                    # swept angle, signed
        phi = angle - (math.pi if ell < 0.0 else 0.0)
        return cls(math.inf, 0.0, ell, 1.0 / abs(kappa), phi, x0, y0)

    @property
    def kind(self):
        return "arc"

    @property
    def center(self):
        """Centre of the circle, R_φ(0, S) + (x0, y0)."""
        return np.array([self.x0 - self.S * math.sin(self.phi),
                         self.y0 + self.S * math.cos(self.phi)])

    def _zeta(self, s):
        return _stack(np.sin(s), 1.0 - np.cos(s))

    def _zeta_partials(self, s):
        sn, cs = np.sin(s), np.cos(s)
        return _stack(sn, 1.0 - cs), _stack(cs, sn), np.zeros((s.size, 2))

    def _zeta_velocity(self, s):
        return _stack(np.cos(s), np.sin(s))

    def _curvature_parts(self, s, want_dk):
        ones = np.ones(s.size)
        return ones, np.zeros(s.size), (np.zeros(s.size) if want_dk else None)

    def _angle_parts(self, s, want_dk):
        if not want_dk:
            return s.copy(), None, None
        return s.copy(), np.zeros(s.size), np.ones(s.size)

    @property
    def inflectional(self):
        return False

    def energy(self):
        """½∫κ² dσ = ½·(1/S²)·|ℓ|S."""
        return 0.5 * abs(self.ell) / self.S
