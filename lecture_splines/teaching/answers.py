"""The answers a graded notebook hands out, as plain data, and how the trusted side reads them.

In the sandbox, the kernel writes each task's ``answer`` as JSON (``_runner.encode``):
numbers, strings, nested lists, and tagged objects ``{"$": kind, ...}`` for what JSON
has no word for (a tuple, a fraction, an array, a SymPy expression as text, an equation,
non-finite floats, Ellipsis, a function by its name) or for what happened instead of an answer (the cell raised,
ran out of time, assigned nothing). :func:`decode` turns that back into values the
checkers read, building nothing but numbers, strings, lists, tuples, Fractions, float
arrays and :class:`Outcome` markers: a SymPy expression arrives as its text and is read
by the checkers' own whitelisted grammar, never evaluated. Anything malformed is "not an
answer". So a forged file is no better than an honest answer.
"""
from __future__ import annotations

import json
import re
from fractions import Fraction
from pathlib import Path

import numpy as np

__all__ = ["MAX_BYTES", "Outcome", "decode", "read_answers"]

#: The largest answers file read (bytes); larger: every answer is "missing".
MAX_BYTES = 8 << 20
_MAX_DEPTH = 24
_FRACTION = re.compile(r"^-?\d{1,4000}/\d{1,4000}$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]{0,60}$")


class Outcome:
    """What a task's answer cell left instead of an answer.

    ``kind``: ``"error"`` (the cell raised; ``ename``, ``evalue``), ``"timeout"``,
    ``"unset"`` (no ``answer = ...`` ran), ``"missing"`` (nothing was recorded: the
    notebook stopped earlier, or the file was unreadable)."""

    __slots__ = ("kind", "ename", "evalue")

    def __init__(self, kind: str, ename: str = "", evalue: str = ""):
        self.kind, self.ename, self.evalue = kind, ename, evalue

    def __repr__(self) -> str:
        return f"Outcome({self.kind!r}, {self.ename!r}, {self.evalue!r})"


class _Opaque:
    """An answer of a type the wire has no form for; checkers report its type."""

    def __repr__(self) -> str:
        return f"<{type(self).__name__}>"


def _opaque(type_name) -> object:
    name = type_name if isinstance(type_name, str) and _NAME.match(type_name) else "object"
    return type(name.rsplit(".", 1)[-1], (_Opaque,), {"__slots__": ()})()


class NotAnAnswerFile(ValueError):
    pass


def decode(data, depth: int = 0):
    """A value for the checkers from the JSON form (see the module docstring)."""
    if depth > _MAX_DEPTH:
        raise NotAnAnswerFile("nested too deeply")
    if data is None or isinstance(data, (bool, int, float, str)):
        return data
    if isinstance(data, list):
        return [decode(v, depth + 1) for v in data]
    if not isinstance(data, dict) or not isinstance(data.get("$"), str):
        raise NotAnAnswerFile("not an encoded answer")
    kind = data["$"]
    if kind == "ellipsis":
        return ...
    if kind == "tuple":
        return tuple(decode(v, depth + 1) for v in _list(data.get("v")))
    if kind == "float":
        v = data.get("v")
        if v not in ("nan", "inf", "-inf"):
            raise NotAnAnswerFile("bad float")
        return float(v)
    if kind == "fraction":
        v = data.get("v")
        if not isinstance(v, str) or not _FRACTION.match(v) or v.endswith("/0"):
            raise NotAnAnswerFile("bad fraction")
        return Fraction(v)
    if kind == "array":
        values = decode(_list(data.get("v")), depth + 1)
        try:
            return np.array(values, dtype=float)
        except (TypeError, ValueError, OverflowError):
            return values  # ragged or not numbers: the checker says what is wrong
    if kind == "matrix":
        return decode(_list(data.get("v")), depth + 1)
    if kind == "sympy":
        return _text(data.get("v"))
    if kind == "sympy_eq":
        return f"{_text(data.get('lhs'))} = {_text(data.get('rhs'))}"
    if kind == "object":
        return _opaque(data.get("type"))
    if kind == "function":
        name = _text(data.get("name"))
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,99}", name):
            raise NotAnAnswerFile("bad function name")
        from .functions import FunctionAnswer

        return FunctionAnswer(name)  # its source comes from the submission (TrustedExecute)
    if kind == "error":
        return Outcome("error", _text(data.get("ename", ""))[:100], _text(data.get("evalue", ""))[:300])
    if kind in ("timeout", "unset", "missing"):
        return Outcome(kind)
    raise NotAnAnswerFile(f"unknown kind {kind[:20]!r}")


def _list(v) -> list:
    if not isinstance(v, list):
        raise NotAnAnswerFile("a list was expected")
    return v


def _text(v) -> str:
    if not isinstance(v, str):
        raise NotAnAnswerFile("a string was expected")
    return v


def read_answers(path: Path, keys) -> tuple[dict, float | None]:
    """``({key: decoded answer or Outcome}, seconds)`` from the runner's ``answers.json``;
    every key it lacks, or cannot read, is ``Outcome("missing")``."""
    out = {k: Outcome("missing") for k in keys}
    seconds = None
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
        if len(raw) > MAX_BYTES:
            return out, None
        doc = json.loads(raw.decode("utf-8"))
        answers = doc.get("answers", {}) if isinstance(doc, dict) else {}
        if isinstance(doc.get("seconds"), (int, float)):
            seconds = float(doc["seconds"])
    except (OSError, ValueError, UnicodeDecodeError, RecursionError, AttributeError):
        return out, None
    if not isinstance(answers, dict):
        return out, seconds
    for k in keys:
        if k in answers:
            try:
                out[k] = decode(answers[k])
            except (NotAnAnswerFile, RecursionError, ValueError, OverflowError):
                out[k] = Outcome("missing")
    return out, seconds
