"""Entry point of ``python -m freecad_elastica``.

Subcommands: ``fit FILE`` (continuous, ``--discrete`` or ``--piecewise TOL``),
``demo`` (a built-in Bézier, fitted and plotted), ``design`` (a batten
between end conditions).  Exit codes: 0 success, 1 the fit did not
converge (outputs are still written), 2 bad input or usage.
"""

import argparse
import sys

from ..engine.errors import ElasticaError
from . import demo_cmd, design_cmd, fit_cmd


def build_parser():
    parser = argparse.ArgumentParser(
        prog="python -m freecad_elastica",
        description="Fair planar curves by Euler elastica (Elastica Workbench engine).")
    sub = parser.add_subparsers(dest="command", metavar="{fit,demo,design}")
    sub.required = True
    fit_cmd.add_parser(sub)
    demo_cmd.add_parser(sub)
    design_cmd.add_parser(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ElasticaError as exc:
        print("error: %s" % exc, file=sys.stderr)
        return 2
    except OSError as exc:
        print("error: %s" % exc, file=sys.stderr)
        return 2
