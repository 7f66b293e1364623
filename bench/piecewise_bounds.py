"""Wall time of fit_piecewise on the issue-12 inputs that once ran unbounded (deliverable 3).

    /usr/bin/python3 bench/piecewise_bounds.py [--timeout 200] [case ...]

Each case runs in its own process with a hard timeout; printed: wall seconds, CPU seconds of
the process (the wall time a free core would take, near enough, when the machine is shared),
and the outcome (pieces and largest deviation, or the ElasticaError's first 160 characters).
"""

import argparse
import multiprocessing as mp
import os
import resource
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from freecad_elastica.engine import ElasticaError, fit_piecewise  # noqa: E402
from freecad_elastica.engine.examples import bezier_points  # noqa: E402


def _length(pts):
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def c_curve(n=60):
    """P: 60 samples of the C-shaped Bézier."""
    return bezier_points("C-deep", n)


def noisy(seed=1):
    """P with Gaussian noise of σ = 10 % of its length."""
    P = c_curve()
    return P + np.random.default_rng(seed).normal(scale=0.1 * _length(P), size=P.shape)


def zigzag(teeth=10, n=60, corners_sampled=False):
    """A zigzag of ``teeth`` teeth 10 wide and 10 high: ``n`` samples even in arc length, or
    (``corners_sampled``) its corners with 4 samples on each edge between them."""
    corners = np.array([(5.0 * k, 10.0 * (k % 2)) for k in range(2 * teeth + 1)])
    if corners_sampled:
        parts = [np.linspace(a, b, 6)[:-1] for a, b in zip(corners[:-1], corners[1:])]
        return np.vstack(parts + [corners[-1:]])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(corners, axis=0).T))])
    u = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(u, s, corners[:, 0]), np.interp(u, s, corners[:, 1])])


def random_walk(steps=300, seed=1):
    return np.cumsum(np.random.default_rng(seed).normal(size=(steps + 1, 2)), axis=0)


CASES = {
    "noise": lambda: fit_piecewise(noisy(), 2.0),
    "zigzag-G0": lambda: fit_piecewise(zigzag(), 0.5, continuity="G0"),
    "zigzag-corners-G0": lambda: fit_piecewise(zigzag(corners_sampled=True), 0.5, continuity="G0"),
    "max_length": lambda: fit_piecewise(c_curve(), 2.0, max_length=_length(c_curve()) / 200,
                                        max_segments=200),
    "random-walk": lambda: fit_piecewise(random_walk(), 2.0),
    "random-walk-3": lambda: fit_piecewise(random_walk(), 2.0, max_segments=3),
    "closed-open": lambda: fit_piecewise(c_curve(), 2.0, closed=True),
}


def _child(name, conn):
    try:
        res = CASES[name]()
        sizes = [len(s.points) for s in res.segments]
        conn.send("%d pieces, max dev %.3g, converged %s, fewest samples in a piece %d"
                  % (len(res.segments), max(s.max_distance for s in res.segments),
                     res.converged, min(sizes)))
    except ElasticaError as exc:
        conn.send("ElasticaError: " + str(exc)[:160])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=200.0)
    ap.add_argument("cases", nargs="*", default=list(CASES))
    args = ap.parse_args(argv)
    ctx = mp.get_context("fork")
    for name in args.cases:
        recv, send = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_child, args=(name, send))
        start = time.time()
        proc.start()
        send.close()
        outcome = "timeout (over %.0f s)" % args.timeout
        if recv.poll(args.timeout):
            outcome = recv.recv()
        wall = time.time() - start
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc.kill()
        proc.join()
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
        print("%-14s %7.1f s wall %7.1f s CPU  %s" % (name, wall, cpu, outcome), flush=True)


if __name__ == "__main__":
    main()
