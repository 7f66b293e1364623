"""``python -m freecad_elastica demo``: fit a built-in Bézier and plot it (Fig. 7 style)."""

from ..engine.examples import BEZIERS, bezier_points


def add_parser(subparsers):
    p = subparsers.add_parser("demo", help="fit a built-in example Bézier and write its plot")
    p.add_argument("--example", choices=list(BEZIERS), default="S-asymmetric",
                   help="which of the twelve built-in Béziers (default S-asymmetric)")
    p.add_argument("--samples", type=int, default=200, help="samples of the Bézier (default 200)")
    p.add_argument("--plot", metavar="PNG", default="demo.png", help="output plot (default demo.png)")
    p.add_argument("--fix-endpoints", action="store_true")
    p.add_argument("--fix-tangents", action="store_true")
    p.set_defaults(func=run)
    return p


def run(args):
    from ..engine import fit
    from .fit_cmd import _summary
    from .plotting import plot_fit

    points = bezier_points(args.example, args.samples)
    result = fit(points, fix_endpoints=args.fix_endpoints, fix_tangents=args.fix_tangents)
    print("example: %s (cubic Bézier, control points %s)" % (args.example, BEZIERS[args.example]))
    print(_summary(result))
    plot_fit(args.plot, points, result, title="%s: R4 = %.3g, max distance = %.3g mm"
             % (args.example, result.R4, result.max_distance))
    print("wrote %s" % args.plot)
    return 0 if result.converged else 1
