"""Benchmark of the continuous fit on the twelve Béziers (issue 2).

For each Bézier and sample count (200, 1000): median wall time of ``fit``
(free ends), its iterations, evaluations and R4, and as the baseline the
same §4 objective solved by ``scipy.optimize.least_squares`` (7 parameters,
analytic Jacobian, trust-region reflective) from the same start (the
affine initializer's), in the same process.  Times are medians of
``--repeat`` runs.

    /usr/bin/python3 bench/fit_bench.py [--repeat 3] [--samples 200 1000]
"""

import argparse
import os
import sys
import time

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from freecad_elastica.engine import Elastica, fit, initial_guess  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier_points  # noqa: E402
from freecad_elastica.engine.objective import Sample, elastica_objective, r4  # noqa: E402


def baseline(pts, start):
    """§4's F with the samples at fixed arc-length fractions, by least_squares."""
    sample = Sample.from_points(pts)
    sw = np.sqrt(sample.weights)

    def resid(p):
        try:
            el = Elastica(*p)
        except ValueError:
            return np.full(2 * len(pts), 1e6)
        return ((el.points(sample.tau) - pts) * sw[:, None]).ravel()

    def jac(p):
        try:
            el = Elastica(*p)
        except ValueError:
            return np.zeros((2 * len(pts), 7))
        return (el.jacobian(sample.tau) * sw[:, None, None]).reshape(-1, 7)

    out = least_squares(resid, start.params, jac=jac, method="trf", x_scale="jac",
                        xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    el = Elastica(*out.x)
    return r4(elastica_objective(el, sample), sample.length), out.nfev


def timed(func, repeat):
    times, value = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = func()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), value


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--samples", type=int, nargs="+", default=[200, 1000])
    args = ap.parse_args()
    print("| # | Bézier | n | fit time (s) | iters | evals | R4 fit | least_squares time (s) | "
          "nfev | R4 least_squares | time ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    ratios = []
    for n in args.samples:
        for i, name in enumerate(BEZIERS, start=1):
            pts = bezier_points(name, n)
            t_fit, res = timed(lambda: fit(pts), args.repeat)
            start = initial_guess(pts).elastica
            if start.kind != "elastica":
                start = res.elastica
            t_ls, (r4_ls, nfev) = timed(lambda: baseline(pts, start), args.repeat)
            ratios.append(t_fit / t_ls)
            print("| %d | %s | %d | %.3f | %d | %d | %.3g | %.3f | %d | %.3g | %.2f |"
                  % (i, name, n, t_fit, res.iterations, res.evaluations, res.R4, t_ls, nfev,
                     r4_ls, t_fit / t_ls))
    print("\nmedian time ratio fit / least_squares: %.2f" % np.median(ratios))


if __name__ == "__main__":
    main()
