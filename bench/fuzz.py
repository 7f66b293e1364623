"""Fuzz benchmark (issue 12): thousands of generated and hostile calls, each in its own process
with a hard timeout, and a table of outcomes per entry point.

    /usr/bin/python3 bench/fuzz.py [--count 5000] [--jobs 2] [--timeout 60] [--seed 12]
                                   [--entry fit_piecewise]

Outcomes: ``ok`` (a result with only finite numbers; an exact arc's k = inf excepted),
``refused`` (an ElasticaError), ``internal`` (the entry's last guard was reached: a bug),
``other`` (any other exception: a bug), ``timeout``, ``nan`` (NaN or inf in a result or a
JSON file), and for the CLI ``cli-format`` (a refusal that is not one ``error: …`` line with
exit 2) and ``warning`` (a warning printed).  Cases come from ``bench/fuzz_cases.py``.
``--entry`` keeps only the cases of one entry point (the same cases a full run of
``--count`` makes, so a case keeps its number).  The exit code is 0 when no bug outcome
occurred.
"""

import argparse
import collections
import contextlib
import io
import math
import multiprocessing as mp
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from bench.fuzz_cases import all_cases  # noqa: E402
from freecad_elastica.engine import ElasticaError  # noqa: E402

OUTCOMES = ("ok", "refused", "internal", "other", "timeout", "nan", "cli-format", "warning")
BUGS = ("internal", "other", "timeout", "nan", "cli-format", "warning")
#: seconds a case may run (piecewise chains take longer)
TIMEOUTS = {"fit_piecewise": 180.0}

CASES = []   # filled before forking: children read their case from here


def _finite(obj, depth=0):
    """True when every number inside ``obj`` is finite (an arc's k = inf allowed)."""
    if depth > 20:
        return True
    if isinstance(obj, dict):
        return all(_finite(v, depth + 1) for k, v in obj.items()
                   if not (k == "k" and obj.get("kind") == "arc"))
    if isinstance(obj, (list, tuple)):
        return all(_finite(v, depth + 1) for v in obj)
    if isinstance(obj, np.ndarray):
        return obj.dtype.kind not in "fc" or bool(np.all(np.isfinite(obj)))
    if isinstance(obj, (float, np.floating)):
        return math.isfinite(obj)
    if isinstance(obj, ElasticaError):
        return True
    if hasattr(obj, "to_dict"):
        return _finite(obj.to_dict(), depth + 1)
    return True


def _engine(thunk):
    try:
        result = thunk()
    except ElasticaError as exc:
        return "internal" if "internal error" in str(exc) else "refused", str(exc)[:120]
    except Exception as exc:  # noqa: BLE001 - what the benchmark counts
        return "other", "%s: %s" % (type(exc).__name__, str(exc)[:100])
    if isinstance(result, list) and any(isinstance(r, ElasticaError) and "internal error" in str(r)
                                        for r in result):
        return "internal", "in fit_many"
    return ("ok", "") if _finite(result) else ("nan", "non-finite number in the result")


def _cli(argv):
    from freecad_elastica.cli.main import main
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = main(argv)
        except SystemExit as exc:      # --help and the like
            code = exc.code
        except BaseException as exc:  # noqa: BLE001
            return "other", "%s: %s" % (type(exc).__name__, exc)
    text = err.getvalue()
    if "Warning" in text:
        return "warning", text.splitlines()[0][:120]
    if "internal error" in text:
        return "internal", text[:120]
    if code == 2:
        lines = text.splitlines()
        ok = len(lines) == 1 and lines[0].startswith("error: ")
        return ("refused", lines[0][:120]) if ok else ("cli-format", repr(text[:120]))
    if code not in (0, 1):
        return "other", "exit code %r" % (code,)
    for i, arg in enumerate(argv[:-1]):
        if arg == "--json" and os.path.exists(argv[i + 1]):
            with open(argv[i + 1], encoding="utf-8") as handle:
                data = handle.read()
            if "Infinity" in data or "NaN" in data:
                return "nan", "non-strict JSON in %s" % argv[i + 1]
    return "ok", ""


def _child(index, conn):
    entry, _, payload = CASES[index]
    with np.errstate(all="warn"):
        outcome = _cli(payload) if entry == "CLI" else _engine(payload)
    conn.send(outcome)
    conn.close()


def run(cases, jobs, timeout):
    """Run every case in its own forked process; yields (index, entry, outcome, detail, s)."""
    ctx = mp.get_context("fork")
    pending = [i for i, case in enumerate(cases) if case is not None]
    running = []
    while pending or running:
        while pending and len(running) < jobs:
            i = pending.pop(0)
            recv, send = ctx.Pipe(duplex=False)
            proc = ctx.Process(target=_child, args=(i, send))
            proc.start()
            send.close()
            running.append((i, proc, recv, time.time()))
        time.sleep(0.005)
        for item in list(running):
            i, proc, recv, started = item
            entry = cases[i][0]
            limit = TIMEOUTS.get(entry, timeout)
            # is_alive() before the poll: a child that had ended by then (a refusal takes
            # under a millisecond) has its outcome in the pipe already, not "died"
            alive = proc.is_alive()
            if recv.poll():
                try:
                    outcome, detail = recv.recv()
                except EOFError:
                    outcome, detail = "other", "the process died (exit %r)" % proc.exitcode
            elif not alive:
                outcome, detail = "other", "the process died (exit %r)" % proc.exitcode
            elif time.time() - started > limit:
                proc.kill()
                outcome, detail = "timeout", "over %.0f s" % limit
            else:
                continue
            proc.join()
            recv.close()
            running.remove(item)
            yield i, entry, outcome, detail, time.time() - started


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=5000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--entry", default=None,
                    help="run only this entry point's cases, e.g. fit_piecewise or CLI")
    args = ap.parse_args(argv)
    cases, workdir = all_cases(args.count, args.seed)
    if args.entry is not None:
        # blanks keep the numbering of the full run; run() skips them
        cases = [c if c[0] == args.entry else None for c in cases]
    CASES[:] = cases
    table = collections.defaultdict(collections.Counter)
    examples = collections.defaultdict(list)
    slowest = collections.defaultdict(float)
    start = time.time()
    for done, (index, entry, outcome, detail, seconds) in enumerate(
            run(cases, args.jobs, args.timeout), 1):
        table[entry][outcome] += 1
        slowest[entry] = max(slowest[entry], seconds)
        if outcome in BUGS and len(examples[(entry, outcome)]) < 3:
            examples[(entry, outcome)].append("case %d: %s" % (index, detail))
        if done % 500 == 0:
            print("... %d of %d (%.0f s)" % (done, len(cases), time.time() - start), flush=True)
    ran = sum(case is not None for case in cases)
    print("\n%d cases in %.0f s (%d jobs), files in %s\n" % (ran, time.time() - start,
                                                            args.jobs, workdir))
    print("%-14s" % "entry" + "".join("%11s" % o for o in OUTCOMES) + "%11s" % "slowest s")
    for entry in sorted(table):
        print("%-14s" % entry + "".join("%11d" % table[entry][o] for o in OUTCOMES)
              + "%11.1f" % slowest[entry])
    total = collections.Counter()
    for counts in table.values():
        total.update(counts)
    print("%-14s" % "all" + "".join("%11d" % total[o] for o in OUTCOMES))
    for (entry, outcome), details in sorted(examples.items()):
        for d in details:
            print("  %s %s: %s" % (entry, outcome, d))
    return 1 if any(total[b] for b in BUGS) else 0


if __name__ == "__main__":
    sys.exit(main())
