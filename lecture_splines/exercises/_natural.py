"""Checkers for the natural-spline exercises (notebooks/exercises/01_natural_cubic_spline_exercises).

Answers are held against :mod:`lecture_splines.symbolic.natural`: the condition count
(:func:`condition_count`), row i of the tridiagonal system (:func:`tridiagonal_row`,
convention S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3,
h_i = x_{i+1} - x_i, so c_i = S''(x_i) / 2), and the exact solution of all 4n
conditions (:func:`solve_natural_spline`) for the task's data.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from ..symbolic import natural as nat
from ..i18n import N_, Number, ngettext, number
from ..i18n import gettext as _
from ._core import (DIGITS, AnswerError, checker, join_names, like, precision, same,
                    significant, task_data, to_array, to_expr)

__all__ = [
    "NATURAL_X",
    "NATURAL_Y",
    "natural_c_values",
    "natural_coefficients",
    "natural_condition_count",
    "natural_extrapolation",
    "natural_tridiagonal_row",
]

#: The data of tasks 3-5 (also printed in the notebook): non-uniform steps h = 1, 2, 1.
NATURAL_X = (0, 1, 3, 4)
NATURAL_Y = (0, 1, 0, 1)

NAMES = {"h_im1": nat.h_im1, "h_i": nat.h_i, "y_im1": nat.y_im1, "y_i": nat.y_i,
         "y_ip1": nat.y_ip1, "c_im1": nat.c_im1, "c_i": nat.c_i, "c_ip1": nat.c_ip1}
ALIASES = {"h_{i-1}": "h_im1", "y_{i-1}": "y_im1", "y_{i+1}": "y_ip1",
           "c_{i-1}": "c_im1", "c_{i+1}": "c_ip1"}
UNKNOWNS = (nat.c_im1, nat.c_i, nat.c_ip1)
PART_NAMES = (N_("the coefficient of c_{i-1}"), N_("the coefficient of c_i"),
              N_("the coefficient of c_{i+1}"), N_("the right-hand side"))


# --- task 1 --------------------------------------------------------------------

@lru_cache(maxsize=None)
def _condition_count(n: int) -> dict:
    """The derivation's counts for n pieces. Every count is linear in n (per piece, per
    interior node, or fixed), so for large n they are extrapolated from the derivation's
    own counts for 3 and 4 pieces instead of building thousands of SymPy conditions."""
    if n < 1:
        raise ValueError(f"n must be a whole number >= 1, got {n!r}")
    if n <= 12:
        return nat.condition_count(n)
    three, four = nat.condition_count(3), nat.condition_count(4)
    return {key: three[key] + (four[key] - three[key]) * (n - 3) for key in three}


@checker(N_("natural spline, task 1: unknowns and conditions"))
def natural_condition_count(answer, n=5):
    """Check (number of unknowns, number of conditions from properties 1-3) for n pieces."""
    with task_data("n"):
        count = _condition_count(int(n))
    values = to_array(answer, (2,), _("your (unknowns, conditions)"))
    if not np.all(values == np.round(values)):
        return False, _("both counts are whole numbers.")
    unknowns, conditions = (int(v) for v in values)
    want_u, want_c = count["unknowns"], count["from properties 1-3"]
    msgs = []
    if unknowns != want_u:
        if unknowns == 4 * (n + 1):
            msgs.append(_("{n} pieces have {nodes} nodes but only {n} cubics: count the "
                          "coefficients per piece, not per node").format(n=n, nodes=n + 1))
        else:
            msgs.append(_("the number of unknowns is off: every piece S_i is a cubic with "
                          "its own coefficients a_i, b_i, c_i, d_i"))
    if conditions != want_c:
        if conditions == want_c + count["natural"]:
            msgs.append(_("you counted the two natural conditions S''(a) = S''(b) = 0 too; "
                          "they are property 4, not 1-3"))
        else:
            msgs.append(_("the number of conditions from properties 1-3 is off: count the "
                          "interpolation conditions at both ends of every piece, then C1 and "
                          "C2 at the interior nodes only"))
    if msgs:
        return False, "; ".join(msgs) + "."
    return True, (_("{unknowns} unknowns and {conditions} conditions: {missing} are "
                    "missing, and the natural conditions S''(a) = S''(b) = 0 supply them "
                    "(property 4).").format(
        unknowns=want_u, conditions=want_c, missing=count["natural"]))


# --- task 2 --------------------------------------------------------------------

def _row_parts(answer) -> list[sp.Expr]:
    """[lower, diag, upper, rhs] from a list of four, an equation, or lhs - rhs."""
    if isinstance(answer, (list, tuple, np.ndarray)):
        if len(answer) != 4:
            raise AnswerError(_("give the row as four entries [coefficient of c_{i-1}, of c_i, "
                                "of c_{i+1}, right-hand side], or as an equation"))
        parts = [to_expr(a, NAMES, ALIASES, _("entry {k} of your row").format(k=k))
                 for k, a in enumerate(answer)]
        if any(p.has(*UNKNOWNS) for p in parts):
            raise AnswerError(_("the four entries are coefficients: they must not contain "
                                "c_im1, c_i or c_ip1"))
        return parts
    if isinstance(answer, str) and answer.count("=") == 1 and "==" not in answer:
        lhs, rhs = answer.split("=")
        expr = to_expr(lhs, NAMES, ALIASES, _("the left side")) - to_expr(rhs, NAMES, ALIASES,
                                                                            _("the right side"))
    elif isinstance(answer, sp.Eq):
        expr = to_expr(answer.lhs, NAMES, ALIASES) - to_expr(answer.rhs, NAMES, ALIASES)
    else:
        expr = to_expr(answer, NAMES, ALIASES, _("your row (read as left side - right side = 0)"))
    expr = sp.expand(expr)
    try:
        poly = sp.Poly(expr, *UNKNOWNS)
    except sp.PolynomialError:
        raise AnswerError(_("your row must be linear in c_im1, c_i, c_ip1")) from None
    if poly.total_degree() > 1:
        raise AnswerError(_("your row must be linear in c_im1, c_i, c_ip1 (no products)"))
    return [poly.coeff_monomial(c) for c in UNKNOWNS] + [-poly.coeff_monomial(1)]


@lru_cache(maxsize=None)
def _correct_row_cached() -> tuple:
    row = nat.tridiagonal_row()
    return (row.lower, row.diag, row.upper, row.rhs)


def _correct_row() -> list[sp.Expr]:
    return list(_correct_row_cached())


def _certainly_nonzero(k) -> bool:
    """Is the factor nonzero for all steps h_{i-1}, h_i > 0 (e.g. 3, h_i h_{i-1}, not
    h_i - h_{i-1})?"""
    pos = {nat.h_im1: sp.Symbol("h_im1_pos", positive=True),
           nat.h_i: sp.Symbol("h_i_pos", positive=True)}
    k = sp.factor(k.xreplace(pos))
    return k.is_nonzero is True or k.is_positive is True or k.is_negative is True


def _swap_h(expr):
    return expr.xreplace({nat.h_im1: nat.h_i, nat.h_i: nat.h_im1})


def _numeric_row(parts, correct, h) -> tuple[bool, str]:
    """Row i with the task's numbers: four numbers, any nonzero multiple."""
    symbols = set().union(*(sp.sympify(p).free_symbols for p in parts))
    if symbols:
        raise AnswerError(_("put your numbers in: with h_{{i-1}} = {h0:g} and h_i = {h1:g} and "
                            "your y's the row has number entries (your row contains "
                            "{names})").format(h0=Number(h[0]), h1=Number(h[1]), names=", ".join(
                                sorted(s.name for s in symbols))))
    vals = np.array([float(p) for p in parts])
    want = np.array([float(q) for q in correct])
    if np.all(vals[:3] == 0):
        return False, _("your row has no unknowns in it: it needs c_{i-1}, c_i and c_{i+1}.")
    if vals[1] == 0:
        return False, _("the coefficient of c_i is 2 (h_{i-1} + h_i), never 0.")
    scaled = vals * (want[1] / vals[1])
    if significant(scaled, want, DIGITS):
        return True, _("row i agrees with the derivation from the C1 condition at x_i.")
    if (near := precision(scaled, want, DIGITS)) is not None:
        return near
    swapped = np.array([want[2], want[1], want[0], want[3]])
    if h[0] != h[1] and like(scaled[:3], swapped[:3]):
        return False, _("you swapped h_{i-1} and h_i on the left side: c_{i-1} belongs to the "
                        "interval [x_{i-1}, x_i], whose length is h_{i-1}.")
    if like(scaled[:3], want[:3]) and like(scaled[3], -want[3]):
        return False, _("the left side is right but the right-hand side has the wrong sign: "
                        "check the order in S'_{i-1}(x_i) = S'_i(x_i) when you move the y's over.")
    if like(scaled[:3], want[:3]):
        return False, _("the left side is right, but the right-hand side is off: recheck b_i "
                        "from S_i(x_{i+1}) = y_{i+1} and b_{i-1} from S_{i-1}(x_i) = y_i.")
    return False, _("the coefficients of your row do not fit the derived row: start from "
                    "S'_{i-1}(x_i) = S'_i(x_i) and write b and d of both pieces with c's "
                    "(d_i from S_i''(x_{i+1}) = 2 c_{i+1}, b_i from S_i(x_{i+1}) = y_{i+1}).")


@checker(N_("natural spline, task 2: row i of the tridiagonal system"))
def natural_tridiagonal_row(answer, xi=None, yi=None):
    """Check row i of the system for c_{i-1}, c_i, c_{i+1}: a list [lower, diag, upper,
    rhs] or an equation in h_im1, h_i, y_im1, y_i, y_ip1, c_im1, c_i, c_ip1. Any nonzero
    multiple of the row is accepted. With the three nodes ``xi`` = (x_{i-1}, x_i,
    x_{i+1}) and values ``yi`` the row is asked for in numbers (4 significant digits)."""
    with task_data("the derivation, xi, yi"):
        correct = _correct_row()
        if xi is not None:
            if yi is None or len(xi) != 3 or len(yi) != 3:
                raise ValueError("xi and yi must be three nodes and three values")
            h = (sp.nsimplify(xi[1]) - sp.nsimplify(xi[0]), sp.nsimplify(xi[2]) - sp.nsimplify(xi[1]))
            if not (h[0] > 0 and h[1] > 0):
                raise ValueError(f"xi must increase, got {xi!r}")
            subs = {nat.h_im1: h[0], nat.h_i: h[1], nat.y_im1: sp.nsimplify(yi[0]),
                    nat.y_i: sp.nsimplify(yi[1]), nat.y_ip1: sp.nsimplify(yi[2])}
            correct = [sp.sympify(e).subs(subs) for e in correct]
    parts = _row_parts(answer)
    if xi is not None:
        return _numeric_row(parts, correct, (float(h[0]), float(h[1])))
    if all(p == 0 for p in parts[:3]):
        return False, _("your row has no unknowns in it: it needs c_{i-1}, c_i and c_{i+1}.")
    # The common factor, read off the first coefficient the student got nonzero.
    ratios = [sp.cancel(p / q) for p, q in zip(parts, correct)]
    k = next((r for r in ratios if r != 0), None)
    if k is not None and all(same(p, k * q) for p, q in zip(parts, correct)):
        if k.has(nat.y_im1, nat.y_i, nat.y_ip1):
            return False, _("your row is the right one times a factor containing y's; scale by "
                            "numbers or h's only.")
        if not _certainly_nonzero(k):
            return False, _("your row is the right one times a factor that can be zero for "
                            "some steps h_{i-1}, h_i > 0, and a row multiplied by zero says "
                            "nothing: scale only by a nonzero number or a product of h's.")
        if k == 1:
            return True, _("row i agrees with the derivation from the C1 condition at x_i.")
        return True, _("row i agrees with the derivation from the C1 condition at x_i, "
                       "up to a nonzero factor.")
    lhs_swapped = [_swap_h(q) for q in correct[:3]]
    k_diag = sp.cancel(parts[1] / correct[1])  # the diagonal is symmetric in the h's
    if k_diag != 0 and all(same(p, k_diag * q) for p, q in zip(parts[:3], lhs_swapped)):
        return False, _("you swapped h_{i-1} and h_i on the left side: c_{i-1} belongs to the "
                        "interval [x_{i-1}, x_i], whose length is h_{i-1}.")
    # Which parts share the most common ratio: those are right, the others off.
    groups: list[tuple[sp.Expr, list[int]]] = []
    for j, r in enumerate(ratios):
        for g in groups:
            if r != 0 and same(g[0], r):
                g[1].append(j)
                break
        else:
            groups.append((r, [j]))
    best_ratio, best = max(groups, key=lambda g: (len(g[1]) if g[0] != 0 else 0, -g[1][0]))
    off = [j for j in range(4) if j not in best]
    if off == [3] and same(parts[3], -best_ratio * correct[3]):
        return False, _("the left side is right but the right-hand side has the wrong sign: "
                        "check the order in S'_{i-1}(x_i) = S'_i(x_i) when you move the y's over.")
    if off == [3] and sp.simplify(parts[3] / (best_ratio * correct[3])).is_number:
        return False, _("the left side is right, but the right-hand side is off by a constant "
                        "factor: recheck b_i from S_i(x_{i+1}) = y_{i+1}.")
    if len(best) < 2:
        return False, _("none of the entries fits the derived row: start from "
                        "S'_{i-1}(x_i) = S'_i(x_i) and write b and d of both pieces with c's "
                        "(d_i from S_i''(x_{i+1}) = 2 c_{i+1}, b_i from S_i(x_{i+1}) = y_{i+1}).")
    right = join_names([_(PART_NAMES[j]) for j in best])
    wrong = join_names([_(PART_NAMES[j]) for j in off])
    fits = ngettext("{names} fits (up to a common factor)", "{names} fit (up to a common factor)",
                    len(best)).format(names=right)
    are_off = ngettext("{names} is off", "{names} are off", len(off)).format(names=wrong)
    return False, _("{fits}, but {off}. Hint: the row is the C1 condition "
                    "S'_{{i-1}}(x_i) = S'_i(x_i) with b and d of both pieces written "
                    "with c's.").format(fits=fits, off=are_off)


# --- tasks 3-5: numbers for the task's data -------------------------------------

@lru_cache(maxsize=None)
def _solution(xs: tuple, ys: tuple):
    return nat.solve_natural_spline(list(xs), list(ys))


def _c_from_rows(xs, ys, swap=False) -> np.ndarray:
    """c_0..c_n from the tridiagonal rows (optionally the h-swapped mistake)."""
    row = _correct_row()
    if swap:
        row = [_swap_h(e) for e in row[:3]] + [row[3]]
    n = len(xs) - 1
    A = np.zeros((n - 1, n - 1))
    r = np.zeros(n - 1)
    for i in range(1, n):
        subs = {nat.h_im1: xs[i] - xs[i - 1], nat.h_i: xs[i + 1] - xs[i],
                nat.y_im1: ys[i - 1], nat.y_i: ys[i], nat.y_ip1: ys[i + 1]}
        vals = [float(e.subs(subs)) for e in row]
        for off, v in zip((-1, 0, 1), vals[:3]):
            if 0 <= i - 1 + off < n - 1:
                A[i - 1, i - 1 + off] = v
        r[i - 1] = vals[3]
    c = np.zeros(n + 1)
    c[1:n] = np.linalg.solve(A, r)
    return c


def _key(xs, ys):
    return tuple(float(v) for v in xs), tuple(float(v) for v in ys)


@checker(N_("natural spline, task 3: the c_i"))
def natural_c_values(answer, x=NATURAL_X, y=NATURAL_Y):
    """Check c_0..c_n (or the inner c_1..c_{n-1}) of the natural spline through (x, y)."""
    with task_data("x, y"):
        xs, ys = _key(x, y)
        n = len(xs) - 1
        correct = np.array([float(v) for v in _solution(xs, ys).coefficients[:, 2]] + [0.0])
        swapped = _c_from_rows(xs, ys, swap=True)
    values = to_array(answer, None, _("your c values")).ravel()
    if values.size == n - 1:
        values = np.concatenate([[0.0], values, [0.0]])
    elif values.size != n + 1:
        raise AnswerError(_("give c_0..c_{n} ({all} numbers) or the inner c_1..c_{inner} "
                            "({inner} numbers); got {got}").format(n=n, all=n + 1, inner=n - 1,
                                                                   got=values.size))
    if significant(values, correct, DIGITS):
        return True, _("these are the c_i of the natural spline (all 4n conditions "
                       "solved exactly).")
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    if abs(values[0]) > 1e-12 or abs(values[-1]) > 1e-12:
        return False, _("a natural spline has S''(a) = S''(b) = 0, so c_0 and c_n must be 0 "
                        "(solve the small system for the inner c's only).")
    if like(values, 2 * correct):
        return False, _("these are the second derivatives S''(x_i); with S_i(x) = a_i + b_i "
                        "(x - x_i) + c_i (x - x_i)^2 + ... the c_i are half of them.")
    if like(values, -correct):
        return False, _("the signs are flipped: check the sign of the right-hand side of your "
                        "rows.")
    if like(values, swapped):
        return False, _("you swapped h_{{i-1}} and h_i in the rows: here the steps differ "
                        "(h = {steps}), so it matters which interval each c belongs to.").format(
            steps=_steps(xs))
    return False, _("not the right c's: write row i for i = 1..{inner} with h = {steps} "
                    "and c_0 = c_{n} = 0, then solve the {inner} x {inner} system.").format(
        inner=n - 1, steps=_steps(xs), n=n)


def _steps(xs) -> str:
    return ", ".join(number(h) for h in np.diff(xs))


@checker(N_("natural spline, task 4: the coefficient table"))
def natural_coefficients(answer, x=NATURAL_X, y=NATURAL_Y):
    """Check the table of (a_i, b_i, c_i, d_i), one row per piece."""
    with task_data("x, y"):
        xs, ys = _key(x, y)
        n = len(xs) - 1
        correct = np.array(_solution(xs, ys).coefficients.tolist(), dtype=float)
    values = to_array(answer, None, _("your table"))
    if values.shape == (4, n) and n != 4:
        return False, _("one row per piece, please: your table has one row per coefficient "
                        "(transpose it).")
    if values.shape != (n, 4):
        raise AnswerError(_("the table should have {n} rows (pieces) of 4 numbers "
                            "(a_i, b_i, c_i, d_i); got shape {got}").format(n=n, got=values.shape))
    if significant(values, correct, DIGITS):
        return True, _("this is the coefficient table of the natural spline.")
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    if like(values[:, ::-1], correct):
        return False, _("right numbers, reversed columns (that is scipy's order, highest power "
                        "first); the table is a_i, b_i, c_i, d_i in ascending powers of "
                        "(x - x_i).")
    cols = "abcd"
    hints = {
        "a": _("a_i from S_i(x_i) = y_i"),
        "b": _("b_i from S_i(x_{i+1}) = y_{i+1}"),
        "c": _("the c_i are those of task 3"),
        "d": _("d_i from S_i''(x_{i+1}) = 2 c_{i+1}"),
    }
    bad = [k for k in range(4) if not significant(values[:, k], correct[:, k], DIGITS)]
    return False, ngettext("column {names} is off: {hints} (with h_i = x_{{i+1}} - x_i).",
                           "columns {names} are off: {hints} (with h_i = x_{{i+1}} - x_i).",
                           len(bad)).format(names=join_names([cols[k] for k in bad]),
                                            hints="; ".join(hints[cols[k]] for k in bad))


@checker(N_("natural spline, task 5: S beyond the last node"))
def natural_extrapolation(answer, x=NATURAL_X, y=NATURAL_Y, at=5):
    """Check S(at) for ``at`` beyond b = x_n (property 4: the tangent line)."""
    with task_data("x, y, at"):
        xs, ys = _key(x, y)
        sol = _solution(xs, ys)
        last = sol.pieces[-1]
        b = sp.nsimplify(xs[-1])
        at_ = sp.nsimplify(at)
        if not at_ > b:
            raise ValueError(f"at must lie beyond the last node {xs[-1]:g}, got {at!r}")
        tangent = last.subs(nat.x, b) + sp.diff(last, nat.x).subs(nat.x, b) * (at_ - b)
    value = float(to_array(answer, (), _("your S value")))
    if significant(value, float(tangent), DIGITS):
        return True, _("beyond b the natural spline is the tangent line at b (property 4).")
    if (near := precision(value, float(tangent), DIGITS)) is not None:
        return near
    if like(value, float(last.subs(nat.x, at_))):
        return False, _("that continues the last cubic; property 4 says that beyond b the "
                        "spline is the tangent line at x = b.")
    if like(value, float(last.subs(nat.x, b))):
        return False, _("that is S(b): beyond b the spline is not constant but follows the "
                        "tangent at b, with slope S'(b).")
    return False, _("beyond b the spline is the tangent line at b: S(b) + S'(b) (x - b); "
                    "compute S'(b) from the last piece's coefficients.")
