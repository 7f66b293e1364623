"""Time and piece count of ``fit_piecewise`` on 1,000- and 10,000-point inputs.

Run:  /usr/bin/python3 bench/piecewise_bench.py [--repeat 3]

Prints one table row per (curve, points, continuity, tolerance): the median
wall time over the repeats, the pieces found, the pieces §5's plain
bisection needs, the single-piece fits the search made and the maximum
deviation reached.  No assertions: speed is measured, not tested.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from freecad_elastica.engine.examples_piecewise import closed_points, fig10_points  # noqa: E402
from freecad_elastica.engine.piecewise import fit_piecewise  # noqa: E402

CASES = [
    ("fig10", fig10_points, "G1", 1.0),
    ("fig10", fig10_points, "G2", 1.0),
    ("closed", closed_points, "G1", 0.5),
]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000])
    args = ap.parse_args(argv)
    head = "%-7s %6s %4s %6s %9s %6s %9s %6s %11s" % (
        "curve", "points", "cont", "tol", "median_s", "pieces", "bisection", "fits", "max_dev")
    print(head)
    print("-" * len(head))
    for name, make, cont, tol in CASES:
        for n in args.sizes:
            pts = make(n)
            times, res = [], None
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                res = fit_piecewise(pts, tol, continuity=cont)
                times.append(time.perf_counter() - t0)
            print("%-7s %6d %4s %6.2f %9.2f %6d %9s %6d %11.3g%s" % (
                name, n, cont, tol, statistics.median(times), len(res.segments),
                res.bisection_segments, res.single_fits, res.max_distance,
                "" if res.converged else "  (not converged: %s)" % res.message))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
