"""Speed of the elliptic core and the basic elastica, against SciPy in the same run.

Run:  /usr/bin/python3 bench/elliptic_bench.py [n_points ...]   (default 200 1000)

Prints, for several moduli k (below 1, near 1, above 1) and each n, the median
CPU time in microseconds of one call on n points of s in [-4, 4]:
  scipy      scipy.special.ellipj(s, k²) followed by ellipeinc(am, k²), the
             values evaluate() returns (baseline; k < 1 only, and known to be
             inaccurate near m = 1 — see NOTES.md)
  evaluate   elliptic.evaluate(s, k): sn, cn, dn, E and the period count
  eval+dk    elliptic.evaluate(s, k, want_dk=True): also the four ∂/∂k
  ratio      evaluate / scipy
  partials   elastica.basic_zeta_partials(s, k)  (ζ, ∂ζ/∂s, ∂ζ/∂k)
  jacobian   Elastica(...).jacobian(t), the (n, 2, 7) array, new curve each call

With ``--accuracy`` it prints instead the largest errors near k = 1 against
mpmath (25 digits): sn, cn, dn, E on 200 arguments out to 50 periods, and
∂ζ/∂k (relative to max(1, |∂ζ/∂k|)) at 6 arguments in [-5, 5].
"""

import os
import statistics
import sys
import time
import timeit

import numpy as np
import scipy.special as sps

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from freecad_elastica.engine.continuous import elliptic  # noqa: E402
from freecad_elastica.engine.continuous.elastica import Elastica, basic_zeta_partials  # noqa: E402


def median_us(func, number=200, repeat=7):
    # CPU time of this process: less sensitive than wall time to other jobs
    times = timeit.repeat(func, number=number, repeat=repeat, timer=time.process_time)
    return 1e6 * statistics.median(times) / number


def accuracy():
    import mpmath as mp
    mp.mp.dps = 25
    print("max |error|: sn, cn, dn for |u| <= 4K; 'far' = worst of the three out to 50")
    print("periods (|u| up to ~3000, where one ulp of u is 4.5e-13); E for |u| < 8")
    print("%-16s %9s %9s %9s %9s %9s %11s" % ("k", "sn", "cn", "dn", "far", "E", "dzeta/dk"))
    for k in (1 - 1e-6, 1 - 1e-8, 1 - 1e-10, 1 - 1e-12, 1.0, 1 + 1e-12, 1 + 1e-10,
              1 + 1e-8, 1 + 1e-6):
        m = mp.mpf(k) ** 2
        period = 30.0 if k == 1.0 else float(elliptic.quarter_period(k)) * 4
        u = np.concatenate([np.linspace(-period, period, 150),
                            np.random.default_rng(1).uniform(-50 * period, 50 * period, 50)])
        ev = elliptic.evaluate(u, k)
        errs, far = [], 0.0
        for name, got in (("sn", ev.sn), ("cn", ev.cn), ("dn", ev.dn)):
            ref = np.array([float(mp.re(mp.ellipfun(name, x, m=m))) for x in u])
            errs.append(np.max(np.abs(got - ref)[:150]))
            far = max(far, np.max(np.abs(got - ref)[150:]))
        errs.append(far)
        ue = u[np.abs(u) < 8][::6]
        ref_e = np.array([float(mp.re(mp.quad(lambda v: mp.ellipfun("dn", v, m=m) ** 2,
                                              mp.linspace(0, x, 4)))) for x in ue])
        errs.append(np.max(np.abs(elliptic.ellip_e(ue, k) - ref_e)))
        s = np.linspace(-5, 5, 6)
        zk = basic_zeta_partials(s, k)[2]

        def zeta_y(kk, x):
            return 2 * kk * (1 - mp.ellipfun("cn", x, m=kk * kk))

        ref_y = np.array([float(mp.re(mp.diff(lambda kk: zeta_y(kk, mp.mpf(x)), mp.mpf(k))))
                          for x in s])
        errs.append(np.max(np.abs(zk[:, 1] - ref_y) / np.maximum(1, np.abs(ref_y))))
        print("%-16.13g %9.1e %9.1e %9.1e %9.1e %9.1e %11.1e" % ((k,) + tuple(errs)))


def scipy_values(s, k):
    """sn, cn, dn (ellipj) and E(u) = E(am u | m) (ellipeinc), as SciPy gives them."""
    m = k * k
    sn, cn, dn, am = sps.ellipj(s, m)
    return sn, cn, dn, sps.ellipeinc(am, m)


def main():
    if "--accuracy" in sys.argv:
        accuracy()
        return
    sizes = [int(a) for a in sys.argv[1:]] or [200, 1000]
    ks = [0.0, 0.3, 0.7, 0.75, 0.9089, 0.99, 1 - 1e-9, 1.0, 1 + 1e-9, 1.05, 1.2, 1.5, 3.0, 20.0]
    head = "%6s %-12s %9s %9s %9s %7s %9s %9s" % ("n", "k", "scipy", "evaluate", "eval+dk",
                                                 "ratio", "partials", "jacobian")
    print("median µs of CPU time per call")
    print(head)
    print("-" * len(head))
    for n in sizes:
        s = np.linspace(-4.0, 4.0, n)
        t = np.linspace(0.0, 1.0, n)
        for k in ks:
            base = median_us(lambda: scipy_values(s, k)) if k < 1 else float("nan")
            ev = median_us(lambda: elliptic.evaluate(s, k))
            ev_dk = median_us(lambda: elliptic.evaluate(s, k, True))
            part = median_us(lambda: basic_zeta_partials(s, k))
            # a new curve per call: an Elastica reuses its last Jacobi evaluation
            full = median_us(lambda: Elastica(k, -2.0, 4.0, 1.0, 0.3, 0.0, 0.0).jacobian(t))
            ratio = ev / base if k < 1 else float("nan")
            print("%6d %-12.10g %9.1f %9.1f %9.1f %7.2f %9.1f %9.1f"
                  % (n, k, base, ev, ev_dk, ratio, part, full))


if __name__ == "__main__":
    main()
