"""Elastica engine: pure numpy / scipy / nlopt, never FreeCAD.

Public names (kept stable; other parts of the product and outside checks use them):

* continuous (Brander, Gravesen & Nørbjerg 2017): ``Elastica``, ``initial_guess``, ``fit``
* discrete (Graiff Zurita & Kajiwara): ``DiscreteElastica``, ``fit_discrete``
* piecewise (Brander et al. §5): ``fit_piecewise``
* design between end conditions (Bruckstein, Holt & Netravali 2001): ``design``
* many curves at once, serially or on any executor: ``fit_many``
* a surface's sections with one segmentation (Fig. 9): ``rationalize_sections``
* ``ElasticaError`` for every bad input.
"""

from .errors import ElasticaError  # noqa: F401
from .continuous.elastica import Elastica  # noqa: F401
from .continuous.circular_arc import CircularArc  # noqa: F401
from .continuous.initializer import InitialGuess, initial_guess  # noqa: F401
from .design import DesignResult, design  # noqa: F401
from .discrete import DiscreteElastica, fit_discrete  # noqa: F401
from .continuous.fit import fit  # noqa: F401
from .piecewise import PiecewiseResult, fit_piecewise  # noqa: F401
from .batch import fit_many  # noqa: F401
from .surface import SectionsResult, rationalize_sections  # noqa: F401
