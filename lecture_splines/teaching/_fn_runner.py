"""Call a function a student wrote on hidden inputs, inside a grading sandbox.

Copied into the sandbox with ``_runner.py`` and run there (``python _fn_runner.py JOB``),
where ``lecture_splines`` and the other solvers (scipy, sympy) are empty folders: what a
student's function computes, it computes itself, with numpy and math. ``JOB/fn.json``:
``{"source": [the earlier function-task answer cells, this answer cell], "name": the
function, "inputs": [[arg, ...], ...],
"seconds": per call}``; inputs are plain JSON (lists become float arrays where they are
numbers). ``JOB/outputs.json``: one entry per input, ``{"value": encoded}``, ``{"error":
"Name: text"}`` or ``{"timeout": true}``; plus ``"defined"`` (False, with ``"error"``, when
the cell did not define the function). Nothing here is trusted: the checks read the
outputs as data (:mod:`.functions`).
"""
import json
import math
import os
import signal
import sys


class _Late(BaseException):
    pass


def _arg(value):
    import numpy as np

    if isinstance(value, list):
        try:
            a = np.array(value, dtype=float)
        except (TypeError, ValueError):
            return [_arg(v) for v in value]
        return a
    return value


def main(job: str) -> int:
    settings = json.load(open(os.path.join(job, "settings.json")))
    sys.path.insert(0, job)
    import _runner

    _runner._limits(settings["memory_mb"], settings["cpu_s"], settings["nproc"],
                    settings["fsize_mb"])
    task = json.load(open(os.path.join(job, "fn.json")))
    import numpy as np

    out = {"defined": True, "results": []}

    def late(signum, frame):
        raise _Late()

    signal.signal(signal.SIGALRM, late)
    ns = {"np": np, "numpy": np, "math": math, "__name__": "__student__"}
    sources = task["source"] if isinstance(task["source"], list) else [task["source"]]
    for k, source in enumerate(sources):  # the earlier function cells, then this one
        signal.setitimer(signal.ITIMER_REAL, float(task["seconds"]) * 4)
        try:
            exec(compile(str(source), "<your answer cell>", "exec"), ns)
        except _Late:
            pass
        except BaseException as exc:  # the function may be defined before the cell fails
            if k == len(sources) - 1:
                out["cell_error"] = f"{type(exc).__name__}: {str(exc)[:200]}"
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    fn = ns.get(task["name"])

    def _stub():
        ...

    code = getattr(fn, "__code__", None)
    if code is not None and code.co_code == _stub.__code__.co_code and not code.co_names:
        out["stub"] = True  # the skeleton of the student copy: nothing written yet
    if not callable(fn):
        out["defined"] = False
        out["error"] = out.get("cell_error", "")
    else:
        for args in task["inputs"]:
            signal.setitimer(signal.ITIMER_REAL, float(task["seconds"]))
            try:
                value = fn(*[_arg(a) for a in args])
                signal.setitimer(signal.ITIMER_REAL, 0)
                out["results"].append({"value": _runner.encode(value)})
            except _Late:
                out["results"].append({"timeout": True})
            except BaseException as exc:
                signal.setitimer(signal.ITIMER_REAL, 0)
                out["results"].append({"error": f"{type(exc).__name__}: {str(exc)[:200]}"})
    text = json.dumps(out, allow_nan=False)
    with open(os.path.join(job, "outputs.json"), "w") as fh:
        fh.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
