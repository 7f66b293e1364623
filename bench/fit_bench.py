"""Benchmark of the continuous fit: cost, accuracy, warm refits, scaling, batches.

All costs are CPU time (``time.process_time``, this process, all its threads)
and, to be machine-independent, *model evaluations*: one model evaluation is
a fresh ``Elastica(k, s0, ell, S, phi, x0, y0)`` plus ``.points(t)`` with
len(t) = n, timed in the same run at the same n (median of a few hundred
repetitions, on the initializer's start curve of C-shallow at that n, k moved
by a relative 1e-9 each time so that no per-k constant is reused, as in a fit).
Each row's cost is its time over the unit timed right after it (100
repetitions), so that load from other processes on a shared machine
changes both alike; the unit printed below the table is a separate median.
R4 of every answer (the fit's and the peers') is measured the same way: by
foot points (``foot_parameters``, 30 Newton steps from the chord parameters).
The cold table puts the fit beside general solvers on the same model
(``fit_peers.py``), all on the §4 objective at fixed τ,
F(p) = ½ Σ w_i |γ_p(τ_i) − P_i|², 7 parameters, analytic Jacobian:
``scipy.optimize.least_squares`` "lm" and "trf" from the initializer's start
("skip" where that start is no elastica, e.g. an arc; "fail" where the peer
raised) and from each of the fit's own 3 best ranked starts (the best answer
kept; the ranking's time counted); IPOPT (cyipopt, when it imports: built by
``tools/build_cyipopt.sh``, else "not built") with the gradient Jᵀr and the
Gauss–Newton Hessian JᵀJ from the initializer's start (the fit's best ranked
start where that is an arc, marked †). In ends+tangents mode the fit is
given the end tangents it would estimate (``tangents=``) and IPOPT holds the
same 6 end equalities; least_squares cannot hold them ("n/a"). Each row's
R4 best is the least of every solver's feasible answer; below the table, per
solver, on how many rows it reaches it (within 2 %) and the median of fit
time / its time, and the must-show of issue 11 read off from them.

    /usr/bin/python3 bench/fit_bench.py [--table cold|warm|scaling|batch|all] [--quick]
                                        [--max-n 100000]
    /var/tmp/elastica-ipopt/bin/python bench/fit_bench.py --table cold     # with IPOPT

``--quick`` uses the first 4 Béziers only (cold, warm and batch tables).
"""

import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from freecad_elastica.engine import Elastica, ElasticaError, fit, initial_guess  # noqa: E402
from freecad_elastica.engine.continuous.fit_projection import foot_parameters  # noqa: E402
from freecad_elastica.engine.examples import BEZIERS, bezier, bezier_points  # noqa: E402
from freecad_elastica.engine.objective import Sample, r4  # noqa: E402
from fit_peers import (cyipopt, end_tangents, ipopt_from_initializer,  # noqa: E402
                       least_squares_peer, peer_from_fit_starts)

MODES = {"free": {}, "ends+tangents": {"fix_endpoints": True, "fix_tangents": True}}
_EVAL_CACHE = {}


def model_eval_time(n, reps=300, fresh=False):
    """Median CPU seconds of Elastica(*params) + .points(t), len(t) = n.

    ``fresh``: measured now (``reps`` repetitions) and not cached: a row's cost is
    its fit time over the unit timed right after it, so that a load that comes and
    goes on a shared machine changes both alike.
    """
    if fresh:
        _EVAL_CACHE.pop(n, None)
    if n not in _EVAL_CACHE:
        params = initial_guess(bezier_points("C-shallow", n)).elastica.params
        t = np.linspace(0.0, 1.0, n)
        Elastica(*params).points(t)
        times = []
        for i in range(reps if n <= 10000 else 50):
            # a fresh model each time, k moved by a relative 1e-9: a fit rarely evaluates
            # the same k twice, and the per-k constants are cached (same k: ~2x cheaper)
            p = params.copy()
            p[0] *= 1.0 + 1e-9 * (i + 1)
            t0 = time.process_time()
            Elastica(*p).points(t)
            times.append(time.process_time() - t0)
        _EVAL_CACHE[n] = float(np.median(times))
    value = _EVAL_CACHE[n]
    if fresh:
        del _EVAL_CACHE[n]
    return value


def cpu(func):
    """(CPU seconds, value) of one call."""
    t0 = time.process_time()
    value = func()
    return time.process_time() - t0, value


def foot_r4(curve, pts):
    """R4 of any curve by foot points (the fit's own measure)."""
    sample = Sample.from_points(pts)
    tau = foot_parameters(curve, pts, sample.tau, iterations=30)
    d = np.hypot(*(curve.points(tau) - pts).T)
    return r4(0.5 * float(np.sum(sample.weights * d * d)), sample.length)


def fmt(x, spec="%.3g"):
    """``spec % x``; "fail" for None, strings as they are."""
    if x is None:
        return "fail"
    return x if isinstance(x, str) else spec % x


FEASIBLE = 1e-8       # an ends+tangents answer counts only with its end residuals below this
SOLVERS = ("fit", "lm", "trf", "lm3", "trf3", "ipopt")
HEADS = {"fit": "fit", "lm": "lm", "trf": "trf", "lm3": "lm, fit's 3 starts",
         "trf3": "trf, fit's 3 starts", "ipopt": "IPOPT (GN Hessian)"}


def row_solvers(pts, mode, kw):
    """({solver: (R4, CPU s, evaluations text, constraint violation, status)}, the
    initializer's CPU s, the solvers started from the initializer's start) of one input
    and mode; a string R4 ("skip", "n/a", "not built") where the solver did not run, None
    where it raised."""
    cells = {}
    tangents = end_tangents(pts) if mode == "ends+tangents" else None
    if tangents is not None:
        kw = dict(kw, tangents=tangents)     # both solve for the same end tangents
    t_fit, res = cpu(lambda: fit(pts, **kw))
    cells["fit"] = (foot_r4(res.elastica, pts), t_fit, "%d" % res.evaluations,
                    res.constraint_violation, res.converged)
    t_init, guess = cpu(lambda: initial_guess(pts))
    start, free_start = guess.elastica, set()
    for method in ("lm", "trf"):
        if mode != "free":
            cells[method] = cells[method + "3"] = ("n/a",) * 5
            continue
        if start.kind != "elastica":
            cells[method] = ("skip",) * 5
        else:
            try:
                t_p, run = cpu(lambda: least_squares_peer(pts, start, method))
                cells[method] = (foot_r4(run.elastica, pts), t_p,
                                 "%d/%d" % (run.nfev, run.njev), 0.0, run.status)
                free_start.add(method)
            except Exception:  # noqa: BLE001 - a peer's failure is a result
                cells[method] = (None,) * 5
        r, t_p, nfev, njev = peer_from_fit_starts(pts, method, foot_r4)
        cells[method + "3"] = (r, t_p, "%d/%d" % (nfev, njev), 0.0, "")
    if cyipopt is None:
        cells["ipopt"] = ("not built",) * 5
    else:
        try:
            run, t_p, ranked = ipopt_from_initializer(pts, mode, tangents)
            cells["ipopt"] = (foot_r4(run.elastica, pts), t_p,
                              "%d/%d (f %d)%s" % (run.nfev, run.njev, run.calls["objective"],
                                                  "†" if ranked else ""),
                              run.constraint_violation, run.calls["status"])
            if not ranked:
                free_start.add("ipopt")
        except Exception:  # noqa: BLE001
            cells["ipopt"] = (None,) * 5
    return cells, t_init, free_start


def table_cold(names):
    print("## Cold fits\n")
    print("Each solver's cell: R4 over the row's best − 1 (%%) · CPU ms · evaluations "
          "(the fit's objective evaluations; a peer's residual/Jacobian evaluations, for IPOPT "
          "at distinct points, \"f\": IPOPT's objective calls) "
          "· cost in model evaluations. † IPOPT from the fit's best ranked start (the "
          "initializer's is an arc). \"infeasible\": end residuals above %g.\n" % FEASIBLE)
    print("| Bézier | n | mode | R4 best | fit converged | %s | end residual fit / IPOPT |"
          % " | ".join(HEADS[s] for s in SOLVERS))
    print("|---|---|---|---|---|%s---|" % ("---|" * len(SOLVERS)))
    costs, stats = {}, {}
    for n in (200, 1000):
        model_eval_time(n)
        for mode, kw in MODES.items():
            for name in names:
                pts = bezier_points(name, n)
                try:
                    cells, t_init, free_start = row_solvers(pts, mode, kw)
                except ElasticaError as exc:
                    print("| %s | %d | %s | fit raised: %s |" % (name, n, mode, exc))
                    continue
                unit = model_eval_time(n, reps=100, fresh=True)    # this row's unit
                ok = {s: c for s, c in cells.items() if isinstance(c[0], float)
                      and not c[3] > FEASIBLE}
                best = min(c[0] for c in ok.values())
                costs.setdefault((mode, n), []).append(cells["fit"][1] / unit)
                out = []
                for s in SOLVERS:
                    r, t, ev, cv, _ = cells[s]
                    st = stats.setdefault((mode, s), {"runs": 0, "best": {}, "ratio": [],
                                                      "ratio_init": [], "ratio_best": []})
                    if isinstance(r, str):
                        out.append(r)
                        continue
                    st["runs"] += 1
                    st["best"].setdefault(n, [0, 0])
                    st["best"][n][1] += 1
                    if r is None:
                        out.append("fail")
                        continue
                    gap = r / best - 1.0 if best > 0 else 0.0
                    at_best = s in ok and gap <= 0.02
                    st["best"][n][0] += at_best
                    if s != "fit":
                        st["ratio"].append(cells["fit"][1] / t)
                        st["ratio_init"].append(cells["fit"][1] / (
                            t + (t_init if s in free_start else 0.0)))
                        if at_best:
                            st["ratio_best"].append(cells["fit"][1] / t)
                    out.append("%s · %.1f · %s · %.0f" % (
                        "%+.2f %%" % (100 * gap) if s in ok else "infeasible %.1g" % cv,
                        1e3 * t, ev, t / unit))
                resid = "—"
                if mode == "ends+tangents":
                    resid = "%.1g / %s" % (cells["fit"][3], fmt(
                        cells["ipopt"][3], "%.1g") if not isinstance(cells["ipopt"][0], str)
                        else cells["ipopt"][0])
                print("| %s | %d | %s | %.4g | %s | %s | %s |"
                      % (name, n, mode, best, cells["fit"][4], " | ".join(out), resid))
    print()
    for n in (200, 1000):
        print("- model evaluation at n = %d: %.3f ms CPU" % (n, 1e3 * model_eval_time(n)))
    for (mode, n), c in costs.items():
        print("- fit cost, %s, n = %d: median %.0f, max %.0f model evaluations"
              % (mode, n, np.median(c), np.max(c)))
    print("- per solver and mode: on how many rows it reaches the row's best R4 (within "
          "2 %, feasible), and the median over the rows it answered of fit CPU time / its CPU "
          "time (\"+ init\": its time plus the initializer's, for the peers started from the "
          "initializer's start, which they are given untimed; and the median over only the "
          "rows where it reaches the best)")
    for mode in MODES:
        for s in SOLVERS:
            st = stats.get((mode, s))
            if st is None or st["runs"] == 0:
                continue
            at = ", ".join("%d of %d at n = %d" % (b[0], b[1], n)
                           for n, b in sorted(st["best"].items())) or "none"
            ratio = ""
            if st["ratio"]:
                ratio = "; fit / %s %.2f, fit / (%s + init) %.2f" % (
                    s, np.median(st["ratio"]), s, np.median(st["ratio_init"]))
                if st["ratio_best"]:
                    ratio += ", fit / %s on the rows it reaches the best %.2f" % (
                        s, np.median(st["ratio_best"]))
            print("  - %s, %s: best on %s%s" % (mode, HEADS[s], at, ratio))
    # the must-show of issue 11: ends+tangents no slower than IPOPT; free >= 2x faster than
    # every peer that reaches the best answer on every row
    ip = stats.get(("ends+tangents", "ipopt"))
    if ip and ip["ratio"]:
        med = np.median(ip["ratio"])
        print("- must-show, ends+tangents: median fit / IPOPT CPU time %.2f over all rows, %s "
              "over those where IPOPT reaches the best (no slower: <= 1) -> %s"
              % (med, "%.2f" % np.median(ip["ratio_best"]) if ip["ratio_best"] else "none",
                 "met" if med <= 1.0 else "NOT met"))
    else:
        print("- must-show, ends+tangents vs IPOPT: IPOPT not built")
    for s in SOLVERS[1:]:
        st = stats.get(("free", s))
        if not st or not st["ratio"]:
            continue
        rows = sum(b[1] for b in stats[("free", "fit")]["best"].values())
        all_best = sum(b[0] for b in st["best"].values()) == rows
        if all_best:
            med = np.median(st["ratio"])
            print("- must-show, free: %s reaches the best on every row; median fit / it %.2f "
                  "(>= 2x faster: <= 0.5) -> %s" % (HEADS[s], med,
                                                    "met" if med <= 0.5 else "NOT met"))
    print()


def table_warm(names, n=200):
    print("## Warm refits (third control point moved by 0.002·L along (0.6, 0.8), n = %d)\n"
          % n)
    print("| Bézier | mode | warm cost (model evals) | cold cost (model evals) "
          "| R4 warm / R4 cold | warm raised | warm converged | cold converged |")
    print("|---|---|---|---|---|---|---|---|")
    t_eval = model_eval_time(n)
    warm_costs, within = [], [0, 0]
    for mode, kw in MODES.items():
        for name in names:
            try:
                cold = fit(bezier_points(name, n), **kw)
            except ElasticaError as exc:
                print("| %s | %s | cold fit of the Bézier raised: %s |" % (name, mode, exc))
                continue
            control = np.array(BEZIERS[name], dtype=float)
            control[2] += 0.002 * cold.length * np.array([0.6, 0.8])
            pts2 = bezier(control, np.linspace(0.0, 1.0, n))
            t_cold, cold2 = cpu(lambda: fit(pts2, **kw))
            raised, warm, t_warm = "no", None, None
            try:
                t_warm, warm = cpu(lambda: fit(pts2, start=cold.elastica, **kw))
            except ElasticaError as exc:
                raised = "yes: %s" % exc
            t_eval = model_eval_time(n, reps=100, fresh=True)     # this row's unit
            if warm is not None:
                warm_costs.append(t_warm / t_eval)
                ratio = warm.R4 / cold2.R4 if cold2.R4 > 0 else 1.0
                within[0] += ratio <= 1.02
            within[1] += 1
            print("| %s | %s | %s | %.0f | %s | %s | %s | %s |"
                  % (name, mode, fmt(t_warm and t_warm / t_eval, "%.0f"), t_cold / t_eval,
                     fmt(warm and ratio, "%.4f"), raised, warm and warm.converged,
                     cold2.converged))
    print()
    print("- model evaluation at n = %d: %.3f ms CPU" % (n, 1e3 * model_eval_time(n)))
    if warm_costs:
        print("- median warm cost: %.0f model evaluations" % np.median(warm_costs))
    print("- warm R4 within 2 %% of cold: %d of %d" % tuple(within))
    print()


def table_scaling(max_n):
    sizes = [n for n in (100, 1000, 10000, 100000) if n <= max_n]
    print("## Scaling (free mode)\n")
    print("| Bézier | n | fit CPU (s) | model eval CPU (ms) | cost (model evals) "
          "| time(n) / time(10000) | R4 |")
    print("|---|---|---|---|---|---|---|")
    for name in ("C-shallow", "S-symmetric"):
        rows = []
        for n in sizes:
            pts = bezier_points(name, n)
            t_fit, res = cpu(lambda: fit(pts))
            rows.append((n, t_fit, model_eval_time(n), res.R4))
        ref = dict((r[0], r[1]) for r in rows).get(10000)
        for n, t_fit, t_eval, r in rows:
            print("| %s | %d | %.3f | %.3f | %.0f | %s | %.4g |"
                  % (name, n, t_fit, 1e3 * t_eval, t_fit / t_eval,
                     "%.2f" % (t_fit / ref) if ref else "—", r))
    print()


def table_batch(names):
    from batch_bench import SAMPLES, batch_table, markdown
    curves = [bezier_points(name, n) for n in SAMPLES for name in names]
    print("## Batch (fit_many, %d curves: %d Béziers × %s samples; wall times)\n"
          % (len(curves), len(names), "/".join(map(str, SAMPLES))))
    print(markdown(batch_table(curves)))
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", choices=["cold", "warm", "scaling", "batch", "all"],
                    default="cold")
    ap.add_argument("--quick", action="store_true", help="first 4 Béziers only")
    ap.add_argument("--max-n", type=int, default=100000, help="largest n of the scaling table")
    args = ap.parse_args()
    names = list(BEZIERS)[:4] if args.quick else list(BEZIERS)
    # the shape-space table of the starts is built once per process (~40 ms): built here,
    # before any timing, so that the first row does not carry it
    fit(bezier_points("C-shallow", 50))
    tables = ["cold", "warm", "scaling", "batch"] if args.table == "all" else [args.table]
    if "cold" in tables:
        table_cold(names)
    if "warm" in tables:
        table_warm(names)
    if "scaling" in tables:
        table_scaling(args.max_n)
    if "batch" in tables:
        table_batch(names)


if __name__ == "__main__":
    main()
