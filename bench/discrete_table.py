"""The twelve-Bézier table of the discrete fit (issue 3), markdown for the README.

For each Bézier (``--samples`` points, uniform in the Bézier parameter; N = that number of
equal links' vertices unless ``--links``): R1–R4 of the discrete initializer's start, then
for free ends, fixed end points, and fixed end points + tangents the R4 = √(2F/L³) after
``fit_discrete`` (F = h·ℒ of (4.1)), SLSQP's iteration count (improvements of the best
feasible point, as counted by the shared wrapper), the evaluations over all starts, and
the converged flag; the wall time of the three fits last.

    /usr/bin/python3 bench/discrete_table.py [--samples 200] [--links N]
    /usr/bin/python3 bench/discrete_table.py --recovery
    /usr/bin/python3 bench/discrete_table.py --multistart 100 [--samples 100]

``--recovery`` prints instead the exact-recovery table: discrete elastica generated from
known parameters (the three regimes of Graiff Zurita & Kajiwara's Fig. 1, N ∈ {20, 50, 200},
length 5), the largest vertex distance / L of the initializer's start and of the fit.
``--multistart M`` checks that the free fit lands on the best discrete elastica: R4 of
``fit_discrete`` against the best of M SLSQP runs (same reduced problem) from random shapes
(k log-uniform in [0.1, 6], q uniform in [−6, 6], ℓ = (N−1)·ω uniform in [−8, 8]).
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

import math  # noqa: E402

import numpy as np  # noqa: E402

from freecad_elastica.engine import DiscreteElastica, fit_discrete  # noqa: E402
from freecad_elastica.engine.discrete import discrete_initial_guess  # noqa: E402
from freecad_elastica.engine.discrete import fit as fit_module  # noqa: E402
from freecad_elastica.engine.discrete.chart import Chart  # noqa: E402
from freecad_elastica.engine.discrete.resample import resample_equal_chords  # noqa: E402
from freecad_elastica.engine.discrete.varpro import Reduced  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier_points  # noqa: E402

MODES = (("free", dict()), ("fixed ends", dict(fix_endpoints=True)),
         ("fixed ends + tangents", dict(fix_endpoints=True, fix_tangents=True)))


REGIMES = {
    "k = 0.6 < 0.9089 (lemniscate-like)": dict(phi=0.6, z=1.3, q=0.4, k=0.6),
    "0.9089 < k = 0.95 < 1": dict(phi=-1.1, z=1.1, q=-0.3, k=0.95),
    "k = 1.4 > 1": dict(phi=2.0, z=0.9, q=0.2, k=1.4),
}


def recovery():
    print("| regime | N | initializer: max dist / L | fit: max dist / L | converged | s |")
    print("|---|---|---|---|---|---|")
    for label, shape in REGIMES.items():
        for n in (20, 50, 200):
            e = DiscreteElastica(x0=1.0, y0=-0.5, h=5.0 / (n - 1), **shape)
            pts = e.points(n)
            t0 = time.perf_counter()
            start = discrete_initial_guess(pts).elastica.points(n)
            r = fit_discrete(pts)
            sec = time.perf_counter() - t0
            d0 = np.max(np.hypot(*(start - pts).T)) / 5.0
            d1 = np.max(np.hypot(*(r.points - pts).T)) / 5.0
            print("| %s | %d | %.2e | %.1e | %s | %.2f |"
                  % (label, n, d0, d1, "yes" if r.converged else "**no**", sec))
    return 0


def multistart(samples, count, seed=1):
    rng = np.random.default_rng(seed)
    print("| # | Bézier | R4 fit_discrete | R4 best of %d random starts | relative gap |" % count)
    print("|---|---|---|---|---|")
    for i, name in enumerate(BEZIERS, start=1):
        pts = bezier_points(name, samples)
        r = fit_discrete(pts)
        G, h = resample_equal_chords(pts)
        L = (len(G) - 1) * h
        chart = Chart(Reduced(((G - G.mean(axis=0)) / L) @ np.array([1.0, 1j]), "free"))
        best = math.inf
        for _ in range(count):
            k = float(np.exp(rng.uniform(math.log(0.1), math.log(6.0))))
            shape = np.array([rng.uniform(-8, 8) / (len(G) - 1), rng.uniform(-6, 6), k])
            out = fit_module._run(chart, chart.x_of(shape), 400)
            if out is not None and out.f < best:
                best = out.f
        r4 = math.sqrt(2.0 * best / (len(G) - 1))  # unit frame: F = ℒ/(N−1), L = 1
        print("| %d | %s | %.6g | %.6g | %+.1e |" % (i, name, r.R4, r4, (r4 - r.R4) / r.R4),
              flush=True)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--links", type=int, default=None, help="N (default: --samples)")
    ap.add_argument("--recovery", action="store_true", help="the exact-recovery table")
    ap.add_argument("--multistart", type=int, default=0, metavar="M",
                    help="compare the free fit with the best of M random starts")
    args = ap.parse_args(argv)
    if args.recovery:
        return recovery()
    if args.multistart:
        return multistart(args.samples, args.multistart)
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
