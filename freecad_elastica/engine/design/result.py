"""DesignResult: what :func:`design` returns."""

import numpy as np


class DesignResult:
    """A designed polyline P₀ … P_{N+1} and the solution of the paper's system.

    Attributes
    ----------
    kind, parameters : the problem (parameters holds N, α, β, K, m, end turns, L)
    points : (N + 2, 2) world vertices; points[0] is ``start`` and points[-1]
        is ``end`` exactly.
    angles : Ψ₀ … Ψ_N, world directions of the N + 1 links; angles[0] and
        angles[-1] are the given start and end angles exactly.
    link_length : l in world units.
    energy : the paper's energy for the kind ((1), (3)/(7), (5), (9) or (11)).
    multipliers : dict of the paper's Lagrange multipliers in the paper's frame
        (``lambda1``, ``lambda2`` for the Euclidean kinds, ``lambda`` for the
        similarity kinds, whose paper frame has l = 1).
    paper_angles : Ψ₀ … Ψ_N in the paper's frame (end point on the x-axis).
    paper_link_length : l in the paper's frame (1 for the similarity kinds).
    residual_norm : max |residual| of the kind's optimality system at the answer,
        at the caller's scale (convergence is judged at unit span, see :mod:`.units`).
    frame : the :class:`PaperFrame` (world = origin + scale·R(rotation)·paper).
    local_minimum : True when the Lagrangian's Hessian is positive definite on
        the constraints' tangent space (a strict local minimum, not a saddle;
        see :mod:`.second_order`), False otherwise (also when not converged).
    converged, message, iterations.
    """

    def __init__(self, kind, parameters, points, angles, link_length, energy,
                 multipliers, paper_angles, paper_link_length, residual_norm,
                 frame, converged, message, iterations, local_minimum=False):
        self.kind, self.parameters = kind, dict(parameters)
        self.points = np.asarray(points, float)
        self.angles = np.asarray(angles, float)
        self.link_length = float(link_length)
        self.energy = float(energy)
        self.multipliers = {k: float(v) for k, v in multipliers.items()}
        self.paper_angles = np.asarray(paper_angles, float)
        self.paper_link_length = float(paper_link_length)
        self.residual_norm = float(residual_norm)
        self.frame = frame
        self.converged, self.message = bool(converged), str(message)
        self.iterations = int(iterations)
        self.local_minimum = bool(local_minimum)

    @property
    def N(self):
        return len(self.angles) - 1

    @property
    def length(self):
        """Total length (N + 1)·l."""
        return (self.N + 1) * self.link_length

    @property
    def turns(self):
        """θ₁ … θ_N, the turn angles at P₁ … P_N."""
        return np.diff(self.angles)

    def to_dict(self):
        return {
            "kind": self.kind,
            "parameters": self.parameters,
            "points": self.points.tolist(),
            "angles": self.angles.tolist(),
            "link_length": self.link_length,
            "length": self.length,
            "energy": self.energy,
            "multipliers": self.multipliers,
            "paper_angles": self.paper_angles.tolist(),
            "paper_link_length": self.paper_link_length,
            "residual_norm": self.residual_norm,
            "frame": self.frame.to_dict(),
            "converged": self.converged,
            "local_minimum": self.local_minimum,
            "message": self.message,
            "iterations": self.iterations,
        }

    def __repr__(self):
        return ("DesignResult(kind=%r, N=%d, link_length=%.6g, energy=%.6g, "
                "converged=%s)" % (self.kind, self.N, self.link_length, self.energy,
                                   self.converged))
