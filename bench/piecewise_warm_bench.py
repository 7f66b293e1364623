"""Warm piecewise refits after a small edit against cold runs (issue 15, deliverable 6).

For each curve: a cold ``fit_piecewise``; the curve moved by a smooth
normal bump of ``--bump`` (fraction of the length) at arc-length fraction
0.4 (what dragging one pole does); then the moved curve fitted cold and
warm (``start=`` the first result), CPU time of each in this process.
Columns: pieces (first / moved cold / warm), the warm fit's largest
deviation (what it reports, two-sided) and whether it came from the start
chain or fell back to the full search, and the ratio cold / warm CPU.

    PYTHONPATH=. /usr/bin/python3 bench/piecewise_warm_bench.py [--points 1000] [--bump 0.005]
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from freecad_elastica.engine.examples_piecewise import bumped, closed_points, fig10_points  # noqa: E402,E501
from freecad_elastica.engine.piecewise import fit_piecewise  # noqa: E402

CASES = [("fig10", fig10_points, "G1", 1.0), ("fig10", fig10_points, "G2", 1.0),
         ("closed", closed_points, "G1", 0.5), ("closed", closed_points, "G2", 0.5)]


def cpu(call):
    t0 = time.process_time()
    out = call()
    return out, time.process_time() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--bump", type=float, default=0.005)
    args = ap.parse_args(argv)
    print("| curve | cont | tol (mm) | pieces first / moved cold / warm | warm deviation (mm) "
          "| warm from | cold CPU (s) | warm CPU (s) | cold / warm |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, make, cont, tol in CASES:
        pts = make(args.points)
        first = fit_piecewise(pts, tol, continuity=cont)
        moved = bumped(pts, 0.4, args.bump)
        if first.closed:
            moved[-1] = moved[0]
        cold, t_cold = cpu(lambda: fit_piecewise(moved, tol, continuity=cont))
        warm, t_warm = cpu(lambda: fit_piecewise(moved, tol, continuity=cont, start=first))
        source = "start chain" if warm.message.startswith("refitted") else "full search"
        print("| %s | %s | %g | %d / %d / %d | %.3f | %s | %.1f | %.2f | %.1fx |"
              % (name, cont, tol, len(first), len(cold), len(warm), warm.max_distance, source,
                 t_cold, t_warm, t_cold / t_warm), flush=True)


if __name__ == "__main__":
    main()
