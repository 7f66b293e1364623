"""Continuum limit of the discrete elastica: distance to one exact continuous elastica against N.

    /usr/bin/python3 bench/discrete_continuum.py [--quick]

One continuous elastica (Brander et al.'s seven parameters, :class:`Elastica`) is sampled
finely.  For growing N we report

* ``direct``: the discrete elastica with the *same* parameters (q = s0, z = 1/S, φ, k,
  h = L/(N−1), γ₀ the start), its largest vertex distance to the curve;
* ``fit``: ``fit_discrete`` on the fine sample with N vertices, its R4 and its largest
  vertex distance to the curve (distance to the fine polyline, which is within 1e-9·L of
  the curve);

each with the observed order log(d(N₁)/d(N₂)) / log((N₂−1)/(N₁−1)) between rows, and the
fit's parameter errors in k and in z against 1/S.  Both
should approach 2: θₙ samples the continuous tangent angle at the vertices, and the link
angle ψₙ = (θₙ + θₙ₊₁)/2 misses the chord's by O(h²).
"""

import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from freecad_elastica.engine import DiscreteElastica, Elastica, fit_discrete  # noqa: E402

#: the exact curve: an inflectional elastica with a loop-free S, length about 100
CURVE = dict(k=0.8, s0=-0.6, ell=2.8, S=30.0, phi=0.3, x0=5.0, y0=-2.0)
FINE = 20001


def distance_to_polyline(points, poly):
    """Largest distance from each of ``points`` to the polyline ``poly`` (vectorized by chunks)."""
    a, d = poly[:-1], np.diff(poly, axis=0)
    dd = np.einsum("ij,ij->i", d, d)
    worst = 0.0
    for p in points:
        t = np.clip(np.einsum("ij,ij->i", p - a, d) / dd, 0.0, 1.0)
        worst = max(worst, float(np.min(np.hypot(*(a + t[:, None] * d - p).T))))
    return worst


def direct_discrete(curve, n):
    """The discrete elastica that shares the continuous one's parameters (see module doc)."""
    L = curve.length
    sign = 1.0 if curve.ell > 0 else -1.0
    start = curve.points(np.array([0.0]))[0]
    phi = curve.phi + (0.0 if sign > 0 else math.pi)
    return DiscreteElastica(start[0], start[1], L / (n - 1), phi, sign / curve.S, curve.s0,
                            curve.k)


def order(d1, d2, n1, n2):
    return math.log(d1 / d2) / math.log((n2 - 1) / (n1 - 1))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N up to 81 only")
    args = ap.parse_args(argv)
    curve = Elastica(**CURVE)
    L = curve.length
    fine = curve.points(np.linspace(0.0, 1.0, FINE))
    ns = [11, 21, 41, 81] if args.quick else [11, 21, 41, 81, 161, 321]
    rows = []
    for n in ns:
        t0 = time.time()
        direct = direct_discrete(curve, n).points(n)
        d_direct = distance_to_polyline(direct, fine)
        r = fit_discrete(fine, n)
        d_fit = distance_to_polyline(r.points, fine)
        dk = abs(r.elastica.k - curve.k)
        dz = abs(abs(r.elastica.z) * curve.S - 1.0)
        rows.append((n, d_direct, d_fit, r.R4, r.converged, time.time() - t0, dk, dz))
    print("Continuum limit: %s, L = %.6g" % (", ".join("%s=%g" % kv for kv in CURVE.items()), L))
    print()
    print("| N | direct: max dist / L | order | fit: max dist / L | order | fit R4 "
          "| fit \\|k − k₀\\| | fit \\|z·S − 1\\| | converged | s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    prev = None
    for row in rows:
        n, dd, df, r4, conv, sec, dk, dz = row
        o1 = o2 = ""
        if prev is not None:
            o1 = "%.2f" % order(prev[1], dd, prev[0], n)
            o2 = "%.2f" % order(prev[2], df, prev[0], n)
        print("| %d | %.3e | %s | %.3e | %s | %.2e | %.1e | %.1e | %s | %.1f |"
              % (n, dd / L, o1, df / L, o2, r4, dk, dz, "yes" if conv else "NO", sec))
        prev = row
    return 0


if __name__ == "__main__":
    sys.exit(main())
