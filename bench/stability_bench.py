"""Agreement of the clamped-stability criterion with an independent Hessian, and ``stable_only``.

Run:  PYTHONPATH=. /usr/bin/python3 bench/stability_bench.py [--nodes 600] [--chains]
      [--points 400]

Prints, for every piece of the test cases (``tests/engine/test_piecewise_stability.py``:
inflectional and not, short and multi-period), the spectral margin of
``engine.continuous.stability`` beside the margin of the test's finite-difference
Hessian on ``--nodes`` nodes, and the largest difference and the sign
agreement.  ``--chains`` also fits the Fig. 10-like curve (G1, 1 mm) and the
closed curve (G1, 0.5 mm), the bench's cases, with and without ``stable_only``
and prints their pieces, margins and CPU time.
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from freecad_elastica.engine.continuous.stability import margin  # noqa: E402
from freecad_elastica.engine.examples_piecewise import closed_points, fig10_points  # noqa: E402
from freecad_elastica.engine.piecewise import fit_piecewise  # noqa: E402
from tests.engine.test_piecewise_stability import CASES, fd_margin, piece  # noqa: E402


def agreement(nodes):
    worst, agree = 0.0, 0
    print("%5s %6s %7s %4s %12s %12s %9s" % ("k", "start", "periods", "dir", "spectral",
                                               "fd", "diff"))
    for k, start, periods, sign in CASES:
        e = piece(k, start, periods, sign=sign)
        a, b = margin(e), fd_margin(e, nodes)
        worst = max(worst, abs(a - b) / max(1.0, abs(b)))
        agree += (a > 0) == (b > 0)
        print("%5g %6g %7g %4d %12.6f %12.6f %9.2e" % (k, start, periods, sign, a, b, a - b))
    stable = sum(margin(piece(k, a, p, sign=s)) > 0 for k, a, p, s in CASES)
    print("%d pieces (%d stable, %d unstable): signs agree on %d, largest difference %.2e "
          "(relative to max(1, |fd|))" % (len(CASES), stable, len(CASES) - stable, agree, worst))


def chains(points):
    for name, make, tol in (("fig10", fig10_points, 1.0), ("closed", closed_points, 0.5)):
        pts = make(points)
        for stable_only in (False, True):
            t = time.process_time()
            res = fit_piecewise(pts, tol, continuity="G1", stable_only=stable_only)
            print("%-6s %g mm stable_only=%-5s %2d pieces, max deviation %.3g, margins %s, "
                  "CPU %.1f s" % (name, tol, stable_only, len(res), res.max_distance,
                                  " ".join("%.2f" % m for m in res.stability_margins),
                                  time.process_time() - t))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=600)
    ap.add_argument("--chains", action="store_true")
    ap.add_argument("--points", type=int, default=400)
    args = ap.parse_args(argv)
    agreement(args.nodes)
    if args.chains:
        chains(args.points)


if __name__ == "__main__":
    main()
