"""Discrete elastica design between end conditions (Bruckstein, Holt & Netravali 2001).

``design(start, start_angle, end, end_angle, N, kind=...)`` returns a
:class:`DesignResult`.  Modules: :mod:`.api` (validation, frames, result),
:mod:`.euclidean` (systems (2), (6)), :mod:`.similarity` ((4), (8)),
:mod:`.min_variation` ((10), (12)), :mod:`.initial_guess` (§4.1, §6.1.1),
:mod:`.newton`, :mod:`.solve` (strategy per kind), :mod:`.frames`.
"""

from .api import KINDS, design  # noqa: F401
from .result import DesignResult  # noqa: F401
