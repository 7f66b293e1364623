"""Where a warm refit's time goes, by part, in model evaluations (issue 11).

The 23 warm refits of ``fit_bench.py --table warm`` (12 Béziers at 200 samples, the third
control point moved by 0.002·L; free and ends+tangents, nearly-circular with ends+tangents
left out: its polish makes it an outlier of ~850), each repeated 5 times; every part's CPU
time (``time.process_time``) is summed and divided by the model evaluation (a fresh
``Elastica`` and ``.points`` at 200 samples) timed after each curve, so load changes both
alike.  Parts: the outlier pre-screen (``robust.suspects``), the rule on the fit
(``robust.rule``), the noisy-end handling, the problem set-up (``fit._warm_problem``), the
local solve (``fit._warm``) and the scoring of the result (``fit._choose``); the total is
the whole public ``fit`` call.

    /usr/bin/python3 bench/fit_parts.py
"""

import collections
import functools
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from freecad_elastica.engine import Elastica, fit  # noqa: E402
import freecad_elastica.engine.continuous.fit as fit_module  # noqa: E402
import freecad_elastica.engine.robust as robust  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier, bezier_points  # noqa: E402

MODES = {"free": {}, "ends+tangents": {"fix_endpoints": True, "fix_tangents": True}}
REPEAT = 5


def _timed(module, name, acc):
    func = getattr(module, name)

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        t0 = time.process_time()
        try:
            return func(*args, **kwargs)
        finally:
            acc[name] += time.process_time() - t0
    setattr(module, name, wrapper)


def unit(n=200, reps=100):
    p = np.array([0.8, 0.3, 1.5, 1.0, 0.2, 0.0, 0.0])
    t = np.linspace(0.0, 1.0, n)
    times = []
    for _ in range(reps):
        p[0] *= 1.0 + 1e-9                   # no per-k constant reused
        t0 = time.process_time()
        Elastica(*p).points(t)
        times.append(time.process_time() - t0)
    return float(np.median(times))


def main():
    acc = collections.Counter()
    for name in ("_warm", "_warm_problem", "_choose"):
        _timed(fit_module, name, acc)
    for name in ("suspects", "rule", "with_noisy_ends", "noisy_tangents"):
        _timed(robust, name, acc)
    total, units, cases = 0.0, 0.0, 0
    for mode, kw in MODES.items():
        for name in BEZIERS:
            if name == "nearly-circular" and mode != "free":
                continue
            cold = fit(bezier_points(name, 200), **kw)
            control = np.array(BEZIERS[name], dtype=float)
            control[2] += 0.002 * cold.length * np.array([0.6, 0.8])
            pts = bezier(control, np.linspace(0.0, 1.0, 200))
            t0 = time.process_time()
            for _ in range(REPEAT):
                fit(pts, start=cold.elastica, **kw)
            total += time.process_time() - t0
            units += unit() * REPEAT
            cases += 1
    per = units  # the model evaluation's CPU seconds, summed like the refits
    print("%d warm refits x %d: %.1f model evaluations per refit (whole fit call)\n"
          % (cases, REPEAT, total / per))
    print("| part | model evaluations per refit |")
    print("|---|---|")
    for name, seconds in sorted(acc.items(), key=lambda kv: -kv[1]):
        print("| %s | %.1f |" % (name, seconds / per))


if __name__ == "__main__":
    main()
