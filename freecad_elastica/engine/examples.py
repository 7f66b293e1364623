"""Built-in example curves: the twelve cubic Béziers used by tests, benchmarks and the demo.

Brander et al. test their method on a dozen cubic Béziers (their Fig. 7 and
Table 1) whose control points are not printed.  We use our own twelve,
chosen to cover the same ground: C-shapes, S-shapes, two inflections,
nearly straight and nearly circular curves.  Samples are taken uniformly in
the Bézier parameter, so they are *not* uniform in arc length, as real
input is not.
"""

import numpy as np

#: name -> 4 control points (mm).  Keep the order: tables refer to the index.
BEZIERS = {
    "C-shallow": [(0, 0), (30, 40), (70, 40), (100, 0)],
    "C-deep": [(0, 0), (-10, 80), (110, 80), (100, 0)],
    "C-asymmetric": [(0, 0), (10, 60), (80, 70), (100, 20)],
    "S-symmetric": [(0, 0), (60, 60), (40, -60), (100, 0)],
    "S-asymmetric": [(0, 0), (50, 70), (60, -20), (100, 10)],
    "S-steep": [(0, 0), (100, 40), (0, 60), (100, 100)],
    "two-inflections": [(0, 0), (80, 60), (20, 60), (100, 0)],
    "loop-free-hook": [(0, 0), (120, 0), (100, 60), (60, 50)],
    "nearly-straight": [(0, 0), (33, 1.0), (67, -0.5), (100, 0.3)],
    "nearly-straight-arc": [(0, 0), (33, 3), (67, 3), (100, 0)],
    "nearly-circular": [(0, 0), (0, 55.2285), (44.7715, 100), (100, 100)],
    "spiral-like": [(0, 0), (60, 0), (90, 20), (95, 60)],
}


def bezier(control, t):
    """Points of the cubic Bézier with 4 ``control`` points at parameters ``t``."""
    p = np.asarray(control, dtype=float)
    t = np.asarray(t, dtype=float)[:, None]
    u = 1.0 - t
    return (u ** 3 * p[0] + 3 * u ** 2 * t * p[1]
            + 3 * u * t ** 2 * p[2] + t ** 3 * p[3])


def bezier_points(name_or_control, n=200):
    """``n`` samples, uniform in the Bézier parameter, of a named or given Bézier."""
    control = BEZIERS[name_or_control] if isinstance(name_or_control, str) else name_or_control
    return bezier(control, np.linspace(0.0, 1.0, int(n)))


def example_names():
    """The twelve example names, in table order."""
    return list(BEZIERS)
