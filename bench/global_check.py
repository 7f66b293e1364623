"""Is ``fit`` global?  fit's R4 against an exhaustive multi-start search (issue 2).

For the twelve Béziers × {free, ends, ends+tangents} (60 samples, as in
tests/engine/test_fit_beziers.py): R4 of the default ``fit``, the best R4
of the 81-start grid search of that test (``exhaustive_objective``: the
same local solver from every grid shape, the best five refined and
polished), the relative difference of their objectives F, fit's
evaluations and the wall times.  Both are scored alike: F is the §4
arc-length-weighted L² distance with each sample paired with its foot
point, R4 = √(2F/L³).  "ok" when fit's F is within a relative 1e-6 of the
search's or below it (``as_good``, the test's criterion).  The search
takes 5–40 s a case; the test keeps a subset, this script runs all 36.

    PYTHONPATH=. /usr/bin/python3 bench/global_check.py [--samples 60] [--cases NAME ...]
"""

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from freecad_elastica.engine import fit  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier_points  # noqa: E402
from freecad_elastica.engine.objective import r4  # noqa: E402
from tests.engine.test_fit_beziers import MODES, as_good, exhaustive_objective  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=60)
    ap.add_argument("--cases", nargs="*", default=list(BEZIERS))
    ap.add_argument("--modes", nargs="*", default=list(MODES))
    args = ap.parse_args()
    print("| Bézier | mode | R4 fit | R4 multi-start | (F_fit − F_search)/F_search | fit evals | "
          "fit time (s) | search time (s) | verdict |")
    print("|---|---|---|---|---|---|---|---|---|")
    misses = 0
    for name in args.cases:
        for mode in args.modes:
            pts = bezier_points(name, args.samples)
            t0 = time.perf_counter()
            res = fit(pts, **MODES[mode])
            t1 = time.perf_counter()
            searched = exhaustive_objective(pts, mode)
            t2 = time.perf_counter()
            ok = as_good(res.objective, searched, res.length)
            misses += not ok
            r4_search = r4(searched, res.length)
            rel = (res.objective - searched) / searched if searched > 0 else np.nan
            print("| %s | %s | %.6g | %.6g | %+.1e | %d | %.2f | %.1f | %s |"
                  % (name, mode, res.R4, r4_search, rel, res.evaluations, t1 - t0, t2 - t1,
                     "ok" if ok else "MISS"), flush=True)
    print("\ncases where fit is worse than the multi-start search: %d" % misses)


if __name__ == "__main__":
    main()
