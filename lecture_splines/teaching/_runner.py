"""Run one submitted notebook inside the grading sandbox and write its answers as data.

This file is copied into the sandbox and run there (``python _runner.py JOB``): it
imports nothing of ``lecture_splines.teaching`` (hidden in the sandbox), only nbclient.
Nothing it writes is trusted. The trusted side (:mod:`.trusted`) reads ``answers.json``
as plain JSON, bounded in size, and checks the answers in a process that no student code
has touched: a submission that forges this file has only chosen its own answers.

``JOB/prepared.ipynb`` is the notebook to run, prepared by :mod:`.trusted`: the student's
cells in their order, without the graded test cells and the demos, each marked with
``metadata.lecture_splines_grading`` = ``{"index": i, "capture": key or None}``. After a
cell with a ``capture`` key, the kernel writes the value of ``answer`` (or of
``STUDENT_ID``) as JSON to ``JOB/answers/<key>.json`` (see :func:`encode`); before an
answer cell, ``answer`` is reset, so a cell that raises before assigning it leaves no
stale answer. The runner writes:

- ``JOB/answers.json``: ``{key: value}`` for every capture key, where value is the
  encoded answer, ``{"$": "error", "ename", "evalue"}`` when the cell raised (a
  SyntaxError included), or ``{"$": "timeout"}`` when it ran out of time;
- ``JOB/executed.ipynb``: the executed notebook (for the student's own outputs in the
  feedback).
"""
import json
import os
import resource
import sys
import time

SENTINEL_KEY = "$"


def encode(value, _depth=0):
    """A JSON-safe form of an answer (runs in the student's kernel; see the module doc)."""
    import fractions
    import math
    import numbers

    if _depth > 24:
        return {"$": "object", "type": "list", "note": "nested too deeply"}
    if value is None or isinstance(value, bool):
        return value
    if value is Ellipsis:
        return {"$": "ellipsis"}
    if isinstance(value, str):
        if len(value) > 200_000:
            return {"$": "object", "type": "str", "note": "too long"}
        return value
    if isinstance(value, int) and type(value).__module__ == "builtins":
        if value.bit_length() > 8192:
            return {"$": "object", "type": "int", "note": "too large"}
        return value
    if isinstance(value, float) and type(value).__module__ == "builtins":
        return value if math.isfinite(value) else {"$": "float", "v": repr(value)}
    if isinstance(value, fractions.Fraction):
        return {"$": "fraction", "v": f"{value.numerator}/{value.denominator}"}
    module = type(value).__module__ or ""
    if module.startswith("numpy"):
        import numpy as np

        if isinstance(value, np.ndarray):
            if value.size > 100_000:
                return {"$": "object", "type": "ndarray", "note": "too large"}
            if value.dtype.kind in "biuf":
                return {"$": "array", "v": encode(value.astype(object).tolist(), _depth + 1)}
            return {"$": "array", "v": encode(value.tolist(), _depth + 1)}
        if isinstance(value, np.generic):
            return encode(value.item(), _depth + 1)
    if module.startswith("sympy"):
        import sympy as sp

        if isinstance(value, sp.MatrixBase):
            return {"$": "matrix", "v": encode(value.tolist(), _depth + 1)}
        if isinstance(value, sp.Tuple):
            return {"$": "tuple", "v": [encode(v, _depth + 1) for v in value]}
        if isinstance(value, sp.Equality):
            return {"$": "sympy_eq", "lhs": sp.sstr(value.lhs, full_prec=True),
                    "rhs": sp.sstr(value.rhs, full_prec=True)}
        if isinstance(value, sp.Basic):
            if isinstance(value, sp.Rational):
                return {"$": "fraction", "v": f"{value.p}/{value.q}"}
            if isinstance(value, sp.Float):
                return encode(float(value), _depth + 1)
            return {"$": "sympy", "v": sp.sstr(value, full_prec=True)}
    if isinstance(value, (list, tuple)):
        if len(value) > 100_000:
            return {"$": "object", "type": type(value).__name__, "note": "too large"}
        items = [encode(v, _depth + 1) for v in value]
        return items if isinstance(value, list) else {"$": "tuple", "v": items}
    if callable(value) and hasattr(value, "__code__") and isinstance(
            getattr(value, "__name__", None), str):
        return {"$": "function", "name": value.__name__[:100]}
    if isinstance(value, numbers.Integral):
        return encode(int(value), _depth + 1)
    if isinstance(value, numbers.Real):
        return encode(float(value), _depth + 1)
    return {"$": "object", "type": type(value).__name__}


def _kernel_prelude(folder: str) -> str:
    import inspect

    return "\n".join([
        "__ls_ns__ = {}",
        f"exec({inspect.getsource(encode)!r}, __ls_ns__)",
        "__ls_encode__ = __ls_ns__['encode']",
        "class __ls_unset_type__:\n    pass\n__ls_unset__ = __ls_unset_type__()",
        "def __ls_capture__(key, get):",
        "    import json, os",
        "    try:",
        "        value = get()",
        "    except BaseException:",
        "        value = __ls_unset__",
        "    if value is __ls_unset__:",
        "        data = {'$': 'unset'}",
        "    else:",
        "        try:",
        "            data = __ls_encode__(value)",
        "            text = json.dumps(data, allow_nan=False)",
        "        except BaseException:",
        "            data = {'$': 'object', 'type': type(value).__name__, 'note': 'could not be read'}",
        "    text = json.dumps(data, allow_nan=False)",
        f"    with open(os.path.join({folder!r}, key + '.json'), 'w') as fh:",
        "        fh.write(text)",
    ])


def _limits(memory_mb: int, cpu_s: int, nproc: int, fsize_mb: int) -> None:
    """Hard limits for the runner and everything it starts (the kernel inherits them)."""
    for what, value in ((resource.RLIMIT_AS, memory_mb << 20), (resource.RLIMIT_CPU, cpu_s),
                        (resource.RLIMIT_FSIZE, fsize_mb << 20), (resource.RLIMIT_CORE, 0)):
        resource.setrlimit(what, (value, value))
    if nproc > 0:
        resource.setrlimit(resource.RLIMIT_NPROC, (nproc, nproc))


def defer_iri_syntax() -> None:
    """Put off the import of ``rfc3987_syntax`` until an IRI is validated.

    ``import nbformat`` imports jsonschema's format checkers, which import
    ``rfc3987_syntax`` when it is installed (jsonschema >= 4.25, through jupyter-events);
    that module builds three Earley parsers as it is imported: 1.5-2 s of every process
    that reads a notebook (each graded notebook's runner, the graders, the course
    builder), ~5x the rest of the import. Nothing here validates an IRI (no schema of
    nbformat, nbconvert or nbgrader uses that format). A stand-in module takes its place
    and imports the real one on first use, so an IRI check, if any, behaves as before.
    (Here, not in :mod:`lecture_splines.teaching`, because this file runs alone in the
    sandbox; the package calls it from its ``__init__``.)
    """
    import importlib
    import importlib.util
    import types

    name = "rfc3987_syntax"
    if name in sys.modules or importlib.util.find_spec(name) is None:
        return
    stand_in = types.ModuleType(name, "rfc3987_syntax, imported on first use")

    def real():
        if sys.modules.get(name) is stand_in:
            del sys.modules[name]
        return importlib.import_module(name)

    def attribute(attr):  # (not for dunders: the import system asks for __path__ etc.)
        if attr.startswith("__"):
            raise AttributeError(attr)
        return getattr(real(), attr)

    stand_in.is_valid_syntax = lambda term, value: real().is_valid_syntax(term, value)
    stand_in.__getattr__ = attribute
    sys.modules[name] = stand_in


def main(job: str) -> int:
    settings = json.load(open(os.path.join(job, "settings.json")))
    _limits(settings["memory_mb"], settings["cpu_s"], settings["nproc"], settings["fsize_mb"])
    defer_iri_syntax()
    import nbformat
    from nbclient import NotebookClient

    timeout = int(settings["timeout"])
    nb = nbformat.read(os.path.join(job, "prepared.ipynb"), as_version=4)
    folder = os.path.join(job, "answers")
    os.makedirs(folder, exist_ok=True)
    keys = {}  # cell position -> capture key
    cells = [nbformat.v4.new_code_cell(_kernel_prelude(folder))]
    for cell in nb.cells:
        meta = cell.metadata.get("lecture_splines_grading", {})
        key = meta.get("capture")
        if cell.cell_type == "code" and key is not None:
            if key != "STUDENT_ID":
                cells.append(nbformat.v4.new_code_cell("answer = __ls_unset__"))
            keys[len(cells)] = key
            cells.append(cell)
            name = "STUDENT_ID" if key == "STUDENT_ID" else "answer"
            cells.append(nbformat.v4.new_code_cell(f"__ls_capture__({key!r}, lambda: {name})"))
        else:
            cells.append(cell)
    run = nbformat.v4.new_notebook(cells=cells, metadata=nb.metadata)
    timed_out = set()

    def on_executed(cell, cell_index, execute_reply):
        content = (execute_reply or {}).get("content", {})
        if content.get("ename") == "LSCellTimeout":
            timed_out.add(cell_index)

    client = NotebookClient(
        run, timeout=timeout, interrupt_on_timeout=True, allow_errors=True,
        error_on_timeout={"ename": "LSCellTimeout", "evalue": f"{timeout}", "traceback": []},
        kernel_name="python3", startup_timeout=120, on_cell_executed=on_executed,
        resources={"metadata": {"path": os.getcwd()}})
    started = time.monotonic()
    try:
        client.execute()
    except Exception as exc:  # the kernel died: what was captured so far still counts
        print(f"runner: {type(exc).__name__}: {str(exc)[:300]}", file=sys.stderr)
    answers = {}
    for position, key in keys.items():
        cell = run.cells[position]
        errors = [o for o in cell.get("outputs", []) if o.get("output_type") == "error"]
        if position in timed_out:
            answers[key] = {"$": "timeout"}
        elif errors:
            answers[key] = {"$": "error", "ename": str(errors[-1].get("ename", ""))[:100],
                            "evalue": str(errors[-1].get("evalue", ""))[:300]}
        else:
            path = os.path.join(folder, key + ".json")
            try:
                with open(path) as fh:
                    answers[key] = json.loads(fh.read(20 << 20))
            except (OSError, ValueError):
                answers[key] = {"$": "missing"}
    with open(os.path.join(job, "answers.json"), "w") as fh:
        json.dump({"answers": answers, "seconds": time.monotonic() - started}, fh)
    executed = [c for i, c in enumerate(run.cells)
                if "lecture_splines_grading" in c.metadata]
    nbformat.write(nbformat.v4.new_notebook(cells=executed), os.path.join(job, "executed.ipynb"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
