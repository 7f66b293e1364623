"""The paper's Table 1 for our twelve Béziers (Brander et al. §4), continuous fit.

Columns: residuals R1–R3 of the affine initializer and R4 of its start
p0; after the fit R4, the gradient norm and iterations with free ends,
then R4 and iterations with fixed endpoints (the paper's p*_opt) and with
fixed endpoints and tangents.  Markdown on stdout.

    /usr/bin/python3 bench/table1.py [--samples 200]
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from freecad_elastica.engine import fit  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier_points  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=200)
    args = ap.parse_args()
    print("| # | Bézier | R1 | R2 | R3 | R4(p0) | R4(p_opt) | ‖∇F‖ | # iter | R4(p*_opt) ends "
          "| # iter* | R4 ends+tangents | # iter | converged |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for i, name in enumerate(BEZIERS, start=1):
        pts = bezier_points(name, args.samples)
        free = fit(pts)
        ends = fit(pts, fix_endpoints=True)
        both = fit(pts, fix_endpoints=True, fix_tangents=True)
        r = free.residuals
        conv = "all" if free.converged and ends.converged and both.converged else "NO"
        print("| %d | %s | %.2g | %.2g | %.2g | %.2g | %.2g | %.1e | %d | %.2g | %d | %.2g | %d | %s |"
              % (i, name, r["R1"], r["R2"], r["R3"], r["R4"], free.R4, free.gradient_norm,
                 free.iterations, ends.R4, ends.iterations, both.R4, both.iterations, conv))


if __name__ == "__main__":
    main()
