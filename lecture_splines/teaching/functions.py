"""A function a student wrote, called on hidden data in a sandbox of its own.

A task that asks for a function (the Thomas sweep, c0..c3 of a segment, N_{i,p}(u) by
Cox–de Boor, ...) has its answer cell assign the function (``answer = thomas``). While
grading, the kernel hands out only its name; the trusted side takes the *text* of the
answer cell from the submission (plain data) and builds a :class:`FunctionAnswer`. A
checker calls ``answer.run_calls(inputs)`` (through
:func:`lecture_splines.exercises._functions.call_each`, which calls a real function
directly in a student's own kernel) with inputs it draws fresh at grading time: each
call runs in a new sandbox (:mod:`.sandbox`) where the package, scipy and sympy are empty
folders, so calling their solvers does not pass; the results come back as JSON data.
"""
from __future__ import annotations

import importlib.util
import json
import shutil
import tempfile
from pathlib import Path

from . import sandbox
from .answers import MAX_BYTES, NotAnAnswerFile, decode

__all__ = ["FunctionAnswer", "hidden_packages"]

FN_RUNNER = Path(__file__).resolve().with_name("_fn_runner.py")
#: What a student's function may not call while graded (besides lecture_splines itself).
SOLVERS = ("scipy", "sympy", "mpmath", "splines", "geomdl")


def hidden_packages() -> list[Path]:
    out = [sandbox.PACKAGE]
    for name in SOLVERS:
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError):
            continue
        for loc in (spec.submodule_search_locations or []) if spec else []:
            out.append(Path(loc).resolve())
    return out


class FunctionAnswer:
    """The function of a task's answer cell, as the trusted side holds it: its name and
    the cell's text (``source``: that text, or the texts of the earlier function tasks'
    answer cells and then this one's, run in order); :meth:`run_calls` calls it on
    inputs in a sandbox."""

    def __init__(self, name: str, source: str | list[str] = "", lane: int = 0,
                 sandboxed: bool = True,
                 workdir: Path | None = None):
        self.name, self.source = name, source
        self.lane, self.sandboxed, self.workdir = lane, sandboxed, workdir

    def __repr__(self) -> str:
        return f"<function {self.name} (your answer cell)>"

    def run_calls(self, inputs: list[list], seconds: float = 2.0) -> dict:
        """``{"defined": bool, "error": text, "results": [("value", v) | ("error", text)
        | ("timeout", None)]}`` for each argument list in ``inputs`` (plain JSON)."""
        base = Path(self.workdir) if self.workdir else None
        job = Path(tempfile.mkdtemp(prefix="ls-fn-", dir=base))
        try:
            (job / "fn.json").write_text(json.dumps({"source": self.source, "name": self.name,
                                                     "inputs": inputs, "seconds": seconds}))
            limits = sandbox.Limits(timeout=int(seconds) + 1,
                                    wall_s=10 + seconds * (4 + len(inputs)), memory_mb=2048,
                                    cpu_s=int(30 + seconds * (4 + len(inputs))))
            sandbox.run(job, ".", limits, self.lane, self.sandboxed, hide=hidden_packages(),
                        script=FN_RUNNER)
            return _read_outputs(job / "outputs.json", len(inputs))
        finally:
            shutil.rmtree(job, ignore_errors=True)


def _read_outputs(path: Path, n: int) -> dict:
    lost = {"defined": False, "error": "the cell stopped before the function was defined",
            "results": []}
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
        if len(raw) > MAX_BYTES:
            return lost
        doc = json.loads(raw.decode("utf-8"))
    except (OSError, ValueError, UnicodeDecodeError, RecursionError):
        return lost
    if isinstance(doc, dict) and doc.get("stub") is True:
        return {"defined": True, "stub": True, "error": "", "results": []}
    if not isinstance(doc, dict) or not doc.get("defined"):
        err = doc.get("error") if isinstance(doc, dict) else ""
        return {"defined": False, "error": str(err or lost["error"])[:300], "results": []}
    results = []
    items = doc.get("results") if isinstance(doc.get("results"), list) else []
    for item in items[:n]:
        if not isinstance(item, dict):
            results.append(("error", "no result"))
        elif "value" in item:
            try:
                results.append(("value", decode(item["value"])))
            except (NotAnAnswerFile, RecursionError, ValueError, OverflowError):
                results.append(("error", "the result could not be read"))
        elif item.get("timeout"):
            results.append(("timeout", None))
        else:
            results.append(("error", str(item.get("error", ""))[:300]))
    while len(results) < n:
        results.append(("error", "no result (the run stopped)"))
    return {"defined": True, "error": "", "results": results}
