"""Redraw the figure families of Bruckstein, Holt & Netravali (2001) with design().

    /usr/bin/python3 docs/make_design_figures.py [outdir]

writes docs/design/fig03.png … fig27.png (Figs. 3, 4, 5, 13–16, 23–25, and
the normalized similarity-invariant families of Figs. 8, 18, 27), each with
the paper's parameters, for the README.  A curve whose design did not
converge is drawn dashed and named in the legend.
"""

import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from freecad_elastica.engine.design import design  # noqa: E402

D = math.radians
SWEEP = list(range(-180, 181, 45))


def _family(kind, common, varied):
    """[(label, DesignResult)] for a list of (label, overrides)."""
    out = []
    for label, over in varied:
        kw = dict(common, **over)
        end = (kw.pop("L"), 0.0)
        r = design((0.0, 0.0), D(kw.pop("psi0")), end, D(kw.pop("psiN")), kw.pop("N"),
                   kind=kind, **kw)
        out.append((label, r))
    return out


FIGURES = {
    "fig03": ("Fig. 3  classical, Ψ₀=135°, L=10, N=32, α=β=1", "classical",
              dict(psi0=135, L=10, N=32, alpha=1, beta=1),
              [("Ψ_N=%d°" % t, dict(psiN=t)) for t in SWEEP]),
    "fig04": ("Fig. 4  classical, Ψ₀=Ψ_N=180°, L=10, N=32", "classical",
              dict(psi0=180, psiN=180, L=10, N=32, alpha=1),
              [("β/α=%g" % b, dict(beta=b)) for b in (0.1, 1, 10)]),
    "fig05": ("Fig. 5  classical, Ψ₀=45°, Ψ_N=−135°, L=6, α=β=1", "classical",
              dict(psi0=45, psiN=-135, L=6, alpha=1, beta=1),
              [("N=%d" % n, dict(N=n)) for n in (8, 16, 32, 64)]),
    "fig13": ("Fig. 13  turn-limited, Ψ₀=135°, L=21, N=32, K=0.4, m=100", "turn_limited",
              dict(psi0=135, L=21, N=32, K=0.4, m=100, alpha=1, beta=1),
              [("Ψ_N=%d°" % t, dict(psiN=t)) for t in SWEEP]),
    "fig14": ("Fig. 14  turn-limited, Ψ₀=90°, Ψ_N=−135°, K=6, L=1, N=24, m=10", "turn_limited",
              dict(psi0=90, psiN=-135, L=1, N=24, K=6, m=10, alpha=1),
              [("β/α=%g" % b, dict(beta=b)) for b in (0.1, 1, 10)]),
    "fig15": ("Fig. 15  turn-limited, Ψ₀=90°, Ψ_N=135°, K=0.4, L=12, m=100", "turn_limited",
              dict(psi0=90, psiN=135, L=12, K=0.4, m=100, alpha=1, beta=1),
              [("N=%d" % n, dict(N=n)) for n in (8, 16, 32, 64)]),
    "fig16": ("Fig. 16  turn-limited, Ψ₀=45°, Ψ_N=−90°, K=0.4, L=15, N=32", "turn_limited",
              dict(psi0=45, psiN=-90, L=15, N=32, K=0.4, alpha=1, beta=1),
              [("m=%d" % m, dict(m=m)) for m in (1, 3, 10, 30, 100)]),
    "fig08": ("Fig. 8  similarity (3), N=32, Ψ₀=135°, normalized x_{N+1}=1", "similarity",
              dict(psi0=135, L=1, N=32),
              [("Ψ_N=%d°" % t, dict(psiN=t)) for t in SWEEP]),
    "fig18": ("Fig. 18  similarity turn-limited, Ψ₀=135°, K=0.4, m=100, N=32, x_{N+1}=1",
              "similarity_turn_limited", dict(psi0=135, L=1, N=32, K=0.4, m=100, alpha=1, beta=1),
              [("Ψ_N=%d°" % t, dict(psiN=t)) for t in SWEEP]),
    "fig23": ("Fig. 23  minimum variation, Ψ₀=135°, L=10, N=32, α=β=1", "min_variation",
              dict(psi0=135, L=10, N=32, alpha=1, beta=1),
              [("Ψ_N=%d°" % t, dict(psiN=t)) for t in SWEEP]),
    "fig24": ("Fig. 24  minimum variation, Ψ₀=Ψ_N=180°, L=10, N=32", "min_variation",
              dict(psi0=180, psiN=180, L=10, N=32, alpha=1),
              [("β/α=%g" % b, dict(beta=b)) for b in (0.1, 1, 10)]),
    "fig25": ("Fig. 25  minimum variation, Ψ₀=45°, Ψ_N=−135°, L=6, α=β=1", "min_variation",
              dict(psi0=45, psiN=-135, L=6, alpha=1, beta=1),
              [("N=%d" % n, dict(N=n)) for n in (8, 16, 32, 64)]),
    "fig27": ("Fig. 27  similarity min. variation, Ψ₀=135°, N=32, α=β=1, x_{N+1}=1",
              "similarity_min_variation", dict(psi0=135, L=1, N=32, alpha=1, beta=1),
              [("Ψ_N=%d°" % t, dict(psiN=t)) for t in SWEEP])
}


def draw(name, title, kind, common, varied, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for label, r in _family(kind, common, varied):
        style = "-" if r.converged else "--"
        if not r.converged:
            label += " (not converged)"
        ax.plot(r.points[:, 0], r.points[:, 1], style, lw=1.2, label=label)
    ax.plot([0, common.get("L", 0)], [0, 0], "k.", ms=6)
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    path = os.path.join(outdir, name + ".png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    outdir = argv[0] if argv else os.path.join(HERE, "design")
    os.makedirs(outdir, exist_ok=True)
    for name, (title, kind, common, varied) in FIGURES.items():
        print(draw(name, title, kind, common, varied, outdir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
