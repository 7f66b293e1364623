"""Short transition pieces for G2 where the segmentation left a curvature jump.

The segmentation judges pieces with held points and tangents only (G1),
so at a join between, say, a straight and a circular arc (a stadium) the
curvature jumps from 0 to 1/R.  No G2 joint fit of those two pieces can
close such a jump: the straight would have to bend to 1/R at its end and
leave the input by far more than the tolerance.  What a G2 curve does
there is a *transition*: a short piece whose curvature runs from one
value to the other (a clothoid-like stretch of an elastica, whose
curvature (2.4) is nearly linear near an inflection point).

Size: a transition of length L in which the curvature goes linearly from
κ₁ to κ₂ shifts the curve after it sideways by L²·|κ₂ − κ₁|/24 (integrate
the curvature difference to the jump twice); the joint fit can split that
shift between the two sides, so L = ``SHARE``·sqrt(24·tol / |Δκ|) keeps the
deviation within the tolerance with room to spare.  A transition is
inserted only where it is shorter than half of both neighbours (a longer
one means the pieces can bend to meet the jump themselves), and the jump
used is the smaller of the fits' and the input's own (one-sided local
fits at the samples near the join).
"""

import math

import numpy as np

from .segmentation import MIN_SPAN

#: part of the longest admissible transition (see the docstring) that is used
SHARE = 0.8


def insert(cands, fitter, tol_n, closed):
    """``cands`` with a transition span around every join with a large curvature jump."""
    m = len(cands)
    joins = range(m if closed else m - 1)
    cut = {}  # join index (after piece a) -> half width in working samples
    for a in joins:
        b = (a + 1) % m
        ea, eb = cands[a].elastica, cands[b].elastica
        if ea is None or eb is None:
            continue
        jump = abs(float(ea.curvature(1.0)[0]) - float(eb.curvature(0.0)[0]))
        if fitter.jumps is not None:
            # only where the input's own curvature jumps: the single fits know
            # nothing of curvature, and on a smooth input their jumps are artefacts
            near = np.arange(cands[a].j - MIN_SPAN, cands[a].j + MIN_SPAN + 1)
            near = near % fitter.n if closed else near[(near >= 0) & (near < fitter.n)]
            jump = min(jump, float(np.max(fitter.jumps[near])))
        if jump <= 0.0:
            continue
        length = SHARE * math.sqrt(24.0 * tol_n / jump)
        la, lb = float(ea.length), float(eb.length)
        if length >= 0.5 * min(la, lb):
            continue
        j = cands[a].j
        half = _half_width(fitter, j, 0.5 * length)
        cut[a] = half
    if not cut:
        return list(cands)
    # new breakpoints: each piece shrinks by the half widths at its two ends
    out = []
    for a, c in enumerate(cands):
        i0 = c.i + cut.get((a - 1) % m if (closed or a > 0) else -1, 0)
        j0 = c.j - cut.get(a, 0)
        if j0 - i0 < MIN_SPAN:  # too short to keep: leave this chain alone
            return list(cands)
        out.append(fitter(i0, j0))
        if a in cut:
            out.append(fitter(j0, c.j + cut[a]))
    return out


def _half_width(fitter, j, half_length):
    """Working samples after index ``j`` spanning about ``half_length`` (at least 3)."""
    s_j = fitter.arclength(j)
    h = 1
    while h < 4 * MIN_SPAN:
        if not fitter.closed and j + h >= len(fitter.s):
            break
        if fitter.arclength(j + h) - s_j >= half_length:
            break
        h += 1
    return max(h, (MIN_SPAN + 1) // 2)
