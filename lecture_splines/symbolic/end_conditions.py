r"""End conditions of the cubic spline of a function, derived (beyond the lecture).

The lecture's spline is *natural*: :math:`S''(a) = S''(b) = 0`, i.e.
:math:`c_0 = c_n = 0` ("Funkcje sklejane trzeciego stopnia", property 4). Every other
classical end condition only changes the first and the last row of the same
tridiagonal system in :math:`c_0, \dots, c_n` (:math:`c_i = S''(x_i)/2`); the
interior rows are :func:`.natural.tridiagonal_row` and the pieces follow from
:func:`.natural.coefficient_formulas` as before.

- ``"clamped"``: :math:`S'(a) = s_0`, :math:`S'(b) = s_n` (given slopes);
- ``"not-a-knot"``: :math:`S'''` continuous at :math:`x_1` and :math:`x_{n-1}`
  (the first two and the last two pieces are one cubic each); the three-term
  condition is combined with the neighbouring interior row so that the system
  stays tridiagonal (:func:`not_a_knot_raw_rows` -> :func:`boundary_rows`);
- ``"periodic"``: :math:`S, S', S''` equal at a and b (needs :math:`y_0 = y_n`);
  the unknowns are :math:`c_0..c_{n-1}` with :math:`c_n = c_0`, and the first row
  wraps around: a *cyclic* tridiagonal system (:func:`periodic_row`).

Symbols: those of :mod:`.natural` (``symbol("h", 0)`` is h_0); ``n`` below, the
slopes ``s_0``, ``s_n``. Helpers shared with :mod:`.natural` (``exact``, ``tidy``,
``check_pieces``) live in :mod:`._common`. Numeric code: :mod:`lecture_splines.cubic_spline`; tests:
``tests/test_cubic_spline.py``.
"""
from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import sympy as sp

from . import natural as nat
from ._common import check_pieces, exact, solve_linear, tidy
from ._store import derivation
from .natural import symbol, x

__all__ = [
    "BC",
    "boundary_rows",
    "cubic_spline_system",
    "end_conditions",
    "not_a_knot_raw_rows",
    "periodic_row",
    "polynomial_continuation",
    "solve_cubic_spline",
]

#: The end conditions, in the order scipy lists them.
BC = ("natural", "clamped", "not-a-knot", "periodic")

n = sp.Symbol("n", integer=True, positive=True)
s_0, s_n = sp.symbols("s_0 s_n", real=True)


class Row(NamedTuple):
    """One row: ``sum(coefficients[c_k] * c_k) = rhs``."""

    coefficients: dict
    rhs: sp.Expr

    def equation(self) -> sp.Eq:
        return sp.Eq(sum(v * k for k, v in self.coefficients.items()), self.rhs)


@lru_cache(maxsize=None)
def _piece(index) -> dict[sp.Symbol, sp.Expr]:
    """a, b, d of piece ``index`` from :func:`.natural.coefficient_formulas` (index i).

    (Symbols renamed and substituted by ``xreplace``: a plain replacement of symbols,
    which is what ``subs`` does here, at a fraction of its cost.)"""
    general = nat.coefficient_formulas()
    rename = {symbol(base, nat.i, k): symbol(base, index, k) for base in "hycab" "d" for k in (0, 1)}
    return {rename[key]: value.xreplace(rename) for key, value in general.items()}


def _right_end(index, order):
    """S_index^(order) at its right node x_{index+1} = x_index + h_index."""
    S = nat.natural_spline_piece(index)
    xi = symbol("x", index)
    return sp.expand(sp.diff(S, x, order).xreplace({x: xi + symbol("h", index)}).xreplace(_piece(index)))


def _left_end(index, order):
    S = nat.natural_spline_piece(index)
    return sp.expand(sp.diff(S, x, order).xreplace({x: symbol("x", index)}).xreplace(_piece(index)))


def end_conditions(bc: str, count=None) -> dict[str, sp.Eq]:
    """The two conditions of ``bc`` at a and b, in the spline's pieces.

    ``count`` (the number of pieces, default the symbol n) matters for not-a-knot,
    whose conditions sit at x_1 and x_{n-1}; periodic has its own two conditions.
    """
    bc = _bc(bc)
    last = (n if count is None else count) - 1
    S0, Sl = nat.natural_spline_piece(0), nat.natural_spline_piece(last)
    a, b = symbol("x", 0), symbol("x", last + 1)
    d = lambda S, k, at: sp.diff(S, x, k).xreplace({x: at})  # noqa: E731
    if bc == "natural":
        return {"S''(a) = 0": sp.Eq(d(S0, 2, a), 0), "S''(b) = 0": sp.Eq(d(Sl, 2, b), 0)}
    if bc == "clamped":
        return {"S'(a) = s_0": sp.Eq(d(S0, 1, a), s_0), "S'(b) = s_n": sp.Eq(d(Sl, 1, b), s_n)}
    if bc == "not-a-knot":
        S1, Slm1 = nat.natural_spline_piece(1), nat.natural_spline_piece(last - 1)
        x1, xl = symbol("x", 1), symbol("x", last)
        return {
            "S_0'''(x_1) = S_1'''(x_1)": sp.Eq(d(S0, 3, x1), d(S1, 3, x1)),
            f"S_{{{last - 1}}}'''(x_{{{last}}}) = S_{{{last}}}'''(x_{{{last}}})".replace("{", "").replace("}", "")
            if count is not None else "S_{n-2}'''(x_{n-1}) = S_{n-1}'''(x_{n-1})": sp.Eq(d(Slm1, 3, xl), d(Sl, 3, xl)),
        }
    return {"S'(a) = S'(b)": sp.Eq(d(S0, 1, a), d(Sl, 1, b)),
            "S''(a) = S''(b)": sp.Eq(d(S0, 2, a), d(Sl, 2, b))}


def _row(expr, unknowns, scale_to=None) -> Row:
    """``expr = 0`` as a Row in ``unknowns``, scaled so that ``scale_to`` = (c, value)."""
    A, rhs = sp.linear_eq_to_matrix([sp.expand(expr)], list(unknowns))
    factor = 1 if scale_to is None else scale_to[1] / A[0, list(unknowns).index(scale_to[0])]
    coefficients = {u: sp.factor(sp.cancel(factor * A[0, k])) for k, u in enumerate(unknowns)}
    steps = [1 / symbol("h", j) for j in (0, 1)] + [1 / symbol("h", n, -1), 1 / symbol("h", n, -2)]
    return Row(coefficients, tidy(sp.cancel(factor * rhs[0, 0]), steps))


#: c_0, c_1, c_2 and c_n, c_{n-1}, c_{n-2}: the unknowns of the boundary rows.
c0, c1, c2 = (symbol("c", k) for k in range(3))
cn, cn1, cn2 = (symbol("c", n, -k) for k in range(3))


@derivation
def not_a_knot_raw_rows() -> tuple[Row, Row]:
    """The not-a-knot conditions as they come: three terms (c_0, c_1, c_2) and
    (c_{n-2}, c_{n-1}, c_n); d_0 = d_1 is (c_1 - c_0)/h_0 = (c_2 - c_1)/h_1."""
    first = _left_end(0, 3) - _left_end(1, 3)
    # At x_{n-1}: the right end of piece n-2 and the left end of piece n-1.
    last = _right_end(n - 2, 3) - _left_end(n - 1, 3)
    return (_row(first, (c0, c1, c2), (c2, symbol("h", 0))),
            _row(last, (cn2, cn1, cn), (cn2, symbol("h", n, -1))))


def _interior_row(index) -> Row:
    """:func:`.natural.tridiagonal_row` at node ``index``."""
    row = nat.tridiagonal_row()
    rename = {symbol(base, nat.i, k): symbol(base, index, k) for base in "hyc" for k in (-1, 0, 1)}
    sub = lambda e: e.xreplace(rename)  # noqa: E731
    cs = (symbol("c", index, -1), symbol("c", index), symbol("c", index, 1))
    return Row(dict(zip(cs, (sub(row.lower), sub(row.diag), sub(row.upper)))), sub(row.rhs))


@derivation(calls=[("natural",), ("clamped",), ("not-a-knot",)])
def boundary_rows(bc: str) -> tuple[Row, Row]:
    r"""First and last row of the system in c_0..c_n for ``bc`` (not periodic).

    - natural: :math:`c_0 = 0`, :math:`c_n = 0`;
    - clamped: from :math:`S_0'(x_0) = s_0` and :math:`S_{n-1}'(x_n) = s_n`, scaled so
      the matrix stays symmetric (off-diagonal :math:`h_0`, :math:`h_{n-1}`);
    - not-a-knot: :func:`not_a_knot_raw_rows` with :math:`c_2` (:math:`c_{n-2}`)
      eliminated by the interior row 1 (n - 1): two terms, still tridiagonal, but not
      symmetric (valid for n >= 3; n = 2 gives the parabola, n = 1 the line, as scipy).

    Examples
    --------
    >>> first, last = boundary_rows("clamped")
    >>> first.coefficients, first.rhs
    ({c_0: 2*h_0, c_1: h_0}, -3*s_0 + 3*(-y_0 + y_1)/h_0)
    """
    bc = _bc(bc)
    if bc == "periodic":
        raise ValueError("bc='periodic' has no first and last rows; see periodic_row()")
    h0, hl = symbol("h", 0), symbol("h", n, -1)
    if bc == "natural":
        first = _row(_left_end(0, 2), (c0, c1), (c0, 1))
        last = _row(_right_end(n - 1, 2), (cn1, cn), (cn, 1))
    elif bc == "clamped":
        first = _row(_left_end(0, 1) - s_0, (c0, c1), (c1, h0))
        last = _row(_right_end(n - 1, 1) - s_n, (cn1, cn), (cn1, hl))
    else:
        raw_first, raw_last = not_a_knot_raw_rows()
        one, last_interior = _interior_row(1).equation(), _interior_row(n - 1).equation()
        from_first = solve_linear([raw_first.equation()], [c2])[c2]
        from_last = solve_linear([raw_last.equation()], [cn2])[cn2]
        first = _row((one.lhs - one.rhs).subs(c2, from_first), (c0, c1), (c1, 2 * h0 + symbol("h", 1)))
        last = _row((last_interior.lhs - last_interior.rhs).subs(cn2, from_last), (cn1, cn),
                    (cn1, 2 * hl + symbol("h", n, -2)))
    return first, last


@derivation
def periodic_row() -> Row:
    r"""Row 0 of the cyclic system: C1 at a = b with c_n = c_0 and y_n = y_0.

    :math:`S_{n-1}'(x_n) = S_0'(x_0)` after substituting the pieces; scaled like the
    interior rows, it is :func:`.natural.tridiagonal_row` at i = 0 with the cyclic
    neighbours :math:`c_{-1} = c_{n-1}`, :math:`h_{-1} = h_{n-1}`, :math:`y_{-1} = y_{n-1}`.

    Examples
    --------
    >>> periodic_row().coefficients
    {c_{n-1}: h_{n-1}, c_0: 2*(h_0 + h_{n-1}), c_1: h_0}
    """
    cond = _right_end(n - 1, 1) - _left_end(0, 1)
    cond = cond.subs({cn: c0, symbol("y", n): symbol("y", 0)})
    return _row(cond, (cn1, c0, c1), (cn1, symbol("h", n, -1)))


@derivation
def polynomial_continuation() -> tuple[sp.Expr, ...]:
    r"""The last piece re-expanded about :math:`x_n`: coefficients of
    :math:`(x - x_n)^k`, k = 0..3, in :math:`a, b, c, d, h` of that piece.

    Beyond b the non-natural splines continue their last cubic (scipy's
    ``extrapolate=True``); beyond a the first piece needs no change.
    """
    a, b, c, d, h = (symbol(base, n, -1) for base in "abcdh")
    t = sp.Symbol("t")  # x - x_n
    poly = sp.Poly(sp.expand((a + b * (t + h) + c * (t + h) ** 2 + d * (t + h) ** 3)), t)
    return tuple(sp.factor_terms(poly.coeff_monomial(t**k)) for k in range(4))


def cubic_spline_system(count: int, bc: str):
    """The system A c = r for ``count`` pieces, with symbolic h's and y's.

    Unknowns c_0..c_count (c_0..c_{count-1} for periodic); rows: the boundary rows
    of ``bc`` and :func:`.natural.tridiagonal_row` in between.
    """
    bc = _bc(bc)
    m = check_pieces(count)
    cs = [symbol("c", k) for k in range(m + 1)]
    # Symbols indexed from n (h_{n-1}, c_n, ...) become the concrete ones.
    concrete = {symbol(base, n, -k): symbol(base, m - k) for base in "hyc" for k in range(4)}
    rows = [_interior_row(k) for k in range(1, m)]
    if bc == "periodic":
        first = periodic_row()
        rows = [first] + rows
        wrap = {cs[m]: cs[0], symbol("y", m): symbol("y", 0)}
        unknowns = cs[:m]
    else:
        first, last = boundary_rows(bc)
        rows = [first] + rows + [last]
        wrap = {}
        unknowns = cs
    eqs = []
    for r in rows:
        e = r.equation()
        eqs.append(sp.expand((e.lhs - e.rhs).subs(concrete, simultaneous=True).subs(wrap)))
    A, rhs = sp.linear_eq_to_matrix(eqs, unknowns)
    return sp.ImmutableMatrix(A.applyfunc(sp.factor)), sp.ImmutableMatrix(rhs.applyfunc(sp.factor)), tuple(unknowns)


def solve_cubic_spline(xs, ys, bc: str, slopes=(0, 0)):
    """Exact spline from the full 4n system: interpolation, C1, C2 and ``bc``.

    Independent of the row derivations above (a reference for the tests and the
    notebook). not-a-knot with n = 2 is the parabola (S''' = 0, as scipy), n = 1 the
    line; periodic needs y_0 = y_n.

    Returns
    -------
    NaturalSplineSolution
        As :func:`.natural.solve_natural_spline`.
    """
    bc = _bc(bc)
    X = tuple(exact(v, "x", k) for k, v in enumerate(xs))
    Y = tuple(exact(v, "y", k) for k, v in enumerate(ys))
    m = len(X) - 1
    groups = nat.condition_groups(m)
    base = {**groups["interpolation"], **groups["C1"], **groups["C2"]}
    if bc == "not-a-knot" and m <= 2:
        pieces = [nat.natural_spline_piece(k) for k in range(m)]
        extra = ({"S''(a) = 0": groups["natural"]["S''(a) = 0"], "S''(b) = 0": groups["natural"]["S''(b) = 0"]}
                 if m == 1 else
                 {"S'''(a) = 0": sp.Eq(sp.diff(pieces[0], x, 3), 0), "S'''(b) = 0": sp.Eq(sp.diff(pieces[1], x, 3), 0)})
    else:
        extra = end_conditions(bc, m)
    data = {symbol("x", k): X[k] for k in range(m + 1)}
    data.update({symbol("y", k): Y[k] for k in range(m + 1)})
    data.update({s_0: exact(slopes[0], "slopes", 0), s_n: exact(slopes[1], "slopes", 1)})
    eqs = [(e.lhs - e.rhs).xreplace(data) for e in {**base, **extra}.values()]  # (symbols by numbers)
    unknowns = nat.natural_spline_unknowns(m)
    A, rhs = sp.linear_eq_to_matrix(eqs, unknowns)
    sol = A.LUsolve(rhs)
    table = sp.ImmutableMatrix(m, 4, list(sol))
    pieces = tuple(sp.expand(nat.natural_spline_piece(k).xreplace(data).xreplace(dict(zip(unknowns, sol))))
                   for k in range(m))
    return nat.NaturalSplineSolution(table, pieces, X, Y)


def _bc(bc) -> str:
    if not isinstance(bc, str) or bc not in BC:
        raise ValueError(f"bc must be one of {', '.join(map(repr, BC))}; got {bc!r}")
    return bc
