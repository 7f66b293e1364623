"""A per-thread meter of model-evaluation work, for budgets that must not depend on the clock.

Every elliptic evaluation (:func:`.continuous.elliptic.evaluate`, the core of
every model evaluation, its Jacobian and every foot-point step) adds
``1 + n / SAMPLES_PER_CALL`` units for its n arguments: a call's fixed
Python cost is about that of ``SAMPLES_PER_CALL`` samples, so a unit is
roughly one model evaluation at a few hundred samples.  A long search reads
:func:`done` before and during its work (``piecewise.bounds``) and stops at a
limit, deterministically and alike on fast and slow machines.  The count is
per thread, so fits in other threads (the FreeCAD panels' workers) do not
add to it.
"""

import threading

#: samples whose evaluation costs about one call's fixed overhead
SAMPLES_PER_CALL = 200.0

_TALLY = threading.local()


def add(size):
    """Count one evaluation at ``size`` arguments in this thread."""
    try:
        _TALLY.units += 1.0 + size / SAMPLES_PER_CALL
    except AttributeError:
        _TALLY.units = 1.0 + size / SAMPLES_PER_CALL


def done():
    """Work units counted so far in this thread."""
    return getattr(_TALLY, "units", 0.0)
