"""Benchmark of ``fit_many`` (issue 11): serial, 2 processes, a local Dask cluster.

The batch is the twelve Béziers at 200, 500 and 1000 samples (36 curves).
It is fitted serially in this process, on a
``concurrent.futures.ProcessPoolExecutor(max_workers=2)`` and through a
local Dask cluster (``LocalCluster(n_workers=2, threads_per_worker=1,
processes=True)``, ``Client(cluster).get_executor()``).  Executor times are
taken after the pool or cluster has started: each is first warmed up with a
small job (four 20-point curves, one task each, so that every worker process
exists and has imported the engine), and start-up and shut-down are not
timed.  Columns: wall time (median of ``--repeat`` runs), speed-up = serial
wall time / this wall time, CPU seconds of this process and its child
processes (Linux ``/proc``; the last run), CPU / wall (how many cores were
busy), and whether every result is bitwise the serial one (seven
parameters, R4, max distance).

Dask's nanny by default sets ``OMP/MKL/OPENBLAS_NUM_THREADS=1`` in its
workers, and a fit's last bits depend on the BLAS thread count, so the
cluster of the main Dask row keeps this process's environment.  Its
workers are also set up for CPU-bound tasks (``COMPUTE_CONFIG``): no
statistical profiler (a stack sample every 10 ms) and the event-loop
health tick, system monitor and memory monitor every 1–5 s instead of
every 20–500 ms, and no work stealing (the tasks are dealt evenly).  With Dask's defaults a fit ran ~30 % slower inside a
worker than in this process (every function alike: the worker's event
loop keeps taking the core and the GIL); with these settings ~7 %.  The
row "dask, default config" shows Dask's defaults.

    /usr/bin/python3 bench/batch_bench.py [--repeat 1] [--no-dask-default]

``batch_table(curves, repeat=1)`` returns the rows (dicts) for other bench
scripts; ``markdown(rows)`` formats them.
"""

import argparse
import concurrent.futures
import multiprocessing
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from freecad_elastica.engine import ElasticaError, fit_many  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier_points  # noqa: E402

SAMPLES = (200, 500, 1000)
WORKERS = 2
#: keeps the Dask workers' environment equal to this process's, and quiets their
#: event loop for CPU-bound tasks (see the docstring)
COMPUTE_CONFIG = {"distributed.nanny.pre-spawn-environ": {"MALLOC_TRIM_THRESHOLD_": 65536},
                  "distributed.worker.profile.enabled": False,
                  "distributed.admin.tick.interval": "1s",
                  "distributed.admin.system-monitor.interval": "5s",
                  "distributed.worker.memory.monitor-interval": "1s",
                  "distributed.scheduler.work-stealing": False}


def bench_curves(samples=SAMPLES):
    """The 36 curves: every Bézier at every sample count."""
    return [bezier_points(name, n) for n in samples for name in BEZIERS]


def _warmup_curves():
    return [bezier_points(name, 20) for name in list(BEZIERS)[:4]]


def _proc_cpu(pid):
    """user + system CPU seconds of process ``pid`` from /proc, or None."""
    try:
        with open("/proc/%d/stat" % pid) as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _cpu_snapshot():
    """CPU seconds of this process and of each live multiprocessing child, by pid."""
    snap = {"self": time.process_time()}
    for child in multiprocessing.active_children():
        value = _proc_cpu(child.pid)
        if value is not None:
            snap[child.pid] = value
    return snap


def _cpu_between(before, after):
    return sum(after[key] - before.get(key, 0.0) for key in after)


def _run(curves, executor, repeat):
    """(median wall time, CPU seconds of the last run, results of the last run)."""
    walls = []
    for _ in range(repeat):
        before = _cpu_snapshot()
        t0 = time.perf_counter()
        results = fit_many(curves, executor=executor)
        walls.append(time.perf_counter() - t0)
        cpu = _cpu_between(before, _cpu_snapshot())
    return float(np.median(walls)), cpu, results


def _same(a, b):
    if isinstance(a, ElasticaError) or isinstance(b, ElasticaError):
        return type(a) is type(b) and str(a) == str(b)
    return (type(a.elastica) is type(b.elastica)
            and np.array_equal(a.elastica.params, b.elastica.params)
            and a.R4 == b.R4 and a.max_distance == b.max_distance)


def _identical(results, reference):
    differ = [i for i, (a, b) in enumerate(zip(results, reference)) if not _same(a, b)]
    if not differ:
        return "yes"
    return "no (%d of %d differ)" % (len(differ), len(reference))


def _row(mode, wall, cpu, results, serial):
    return {"mode": mode, "wall": wall, "speedup": serial["wall"] / wall, "cpu": cpu,
            "cpu_ratio": cpu / wall,
            "identical": "—" if results is None else _identical(results, serial["results"])}


def _dask_row(curves, repeat, serial, mode, config):
    try:
        import dask
        import distributed
    except ImportError as exc:
        return {"mode": mode, "skipped": "distributed not importable: %s" % exc}
    with dask.config.set(config):
        cluster = distributed.LocalCluster(n_workers=WORKERS, threads_per_worker=1,
                                           processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        # pure=False: every repeat computes afresh (no reuse of a result the
        # scheduler still holds from the previous, identical submission)
        executor = client.get_executor(pure=False)
        fit_many(_warmup_curves(), executor=executor)
        wall, cpu, results = _run(curves, executor, repeat)
    finally:
        client.close()
        cluster.close()
    return _row(mode, wall, cpu, results, serial)


def batch_table(curves, repeat=1, dask_default_env=True):
    """Rows (dicts: mode, wall, speedup, cpu, cpu_ratio, identical) for ``curves``.

    A Dask row whose cluster could not be made has ``skipped`` instead.
    The Dask cluster changes this process's os.environ only when
    ``dask_default_env`` (its default nanny sets the BLAS thread variables
    here too), so that row comes last.
    """
    curves = [np.asarray(c, dtype=float) for c in curves]
    wall, cpu, results = _run(curves, None, repeat)
    serial = {"wall": wall, "results": results}
    rows = [_row("serial", wall, cpu, None, serial)]
    rows[0]["identical"] = "(reference)"

    with concurrent.futures.ProcessPoolExecutor(max_workers=WORKERS) as pool:
        fit_many(_warmup_curves(), executor=pool)
        wall, cpu, results = _run(curves, pool, repeat)
    rows.append(_row("ProcessPoolExecutor(%d)" % WORKERS, wall, cpu, results, serial))

    rows.append(_dask_row(curves, repeat, serial,
                          "dask LocalCluster(%d×1), compute config" % WORKERS, COMPUTE_CONFIG))
    if dask_default_env:
        rows.append(_dask_row(curves, repeat, serial,
                              "dask LocalCluster(%d×1), default config" % WORKERS, {}))
    return rows


def markdown(rows):
    lines = ["| mode | wall (s) | speed-up vs serial | CPU (s) | CPU / wall "
             "| identical to serial |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        if "skipped" in r:
            lines.append("| %s | skipped: %s | | | | |" % (r["mode"], r["skipped"]))
            continue
        lines.append("| %s | %.2f | %.2f× | %.1f | %.2f | %s |"
                     % (r["mode"], r["wall"], r["speedup"], r["cpu"], r["cpu_ratio"],
                        r["identical"]))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=1, help="timed runs per mode (median)")
    ap.add_argument("--no-dask-default", action="store_true",
                    help="leave out the Dask row with Dask's default worker environment")
    args = ap.parse_args()
    curves = bench_curves()
    print("%d curves (%d Béziers × %s samples), %d CPUs seen by os.cpu_count()\n"
          % (len(curves), len(BEZIERS), "/".join(map(str, SAMPLES)), os.cpu_count()))
    print(markdown(batch_table(curves, repeat=args.repeat,
                               dask_default_env=not args.no_dask_default)))


if __name__ == "__main__":
    main()
