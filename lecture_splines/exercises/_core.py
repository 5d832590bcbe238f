"""What every checker shares: the result object, reading answers, the safety net.

A checker takes the student's answer in any reasonable form (a SymPy expression, a
string in the lecture's names, a number, a list, an array, Fractions), compares it with
what the package derived or computed, and returns a :class:`CheckResult`. It never
raises: an unanswered task (``...`` or ``None``) and an unreadable answer are messages
too. Wrong answers get a hint that says *what* is wrong, never the solution.
"""
from __future__ import annotations

import contextlib
import ctypes
import functools
import html
import numbers
import re
import threading
import time
from fractions import Fraction

import numpy as np
import sympy as sp

from ..i18n import N_, get_language, ngettext, number
from ..i18n import gettext as _
from ._parse import NotAnAnswer, bound_sympy, parse_answer

__all__ = ["NO_ANSWER", "AnswerError", "CheckResult", "Checked", "TIME_LIMIT", "checker", "task_data"]

#: Seconds a checker may spend on one answer; then it gives up with a message.
TIME_LIMIT = 1.5
#: Most numbers in an array answer.
MAX_ENTRIES = 400

_MARKS = {"correct": "✔", "wrong": "✘", "unanswered": "…", "unreadable": "?"}
_HEADINGS = {
    "correct": N_("Correct"),
    "wrong": N_("Not yet"),
    "unanswered": N_("Not answered yet"),
    "unreadable": N_("Could not read your answer"),
}
_COLOURS = {"correct": "#1a7f37", "wrong": "#b35900", "unanswered": "#57606a",
            "unreadable": "#b35900"}


class CheckResult:
    """The verdict on one answer: ``ok`` (bool) and a ``message`` for the student.

    Truthy exactly when the answer is right, so ``assert check.x(answer)`` works;
    shows as text, Markdown or HTML in a notebook.
    """

    __slots__ = ("ok", "message", "task", "status")

    def __init__(self, ok: bool, message: str, task: str = "", status: str | None = None):
        self.ok = bool(ok)
        self.message = message
        self.task = task
        self.status = status or ("correct" if ok else "wrong")

    def __bool__(self) -> bool:
        return self.ok

    def _heading(self) -> str:
        task = f" ({_(self.task)})" if self.task else ""
        return f"{_MARKS[self.status]} {_(_HEADINGS[self.status])}{task}"

    def __str__(self) -> str:
        return f"{self._heading()}: {self.message}"

    __repr__ = __str__

    def _repr_markdown_(self) -> str:
        return f"**{self._heading()}**: {self.message}"

    def _repr_html_(self) -> str:
        colour = _COLOURS[self.status]
        return (
            f'<div style="border-left: 4px solid {colour}; padding: 0.3em 0.8em">'
            f'<b style="color: {colour}">{html.escape(self._heading())}</b>: '
            f"{html.escape(self.message)}</div>"
        )


class AnswerError(Exception):
    """The answer cannot be read; the text is shown to the student as is."""


class _OutOfTime(BaseException):
    """Raised in the checking thread when its time is up (a BaseException, so SymPy's own
    ``except Exception`` clauses do not swallow it)."""


_clock = threading.local()
# CPython's PyThreadState_SetAsyncExc: raise an exception in another thread at its next
# bytecode; the second prototype passes NULL, which clears a pending one.
_raise_in = ctypes.PYFUNCTYPE(ctypes.c_int, ctypes.c_ulong, ctypes.py_object)(
    ("PyThreadState_SetAsyncExc", ctypes.pythonapi))
_clear_in = ctypes.PYFUNCTYPE(ctypes.c_int, ctypes.c_ulong, ctypes.c_void_p)(
    ("PyThreadState_SetAsyncExc", ctypes.pythonapi))


class _Watch:
    """The clock of one check: a deadline that stops while the checker computes its own
    task data (:func:`task_data`)."""

    def __init__(self, seconds: float):
        self.thread_id = threading.get_ident()
        self.deadline = time.monotonic() + seconds
        self.paused_at = None
        self.done = False
        self.fired = False
        self.lock = threading.Lock()
        self.wake = threading.Event()

    def run(self):
        """The watchdog: when the deadline passes, raise _OutOfTime in the checking thread
        (again every 0.1 s, in case some code caught it), until the check has ended."""
        while True:
            with self.lock:
                if self.done:
                    return
                now = time.monotonic()
                left = None if self.paused_at is not None else self.deadline - now
                if left is not None and left <= 0:
                    self.fired = True
                    _raise_in(self.thread_id, _OutOfTime)
                    left = 0.1
            self.wake.wait(0.05 if left is None else min(left, 0.1))
            self.wake.clear()

    def pause(self):
        with self.lock:
            if self.paused_at is None:
                self.paused_at = time.monotonic()

    def resume(self):
        with self.lock:
            if self.paused_at is not None:
                self.deadline += time.monotonic() - self.paused_at
                self.paused_at = None
        self.wake.set()

    def stop(self):
        with self.lock:
            self.done = True
            if self.fired:  # a pending exception not yet raised must not escape the check
                _clear_in(self.thread_id, None)
        self.wake.set()


@contextlib.contextmanager
def _time_limit(seconds: float):
    """Raise _OutOfTime in this thread after ``seconds`` spent on the answer. A watchdog
    thread keeps the time, so it works in any thread and beside any other timer (no
    signals). Time spent in :func:`task_data` blocks (the checker's own derivations,
    cached) is not counted."""
    if getattr(_clock, "watch", None) is not None:  # a check inside a check: one clock
        yield
        return
    watch = _Watch(seconds)
    dog = threading.Thread(target=watch.run, name="lecture-splines check watchdog", daemon=True)
    _clock.watch = watch
    dog.start()
    out_of_time = False
    try:
        yield
    except _OutOfTime:
        out_of_time = True
    finally:
        while True:  # the watchdog's exception may arrive while it is being stopped
            try:
                watch.stop()
                break
            except _OutOfTime:
                out_of_time = True
        _clock.watch = None
    if out_of_time or watch.fired:
        raise _OutOfTime()


@contextlib.contextmanager
def _paused():
    """The check's clock stopped for the block (nothing to do without a clock, or when it
    is stopped already: an inner block does not restart it early)."""
    watch = getattr(_clock, "watch", None)
    if watch is None or watch.paused_at is not None:
        yield
        return
    watch.pause()
    try:
        yield
    finally:
        watch.resume()


class TaskDataError(ValueError):
    """A checker's own task parameters are invalid (the lecturer's input, not the answer)."""


@contextlib.contextmanager
def task_data(argument: str):
    """Wrap the checker's own computation from its task parameters: a failure there is
    the task's fault (a ValueError naming ``argument``), never blamed on the answer.
    Its time does not count against the answer's time limit."""
    try:
        with _paused():
            yield
    except (_OutOfTime, TaskDataError):
        raise
    except Exception as exc:
        raise TaskDataError(f"{argument}: the task's data is invalid ({type(exc).__name__}: "
                         f"{exc}); this is not the student's answer's fault") from exc


def _contains_ellipsis(value, depth=0) -> bool:
    if value is ... or value is None:
        return True
    if depth > 4:
        return False
    if isinstance(value, (list, tuple)) and len(value) <= MAX_ENTRIES:
        return any(_contains_ellipsis(v, depth + 1) for v in value)
    if isinstance(value, np.ndarray) and value.dtype == object and value.size <= MAX_ENTRIES:
        return any(_contains_ellipsis(v, depth + 1) for v in value.ravel())
    return False


def checker(task: str):
    """Decorate a checker ``f(answer, ...) -> (ok, message)`` or CheckResult.

    Handles the unanswered case, turns AnswerError and any other exception from
    reading the answer into a message, and stamps the task name on the result.
    """
    def decorate(fn):
        @functools.wraps(fn)
        def wrapper(answer=..., *args, **kwargs):
            shell = _notebook_answer(answer)
            if isinstance(answer, Checked):
                if answer.task != task:  # nothing assigned since another task's check
                    return CheckResult(False, _stale(answer.task, shell), task, "unanswered")
                answer = answer.value  # this task's check, run again
            if shell is not None:  # the notebook's `answer` now belongs to this task
                shell.user_ns["answer"] = Checked(task, answer)
            if _contains_ellipsis(answer):
                what = _("replace `...` in `answer = ...` with your answer, then run "
                         "the cell again")
                if answer is not ... and answer is not None:
                    what = _("some entries are still `...` (or None); fill them all in")
                return CheckResult(False, what, task, "unanswered")
            try:
                with _time_limit(TIME_LIMIT):
                    out = fn(answer, *args, **kwargs)
            except _OutOfTime:
                return CheckResult(
                    False,
                    _("not an answer: checking it took longer than {seconds} s; write it "
                      "as a short formula or plain numbers").format(seconds=number(TIME_LIMIT)),
                    task,
                    "unreadable",
                )
            except TaskDataError:
                raise  # the task's fault: the lecturer must see it
            except (AnswerError, NotAnAnswer) as exc:
                return CheckResult(False, str(exc), task, "unreadable")
            except Exception as exc:  # never crash a student's notebook
                return CheckResult(False, _unreadable(exc), task, "unreadable")
            if isinstance(out, CheckResult):
                out.task = out.task or task
                return out
            ok, message = out
            return CheckResult(ok, message, task)

        wrapper.task = task
        return wrapper

    return decorate


class Checked:
    """The notebook's ``answer`` once a task's check has read it.

    Every check cell leaves ``answer`` as ``Checked(task, value)``: running the same check
    again reads ``value``, but the next task's check sees that no new answer was assigned
    (say, because the answer cell raised before its ``answer = ...``) instead of checking
    the previous task's answer against the wrong task. ``Checked(None, ...)``
    (:data:`NO_ANSWER`) is what the setup cell assigns: nothing answered yet, so a first
    answer cell that raises gets the same true message.
    """

    __slots__ = ("task", "value")

    def __init__(self, task: str | None, value):
        self.task = task
        self.value = value

    def __repr__(self) -> str:
        if self.task is None:
            return _("<no answer yet>")
        text = repr(self.value)
        text = text if len(text) <= 200 else text[:200] + "..."
        return _("<your answer to {task} (already checked): {text}>").format(task=_(self.task),
                                                                             text=text)


#: The notebook's ``answer`` before the first task (assigned by the setup cell).
NO_ANSWER = Checked(None, ...)


def _shell():
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with Jupyter
        return None
    shell = get_ipython()
    return shell if shell is not None and isinstance(getattr(shell, "user_ns", None), dict) else None


def _notebook_answer(answer):
    """The IPython shell when ``answer`` is the notebook's variable ``answer``, else None."""
    shell = _shell()
    if shell is None or "answer" not in shell.user_ns or shell.user_ns["answer"] is not answer:
        return None
    return shell


def _stale(previous: str, shell) -> str:
    """Why a check got an answer that was already checked for another task."""
    head = _("no answer given for this task")
    if previous is not None:
        head = _("no answer given for this task (`answer` still holds your answer to "
                 "{task})").format(task=_(previous))
    last = getattr(shell or _shell(), "last_execution_result", None)
    error = getattr(last, "error_in_exec", None) if last is not None else None
    before = getattr(last, "error_before_exec", None) if last is not None else None
    if isinstance(before, SyntaxError) or isinstance(error, SyntaxError):
        return _("The answer cell did not run (a syntax error). Fix it, run it again, then "
                 "this check.")
    if isinstance(error, KeyboardInterrupt):
        return _("The answer cell was stopped before it finished (it ran out of time: an endless "
                 "loop?). Fix it, run it again, then this check.")
    if error is not None:
        text = str(error).strip()
        text = text if len(text) <= 200 else text[:200] + "..."
        return _("{head}: the cell run before this check raised {error}{text}. Fix the error in "
                 "your answer cell, run it again, then this check.").format(
            head=head, error=type(error).__name__, text=": " + text if text else "")
    return _("{head}: assign `answer = ...` in the answer cell above, run it, then run this "
             "check.").format(head=head)


def _unreadable(exc) -> str:
    if isinstance(exc, (AnswerError, NotAnAnswer)):
        return str(exc)
    return _("{error}: {text}. Check the form of your answer (see the task text for the "
             "accepted forms).").format(error=type(exc).__name__, text=str(exc).rstrip("."))


# --- reading expressions -------------------------------------------------------

def to_expr(answer, symbols: dict[str, sp.Symbol], aliases: dict[str, str] | None = None,
            what: str = N_("your answer")) -> sp.Expr:
    """``answer`` as a SymPy expression in the lecture's ``symbols``.

    ``symbols`` maps the names a student types (``"p_im1"``, ``"tau"``) to the
    package's symbols; ``aliases`` maps other spellings (``"p_{i-1}"``) to those names.
    A string is read by the whitelisted grammar of :mod:`._parse` (never evaluated);
    a SymPy object is held to the same bounds. Symbols of the student's own making are
    matched by name, whatever their assumptions, so ``sp.Symbol("tau")`` counts as the
    lecture's tau.
    """
    what = _(what)  # the caller's N_() or already translated text
    aliases = dict(aliases or {})
    by_name = dict(symbols)
    for written, name in aliases.items():
        by_name.setdefault(written, symbols[name])
    for name, sym in symbols.items():
        by_name.setdefault(sym.name, sym)
    if isinstance(answer, str):
        if not answer.strip():
            raise AnswerError(_("{what} is an empty string").format(what=what))
        try:
            expr = parse_answer(answer, symbols, aliases)
        except NotAnAnswer as exc:
            name = getattr(exc, "name", None)
            if name is not None:
                raise AnswerError(
                    _("{what} uses {name}, which is not one of the names of this task: "
                      "{names}").format(what=what, name=name, names=", ".join(symbols))) from None
            first = list(symbols)[:2]  # an example in this task's own names
            example = " - ".join([f"2*{first[0]}"] + first[1:]) if first else "2*3"
            raise AnswerError(
                _("{what} could not be parsed as a formula ({error}). Write it with the names "
                  "{names}, e.g. \"{example}\".").format(what=what, error=exc, example=example,
                                                         names=", ".join(symbols))) from None
        if isinstance(expr, list):
            raise AnswerError(_("{what} should be one formula, not a list").format(what=what))
    elif isinstance(answer, (bool, np.bool_)):
        raise AnswerError(_("{what} is a truth value ({value}); a formula or number is "
                            "needed").format(what=what, value=answer))
    elif isinstance(answer, (numbers.Number, Fraction, np.number)):
        expr = _exact(answer, what)
    elif isinstance(answer, sp.Basic):
        if isinstance(answer, sp.Eq):
            raise AnswerError(_("{what} is an equation; give only the right-hand "
                                "side").format(what=what))
        expr = bound_sympy(answer)
    else:
        raise AnswerError(
            _("{what} should be a formula (a SymPy expression or a string), got a "
              "{type}").format(what=what, type=type(answer).__name__)
        )
    if not isinstance(expr, sp.Expr):
        raise AnswerError(_("{what} is not a formula (it is a {type})").format(
            what=what, type=type(expr).__name__))
    mapping = {s: by_name[s.name] for s in expr.free_symbols if s.name in by_name}
    expr = expr.xreplace(mapping)
    unknown = sorted(s.name for s in expr.free_symbols if s not in symbols.values())
    if unknown:
        raise AnswerError(
            _("{what} uses {name}, which is not one of the names of this task: "
              "{names}").format(what=what, name=", ".join(unknown), names=", ".join(symbols))
        )
    return expr


def _exact(value, what):
    """A Python/numpy number as an exact SymPy number (floats via their shortest repr)."""
    if isinstance(value, (bool, np.bool_)):
        raise AnswerError(_("{what}: {value} is a truth value, not a number").format(
            what=what, value=value))
    if isinstance(value, Fraction):
        return sp.Rational(value.numerator, value.denominator)
    if isinstance(value, (numbers.Integral, np.integer)):
        value = int(value)
        if value.bit_length() > 2048:
            raise AnswerError(_("not an answer: {what} is a number too large to be an "
                                "answer").format(what=what))
        return sp.Integer(value)
    if isinstance(value, (numbers.Real, np.floating)):
        value = float(value)
        if not np.isfinite(value):
            raise AnswerError(_("{what} contains NaN or infinite values").format(what=what))
        return sp.Rational(repr(value))
    raise AnswerError(_("{what} must be a real number, got a {type}").format(
        what=what, type=type(value).__name__))


def same(a: sp.Expr, b: sp.Expr) -> bool:
    """SymPy equivalence: expand, then cancel (exact for the rational functions of the
    tasks), then simplify only when functions such as sqrt are involved."""
    d = sp.expand(a - b)
    if d == 0:
        return True
    if d.is_number:
        try:
            return abs(complex(sp.N(d, 30))) < 1e-20
        except (TypeError, ValueError):
            return False
    d = sp.cancel(sp.together(d))
    if d == 0:
        return True
    if d.atoms(sp.Function) or any(not e.is_Integer for e in
                                   (p.exp for p in d.atoms(sp.Pow))):
        return sp.simplify(d) == 0
    return False


# --- reading numbers -----------------------------------------------------------

def _written(value) -> str:
    """What the student wrote, short enough to quote in a message."""
    text = value if isinstance(value, str) else str(value)
    return repr(text if len(text) <= 60 else text[:60] + "...")


def _huge(value, what, written) -> AnswerError:
    digits = int(sp.floor(sp.log(abs(value), 10))) + 1
    if written is None:
        return AnswerError(_("{what} is a number with {digits} digits, far too large for this "
                             "task").format(what=what, digits=digits))
    return AnswerError(_("{what}: {value} is a number with {digits} digits, far too large "
                         "for this task").format(what=what, value=written, digits=digits))


def _number(value, what: str, written: str | None = None) -> float:
    """``value`` as a float; ``written`` is the student's text, quoted in messages."""
    if written is None and isinstance(value, str):
        written = _written(value)
    if isinstance(value, str):
        try:
            value = parse_answer(value, {})
        except NotAnAnswer as exc:
            raise AnswerError(_("{what}: {value} is not a number ({error})").format(
                what=what, value=written, error=exc)) from None
        if isinstance(value, list):
            raise AnswerError(_("{what}: a list where a number is needed").format(what=what))
    if isinstance(value, (bool, np.bool_)):
        raise AnswerError(_("{what}: {value} is a truth value, not a number").format(
            what=what, value=value))
    if isinstance(value, (numbers.Integral, np.integer)) and not isinstance(value, bool):
        value = sp.Integer(int(value)) if abs(int(value)) > 2 ** 1000 else value
    if isinstance(value, sp.Basic):
        bound_sympy(value)
        if value.free_symbols:
            raise AnswerError(_("{what} must be a number; it contains {names}").format(
                what=what, names=", ".join(sorted(map(str, value.free_symbols)))))
        written = written or _written(value)
        try:
            value_c = complex(sp.N(value))
        except (TypeError, ValueError, OverflowError):
            raise AnswerError(_("{what}: {value} is not a finite number").format(
                what=what, value=written)) from None
        if not (np.isfinite(value_c.real) and np.isfinite(value_c.imag)):
            if value.is_finite and value.is_real:  # 2**1728, 10**309: exact, only huge
                raise _huge(value, what, None if written.startswith("'") and len(written) > 40
                            and written[1:40].isdigit() else written)
            raise AnswerError(_("{what}: {value} is not a finite number").format(
                what=what, value=written))
        if abs(value_c.imag) > 1e-12 * max(1.0, abs(value_c.real)):
            raise AnswerError(_("{what}: {value} is not a real number (its value is {complex}: "
                                "a logarithm or a square root of a negative number?)").format(
                what=what, value=written, complex=f"{value_c:.4g}".strip("()")))
        return value_c.real
    if isinstance(value, (numbers.Real, Fraction, np.number)):
        try:
            return float(value)
        except OverflowError:
            raise AnswerError(_("{what}: {value} is far too large for this task").format(
                what=what, value=written)) from None
    raise AnswerError(_("{what} must be a number, got a {type}").format(
        what=what, type=type(value).__name__))


def _size(answer, depth=0) -> int:
    """How many numbers a nested answer holds (stops counting past MAX_ENTRIES)."""
    if isinstance(answer, np.ndarray):
        return answer.size
    if isinstance(answer, (list, tuple, sp.Tuple)):
        if depth > 3:
            raise AnswerError(_("the answer is nested too deeply to be a list of numbers"))
        total = 0
        for v in answer:
            total += _size(v, depth + 1)
            if total > MAX_ENTRIES:
                break
        return total
    if isinstance(answer, sp.MatrixBase):
        return answer.rows * answer.cols
    return 1


def to_array(answer, shape: tuple[int, ...] | None = None,
             what: str = N_("your answer")) -> np.ndarray:
    """``answer`` (numbers, Fractions, strings like "1/3" or "−1", SymPy numbers, nested
    lists, arrays, SymPy matrices) as a float array, optionally of exactly ``shape``.
    Strings are read by the whitelisted grammar of :mod:`._parse`, never evaluated."""
    what = _(what)  # the caller's N_() or already translated text
    text = None
    if isinstance(answer, str):
        text = answer
        try:
            answer = parse_answer(text, {})
        except NotAnAnswer as exc:
            if getattr(exc, "name", None) is not None:  # a name where numbers are asked for
                raise AnswerError(_("{what}: `{name}` is not a number (this task asks for "
                                    "numbers)").format(what=what, name=exc.name)) from None
            raise AnswerError(_("{what} could not be read as numbers: {error}").format(
                what=what, error=exc)) from None
        if shape is not None and get_language() == "pl" and np.shape(
                np.array(answer, dtype=object)) != tuple(shape):
            try:  # "[1,2]" in Polish: two numbers, not 1,2
                other = parse_answer(text, {}, decimal_comma=False)
            except NotAnAnswer:
                other = None
            if other is not None and np.shape(np.array(other, dtype=object)) == tuple(shape):
                answer = other
    if _size(answer) > MAX_ENTRIES:
        raise AnswerError(_("not an answer: {what} has more than {n} numbers").format(
            what=what, n=MAX_ENTRIES))
    if isinstance(answer, sp.MatrixBase):
        answer = answer.tolist()
    if isinstance(answer, (sp.Tuple, tuple)):
        answer = list(answer)
    try:
        raw = np.array(answer, dtype=object)
    except Exception:
        raise AnswerError(_("{what} has rows of different lengths").format(what=what)) from None
    if raw.dtype == object and any(isinstance(v, (list, tuple)) for v in raw.ravel()):
        raise AnswerError(_("{what} has rows of different lengths").format(what=what))
    written = _written(text) if text is not None and raw.ndim == 0 else None
    values = np.array([_number(v, what, written) for v in raw.ravel()],
                      dtype=float).reshape(raw.shape)
    if shape is not None and values.shape != tuple(shape):
        message = _("{what} should have shape {shape} ({described}), got shape {got}").format(
            what=what, shape=tuple(shape), described=_describe_shape(shape), got=values.shape)
        if text is not None and get_language() != "pl" and re.search(r"\d,\d", text):
            dotted = re.sub(r"(?<=\d),(?=\d)", ".", text.strip())
            message += _(" — did you mean {dotted}? A decimal point is written as a dot, and "
                         "list entries are separated by a comma and a space").format(dotted=dotted)
        raise AnswerError(message)
    if not np.all(np.isfinite(values)):
        raise AnswerError(_("{what} contains NaN or infinite values").format(what=what))
    return values


def _describe_shape(shape) -> str:
    if len(shape) == 0:
        return _("a single number")
    if len(shape) == 1:
        return ngettext("a list of {n} number", "a list of {n} numbers", shape[0]).format(n=shape[0])
    if len(shape) == 2:
        # TRANSLATORS: the shape of a table, e.g. "3 rows of 4 numbers"
        # (two counts: the cols part has its own plural, "po 4 liczby" / "po 5 liczb")
        numbers = ngettext("of {cols} number", "of {cols} numbers", shape[1]).format(cols=shape[1])
        return ngettext("{rows} row {numbers}", "{rows} rows {numbers}",
                        shape[0]).format(rows=shape[0], numbers=numbers)
    return _("an array")


def close(a, b, rtol: float = 1e-6, atol: float = 1e-9) -> bool:
    return bool(np.allclose(a, b, rtol=rtol, atol=atol))


#: Significant digits a numeric answer needs unless the task states otherwise.
DIGITS = 4


def significant(a, b, digits: int = DIGITS) -> bool:
    """Is ``a`` the exact ``b`` rounded to ``digits`` significant digits (or better)?

    Each entry may be off by half a unit of its ``digits``-th significant digit; an
    entry that is 0 (or tiny beside the others) is measured against a thousandth of the
    largest entry."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    if b.size == 0:
        return True
    largest = float(np.max(np.abs(b)))
    scale = np.maximum(np.abs(b), 1e-3 * largest)
    return bool(np.all(np.abs(a - b) <= 5 * 10.0 ** -digits * scale * (1 + 1e-9) + 1e-12))


def like(a, b) -> bool:
    """Do ``a`` and ``b`` agree to 3 significant digits? (recognising a typical mistake
    in an answer rounded by hand)"""
    return significant(a, b, 3)


def precision(a, b, digits: int = DIGITS):
    """``(False, message)`` when ``a`` is ``b`` to fewer than ``digits`` (but at least 2)
    significant digits, else None."""
    if digits > 2 and significant(a, b, 2):
        return False, _("close: give at least {n} significant digits (or the exact "
                        "fraction).").format(n=digits)
    return None


def join_names(names: list[str]) -> str:
    """'a', 'a and b', 'a, b and c'."""
    names = list(names)
    if len(names) <= 1:
        return "".join(names)
    # TRANSLATORS: the end of a list of names: "a, b and c"
    return _("{names} and {last}").format(names=", ".join(names[:-1]), last=names[-1])
