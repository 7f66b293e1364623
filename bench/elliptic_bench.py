"""Cost of one model evaluation and of the elliptic core, against SciPy in the same run.

Run:  /usr/bin/python3 bench/elliptic_bench.py [n_points ...]   (default 200 1000 10000)

Prints, for several moduli k (0, below 1, near 1, above 1) and each n, the
median CPU time in microseconds of one call (repeated medians of batches; the
machine may be shared, so compare the columns of one run), with
t = linspace(0, 1, n) and s = s0 + ℓt = -6 + 12t (several periods for most k):
  model      Elastica(k, s0, ℓ, S, φ, x0, y0) built afresh, then .points(t):
             one model evaluation as a fit does it
  evaluate   elliptic.evaluate(s, k): sn, cn, dn, E and the period count
  eval+dk    elliptic.evaluate(s, k, want_dk=True): also the four ∂/∂k
  jacobian   Elastica(...).jacobian(t), the (n, 2, 7) array, new curve each call
  frame      points, velocity and curvature of one new curve
             (.points, .velocity, .curvature in turn, one Jacobi evaluation)
  scipy      scipy.special.ellipj(s, k²) followed by ellipeinc(am, k²), the
             values evaluate() returns (k < 1 only, and known to be inaccurate
             near m = 1 — see NOTES.md)
  ratio      evaluate / scipy and model / scipy
The moduli are fixed for a whole timing batch, as in a fit, which evaluates
the same k for points, Jacobian and constraints; the last column times the
model evaluation with a new k at every call (the per-k setup included).

With ``--accuracy`` it prints instead the largest errors near k = 1 against
mpmath (25 digits): sn, cn, dn, E on 200 arguments out to 50 periods, and
∂ζ/∂k (relative to max(1, |∂ζ/∂k|)) at 6 arguments in [-5, 5].
"""

import itertools
import os
import statistics
import sys
import time

import numpy as np
import scipy.special as sps

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from freecad_elastica.engine.continuous import elliptic  # noqa: E402
from freecad_elastica.engine.continuous.elastica import Elastica, basic_zeta_partials  # noqa: E402

KS = (0.0, 0.3, 0.7, 0.95, 0.999, 1.0, 1.001, 1.05, 1.5, 3.0, 10.0)


def median_us(func, n):
    """Median CPU µs per call over 9 batches of 200 calls (fewer for large n)."""
    number = max(4, int(4e4 / max(n, 200)))
    times = []
    for _ in range(9):
        start = time.process_time()     # CPU time: less sensitive to other jobs
        for _ in range(number):
            func()
        times.append(time.process_time() - start)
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


def frame(k, t):
    curve = Elastica(k, -6.0, 12.0, 1.3, 0.3, 0.5, -0.2)
    return curve.points(t), curve.velocity(t), curve.curvature(t)


def main():
    if "--accuracy" in sys.argv:
        accuracy()
        return
    sizes = [int(a) for a in sys.argv[1:]] or [200, 1000, 10000]
    head = "%6s %-7s %8s %8s %8s %8s %8s %8s %7s %7s %9s" % (
        "n", "k", "model", "evaluate", "eval+dk", "jacobian", "frame", "scipy",
        "ev/sp", "mod/sp", "model*")
    print("median µs of CPU time per call   (* a new k at every call)")
    print(head)
    print("-" * len(head))
    for n in sizes:
        t = np.linspace(0.0, 1.0, n)
        s = -6.0 + 12.0 * t
        totals = np.zeros(6)
        for k in KS:
            model = median_us(lambda: Elastica(k, -6.0, 12.0, 1.3, 0.3, 0.5, -0.2).points(t), n)
            ev = median_us(lambda: elliptic.evaluate(s, k), n)
            ev_dk = median_us(lambda: elliptic.evaluate(s, k, True), n)
            jac = median_us(lambda: Elastica(k, -6.0, 12.0, 1.3, 0.3, 0.5, -0.2).jacobian(t), n)
            frm = median_us(lambda: frame(k, t), n)
            base = median_us(lambda: scipy_values(s, k), n) if k < 1 else float("nan")
            # a new k (k + i·1e-13) at every call: no per-k setup is reused
            ks = (k + 1e-13 * i for i in itertools.count(1))
            fresh = median_us(lambda: Elastica(next(ks), -6.0, 12.0, 1.3, 0.3, 0.5,
                                               -0.2).points(t), n)
            totals += (model, ev, ev_dk, jac, frm, fresh)
            print("%6d %-7.5g %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %7.2f %7.2f %9.1f"
                  % (n, k, model, ev, ev_dk, jac, frm, base, ev / base, model / base, fresh))
        totals /= len(KS)
        print("%6d %-7s %8.1f %8.1f %8.1f %8.1f %8.1f %8s %7s %7s %9.1f"
              % ((n, "mean") + tuple(totals[:5]) + ("", "", "", totals[5])))


if __name__ == "__main__":
    main()
