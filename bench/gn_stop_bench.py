"""The joint fit's Gauss–Newton stop (``piecewise/solver.MAX_REJECTED``) against the old rule.

The G2 stadium of the engine tests (``stadium_points(400)``, 0.1 mm) fitted twice in one
process: with the 12-rejection stop, and with the stop switched off (``MAX_REJECTED`` = 10**9:
trials go on until μ exceeds 1e12, the rule before it).  CPU time, pieces, convergence,
largest deviation, and CPU in model evaluations (a fresh ``Elastica`` and ``.points`` at 400
samples, timed in the same run).

    /usr/bin/python3 bench/gn_stop_bench.py
"""

import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from freecad_elastica.engine import fit_piecewise  # noqa: E402
from freecad_elastica.engine.examples_piecewise import stadium_points  # noqa: E402
from freecad_elastica.engine.piecewise import solver  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fit_bench import model_eval_time  # noqa: E402


def main():
    pts = stadium_points(400)
    kept = solver.MAX_REJECTED
    print("| stop | pieces | converged | largest deviation (mm) | CPU (s) | model evaluations |")
    print("|---|---|---|---|---|---|")
    rows = []
    for label, cap in (("12 rejections (now)", kept), ("μ > 1e12 only (before)", 10 ** 9)):
        solver.MAX_REJECTED = cap
        t0 = time.process_time()
        res = fit_piecewise(pts, 0.1, continuity="G2")
        cpu = time.process_time() - t0
        rows.append(cpu)
        unit = model_eval_time(400, fresh=True)
        print("| %s | %d | %s | %.6f | %.1f | %.0f |" % (label, len(res.segments), res.converged,
                                                       res.max_distance, cpu, cpu / unit))
    solver.MAX_REJECTED = kept
    print("\nnow / before CPU: %.2f" % (rows[0] / rows[1]))


if __name__ == "__main__":
    main()
