"""Output checks shared by the CLI's subcommands: strict JSON and plot file names."""

import json
import math
import os

from ..engine.errors import ElasticaError

#: plot formats the Agg backend writes (checked before any fitting runs)
PLOT_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff",
                "webp", "pgf", "raw", "rgba")


def _finite(obj):
    """``obj`` with every non-finite float replaced by None (JSON has no inf or NaN).

    An exact arc's k = inf becomes null; its ``kind`` ("arc") says what it is, and
    ``Elastica.from_dict`` reads it back as a CircularArc.
    """
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def strict_json(obj, **kwargs):
    """``json.dumps`` that never writes Infinity or NaN."""
    return json.dumps(_finite(obj), allow_nan=False, **kwargs)


def check_plot_path(path):
    """Refuse a plot file name whose extension matplotlib cannot write (before fitting)."""
    if path is None:
        return
    ext = os.path.splitext(path)[1].lower().lstrip(".")
    if ext not in PLOT_FORMATS:
        raise ElasticaError("--plot %s: the file name must end in one of .%s"
                            % (path, ", .".join(PLOT_FORMATS[:6])))
