"""Tasks whose answer is a function the student writes: calling it on test inputs.

A checker of such a task draws its inputs, calls :func:`call_each`, and compares each
result with the package's own (without showing it). In the student's notebook the
function is called right there; while an assignment is graded, ``answer`` is the
grader's stand-in for the function (it has ``run_calls``), which calls the text of the
student's answer cell in a sandbox where the package, scipy and sympy are missing, on
inputs drawn fresh at grading time. So a function that calls the package's solvers
passes no graded check; :func:`call_each` says so in the notebook already.
"""
from __future__ import annotations

import contextlib
import threading
import types

import numpy as np

from ..i18n import gettext as _
from . import _core
from ._core import AnswerError

__all__ = ["FORBIDDEN", "NotWritten", "call_each", "is_stub"]

#: Packages whose solvers a student's function may not call.
FORBIDDEN = ("lecture_splines", "scipy", "sympy", "mpmath", "splines", "geomdl")


class NotWritten(AnswerError):
    """The function is still the student copy's skeleton (its body is ``...``)."""


def _stub():
    ...  # what the skeleton's body compiles to


def is_stub(fn) -> bool:
    """Whether ``fn`` does nothing but return None (the skeleton ``def f(...): ...``)."""
    code = getattr(fn, "__code__", None)
    return code is not None and code.co_code == _stub.__code__.co_code \
        and not code.co_names and code.co_consts[:1] in ((None,), ())


def _module_of(value) -> str:
    mod = getattr(value, "__module__", None) or getattr(value, "__name__", "")
    if isinstance(value, types.ModuleType):
        mod = value.__name__
    return mod if isinstance(mod, str) else ""


def _uses(fn, seen=None) -> list[str]:
    """The forbidden things a Python function refers to (by its global names)."""
    seen = set() if seen is None else seen
    if id(fn) in seen or not hasattr(fn, "__code__"):
        return []
    seen.add(id(fn))
    found = []
    codes = [fn.__code__]
    closure = dict(zip(fn.__code__.co_freevars, fn.__closure__ or ()))
    for name, cell in closure.items():  # names of the enclosing function (or cell)
        try:
            value = cell.cell_contents
        except ValueError:
            continue
        if _module_of(value).split(".")[0] in FORBIDDEN:
            found.append(name)
        elif isinstance(value, types.FunctionType):
            found += _uses(value, seen)
    while codes:
        code = codes.pop()
        codes.extend(c for c in code.co_consts if isinstance(c, types.CodeType))
        for name in code.co_names:
            value = fn.__globals__.get(name)
            if value is None:
                continue
            if _module_of(value).split(".")[0] in FORBIDDEN:
                found.append(name)
            elif isinstance(value, types.FunctionType):
                found += _uses(value, seen)
    return sorted(set(found))




def call_each(fn, inputs: list[list], seconds: float = 2.0) -> list[tuple[str, object]]:
    """``[("value", result) | ("error", "Name: text") | ("timeout", None)]``, one per
    argument list in ``inputs`` (plain lists; numbers become float arrays).

    Raises AnswerError when ``fn`` is not a function, was not defined, or calls the
    package's (or scipy's, sympy's) solvers."""
    if hasattr(fn, "run_calls"):  # grading: the sandboxed text of the answer cell
        with _unclocked():  # the sandbox bounds its own time
            got = fn.run_calls(inputs, seconds)
        if got.get("stub"):
            raise NotWritten(_not_written(fn.name))
        if not got["defined"]:
            raise AnswerError(_("your answer cell did not define the function {name} "
                                "({error})").format(name=fn.name, error=got["error"] or "-"))
        return got["results"]
    if not callable(fn) or not hasattr(fn, "__code__"):
        raise AnswerError(_("the answer should be your function itself (`answer = "
                            "name_of_your_function`), got a {type}").format(
            type=type(fn).__name__))
    if is_stub(fn):
        raise NotWritten(_not_written(fn.__name__))
    used = _uses(fn)
    if used:
        raise AnswerError(_("your function uses {names}, from a package that solves the task "
                            "for you; write the algorithm yourself, with np and math only (when "
                            "the assignment is graded, those packages are not there)").format(
            names=", ".join(used)))
    out = []
    with _unclocked():  # each call has its own bound instead
        for args in inputs:
            call = [np.array(a, dtype=float) if isinstance(a, list) and _numeric(a) else a
                    for a in args]
            try:
                with _per_call(seconds):
                    out.append(("value", fn(*call)))
            except _Late:
                out.append(("timeout", None))
            except Exception as exc:  # the student's own code, in their own kernel
                out.append(("error", f"{type(exc).__name__}: {str(exc)[:200]}"))
    return out


def _not_written(name: str) -> str:
    return _("write the body of `{name}` (replace `...` with your code), then run the cell "
             "and this check again").format(name=name)


class _Late(Exception):
    pass


#: The checker's clock paused while the student's calls are bounded one by one.
_unclocked = _core._paused


@contextlib.contextmanager
def _per_call(seconds: float):
    """A bound on one call of the student's function in their own kernel: a watchdog of
    its own (:class:`._core._Watch`), in any thread."""
    watch = _core._Watch(seconds)
    dog = threading.Thread(target=watch.run, name="lecture-splines call watchdog", daemon=True)
    dog.start()
    late = False
    try:
        yield
    except _core._OutOfTime:
        late = True
    finally:
        while True:  # its exception may arrive while it is being stopped
            try:
                watch.stop()
                break
            except _core._OutOfTime:
                late = True
    if late or watch.fired:
        raise _Late()


def _numeric(a) -> bool:
    try:
        np.array(a, dtype=float)
    except (TypeError, ValueError):
        return False
    return True
