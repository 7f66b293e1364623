"""``fit_many``: one :func:`~.continuous.fit.fit` per curve, serially or on any executor.

Algorithm: the fit options are checked once against ``fit``'s own keyword
names; every curve is converted to a plain float64 array (the conversion
``fit`` itself makes first, so results do not change); without an executor
the curves are fitted one after another in this process; with one, the
indices 0..n-1 are dealt round-robin into chunks of at most
``MAX_CHUNK`` curves (chunk j holds curves j, j+m, j+2m, … for m chunks, so
a list sorted by size or difficulty still gives chunks of similar cost), one
``executor.submit`` of the module-level :func:`_fit_chunk` per chunk, and the
results are put back by index, so the returned list is in input order.  A
curve that ``fit`` rejects (:class:`~.errors.ElasticaError`) leaves that
exception instance in its slot and the other curves are still fitted.  Each
curve goes through ``fit``'s full public checks and guard, so a bug inside
``fit`` leaves its "internal error" ElasticaError in that slot too; any other
exception (in the batching itself) cancels the chunks not yet started and is
reported by ``fit_many``'s guard as an internal error with the cause chained
(:mod:`.guard`).
"""

import inspect
import math

import numpy as np

from .continuous.fit import fit
from .errors import ElasticaError
from .guard import call_as_public, public

#: most curves sent in one task: a fit costs ~0.05–2 s, a task's round trip
#: ~1 ms (process pool) to a few ms (Dask), so 4 curves keep the overhead
#: below a few per cent even when fits get much faster
MAX_CHUNK = 4
#: fewest tasks wanted when there are enough curves.  The worker count cannot
#: be read from a general ``Executor``, so the chunking does not depend on it:
#: 16 tasks are ~4 per worker on 4 workers and more on fewer (36 curves →
#: chunks of 2 → 18 tasks, 9 per worker on 2 workers).  The idle tail at the
#: end of a batch is about half a chunk on each worker, so small chunks
#: balance better and cost little.
MIN_TASKS = 16


def _fit_option_names():
    """The keyword options of ``fit`` (every parameter after ``points``)."""
    params = list(inspect.signature(fit).parameters.values())
    return tuple(p.name for p in params[1:]
                 if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD))


FIT_OPTIONS = _fit_option_names()


def _fit_one(points, options):
    """``fit(points, **options)``, or the ElasticaError it raised."""
    try:
        return call_as_public(fit, points, **options)
    except ElasticaError as exc:
        return exc


def _fit_chunk(indexed, options):
    """Worker task: ``[(index, points), …]`` → ``[(index, result or ElasticaError), …]``."""
    return [(i, _fit_one(points, options)) for i, points in indexed]


def _plain(curve):
    """``curve`` as a plain float64 ndarray, or ``curve`` itself if it does not convert.

    An unconvertible curve is fitted in this process (``fit`` rejects it at
    once with an ElasticaError), never sent.
    """
    try:
        return np.array(curve, dtype=np.float64), True
    except (TypeError, ValueError, OverflowError):
        return curve, False


def chunk_size(n):
    """Curves per task for a batch of ``n`` (see ``MAX_CHUNK`` and ``MIN_TASKS``)."""
    return max(1, min(MAX_CHUNK, n // MIN_TASKS))


def _chunks(indices):
    """Deal ``indices`` round-robin into ceil(n / chunk_size(n)) chunks."""
    n = len(indices)
    if n == 0:
        return []
    m = int(math.ceil(n / chunk_size(n)))
    return [indices[j::m] for j in range(m)]


def _check_options(fit_options):
    unknown = sorted(set(fit_options) - set(FIT_OPTIONS))
    if unknown:
        raise ElasticaError(
            "fit_many: unknown fit option%s %s; the options are %s"
            % ("s" if len(unknown) > 1 else "", ", ".join(repr(u) for u in unknown),
               ", ".join(FIT_OPTIONS)))


@public("fit_many")
def fit_many(curves, *, executor=None, **fit_options):
    """Fit one elastica to each curve of ``curves``; a list in input order.

    ``curves``: any iterable of (n, 2) point arrays as :func:`fit` takes them.
    ``executor``: ``None`` fits serially in this process; otherwise any
    :class:`concurrent.futures.Executor` (process or thread pool, a Dask
    ``Client(...).get_executor()``), used only through ``submit`` and never
    shut down here.  ``fit_options`` are passed to every ``fit``
    (``fix_endpoints``, ``fix_tangents``, ``start``, ``max_iter``,
    ``tangents``).  Item i of the result is what ``fit(curves[i],
    **fit_options)`` returns, or the :class:`ElasticaError` it raises.

    Bitwise equality with a serial run needs workers with the same numpy and
    BLAS set-up as this process: a fit's last bits depend on the BLAS thread
    count, and Dask's nanny sets ``OPENBLAS_NUM_THREADS=1`` (and OMP, MKL) in
    its workers unless ``distributed.nanny.pre-spawn-environ`` says otherwise.
    """
    _check_options(fit_options)
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ElasticaError(
            "fit_many: executor must be None or a concurrent.futures.Executor "
            "(an object with a submit method); got %r" % (type(executor).__name__,))
    try:
        iterator = iter(curves)
    except TypeError:
        raise ElasticaError(
            "fit_many: curves must be an iterable of point arrays; got %r"
            % (type(curves).__name__,)) from None
    converted = [_plain(curve) for curve in iterator]
    results = [None] * len(converted)
    if executor is None:
        for i, (points, _) in enumerate(converted):
            results[i] = _fit_one(points, fit_options)
        return results

    sendable = [i for i, (_, ok) in enumerate(converted) if ok]
    futures = [executor.submit(_fit_chunk, [(i, converted[i][0]) for i in chunk], fit_options)
               for chunk in _chunks(sendable)]
    try:
        for i, (points, ok) in enumerate(converted):
            if not ok:  # rejected at once by fit's own conversion
                results[i] = _fit_one(points, fit_options)
        for future in futures:
            for i, outcome in future.result():
                results[i] = outcome
    except BaseException:
        for future in futures:
            future.cancel()
        raise
    return results
