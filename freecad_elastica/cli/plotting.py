"""Plots for the CLI (matplotlib, imported only when a plot is asked for).

The fit plot follows the paper's Fig. 7: the input (solid), the initial
guess (dashed) and the fitted elastica (solid), equal axes; beside it the
curvature against arc length of the fit, with the input's estimated
curvature for comparison.
"""

import numpy as np

from ..engine.errors import ElasticaError


def _pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ElasticaError("--plot needs matplotlib (apt-get install python3-matplotlib "
                            "or pip install matplotlib)") from None
    return plt


def _curve_polyline(curve, n=400):
    if hasattr(curve, "points") and callable(curve.points):
        try:
            return np.asarray(curve.points(np.linspace(0.0, 1.0, n)))
        except TypeError:
            return np.asarray(curve.points())
    return None


def plot_fit(path, points, result, *, title=None):
    """Write the Fig. 7-style plot of one fit to ``path`` (PNG)."""
    from ..engine.sampled_geometry import estimate_geometry

    plt = _pyplot()
    pts = np.asarray(points, dtype=float)
    fig, (ax, axk) = plt.subplots(1, 2, figsize=(11, 4.5), gridspec_kw={"width_ratios": [1.2, 1]})
    ax.plot(pts[:, 0], pts[:, 1], "-", color="tab:blue", lw=2.2, label="input")
    if result.start is not None and result.model == "continuous":
        start = _curve_polyline(result.start)
        if start is not None:
            ax.plot(start[:, 0], start[:, 1], "--", color="tab:red", lw=1.4, label="initial guess")
    fitted = np.asarray(result.points) if result.model != "continuous" else _curve_polyline(result.elastica)
    style = ".-" if result.model == "discrete" else "-"
    ax.plot(fitted[:, 0], fitted[:, 1], style, color="tab:green", lw=1.4, ms=3,
            label="fitted %s elastica" % result.model)
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title or "R4 = %.3g, max distance = %.3g" % (result.R4, result.max_distance),
                 fontsize=10)
    geom = estimate_geometry(pts)
    axk.plot(geom.s, geom.curvature, color="tab:blue", lw=1.5, label="input (estimated)")
    if result.model == "continuous":
        t = np.linspace(0.0, 1.0, 400)
        axk.plot(t * result.elastica.length, result.elastica.curvature(t), color="tab:green",
                 lw=1.2, label="fit (2.4)")
    else:
        # discrete: turn at each interior vertex over the link length
        fp = np.asarray(result.points)
        d = np.diff(fp, axis=0)
        h = np.hypot(*d.T)
        turn = np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))
        s = np.concatenate([[0.0], np.cumsum(h)])
        axk.plot(s[1:-1], turn / h[:-1], ".", color="tab:green", ms=3,
                 label="fit (turn / link length)")
    axk.axhline(0.0, color="0.6", lw=0.8)
    axk.set_xlabel("arc length")
    axk.set_ylabel("curvature")
    axk.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_piecewise(path, points, result):
    """Input and the chain of fitted pieces (alternating colours), joins marked."""
    plt = _pyplot()
    pts = np.asarray(points, dtype=float)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(pts[:, 0], pts[:, 1], "-", color="0.6", lw=3, label="input")
    colours = ("tab:green", "tab:purple")
    for i, seg in enumerate(result.segments):
        poly = np.asarray(seg.points) if seg.model == "discrete" else _curve_polyline(seg.elastica)
        ax.plot(poly[:, 0], poly[:, 1], "-", color=colours[i % 2], lw=1.5)
        ax.plot(*poly[0], "k|", ms=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("%d pieces, max distance %.3g" % (len(result.segments), result.max_distance),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
