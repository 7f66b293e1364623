"""Piecewise elastica for hot-blade rationalization (Brander et al. §5, Fig. 10).

``fit_piecewise(points, tolerance, *, continuity="G1", ...)`` finds few
elastica pieces, joined with G0/G1/G2 continuity, within ``tolerance`` of
the input, open or closed, optionally under blade limits; it returns a
:class:`PiecewiseResult` with per-piece ``FitResult`` objects and a segment
table for fabrication.  Modules: ``segmentation`` (where to cut),
``transitions`` (short G2 pieces where the curvature jumps), ``joint_fit``
(the whole chain in one constrained fit; ``pieces`` its signed-k
parameters), ``blade`` (limits), ``table`` (CSV / strict JSON),
``geometry`` (distances, input tangents).
"""

from .driver import fit_piecewise  # noqa: F401
from .result import PiecewiseResult  # noqa: F401
from .table import SegmentTable  # noqa: F401
