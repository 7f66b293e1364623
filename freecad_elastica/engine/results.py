"""The result object shared by the continuous and the discrete fits."""

import dataclasses
from typing import Any, Dict, Optional, Tuple

import numpy as np


@dataclasses.dataclass
class FitResult:
    """What a fit found, and how well.

    ``R4`` is Brander et al.'s normalized L² distance R4 = sqrt(2F/L³) (§4)
    of the fitted curve; ``residuals`` holds R1–R4 of the *start*
    (the affine initializer).  Distances are in the units of the input.
    ``outliers``: indices (rows of ``points``) of the samples the fit left out
    as gross outliers (:mod:`.robust`); the distances, ``R4`` and the
    objective are then those of the samples kept, and ``points`` still holds
    a foot point for every sample.  Empty for every other fit.
    """

    elastica: Any
    points: np.ndarray
    R4: float
    objective: float
    max_distance: float
    rms_distance: float
    iterations: int
    evaluations: int
    gradient_norm: float
    converged: bool
    message: str
    constraint_violation: float = 0.0
    constraint_residuals: Dict[str, float] = dataclasses.field(default_factory=dict)
    residuals: Dict[str, float] = dataclasses.field(default_factory=dict)
    start: Optional[Any] = None
    model: str = "continuous"
    length: float = 0.0
    fix_endpoints: bool = False
    fix_tangents: bool = False
    outliers: Tuple[int, ...] = ()

    def to_dict(self, *, with_points=True):
        """A JSON-ready dictionary (floats, lists, strings only)."""
        out = {
            "model": self.model,
            "elastica": _as_dict(self.elastica),
            "start": _as_dict(self.start),
            "R4": float(self.R4),
            "objective": float(self.objective),
            "max_distance": float(self.max_distance),
            "rms_distance": float(self.rms_distance),
            "iterations": int(self.iterations),
            "evaluations": int(self.evaluations),
            "gradient_norm": float(self.gradient_norm),
            "converged": bool(self.converged),
            "message": self.message,
            "constraint_violation": float(self.constraint_violation),
            "constraint_residuals": {k: float(v) for k, v in self.constraint_residuals.items()},
            "residuals": {k: float(v) for k, v in self.residuals.items()},
            "length": float(self.length),
            "fix_endpoints": bool(self.fix_endpoints),
            "fix_tangents": bool(self.fix_tangents),
            "outliers": [int(i) for i in self.outliers],
        }
        if with_points:
            out["points"] = np.asarray(self.points, dtype=float).tolist()
        return out


def _as_dict(curve):
    if curve is None:
        return None
    if hasattr(curve, "to_dict"):
        return curve.to_dict()
    return repr(curve)
