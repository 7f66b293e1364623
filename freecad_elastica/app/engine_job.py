"""One engine call in a separate plain-Python process (``python -m freecad_elastica.app.engine_job``).

Imports the engine only, never FreeCAD, so any interpreter with numpy,
scipy and nlopt runs it.  Protocol (gui/fit_worker.py speaks it): the
request, pickled, on stdin: ``{"call": "piecewise" | "sections", "args": (...),
"kwargs": {...}}`` (``fit_piecewise`` or ``rationalize_sections``); progress
lines ``progress <single fits so far>`` on stderr; the reply, pickled, on
stdout: ``{"ok": True, "result": ...}`` or ``{"ok": False, "error": <class
name>, "message": ..., "user_error": bool}`` (``user_error``: a ValueError,
something the designer can fix).
"""

import pickle
import sys
import traceback

#: the engine calls a job may make
CALLS = ("piecewise", "sections")


def _count_single_fits():
    """Print a progress line at every single-piece fit of the piecewise search."""
    from ..engine.piecewise import driver
    inner = getattr(driver, "_lead_fit", None)
    if inner is None:  # the engine moved it: no progress, the fit still runs
        return
    done = [0]

    def counted(*args, **kwargs):
        result = inner(*args, **kwargs)
        done[0] += 1
        sys.stderr.write("progress %d\n" % done[0])
        sys.stderr.flush()
        return result

    driver._lead_fit = counted  # this process only lives for this one call


def run(request, progress=False):
    """The engine's answer to ``request``; ``progress`` prints progress lines (job process only)."""
    if request["call"] not in CALLS:
        raise ValueError("unknown engine call %r" % (request["call"],))
    if progress:
        _count_single_fits()
    if request["call"] == "sections":  # a surface's family of sections (surface_fit)
        from ..engine import rationalize_sections
        return rationalize_sections(*request["args"], **request["kwargs"])
    from ..engine.piecewise import fit_piecewise
    return fit_piecewise(*request["args"], **request["kwargs"])


def main(stdin=None, stdout=None):
    stdin = stdin or sys.stdin.buffer
    stdout = stdout or sys.stdout.buffer
    try:
        reply = {"ok": True, "result": run(pickle.load(stdin), progress=True)}
    except Exception as exc:
        reply = {"ok": False, "error": type(exc).__name__, "user_error": isinstance(exc, ValueError),
                 "message": str(exc) if isinstance(exc, ValueError) else traceback.format_exc()}
    stdout.write(pickle.dumps(reply, protocol=pickle.HIGHEST_PROTOCOL))
    stdout.flush()


if __name__ == "__main__":
    main()
