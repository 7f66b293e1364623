"""Entry point of ``python -m freecad_elastica``.

Subcommands: ``fit FILE`` (continuous, ``--discrete`` or ``--piecewise TOL``),
``demo`` (a built-in Bézier, fitted and plotted), ``design`` (a batten
between end conditions).  Exit codes: 0 success, 1 the fit did not
converge (outputs are still written), 2 bad input or usage.

Every refusal is one line ``error: …`` on stderr with exit code 2: usage
errors too (argparse's usage block is not printed), and an unexpected
exception is reported the same way as an internal error to report, never as
a traceback.  Floating-point warnings are not printed (the engine judges
non-finite trial values itself).
"""

import argparse
import sys
import warnings

from ..engine.errors import ElasticaError
from . import demo_cmd, design_cmd, fit_cmd


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors as one ``error: …`` line (exit 2)."""

    def error(self, message):
        raise ElasticaError("%s (see %s --help)" % (message.splitlines()[0] if message else
                                                    "bad arguments", self.prog))


def build_parser():
    parser = _Parser(
        prog="python -m freecad_elastica",
        description="Fair planar curves by Euler elastica (Elastica Workbench engine).")
    sub = parser.add_subparsers(dest="command", metavar="{fit,demo,design}",
                                parser_class=_Parser)
    sub.required = True
    fit_cmd.add_parser(sub)
    demo_cmd.add_parser(sub)
    design_cmd.add_parser(sub)
    return parser


def _refuse(message):
    text = " ".join(str(message).split()) or "failed"
    print("error: %s" % text, file=sys.stderr)
    return 2


def main(argv=None):
    import numpy as np

    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            args = build_parser().parse_args(argv)
            return int(args.func(args) or 0)
        except (ElasticaError, OSError) as exc:
            return _refuse(exc)
        except RecursionError:
            return _refuse("input nested too deeply to read")
        except MemoryError:
            return _refuse("out of memory: the input is too large")
        except Exception as exc:  # noqa: BLE001 - one line, never a traceback
            return _refuse("internal error in the command line; please report: %s: %s"
                           % (type(exc).__name__, exc))
