"""Benchmark of ``rationalize_sections`` (issue 14): surface families, serial and parallel.

Families (sections in their planes' 2-D coordinates, ``--samples`` points each):
* ``exact``: every section an exact elastica, all seven parameters moving linearly
  along the sweep (k 0.6 → 0.75, ...; length ~60 mm), fitted with free ends
  (``hold_ends=False``) at 1e-3 mm; the table reports how far each fitted piece is
  from its true elastica (dense, relative to the length) and the largest parameter
  step between neighbours against the truth's.
* ``wave-roof``: z = a(y)·sin(2π(x − 10y/Y)/120) over x in [0, 150] mm, the amplitude
  a(y) = 6 + 1.5 sin(πy/Y) and the phase moving along the sweep, at 0.1 mm.
* ``saddle``: z = (1 + y/Y)(x² − y²)/150 over x in [−60, 60], y in [0, Y] (each
  section a parabola, its curvature growing along the sweep), at 0.05 mm.

For each family and section count: pieces (the common count), largest deviation,
CPU per section of the cold fits (each block's first) and of the warm ones
(median; the per-section CPU is measured inside the task, so it is the same
serial or parallel), and the wall time serially, on a 2-process pool and on a
local Dask cluster (the compute configuration of ``batch_bench``), with the
speed-up over serial and whether the parallel answers equal the serial ones
(every piece's seven parameters to 1e-9).

    /usr/bin/python3 bench/surface_bench.py [--sections 10 100] [--families exact wave-roof saddle]
                                            [--no-dask] [--samples 200]
"""

import argparse
import concurrent.futures
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from fit_bench import model_eval_time  # noqa: E402

from freecad_elastica.engine import Elastica, rationalize_sections  # noqa: E402

WORKERS = 2


def exact(count, samples):
    truth = []
    for j in range(count):
        u = j / max(count - 1, 1)
        truth.append(Elastica(0.6 + 0.15 * u, 0.3 + 0.2 * u, 2.0 + 0.5 * u, 30.0 - 5.0 * u,
                              0.1 * u, 1.0 * u, -0.5 * u))
    secs = [e.points(np.linspace(0.0, 1.0, samples)) for e in truth]
    return secs, 1e-3, {"hold_ends": False}, truth


def wave_roof(count, samples):
    x = np.linspace(0.0, 150.0, samples)
    secs = []
    for j in range(count):
        y = j / max(count - 1, 1)
        a = 6.0 + 1.5 * np.sin(np.pi * y)
        secs.append(np.column_stack([x, a * np.sin(2.0 * np.pi * (x - 10.0 * y) / 120.0)]))
    return secs, 0.1, {}, None


def saddle(count, samples):
    x = np.linspace(-60.0, 60.0, samples)
    secs = []
    for j in range(count):
        y = 40.0 * j / max(count - 1, 1)
        secs.append(np.column_stack([x, (1.0 + y / 40.0) * (x * x - y * y) / 150.0]))
    return secs, 0.05, {}, None


FAMILIES = {"exact": exact, "wave-roof": wave_roof, "saddle": saddle}


def _wall(func):
    t0 = time.perf_counter()
    value = func()
    return time.perf_counter() - t0, value


def _same(a, b):
    if a.pieces != b.pieces:
        return False
    return all(np.allclose(pa.params, pb.params, rtol=1e-9, atol=1e-9)
               for ra, rb in zip(a.sections, b.sections)
               for pa, pb in zip(ra.elastica, rb.elastica))


def _dask_executor():
    try:
        import dask
        import distributed
        from batch_bench import COMPUTE_CONFIG
    except ImportError as exc:
        return None, None, "distributed not importable: %s" % exc
    with dask.config.set(COMPUTE_CONFIG):
        cluster = distributed.LocalCluster(n_workers=WORKERS, threads_per_worker=1,
                                           processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    return client, cluster, None


def _recovery(res, truth):
    t = np.linspace(0.0, 1.0, 2001)
    worst = 0.0
    for r, e in zip(res.sections, truth):
        piece = r.segments[0].elastica
        worst = max(worst, float(np.hypot(*(piece.points(t) - e.points(t)).T).max()) / e.length)
    return worst


def run(name, count, samples, use_dask):
    secs, tol, options, truth = FAMILIES[name](count, samples)
    t_serial, serial = _wall(lambda: rationalize_sections(secs, tol, **options))
    cold = [s for s, w in zip(serial.seconds, serial.warm) if not w]
    warm = [s for s, w in zip(serial.seconds, serial.warm) if w]
    row = {"family": name, "sections": count, "samples": samples, "pieces": serial.pieces,
           "converged": serial.converged, "max_distance": serial.max_distance, "tol": tol,
           "cold": float(np.median(cold)) if cold else float("nan"), "n_cold": len(cold),
           "warm": float(np.median(warm)) if warm else float("nan"), "n_warm": len(warm),
           "serial": t_serial, "max_join_move": max(serial.join_moves, default=0.0)}
    if truth is not None:
        row["recovery"] = _recovery(serial, truth)
    with concurrent.futures.ProcessPoolExecutor(max_workers=WORKERS) as pool:
        pool.submit(int, 0).result()                       # the workers exist
        t_pool, par = _wall(lambda: rationalize_sections(secs, tol, executor=pool, **options))
    row["pool"], row["pool_same"] = t_pool, _same(par, serial)
    if use_dask:
        client, cluster, why = _dask_executor()
        if client is None:
            row["dask"], row["dask_same"] = why, None
        else:
            try:
                ex = client.get_executor(pure=False)
                ex.submit(int, 0).result()
                t_dask, dres = _wall(lambda: rationalize_sections(secs, tol, executor=ex,
                                                                  **options))
                row["dask"], row["dask_same"] = t_dask, _same(dres, serial)
            finally:
                client.close()
                cluster.close()
    return row


def markdown(rows):
    out = ["| family | sections | pieces | converged | largest deviation / tolerance "
           "| cold CPU per section (s, n) | warm CPU per section (s, n) | cold / warm "
           "| serial wall (s) | 2 processes wall (s), speed-up, same | Dask wall (s), speed-up, same "
           "| largest join move |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        dask = r.get("dask")
        if isinstance(dask, float):
            dask_cell = "%.1f, %.2f×, %s" % (dask, r["serial"] / dask, r["dask_same"])
        else:
            dask_cell = dask or "not run"
        out.append("| %s | %d | %s | %s | %.3g / %g | %.2f (%d) | %.2f (%d) | %.1f | %.1f "
                   "| %.1f, %.2f×, %s | %s | %.3g |"
                   % (r["family"], r["sections"], r["pieces"], r["converged"],
                      r["max_distance"], r["tol"], r["cold"], r["n_cold"], r["warm"],
                      r["n_warm"], r["cold"] / r["warm"], r["serial"], r["pool"],
                      r["serial"] / r["pool"], r["pool_same"], dask_cell,
                      r["max_join_move"]))
    out.append("")
    for r in rows:  # the unit: a fresh Elastica and its .points(t) at the section's samples
        unit = model_eval_time(r["samples"])
        out.append("- %s, %d sections: CPU per section cold %.0f, warm %.0f model evaluations "
                   "(%.3f ms each at %d samples, timed in this run)"
                   % (r["family"], r["sections"], r["cold"] / unit, r["warm"] / unit,
                      unit * 1e3, r["samples"]))
    for r in rows:
        if "recovery" in r:
            out.append("\n- exact, %d sections: largest distance of a fitted piece from its true "
                       "elastica %.2g of the length" % (r["sections"], r["recovery"]))
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sections", type=int, nargs="+", default=[10, 100])
    ap.add_argument("--families", nargs="+", default=list(FAMILIES), choices=list(FAMILIES))
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    rows = []
    for count in args.sections:
        for name in args.families:
            rows.append(run(name, count, args.samples if name != "exact" else 400,
                            not args.no_dask))
            print("done: %s, %d sections" % (name, count), file=sys.stderr, flush=True)
    print(markdown(rows))


if __name__ == "__main__":
    main()
