"""The twelve-Bézier table of the discrete fit (issue 3), markdown for the README.

For each Bézier (``--samples`` points, uniform in the Bézier parameter; N = that number of
equal links' vertices unless ``--links``): R1–R4 of the discrete initializer's start, then
for free ends, fixed end points, and fixed end points + tangents the R4 = √(2F/L³) after
``fit_discrete`` (F = h·ℒ of (4.1)), SLSQP's iteration count (improvements of the best
feasible point, as counted by the shared wrapper), the evaluations over all starts, and
the converged flag; the wall time of the three fits last.

    /usr/bin/python3 bench/discrete_table.py [--samples 200] [--links N]
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from freecad_elastica.engine import fit_discrete  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier_points  # noqa: E402

MODES = (("free", dict()), ("fixed ends", dict(fix_endpoints=True)),
         ("fixed ends + tangents", dict(fix_endpoints=True, fix_tangents=True)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--links", type=int, default=None, help="N (default: --samples)")
    args = ap.parse_args(argv)
    head = ["#", "Bézier", "R1", "R2", "R3", "R4(p0)"]
    for label, _ in MODES:
        head += ["R4 %s" % label, "iter", "evals", "conv"]
    head.append("time (s)")
    print("Discrete fit, %d samples, N = %s" % (args.samples, args.links or args.samples))
    print()
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    failures = 0
    for i, name in enumerate(BEZIERS, start=1):
        pts = bezier_points(name, args.samples)
        t0 = time.perf_counter()
        results = [fit_discrete(pts, args.links, **kw) for _, kw in MODES]
        seconds = time.perf_counter() - t0
        start = results[0].residuals
        cells = [str(i), name] + ["%.2g" % start[key] for key in ("R1", "R2", "R3")]
        cells.append("%.2g" % start["R4"])
        for r in results:
            cells += ["%.3g" % r.R4, str(r.iterations), str(r.evaluations),
                      "yes" if r.converged else "**no**"]
            failures += not r.converged
        cells.append("%.1f" % seconds)
        print("| " + " | ".join(cells) + " |", flush=True)
    print()
    print("not converged: %d of %d fits" % (failures, len(BEZIERS) * len(MODES)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
