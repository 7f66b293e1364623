"""Speed of the elliptic core and the basic elastica, against scipy.special.ellipj.

Run:  /usr/bin/python3 bench/elliptic_bench.py [n_points]

Prints, for several moduli k, the median CPU time in microseconds of one call on
n points (default 1000) of s in [-4, 4]:
  ellipj     scipy.special.ellipj(s, k²) (baseline; k <= 1 only, and known to
             be inaccurate near m = 1 — see NOTES.md)
  jacobi     elliptic.jacobi(s, k)
  zeta       elastica.basic_zeta(s, k)
  partials   elastica.basic_zeta_partials(s, k)  (ζ, ∂ζ/∂s, ∂ζ/∂k)
  jacobian   Elastica(...).jacobian(t), the (n, 2, 7) array
and the ratio partials / ellipj.
"""

import os
import statistics
import sys
import time
import timeit

import numpy as np
import scipy.special as sps

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from freecad_elastica.engine import elliptic  # noqa: E402
from freecad_elastica.engine.elastica import Elastica, basic_zeta, basic_zeta_partials  # noqa: E402


def median_us(func, number=200, repeat=7):
    # CPU time of this process: less sensitive than wall time to other jobs
    times = timeit.repeat(func, number=number, repeat=repeat, timer=time.process_time)
    return 1e6 * statistics.median(times) / number


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    s = np.linspace(-4.0, 4.0, n)
    t = np.linspace(0.0, 1.0, n)
    ks = [0.0, 0.3, 0.7, 0.9089, 0.99, 1 - 1e-9, 1.0, 1 + 1e-9, 1.2, 1.5, 3.0, 20.0]
    head = "%-12s %9s %9s %9s %9s %9s %8s" % ("k", "ellipj", "jacobi", "zeta", "partials",
                                             "jacobian", "ratio")
    print("n = %d points, median µs per call" % n)
    print(head)
    print("-" * len(head))
    for k in ks:
        base = median_us(lambda: sps.ellipj(s, k * k)) if k <= 1 else float("nan")
        jac = median_us(lambda: elliptic.jacobi(s, k))
        zeta = median_us(lambda: basic_zeta(s, k))
        part = median_us(lambda: basic_zeta_partials(s, k))
        e = Elastica(k, -2.0, 4.0, 1.0, 0.3, 0.0, 0.0)
        full = median_us(lambda: e.jacobian(t))
        ratio = part / base if k <= 1 else float("nan")
        print("%-12.10g %9.1f %9.1f %9.1f %9.1f %9.1f %8.2f" % (k, base, jac, zeta, part, full, ratio))


if __name__ == "__main__":
    main()
