"""``rationalize_sections``: a family of planar sections fitted as consistently segmented chains.

A blade sweeps a surface (Brander et al. Fig. 9): piece i of every section is
the same blade at another position, so every section must have the same
number of pieces and the joins must move continuously from one section to
the next.  Algorithm: the sections are cut into contiguous blocks whose
size depends on their count only (``blocks``), so that the answer does not
depend on the executor.  The blocks' first sections are fitted first, in one
sweep (the first cold, ``fit_piecewise``, each next warm from the one
before), then each block is one task: every section warm from its
neighbour's chain (``start=``: the neighbour's joins and pieces refitted in
one joint fit), the sweep a blade makes (a refit after the surface changed a little,
``rationalize_sections(..., start=earlier)``, starts every section from its
own earlier chain instead); where that chain misses the tolerance, the
same chain with its worst piece cut in two is tried (the joins still carried
along, one piece more), and only then the full search.  Then, in rounds: a
block holding a section with fewer pieces than the most, m, is swept again
warm from the nearest section that has m, outwards from it (a warm chain
keeps its piece count where it meets the tolerance); when the counts agree,
the block before a join that jumps (moves by a good part of a piece: the
segmentation changed) is swept again back from the section after it.  A
family still unequal or jumping after ``ROUNDS`` rounds is reported, not
hidden (``converged`` false, the message names the sections).  The sections
are fitted without corner detection (a crease would make a section a chain
of spans, to which a warm start does not apply) and without §5's bisection
count (``compare_bisection=False``) unless asked.
"""

import dataclasses
import math
import time
from typing import Any, List, Optional

import numpy as np

from ..continuous.circular_arc import CircularArc
from ..continuous.elastica import Elastica
from ..errors import ElasticaError
from ..guard import call_as_public, public
from ..piecewise import fit_piecewise
from ..piecewise.driver import CONTINUITIES
from .blades import blade_changes, blade_table, join_jumps, join_moves

#: options passed through to every section's ``fit_piecewise``
OPTIONS = ("hold_ends", "no_inflection", "max_curvature", "max_length", "max_segments",
           "stable_only", "closed", "compare_bisection")
#: sections per block: a block pays one cold fit, the rest are warm; at most MAX_BLOCKS
#: blocks, so that 1,000 sections are 32 tasks of ~31 (about 16 per worker on 2 workers)
BLOCK = 25
MAX_BLOCKS = 32
#: reconciliation rounds: each one sweeps again the blocks whose sections have too few pieces
#: or a join that jumps
ROUNDS = 4


@dataclasses.dataclass
class SectionsResult:
    """The fitted family.

    ``sections``: one :class:`~..piecewise.PiecewiseResult` per section, in
    order.  ``pieces``: the common piece count, or None if the sections do
    not all have the same.  ``max_distance``: the largest deviation of any
    section from its chain.  ``table``: the blade table (one row per section
    and piece: the seven parameters, length, end points and tangents, max
    curvature, stability), ``.to_csv()`` / ``.to_json()``.  ``blade_changes``:
    per piece, the largest change between neighbouring sections of each
    parameter and of the blade's shape (``max_shift``: the largest distance
    between the two pieces at the same fraction of their length; ``max_bend_change``:
    of their curvature) — what the robot must follow.  ``join_moves``: per
    neighbouring pair of sections the largest distance a join moved (input
    units); ``join_jumps``: the sections j after which a join moves by more than
    ``blades.JUMP`` of the shortest piece there (the segmentation changes: no
    consistent sweep was found; ``converged`` is then false).  ``seconds`` and
    ``warm``: per section the CPU time of its final fit and whether it was
    warm-started.
    """

    sections: List[Any]
    pieces: Optional[int]
    max_distance: float
    tolerance: float
    continuity: str
    converged: bool
    message: str
    table: Any
    blade_changes: List[dict]
    join_moves: List[float]
    join_jumps: List[int]
    seconds: List[float]
    warm: List[bool]

    def __len__(self):
        return len(self.sections)


def blocks(n):
    """Contiguous index ranges of the tasks for ``n`` sections (depends on n alone)."""
    count = max(1, min(MAX_BLOCKS, int(math.ceil(n / BLOCK))))
    edges = np.linspace(0, n, count + 1).round().astype(int)
    return [list(range(a, b)) for a, b in zip(edges[:-1], edges[1:]) if b > a]


def _piecewise(points, tolerance, continuity, options, start, warm_only=False):
    """fit_piecewise of one section (its public checks), the ElasticaError it raised, or
    None where ``warm_only`` and the start chain misses."""
    try:
        return call_as_public(fit_piecewise, points, tolerance, continuity=continuity,
                              start=start, corners=False, _warm_only=warm_only, **options)
    except ElasticaError as exc:
        return exc


def split_worst(res):
    """The pieces of ``res`` with the one closest to missing the tolerance (largest
    deviation) cut at its middle: the same curve, one piece more (None if that piece is a
    circular arc).  (k, s0 + ℓ/2, ℓ/2, S, φ, x0, y0) is the second half of the same ζ_k."""
    pieces = list(res.elastica)
    i = max(range(len(pieces)), key=lambda j: res.segments[j].max_distance)
    p = pieces[i]
    if isinstance(p, CircularArc):
        return None
    half = 0.5 * p.ell
    return (pieces[:i] + [Elastica(p.k, p.s0, half, p.S, p.phi, p.x0, p.y0),
                          Elastica(p.k, p.s0 + half, half, p.S, p.phi, p.x0, p.y0)]
            + pieces[i + 1:])


def _fit(points, tolerance, continuity, options, start):
    """(result or ElasticaError, CPU seconds, warm) of one section: from ``start`` (the
    neighbour's chain) when that meets the tolerance, else from it with one piece more
    (:func:`split_worst`, the joins still carried along), else by the full search."""
    t0 = time.process_time()
    res = None
    if start is not None:
        res = _piecewise(points, tolerance, continuity, options, start, warm_only=True)
        if not _usable(res):
            split = split_worst(start)
            res = None if split is None else _piecewise(points, tolerance, continuity, options,
                                                        split, warm_only=True)
    warm = _usable(res)
    if not warm:
        res = _piecewise(points, tolerance, continuity, options, None)
    return res, time.process_time() - t0, warm


def _usable(res):
    return res is not None and not isinstance(res, ElasticaError) and res.converged


def _sweep(items, tolerance, continuity, options, start=None, own=None):
    """Worker task: fit the sections ``items`` = [(index, points)] in turn, each warm from
    the one before (the first from ``start``, cold when None), or, with ``own``, each from
    its own earlier chain (a refit after the surface changed a little); [(index, result,
    seconds, warm)]."""
    out = []
    for k, (i, points) in enumerate(items):
        if own is not None:
            start = own[k]
        res, sec, warm = _fit(points, tolerance, continuity, options, start)
        out.append((i, res, sec, warm))
        # an error or a chain that misses the tolerance does not start the next one
        start = res if _usable(res) else None
    return out


def _check(sections, tolerance, continuity, executor, options):
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise ElasticaError("rationalize_sections: unknown option%s %s; the options are %s"
                            % ("s" if len(unknown) > 1 else "", ", ".join(map(repr, unknown)),
                               ", ".join(OPTIONS)))
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ElasticaError("executor must be None or a concurrent.futures.Executor (an object "
                            "with a submit method); got %r" % (type(executor).__name__,))
    if continuity not in CONTINUITIES:
        raise ElasticaError("continuity must be one of %s; got %r"
                            % (", ".join(CONTINUITIES), continuity))
    try:
        tol = float(tolerance)
    except (TypeError, ValueError):
        tol = math.nan
    if not (math.isfinite(tol) and tol > 0):
        raise ElasticaError("tolerance must be a positive number; got %r" % (tolerance,))
    if isinstance(sections, np.ndarray) and sections.ndim == 2:
        raise ElasticaError("sections must be a sequence of point arrays (one per section); "
                            "got one array of shape %s" % (sections.shape,))
    try:
        items = list(sections)
    except TypeError:
        raise ElasticaError("sections must be a sequence of point arrays; got %r"
                            % (type(sections).__name__,)) from None
    if not items:
        raise ElasticaError("sections must hold at least one section; got none")
    out = []
    for i, sec in enumerate(items):
        try:
            arr = np.array(sec, dtype=float)
        except (TypeError, ValueError):
            raise ElasticaError("sections[%d] must be an (n, 2) array of numbers" % i) from None
        if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) < 3:
            raise ElasticaError("sections[%d] must be an (n, 2) array with n >= 3 (its plane's "
                                "2-D coordinates); got shape %s" % (i, arr.shape))
        if not np.all(np.isfinite(arr)):
            raise ElasticaError("sections[%d] holds a non-finite coordinate" % i)
        out.append(arr)
    return out, tol


def _reconciling(results):
    """The sweeps that make the family consistent: every block holding a section with
    fewer pieces than the most, m, outwards from the nearest section with m; when the
    counts agree, the block before every jump of a join, back from the section after it."""
    counts = [len(r) for r in results]
    m = max(counts)
    jobs = []
    parts = blocks(len(results))
    for block in parts:
        if any(counts[i] != m for i in block):
            anchor = _nearest_with(counts, m, block)
            jobs += [(walk, results[anchor]) for walk in _orders_from(anchor, block)]
    if jobs:
        return jobs
    swept = set()
    for j in join_jumps(results):
        block = next(b for b in parts if j in b)
        if block[0] not in swept:
            swept.add(block[0])
            jobs.append(([i for i in reversed(block) if i <= j], results[j + 1]))
    return jobs


def _nearest_with(counts, m, block):
    """The section with ``m`` pieces nearest to ``block`` (ties: the earlier one)."""
    candidates = [i for i, c in enumerate(counts) if c == m]
    return min(candidates, key=lambda i: (max(block[0] - i, i - block[-1], 0), i))


def _orders_from(anchor, block):
    """Walks that sweep ``block`` outwards from ``anchor`` (inside or beside it)."""
    left = [i for i in reversed(block) if i < anchor]
    right = [i for i in block if i > anchor]
    return [walk for walk in (left, right) if walk]


def _earlier(start, n):
    """The per-section chains of ``start`` (an earlier SectionsResult for as many sections)."""
    chains = getattr(start, "sections", None)
    if not isinstance(chains, list) or len(chains) != n \
            or not all(hasattr(c, "segments") and hasattr(c, "elastica") for c in chains):
        raise ElasticaError("start must be an earlier rationalize_sections result for the same "
                            "number of sections (%d); got %r" % (n, type(start).__name__))
    return chains


@public("rationalize_sections")
def rationalize_sections(sections, tolerance, *, continuity="G1", executor=None, start=None,
                         **options):
    """Fit every section of a surface as a chain with one segmentation for all (module doc).

    ``sections``: ordered (n_i, 2) point arrays, each in its own plane's 2-D
    coordinates (neighbours close: a blade moves from one to the next).
    ``tolerance``: the largest distance of every section from its chain
    (input units).  ``continuity``: "G0", "G1" or "G2".  ``executor``: None
    fits in this process, or any ``concurrent.futures.Executor`` (a process
    pool, a Dask cluster's executor); the answer is the same either way.
    ``start``: an earlier result for these sections before a small change of the surface:
    every section starts from its own earlier chain (no cold fit where that still serves),
    then the family is made consistent as usual.  ``options``: passed to every section's
    ``fit_piecewise`` (``OPTIONS``).  Returns a :class:`SectionsResult`.
    """
    arrays, tol = _check(sections, tolerance, continuity, executor, options)
    own = None if start is None else _earlier(start, len(arrays))
    options = dict(options)
    options.setdefault("compare_bisection", False)
    n = len(arrays)
    results, seconds, warm = [None] * n, [0.0] * n, [False] * n

    def run(jobs, mine=False):
        """Run (order, start) sweeps, in this process or on the executor (``mine``: each
        section from its own chain of ``start``)."""
        tasks = [([(i, arrays[i]) for i in order], first, [own[i] for i in order] if mine else None)
                 for order, first in jobs]
        if executor is None:
            done = [_sweep(items, tol, continuity, options, first, chains)
                    for items, first, chains in tasks]
        else:
            futures = [executor.submit(_sweep, items, tol, continuity, options, first, chains)
                       for items, first, chains in tasks]
            try:
                done = [f.result() for f in futures]
            except BaseException:
                for f in futures:
                    f.cancel()
                raise
        for part in done:
            for i, res, sec, w in part:
                results[i], seconds[i], warm[i] = res, sec, w

    parts = blocks(n)
    if own is None and len(parts) > 1:
        # the blocks' first sections first, one sweep through them (a block's start warm from
        # the previous block's), so that the blocks start consistent; then the blocks at once
        run([([b[0] for b in parts], None)])
        run([(b[1:], results[b[0]]) for b in parts if len(b) > 1])
    else:
        run([(block, None) for block in parts], mine=own is not None)
    for bad in (i for i, r in enumerate(results) if isinstance(r, ElasticaError)):
        raise ElasticaError("sections[%d]: %s" % (bad, results[bad]))
    for _ in range(ROUNDS):
        jobs = _reconciling(results)
        if not jobs:
            break
        run(jobs)
        for bad in (i for i, r in enumerate(results) if isinstance(r, ElasticaError)):
            raise ElasticaError("sections[%d]: %s" % (bad, results[bad]))
    return _result(results, tol, continuity, seconds, warm)


def _result(results, tol, continuity, seconds, warm):
    counts = [len(r) for r in results]
    same = len(set(counts)) == 1
    missed = [i for i, r in enumerate(results) if not r.converged]
    jumps = join_jumps(results) if same else []
    max_dist = float(max(r.max_distance for r in results))
    if not same:
        m = max(counts)
        short = [i for i, c in enumerate(counts) if c != m]
        message = ("the sections could not all be given %d pieces: sections %s have %s"
                   % (m, _listed(short), _listed(sorted({counts[i] for i in short}))))
    elif missed:
        message = "sections %s miss the tolerance %g" % (_listed(missed), tol)
    elif jumps:
        message = ("%d pieces in every section, but a join jumps between sections %s "
                   "(the segmentation changes there: no blade follows it)"
                   % (counts[0], _listed(["%d and %d" % (j, j + 1) for j in jumps])))
    else:
        message = ("%d sections, %d pieces each, within %g (largest distance %.3g)"
                   % (len(results), counts[0], tol, max_dist))
    return SectionsResult(
        sections=list(results), pieces=counts[0] if same else None, max_distance=max_dist,
        tolerance=tol, continuity=continuity, converged=same and not missed and not jumps,
        message=message, join_jumps=jumps,
        table=blade_table(results), blade_changes=blade_changes(results) if same else [],
        join_moves=join_moves(results) if same else [], seconds=list(seconds), warm=list(warm))


def _listed(items, most=8):
    text = ", ".join(str(i) for i in items[:most])
    return text + (", …" if len(items) > most else "")
