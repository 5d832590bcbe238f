"""Checkers of the natural-spline tasks where the student writes the algorithm (01, tasks 9-11).

Each checker draws test inputs (fixed corner cases and fresh random ones), calls the
student's function on them (:func:`._functions.call_each`: in the notebook directly,
while graded in a sandbox without the package), and compares the results with the
package's :class:`~lecture_splines.NaturalCubicSpline` and a dense ``numpy.linalg.solve``,
to 9 significant digits. The message names the first kind of input it got wrong (one
unknown, unequal steps, a node, t = b, outside [a, b], ...), never the right numbers.
"""
from __future__ import annotations

import secrets

import numpy as np

from ..i18n import N_
from ..i18n import gettext as _
from ._core import CheckResult, checker
from ._functions import NotWritten, _unclocked, call_each

__all__ = ["natural_thomas", "natural_c_function", "natural_evaluate"]

RTOL = 1e-9


def _paused_body(fn):
    """The checker's own work (drawing inputs, the package's answers) is not the answer's
    time; each call of the student's function has its own bound (2 s)."""
    import functools

    @functools.wraps(fn)
    def wrapper(answer):
        with _unclocked():
            return fn(answer)

    return wrapper


def _rng() -> np.random.Generator:
    return np.random.default_rng(secrets.randbits(64))  # fresh inputs at every check


def _close(got, want) -> bool:
    scale = max(1.0, float(np.max(np.abs(want)))) if np.size(want) else 1.0
    return bool(np.allclose(got, want, rtol=RTOL, atol=RTOL * scale))


def _as_vector(kind_value, n: int, what: str):
    """The result as n floats, or a message saying what it is instead."""
    kind, value = kind_value
    if kind == "timeout":
        return None, _("it ran longer than 2 s on {what} and was stopped").format(what=what)
    if kind == "error":
        return None, _("it raised {error} on {what}").format(error=value, what=what)
    if value is None or isinstance(value, (str, bool, dict)):
        return None, _("it returned {type} on {what}, not a list of numbers").format(
            type=type(value).__name__, what=what)
    try:
        got = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        return None, _("it returned {type} on {what}, not a list of numbers").format(
            type=type(value).__name__, what=what)
    if n is not None and got.size != n:
        return None, _("it returned {got} numbers on {what}; {n} are expected").format(
            got=got.size, what=what, n=n)
    if not np.all(np.isfinite(got)):
        return None, _("it returned NaN or infinite values on {what}").format(what=what)
    return got, None


def _first_wrong(fn, cases, hints):
    """cases: [(what, args, want)] or [(what, args, want, alternatives)] with
    alternatives [(what a typical mistake gives, hint)]; (ok, message): the first kind of
    input it gets wrong, with the hint of the mistake it matches, else the first hint
    whose test fits (got, want)."""
    try:
        results = call_each(fn, [case[1] for case in cases])
    except NotWritten as exc:
        return CheckResult(False, str(exc), status="unanswered")
    for case, result in zip(cases, results):
        what, want = case[0], case[2]
        got, problem = _as_vector(result, None, _(what))
        if problem is not None:
            return False, problem
        want = np.asarray(want, dtype=float).reshape(-1)
        if got.size != want.size or not _close(got, want):
            for other, hint in (case[3] if len(case) > 3 else ()):
                other = np.asarray(other, dtype=float).reshape(-1)
                if other.size == got.size and _close(got, other):
                    return False, _("wrong on {what}: {hint}").format(what=_(what), hint=_(hint))
            if got.size != want.size:
                return False, _("it returned {got} numbers on {what}; {n} are expected").format(
                    got=got.size, what=_(what), n=want.size)
            for test, hint in hints:
                if test(got, want):
                    return False, _("wrong on {what}: {hint}").format(what=_(what), hint=_(hint))
            return False, _("wrong on {what}").format(what=_(what))
    return True, _("right on all {n} test inputs").format(n=len(cases))


# --- task 9: the Thomas sweep ------------------------------------------------------

def _tridiagonal(rng, n, symmetric=True, scale=1.0):
    diag = rng.uniform(4, 8, n) * scale
    lower = rng.uniform(0.5, 1.5, n - 1) * scale
    upper = lower.copy() if symmetric else rng.uniform(-1.5, 1.5, n - 1) * scale
    rhs = rng.uniform(-5, 5, n) * scale
    A = np.diag(diag) + np.diag(lower, -1) + np.diag(upper, 1)
    return [lower.tolist(), diag.tolist(), upper.tolist(), rhs.tolist()], np.linalg.solve(A, rhs)


@checker(N_("natural spline, task 9: the Thomas algorithm"))
@_paused_body
def natural_thomas(answer):
    """Check a function ``thomas(lower, diag, upper, rhs)`` solving a tridiagonal system."""
    rng = _rng()
    cases = []
    for what, n, sym, scale in ((N_("a system of one unknown"), 1, True, 1.0),
                                (N_("a system of two unknowns"), 2, True, 1.0),
                                (N_("a symmetric system (as the spline's)"), 6, True, 1.0),
                                (N_("a system whose entries below and above the diagonal "
                                    "differ"), 7, False, 1.0),
                                (N_("a system with entries near 1e6"), 5, False, 1e6),
                                (N_("a random system"), int(rng.integers(3, 13)), False, 1.0)):
        args, want = _tridiagonal(rng, n, sym, scale)
        cases.append((what, args, want))
    hints = [
        (lambda g, w: _close(g[::-1], w), N_("the unknowns come out in reverse order")),
    ]
    return _first_wrong(answer, cases, hints)


# --- task 10: the c_i for any nodes ---------------------------------------------------

def _spline_case(rng, n, equal=False, scale=1.0, shift=0.0, flat=False):
    from ..natural import NaturalCubicSpline

    steps = np.ones(n) if equal else rng.uniform(0.5, 3.0, n)
    x = shift + scale * np.concatenate([[0.0], np.cumsum(steps)])
    y = np.full(n + 1, 2.0) if flat else rng.uniform(-3, 3, n + 1)
    s = NaturalCubicSpline(x, y)
    c = np.append(np.asarray(s.coefficients)[:, 2], 0.0)
    return x, y, s, c


@checker(N_("natural spline, task 10: the c_i for any nodes"))
@_paused_body
def natural_c_function(answer):
    """Check a function ``natural_c(x, y)`` returning c_0, ..., c_n of the natural spline."""
    rng = _rng()
    cases = []
    for what, n, kw in ((N_("three nodes (one unknown)"), 2, {}),
                        (N_("equally spaced nodes"), 6, {"equal": True}),
                        (N_("unequally spaced nodes"), 5, {}),
                        (N_("constant values y"), 4, {"flat": True}),
                        (N_("nodes far from 0 (x near 10^4, steps near 10^3)"), 5,
                         {"scale": 1e3, "shift": 1e4}),
                        (N_("random nodes"), int(rng.integers(3, 11)), {})):
        x, y, _s, c = _spline_case(rng, n, **kw)
        cases.append((what, [x.tolist(), y.tolist()], c))
    hints = [
        (lambda g, w: _close(g, 2 * w), N_("off by the factor 2 (c_i = S''(x_i)/2)")),
        (lambda g, w: _close(g * 3, w) or _close(g, 3 * w),
         N_("off by the factor 3 (look at the right-hand side of row i)")),
        (lambda g, w: abs(g[0]) > 1e-12 or abs(g[-1]) > 1e-12,
         N_("c_0 and c_n are 0 for the natural spline")),
    ]
    return _first_wrong(answer, cases, hints)


# --- task 11: evaluating S ------------------------------------------------------------

@checker(N_("natural spline, task 11: evaluating S"))
@_paused_body
def natural_evaluate(answer):
    """Check a function ``evaluate(x, table, t)`` giving S(t) from the nodes and the
    coefficient table (rows a_i, b_i, c_i, d_i), tangent lines outside [a, b]."""
    rng = _rng()
    x, _y, s, _c = _spline_case(rng, int(rng.integers(4, 8)))
    table = np.asarray(s.coefficients)
    a, b = x[0], x[-1]
    inner = np.sort(rng.uniform(a, b, 7))
    inner = inner[~np.isin(inner, x)]
    groups = ((N_("points inside the pieces"), inner),
              (N_("the interior nodes x_1, ..., x_{n-1}"), x[1:-1]),
              (N_("t = a and t = b"), np.array([a, b])),
              (N_("points left of a (property 4: the tangent line)"), a - rng.uniform(0.1, 3, 3)),
              (N_("points right of b (property 4: the tangent line)"), b + rng.uniform(0.1, 3, 3)))
    cases = [(what, [x.tolist(), table.tolist(), t.tolist()], s(t)) for what, t in groups]
    return _first_wrong(answer, cases, [])
