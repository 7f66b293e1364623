"""``python -m freecad_elastica design``: a discrete elastica between end conditions.

Example (Fig. 13 of Bruckstein, Holt & Netravali 2001, one curve)::

    python -m freecad_elastica design --start 0 0 --start-angle 135 \\
        --end 21 0 --end-angle -45 -N 32 --kind turn_limited --K 0.4 --m 100 \\
        --beta 1 --json out.json --plot out.png

Angles are in degrees unless ``--radians``.  The JSON holds kind, parameters,
points, angles (radians), link_length, energy, multipliers, converged,
message and residual_norm.  Exit code 0: converged; 1: no solution found
(the JSON is still written, with converged = false); 2: bad input.
"""

import math
import sys

from ..engine.design import KINDS, design
from ..engine.errors import ElasticaError
from .output import check_plot_path, strict_json


def add_parser(subparsers):
    """Register the ``design`` subcommand on an argparse subparsers object."""
    p = subparsers.add_parser(
        "design", help="design a discrete elastica (batten) between end conditions",
        description="Polyline of N + 1 equal links from START to END minimising the "
                    "energy of Bruckstein, Holt & Netravali (2001) for the chosen kind.")
    p.add_argument("--start", nargs=2, type=float, default=(0.0, 0.0), metavar=("X", "Y"),
                   help="start point P0 (default 0 0)")
    p.add_argument("--end", nargs=2, type=float, required=True, metavar=("X", "Y"),
                   help="end point P_{N+1}")
    p.add_argument("--start-angle", type=float, required=True,
                   help="direction of the first link, Psi_0 (degrees unless --radians)")
    p.add_argument("--end-angle", type=float, required=True,
                   help="direction of the last link, Psi_N (not reduced mod 360: "
                        "end - start angle is the total turn)")
    p.add_argument("--radians", action="store_true", help="angles are in radians, not degrees")
    p.add_argument("-N", type=int, default=32, help="interior joints; N + 1 links (default 32)")
    p.add_argument("--kind", choices=KINDS, default="classical",
                   help="the paper's problem: classical (sec. 2), similarity (3), turn_limited "
                        "(4), similarity_turn_limited (5), min_variation (6.1), "
                        "similarity_min_variation (6.2)")
    p.add_argument("--alpha", type=float, default=1.0, help="bending weight (default 1)")
    p.add_argument("--beta", type=float, default=None, help="default depends on the kind")
    p.add_argument("--K", type=float, default=None,
                   help="curvature limit (turn_limited) or turn limit per joint "
                        "(similarity_turn_limited)")
    p.add_argument("--m", type=int, default=None, help="penalty exponent (default 100)")
    p.add_argument("--end-turns", nargs=2, type=float, default=(0.0, 0.0),
                   metavar=("THETA0", "THETA_N1"),
                   help="minimum-variation kinds: turns theta_0, theta_{N+1} (same unit "
                        "as the angles; default 0 0)")
    p.add_argument("--json", default="-", metavar="FILE",
                   help="write the result as JSON here ('-' = standard output, the default)")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="also draw the design")
    p.set_defaults(func=run)
    return p


def _plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    pts = result.points
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    ax.plot(pts[:, 0], pts[:, 1], "-o", ms=2.5, lw=1.2,
            color="C0" if result.converged else "C3")
    span = max(float((pts.max(axis=0) - pts.min(axis=0)).max()), 1e-12)
    for k, psi in ((0, result.angles[0]), (-1, result.angles[-1])):
        ax.annotate("", xy=pts[k] + 0.08 * span * np.array((math.cos(psi), math.sin(psi))), xytext=pts[k],
                    arrowprops=dict(arrowstyle="->", color="k"))
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.set_title("%s, N=%d, l=%.4g, E=%.5g%s" % (
        result.kind, result.N, result.link_length, result.energy,
        "" if result.converged else " (NOT converged)"), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def run(args):
    """Run the subcommand; returns the exit code."""
    conv = (lambda a: a) if args.radians else math.radians
    try:
        check_plot_path(args.plot)
        result = design(args.start, conv(args.start_angle), args.end, conv(args.end_angle),
                        args.N, kind=args.kind, alpha=args.alpha, beta=args.beta, K=args.K,
                        m=args.m, end_turns=tuple(conv(t) for t in args.end_turns))
    except ElasticaError as exc:
        print("error: %s" % " ".join(str(exc).split()), file=sys.stderr)
        return 2
    out = result.to_dict()
    out["start"], out["end"] = list(args.start), list(args.end)
    text = strict_json(out, indent=1)
    if args.json == "-":
        print(text)
    else:
        with open(args.json, "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
    if args.plot:
        _plot(result, args.plot)
    if not result.converged:
        print("design: %s" % result.message, file=sys.stderr)
        return 1
    return 0
