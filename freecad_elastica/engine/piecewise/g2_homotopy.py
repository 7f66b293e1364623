"""A G2 chain reached from a G1 one by a penalty homotopy on the curvature jumps.

The G2 joint fit (``joint_fit`` with continuity "G2") is a constrained
Gauss–Newton whose curvature rows are linearized at the start.  Started
from a G1 chain — single fits with held points and tangents, or a G1
joint fit — whose curvature jumps at every join by O(1/L), its first
steps have to move the pieces far, the linearization is poor, and it
stops infeasible (measured: from the two-piece G1 joint fit of the
Fig. 10-like curve at 4 mm, join constraints violated by 0.76 after 4 or
10 rounds; ``tests/engine/test_piecewise_search.py`` starts there).

Here the chain stays G1 (points and tangents as hard constraints) while
the curvature jump Δκ at each join enters the least-squares objective as
a penalty residual √w·Δκ, with w raised by ``GROWTH`` per stage from
``W_FIRST`` to ``W_LAST`` (a few Gauss–Newton steps each, on a thinned
sample: the stages only have to get near): each stage starts near the last, so the
pieces are bent towards equal curvature a little at a time, the joins
sliding along the input (samples re-assigned to the nearest piece after
every stage, as §5's "C² if end-points are allowed to move" needs).
The last chain, whose jumps are then small, starts the hard G2 fit.

Units: the residuals of ``joint_fit`` are distances divided by the
tolerance (times √(length share)); Δκ is in the normalized units of the
driver (1/curve length).  A jump Δκ that a transition of length ℓ would
absorb moves the curve by about ℓ²·Δκ/24 (see ``transitions``), so w of
order (ℓ²/24/tol)² with ℓ ~ a piece makes the penalty comparable to the
distances; the ladder spans that and goes well beyond.
"""

import numpy as np

from . import pieces as pc
from .chart import ChartedProblem
from .geometry import assign_to_chain
from .joint_fit import EXTEND, _Chain, _piece_data, _residuals, joint_fit
from .solver import gauss_newton

W_FIRST = 1e-4
W_LAST = 1e8
GROWTH = 100.0
STAGE_ITER = 10
#: largest curvature jump (normalized units) at which the stages end
CLOSE_ENOUGH = 1e-3
#: samples per piece in the stages (the last, hard G2 fit uses the joint fit's own)
STAGE_SAMPLES = 48


def _jumps(chain, x):
    """Curvature jump per join (piece i's end minus piece i+1's start) and its Jacobian."""
    parts = chain.build(x)
    rows, jac = [], []
    ends = [pc.curvature_and_jac(p, np.array([0.0, 1.0]), chain.masks[i])
            for i, p in enumerate(parts)]
    for i, j in chain.joins():
        (ka, ga), (kb, gb) = ends[i], ends[j]
        row = np.zeros(7 * chain.m)
        row[7 * i:7 * i + 7] += ga[1]
        row[7 * j:7 * j + 7] -= gb[0]
        rows.append(ka[1] - kb[0])
        jac.append(row)
    return np.array(rows, dtype=float), np.array(jac, dtype=float).reshape(len(rows), 7 * chain.m)


def homotopy_g2(templates, pts, *, closed, ends, limits, scale, per_piece=STAGE_SAMPLES):
    """The G2 joint fit started from the end of the curvature-penalty homotopy."""
    pts = np.asarray(pts, dtype=float)
    chain = _Chain(templates, closed, "G1", ends, limits)
    x = chain.x0()
    lower = chain.bounds()
    owner, tau, _ = assign_to_chain(chain.build(x), pts, closed)
    w = W_FIRST
    while w <= W_LAST * (1 + 1e-9):
        lengths = [pc.length_and_grad(p)[0] for p in chain.build(x)]
        res = _residuals(chain, _piece_data(owner, tau, pts, lengths, per_piece), pts, scale)
        root = np.sqrt(w)

        def augmented(xv, res=res, root=root):
            r, J = res(xv)
            k, K = _jumps(chain, xv)
            return np.concatenate([r, root * k]), np.vstack([J, root * K])

        charted = ChartedProblem(chain, augmented)
        try:
            y, _, _, _ = gauss_newton(charted.residuals, charted.y0(x), eq=charted.eq,
                                      lower=lower, max_iter=STAGE_ITER, xtol=1e-10)
            x = charted.x_of(y)[0]
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            break
        if float(np.max(np.abs(_jumps(chain, x)[0]), initial=0.0)) < CLOSE_ENOUGH:
            break  # nearly G2 already: heavier weights only let the joins slide further
        new_owner, new_tau, _ = assign_to_chain(chain.build(x), pts, closed, extend=EXTEND)
        if np.all(np.bincount(new_owner, minlength=chain.m) >= 3):
            owner, tau = new_owner, new_tau
        w *= GROWTH
    return joint_fit(chain.build(x), pts, closed=closed, continuity="G2", ends=ends,
                     limits=limits, scale=scale)
