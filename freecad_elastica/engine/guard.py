"""The last guard of every public entry point: no exception but ElasticaError escapes.

``@public("fit")`` wraps an entry point so that, when it is called from
outside the engine, any exception other than :class:`ElasticaError` becomes
``ElasticaError("internal error in fit; please report: …")`` with the cause
chained (``raise … from exc``), and numpy's floating-point warnings are
silenced (wild trial steps are rejected by the solvers, not reported).

Calls made from inside the engine (``fit_piecewise`` fitting its spans,
``fit_many`` its curves) pass straight through: the inner code keeps
catching the exceptions it expects, exactly as before the guard existed.
The depth is kept per thread, so thread pools (``fit_many``) work.

Every time the guard converts an exception it calls each function in
``INTERNAL_ERROR_HOOKS`` with (entry name, exception); the test suite
registers one that fails the test, since reaching the guard is a bug.
"""

import functools
import inspect
import threading

import numpy as np

from .errors import ElasticaError

#: callables (entry_name, exception) told of every exception the guard converts
INTERNAL_ERROR_HOOKS = []

_state = threading.local()


def inside_engine():
    """True while an entry point of the engine is running in this thread."""
    return getattr(_state, "depth", 0) > 0


def outermost_entry():
    """The name of the entry point the caller came in by in this thread (None outside)."""
    return getattr(_state, "entry", None) if inside_engine() else None


class entered:
    """Context manager: mark this thread as inside the engine (nested entries pass through).

    ``entry`` names the entry point; it is recorded when this is the outermost one
    (``fit`` leaves out outliers only when called as the outermost entry, :mod:`.robust`).
    """

    def __init__(self, entry=None):
        self.entry = entry

    def __enter__(self):
        self.previous = getattr(_state, "entry", None)
        if getattr(_state, "depth", 0) == 0:
            _state.entry = self.entry
        _state.depth = getattr(_state, "depth", 0) + 1
        return self

    def __exit__(self, *exc):
        _state.depth -= 1
        _state.entry = self.previous
        return False


def call_as_public(fn, *args, **kwargs):
    """Call the entry point ``fn`` with its full public checks even from inside the engine
    (``fit_many`` passes each curve to ``fit`` as the user would)."""
    depth = getattr(_state, "depth", 0)
    _state.depth = 0
    try:
        return fn(*args, **kwargs)
    finally:
        _state.depth = depth


def internal_error(entry, exc):
    """The ElasticaError reported for an unexpected exception ``exc`` in ``entry``."""
    for hook in list(INTERNAL_ERROR_HOOKS):
        hook(entry, exc)
    detail = str(exc).splitlines()[0][:200] if str(exc) else ""
    return ElasticaError("internal error in %s; please report: %s%s"
                         % (entry, type(exc).__name__, ": " + detail if detail else ""))


def public(entry, rescale=None, **checks):
    """Decorator for the public function named ``entry`` (see the module docstring).

    ``checks`` map argument names to validators ``check(name, value) -> value``
    (:mod:`.inputs`), run on the bound arguments before the call; ``rescale``,
    if given, is called as ``rescale(fn, arguments)`` instead of ``fn(**arguments)``
    (:mod:`.scaling` moves the input to a unit frame and the result back).
    Both only at the outermost call.
    """
    def wrap(fn):
        signature = inspect.signature(fn)

        def call(args, kwargs):
            if not checks and rescale is None:
                return fn(*args, **kwargs)
            try:
                bound = signature.bind(*args, **kwargs)
            except TypeError as exc:
                raise ElasticaError("%s: %s" % (entry, exc)) from None
            bound.apply_defaults()
            for name, check in checks.items():
                bound.arguments[name] = check(name, bound.arguments[name])
            if rescale is not None:
                return rescale(fn, bound)
            return fn(*bound.args, **bound.kwargs)

        @functools.wraps(fn)
        def guarded(*args, **kwargs):
            if inside_engine():
                return fn(*args, **kwargs)
            try:
                with entered(entry), np.errstate(all="ignore"):
                    return call(args, kwargs)
            except ElasticaError:
                raise
            except Exception as exc:  # noqa: BLE001 - the point of the guard
                raise internal_error(entry, exc) from exc
        return guarded
    return wrap
