r"""Natural cubic spline, derived (lecture: "Funkcje sklejane trzeciego stopnia").

Slide "Ogólna postać funkcji sklejanych stopnia trzeciego" (the general form): on
each subinterval :math:`[x_i, x_{i+1}]`, :math:`i = 0, \dots, n-1`,

.. math::  S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3 .

Slide "Warunki wynikające z 1.-3." (the conditions that follow from properties
1.-3.): interpolation at both ends of every piece (2n), equal first and second
derivatives at the n - 1 interior nodes (2n - 2); that is 4n - 2 conditions for 4n
unknowns, and the two natural conditions S''(a) = S''(b) = 0 close the system.

Slide "Algorytm znajdowania funkcji sklejanych stopnia trzeciego" (the algorithm):
with :math:`h_i = x_{i+1} - x_i` and the convention :math:`c_n = S''(x_n)/2`, the
conditions of piece i give :math:`a_i, b_i, d_i` in terms of :math:`c_i, c_{i+1}`
(:func:`coefficient_formulas`); the C1 condition at :math:`x_i` then becomes one row
of a symmetric tridiagonal system in :math:`c_{i-1}, c_i, c_{i+1}`
(:func:`tridiagonal_row`), and the natural conditions give :math:`c_0 = c_n = 0`
(:func:`tridiagonal_system`).

Property 4 (the tangent beyond [a, b]) is :func:`tangent_continuation`.

Nothing here is typed in: every formula is solved from the conditions. The numeric
code (:mod:`lecture_splines.natural`) uses these expressions through
:mod:`lecture_splines.codegen`. The helpers this module shares with
:mod:`.end_conditions` (``exact``, ``tidy``, ``check_pieces``) are in :mod:`._common`.

Symbols: ``x`` is the variable; node ``x_i``, value ``y_i``, step ``h_i`` and the
coefficients ``a_i, b_i, c_i, d_i`` come from :func:`symbol` (``symbol("h", "i", -1)``
is :math:`h_{i-1}`). The general-index symbols used by :func:`tridiagonal_row` and
:func:`coefficient_formulas` are module attributes: ``x_i, h_im1, h_i, y_im1, y_i,
y_ip1, c_im1, c_i, c_ip1, a_i, b_i, d_i``.
"""
from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import sympy as sp

from ._common import check_pieces, exact, solve_linear, tidy
from ._store import derivation

__all__ = [
    "coefficient_formulas",
    "condition_count",
    "condition_groups",
    "natural_spline_conditions",
    "natural_spline_piece",
    "natural_spline_unknowns",
    "slope_form",
    "solve_natural_spline",
    "tangent_continuation",
    "tridiagonal_row",
    "tridiagonal_system",
]

x = sp.Symbol("x", real=True)
#: The general index of the slides.
i = sp.Symbol("i", integer=True)


def _label(index, shift: int = 0) -> str:
    """``"3"`` for index 2 shifted by 1, ``"i+1"`` for the symbol i shifted by 1."""
    if isinstance(index, int):
        return str(index + shift)
    return str(sp.sympify(index) + shift).replace(" ", "")


@lru_cache(maxsize=None)  # (the derivations ask for the same few hundred symbols often)
def symbol(base: str, index=i, shift: int = 0) -> sp.Symbol:
    """The symbol ``base`` with subscript ``index + shift`` (``x_3``, ``h_{i-1}``)."""
    lab = _label(index, shift)
    name = f"{base}_{lab}" if len(lab) == 1 else f"{base}_{{{lab}}}"
    return sp.Symbol(name, real=True)


def _coefficients(index) -> tuple[sp.Symbol, ...]:
    return tuple(symbol(name, index) for name in "abcd")


def natural_spline_piece(index=i) -> sp.Expr:
    """S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3.

    Parameters
    ----------
    index : int or sympy expression, optional
        The piece number; the general ``i`` by default.

    Examples
    --------
    >>> natural_spline_piece(0)
    a_0 + b_0*(x - x_0) + c_0*(x - x_0)**2 + d_0*(x - x_0)**3
    """
    xi = symbol("x", index)
    return sum(ck * (x - xi) ** k for k, ck in enumerate(_coefficients(index)))


@derivation(calls=[(n,) for n in (1, 2, 3, 4, 5, 10)])
def condition_groups(n: int) -> dict[str, dict[str, sp.Eq]]:
    """The conditions of :func:`natural_spline_conditions`, grouped by origin.

    Groups: ``"interpolation"`` (property 3 at both ends of each piece; with it
    S is continuous), ``"C1"`` and ``"C2"`` (property 1 at the interior nodes),
    ``"natural"`` (S''(a) = 0 and S''(b) = 0).
    """
    n = check_pieces(n)
    S = [natural_spline_piece(j) for j in range(n)]
    X = [symbol("x", j) for j in range(n + 1)]
    Y = [symbol("y", j) for j in range(n + 1)]
    interp, c1, c2 = {}, {}, {}
    for j in range(n):
        interp[f"S_{j}(x_{j}) = y_{j}"] = sp.Eq(S[j].subs(x, X[j]), Y[j])
        interp[f"S_{j}(x_{j + 1}) = y_{j + 1}"] = sp.Eq(S[j].subs(x, X[j + 1]), Y[j + 1])
    for j in range(1, n):
        for order, group, mark in ((1, c1, "'"), (2, c2, "''")):
            left = sp.diff(S[j - 1], x, order).subs(x, X[j])
            right = sp.diff(S[j], x, order).subs(x, X[j])
            group[f"S_{j - 1}{mark}(x_{j}) = S_{j}{mark}(x_{j})"] = sp.Eq(left, right)
    natural = {
        "S''(a) = 0": sp.Eq(sp.diff(S[0], x, 2).subs(x, X[0]), 0),
        "S''(b) = 0": sp.Eq(sp.diff(S[-1], x, 2).subs(x, X[n]), 0),
    }
    return {"interpolation": interp, "C1": c1, "C2": c2, "natural": natural}


def natural_spline_conditions(n: int) -> dict[str, sp.Eq]:
    """All 4n conditions for n pieces, named as a reader would write them.

    Order: interpolation ``"S_j(x_j) = y_j"``, ``"S_j(x_{j+1}) = y_{j+1}"``; then
    ``"S_{j-1}'(x_j) = S_j'(x_j)"``; then ``"S_{j-1}''(x_j) = S_j''(x_j)"``; then
    ``"S''(a) = 0"`` and ``"S''(b) = 0"``.

    Examples
    --------
    >>> eqs = natural_spline_conditions(2)
    >>> len(eqs), eqs["S''(a) = 0"]
    (8, Eq(2*c_0, 0))
    """
    out = {}
    for group in condition_groups(n).values():
        out.update(group)
    return out


def natural_spline_unknowns(n: int) -> tuple[sp.Symbol, ...]:
    """(a_0, b_0, c_0, d_0, a_1, ..., d_{n-1}): the 4n unknowns, piece by piece."""
    n = check_pieces(n)
    return tuple(s for j in range(n) for s in _coefficients(j))


def condition_count(n: int) -> dict[str, int]:
    """How many unknowns and conditions there are, counted from the derivation.

    Examples
    --------
    >>> condition_count(3)
    {'unknowns': 12, 'from properties 1-3': 10, 'natural': 2}
    """
    groups = condition_groups(n)
    return {
        "unknowns": len(natural_spline_unknowns(n)),
        "from properties 1-3": sum(len(groups[g]) for g in ("interpolation", "C1", "C2")),
        "natural": len(groups["natural"]),
    }


class NaturalSplineSolution(NamedTuple):
    """Exact solution: ``coefficients`` row j = (a_j, b_j, c_j, d_j); ``pieces`` S_j(x)."""

    coefficients: sp.ImmutableMatrix
    pieces: tuple
    x: tuple
    y: tuple


def solve_natural_spline(xs, ys) -> NaturalSplineSolution:
    """Solve the full 4n system of :func:`natural_spline_conditions` exactly.

    Parameters
    ----------
    xs, ys : sequences of numbers
        Nodes (strictly increasing, at least 2) and values; floats are read as their
        shortest decimal (0.5 -> 1/2).

    Returns
    -------
    NaturalSplineSolution
        ``coefficients`` (n x 4 matrix of a_j, b_j, c_j, d_j), ``pieces`` (S_j(x)).

    Examples
    --------
    >>> sol = solve_natural_spline([0, 1, 2], [0, 1, 0])
    >>> sol.coefficients.tolist()
    [[0, 3/2, 0, -1/2], [1, 0, -3/2, 1/2]]
    """
    X = tuple(exact(v, "x", k) for k, v in enumerate(xs))
    Y = tuple(exact(v, "y", k) for k, v in enumerate(ys))
    if len(X) < 2:
        raise ValueError(f"x must have at least 2 nodes, got {len(X)}")
    if len(Y) != len(X):
        raise ValueError(f"y must have len(x) = {len(X)} values, got {len(Y)}")
    for k in range(1, len(X)):
        if not X[k] > X[k - 1]:
            raise ValueError(
                f"x must be strictly increasing; x[{k}] = {X[k]} follows x[{k - 1}] = {X[k - 1]}"
            )
    n = len(X) - 1
    data = {symbol("x", k): X[k] for k in range(n + 1)}
    data.update({symbol("y", k): Y[k] for k in range(n + 1)})
    eqs = [e.lhs - e.rhs for e in natural_spline_conditions(n).values()]
    unknowns = natural_spline_unknowns(n)
    A, rhs = sp.linear_eq_to_matrix([e.subs(data) for e in eqs], unknowns)
    sol = A.LUsolve(rhs)
    table = sp.ImmutableMatrix(n, 4, list(sol))
    pieces = tuple(
        sp.expand(natural_spline_piece(j).subs(data).subs(dict(zip(unknowns, sol))))
        for j in range(n)
    )
    return NaturalSplineSolution(table, pieces, X, Y)


# --- the algorithm (general index i) -----------------------------------------------

x_i = symbol("x", i)
h_im1, h_i = symbol("h", i, -1), symbol("h", i)
y_im1, y_i, y_ip1 = symbol("y", i, -1), symbol("y", i), symbol("y", i, 1)
c_im1, c_i, c_ip1 = symbol("c", i, -1), symbol("c", i), symbol("c", i, 1)
a_i, b_i, d_i = symbol("a", i), symbol("b", i), symbol("d", i)


def _piece_formulas(index) -> dict[sp.Symbol, sp.Expr]:
    """a, b, d of piece ``index`` from its two interpolation conditions and C2 at its
    right end, where the next piece has S''_{index+1}(x_{index+1}) = 2 c_{index+1}."""
    S = natural_spline_piece(index)
    nxt = natural_spline_piece(_shift(index, 1))
    x0, x1 = symbol("x", index), symbol("x", index, 1)
    a, b, c, d = _coefficients(index)
    eqs = [
        sp.Eq(S.subs(x, x0), symbol("y", index)),
        sp.Eq(S.subs(x, x1), symbol("y", index, 1)),
        sp.Eq(sp.diff(S, x, 2).subs(x, x1), sp.diff(nxt, x, 2).subs(x, x1)),
    ]
    step = {x1: x0 + symbol("h", index)}
    sol = solve_linear([e.subs(step) for e in eqs], [a, b, d])  # tidy() below
    h = symbol("h", index)
    return {k: tidy(v, [h, 1 / h]) for k, v in sol.items()}


def _shift(index, k):
    return index + k if isinstance(index, int) else sp.sympify(index) + k


@derivation
def coefficient_formulas() -> dict[sp.Symbol, sp.Expr]:
    r"""a_i, b_i, d_i in terms of c_i, c_{i+1} (h_i = x_{i+1} - x_i, c_n = S''(b)/2).

    Derived from S_i(x_i) = y_i, S_i(x_{i+1}) = y_{i+1} and
    S_i''(x_{i+1}) = S_{i+1}''(x_{i+1}).

    Examples
    --------
    >>> f = coefficient_formulas()
    >>> sp.simplify(f[d_i] - (c_ip1 - c_i) / (3 * h_i))
    0
    """
    return _piece_formulas(i)


class TridiagonalRow(NamedTuple):
    """Row i: ``lower*c_{i-1} + diag*c_i + upper*c_{i+1} = rhs``."""

    lower: sp.Expr
    diag: sp.Expr
    upper: sp.Expr
    rhs: sp.Expr
    scale: sp.Expr  # the C1 condition S'_{i-1}(x_i) - S'_i(x_i) = 0 times this


@derivation
def tridiagonal_row() -> TridiagonalRow:
    r"""Row i (i = 1..n-1) of the system for c, derived from C1 at x_i.

    Substitute :func:`coefficient_formulas` of pieces i-1 and i into
    :math:`S_{i-1}'(x_i) = S_i'(x_i)` and scale it so that the coefficient of
    :math:`c_{i-1}` is :math:`h_{i-1}` (which makes the matrix symmetric).

    Examples
    --------
    >>> row = tridiagonal_row()
    >>> row.lower, row.diag, row.upper
    (h_{i-1}, 2*(h_i + h_{i-1}), h_i)
    """
    prev = _piece_formulas(i - 1)
    here = _piece_formulas(i)
    im1 = i - 1
    left = sp.diff(natural_spline_piece(im1), x).subs(x, x_i)
    right = sp.diff(natural_spline_piece(i), x).subs(x, x_i)
    cond = (left - right).subs(x_i, symbol("x", im1) + h_im1)
    cond = cond.subs(prev).subs(here)
    A, rhs = sp.linear_eq_to_matrix([sp.expand(cond)], [c_im1, c_i, c_ip1])
    scale = sp.cancel(h_im1 / A[0, 0])
    lower, diag, upper = (sp.factor_terms(sp.cancel(scale * A[0, k])) for k in range(3))
    rhs = tidy(scale * rhs[0, 0], [1 / h_i, 1 / h_im1])
    return TridiagonalRow(lower, diag, upper, rhs, scale)


@derivation(calls=[(n,) for n in (2, 3, 4)])
def tridiagonal_system(n: int) -> tuple[sp.ImmutableMatrix, sp.ImmutableMatrix]:
    """The (n-1) x (n-1) system A c = r for c_1..c_{n-1}, from the 4n conditions.

    Derived from :func:`natural_spline_conditions` directly (independently of
    :func:`tridiagonal_row`): solve interpolation, C2 and S''(b) = 0 for all a, b, d;
    substitute into C1 and S''(a) = 0 (so c_0 = 0); write x_j = x_0 + h_0 + ... +
    h_{j-1}; scale each row by :attr:`TridiagonalRow.scale`. For n = 1 both are empty.

    Examples
    --------
    >>> A, r = tridiagonal_system(2)
    >>> A
    Matrix([[2*(h_0 + h_1)]])
    """
    groups = condition_groups(n)
    abd = [s for j in range(n) for s in _coefficients(j) if not s.name.startswith("c")]
    first = list(groups["interpolation"].values()) + list(groups["C2"].values())
    first.append(groups["natural"]["S''(b) = 0"])
    sol = sp.solve(first, abd, dict=True)[0]
    c0 = sp.solve(groups["natural"]["S''(a) = 0"], symbol("c", 0), dict=True)[0]
    hs = [symbol("h", j) for j in range(n)]
    nodes = {symbol("x", j): symbol("x", 0) + sum(hs[:j]) for j in range(1, n + 1)}
    rows = [
        sp.expand((e.lhs - e.rhs).subs(sol).subs(c0).subs(nodes))
        for e in groups["C1"].values()
    ]
    cs = [symbol("c", j) for j in range(1, n)]
    if not rows:
        return sp.ImmutableMatrix(0, 0, []), sp.ImmutableMatrix(0, 1, [])
    A, r = sp.linear_eq_to_matrix(rows, cs)
    scale = tridiagonal_row().scale
    A = A.applyfunc(lambda e: sp.factor_terms(sp.simplify(scale * e)))
    r = r.applyfunc(lambda e: tidy(scale * e, [1 / h for h in hs]))
    return sp.ImmutableMatrix(A), sp.ImmutableMatrix(r)


delta_im1, delta_i = symbol("delta", i, -1), symbol("delta", i)


@derivation
def slope_form() -> dict:
    r"""The row's right-hand side and b_i in the divided differences
    :math:`\delta_i = (y_{i+1} - y_i)/h_i` (each is then computed once, not twice).

    Obtained by substituting :math:`y_{i+1} = y_i + h_i \delta_i` and
    :math:`y_{i-1} = y_i - h_{i-1} \delta_{i-1}` into :func:`tridiagonal_row` and
    :func:`coefficient_formulas`.

    Examples
    --------
    >>> slope_form()["rhs"]
    3*delta_i - 3*delta_{i-1}
    """
    sub = {y_ip1: y_i + h_i * delta_i, y_im1: y_i - h_im1 * delta_im1}
    f = coefficient_formulas()
    return {
        "rhs": sp.expand(tridiagonal_row().rhs.subs(sub)),
        b_i: tidy(f[b_i].subs(sub), [h_i]),
        d_i: f[d_i],
    }


class TangentContinuation(NamedTuple):
    """Property 4: S beyond [a, b], derived.

    ``left``/``right`` are S(x) for x < a and x > b in terms of S(a), S'(a), S(b),
    S'(b); ``left_row``/``right_row`` are the four coefficients (powers of x - a,
    x - b) from the coefficients of the first and the last piece, as the numeric code
    stores them; ``conditions`` the equations solved.
    """

    left: sp.Expr
    right: sp.Expr
    left_row: tuple
    right_row: tuple
    conditions: dict


@derivation
def tangent_continuation() -> TangentContinuation:
    r"""Property 4 derived: a cubic beyond [a, b] with S'' = 0 there, joined C1.

    Write the continuation as :math:`E(x) = e_0 + e_1 (x-a) + e_2 (x-a)^2 +
    e_3 (x-a)^3`; :math:`E'' \equiv 0` forces :math:`e_2 = e_3 = 0`, and
    :math:`E(a) = S(a)`, :math:`E'(a) = S'(a)` give the tangent line (likewise at b).
    The joins are C2 as well, because S''(a) = S''(b) = 0 (the natural conditions).

    Examples
    --------
    >>> tangent_continuation().left
    S'(a)*(-a + x) + S(a)
    """
    a, b = sp.symbols("a b", real=True)
    Sa, dSa, Sb, dSb = sp.symbols("S(a) S'(a) S(b) S'(b)", real=True)
    e = sp.symbols("e0:4", real=True)
    out, conditions = [], {}
    for end, value, slope, side in ((a, Sa, dSa, "x < a"), (b, Sb, dSb, "x > b")):
        E = sum(ek * (x - end) ** k for k, ek in enumerate(e))
        second = sp.Poly(sp.diff(E, x, 2), x).all_coeffs()
        eqs = {f"E''(x) = 0 for {side} (coefficient of x^{k})": sp.Eq(cf, 0)
               for k, cf in enumerate(reversed(second))}
        eqs[f"E({end}) = S({end})"] = sp.Eq(E.subs(x, end), value)
        eqs[f"E'({end}) = S'({end})"] = sp.Eq(sp.diff(E, x).subs(x, end), slope)
        sol = sp.solve(list(eqs.values()), e, dict=True)[0]
        conditions[side] = eqs
        out.append((E.subs(sol), tuple(sol[ek] for ek in e)))
    (left, lcoef), (right, rcoef) = out
    # S(a), S'(a) from the first piece; S(b), S'(b) from the last one, at x_n.
    first, last = natural_spline_piece(0), natural_spline_piece(sp.Symbol("n") - 1)
    xn, hlast = symbol("x", sp.Symbol("n")), symbol("h", sp.Symbol("n") - 1)
    x0 = symbol("x", 0)
    at_a = {Sa: first.subs(x, x0), dSa: sp.diff(first, x).subs(x, x0)}
    xlast = symbol("x", sp.Symbol("n") - 1)
    at_b = {
        Sb: sp.expand(last.subs(x, xn).subs(xn, xlast + hlast)),
        dSb: sp.expand(sp.diff(last, x).subs(x, xn).subs(xn, xlast + hlast)),
    }
    left_row = tuple(sp.sympify(v).subs(at_a) for v in lcoef)
    right_row = tuple(sp.sympify(v).subs(at_b) for v in rcoef)
    return TangentContinuation(left, right, left_row, right_row, conditions)

