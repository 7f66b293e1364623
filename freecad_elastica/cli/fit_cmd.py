"""``python -m freecad_elastica fit FILE``: fit one elastica, a discrete one, or a piecewise chain."""

from .output import check_plot_path, strict_json
from .point_files import read_points


def add_parser(subparsers):
    p = subparsers.add_parser(
        "fit", help="fit an elastica to the points in FILE",
        description="Fit the elastica closest to the points of FILE (CSV: x,y a line; "
                    'JSON: {"points": [[x, y], ...]}).')
    p.add_argument("file", help="CSV or JSON file of ordered points")
    p.add_argument("--fix-endpoints", action="store_true",
                   help="the elastica passes through the first and last point")
    p.add_argument("--fix-tangents", action="store_true",
                   help="the elastica's end tangents match the input's")
    p.add_argument("--json", metavar="OUT", help="write parameters, residuals, iterations "
                   "and fitted samples as JSON")
    p.add_argument("--plot", metavar="PNG", help="plot input, initial guess and fit "
                   "(paper's Fig. 7) and curvature against arc length")
    p.add_argument("--discrete", action="store_true",
                   help="fit a discrete elastica (Graiff Zurita & Kajiwara) instead")
    p.add_argument("--links", type=int, metavar="N",
                   help="with --discrete: number of points of the equal-link polyline")
    p.add_argument("--piecewise", type=float, metavar="TOL",
                   help="fit a chain of elastica, each within TOL of the input (§5)")
    p.add_argument("--continuity", choices=("G0", "G1", "G2"), default="G1",
                   help="with --piecewise: smoothness at the joins (default G1)")
    p.add_argument("--table-csv", metavar="CSV", help="with --piecewise: segment table as CSV")
    p.add_argument("--table-json", metavar="JSON", help="with --piecewise: segment table as JSON")
    p.set_defaults(func=run)
    return p


def _summary(result):
    el = result.elastica
    lines = ["model: %s" % result.model]
    if hasattr(el, "to_dict"):
        lines.append("parameters: " + ", ".join(
            "%s=%.10g" % (k, v) for k, v in el.to_dict().items() if isinstance(v, float)))
    lines.append("R1..R4 of the start: " + ", ".join(
        "%s=%.3g" % (k, v) for k, v in sorted(result.residuals.items())))
    lines.append("R4 = %.4g   max distance = %.4g   length = %.6g"
                 % (result.R4, result.max_distance, result.length))
    lines.append("iterations = %d   evaluations = %d   converged = %s (%s)"
                 % (result.iterations, result.evaluations, result.converged, result.message))
    if result.constraint_residuals:
        lines.append("constraint residuals: " + ", ".join(
            "%s=%.2e" % kv for kv in result.constraint_residuals.items()))
    return "\n".join(lines)


def _write(path, text):
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(text)
    print("wrote %s" % path)


def run(args):
    from ..engine import fit

    check_plot_path(args.plot)
    points = read_points(args.file)
    if args.piecewise is not None:
        return _run_piecewise(args, points)
    if args.discrete:
        from ..engine import fit_discrete
        result = fit_discrete(points, args.links, fix_endpoints=args.fix_endpoints,
                              fix_tangents=args.fix_tangents)
    else:
        result = fit(points, fix_endpoints=args.fix_endpoints, fix_tangents=args.fix_tangents)
    print(_summary(result))
    if args.json:
        _write(args.json, strict_json(result.to_dict(), indent=1))
    if args.plot:
        from .plotting import plot_fit
        plot_fit(args.plot, points, result)
        print("wrote %s" % args.plot)
    return 0 if result.converged else 1


def _run_piecewise(args, points):
    from ..engine import fit_piecewise

    model = "discrete" if args.discrete else "continuous"
    result = fit_piecewise(points, args.piecewise, continuity=args.continuity, model=model)
    print("%d pieces, max distance %.4g (tolerance %.4g), converged = %s: %s"
          % (len(result.segments), result.max_distance, args.piecewise, result.converged,
             result.message))
    print(result.table.to_csv())
    for path, text in ((args.table_csv, result.table.to_csv), (args.table_json, result.table.to_json),
                       (args.json, lambda: strict_json(result.to_dict(), indent=1))):
        if path:
            _write(path, text())
    if args.plot:
        from .plotting import plot_piecewise
        plot_piecewise(args.plot, points, result)
        print("wrote %s" % args.plot)
    return 0 if result.converged else 1
