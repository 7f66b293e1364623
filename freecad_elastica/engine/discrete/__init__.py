"""The integrable discrete elastica of Graiff Zurita & Kajiwara and its fit (issue 3).

* :class:`DiscreteElastica` — the seven-parameter model (3.18)–(3.21);
* :func:`resample_equal_chords` — any ordered sample → N points with equal links;
* :func:`discrete_initial_guess` — the affine initializer of §4.2 / §5;
* :func:`fit_discrete` — the L² fit (4.1) by NLopt SLSQP with variable projection.
"""

from .fit import fit_discrete  # noqa: F401
from .initializer import discrete_initial_guess  # noqa: F401
from .model import DiscreteElastica  # noqa: F401
from .resample import resample_equal_chords  # noqa: F401
