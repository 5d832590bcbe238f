"""Helpers shared by the cubic-spline derivations (:mod:`.natural`, :mod:`.end_conditions`).

Not part of the public :mod:`lecture_splines.symbolic` namespace (nothing here is in
an ``__all__``), but an official interface between those two modules: both import
from here, neither reaches into the other's private names.

- :func:`exact`: a user-supplied number as an exact SymPy number (0.1 -> 1/10);
- :func:`tidy`: group an expression by given terms, as the slides write it;
- :func:`check_pieces`: validate a number of pieces n >= 1.

Tests: ``tests/test_symbolic_natural.py``, ``tests/test_cubic_spline.py``.
"""
from __future__ import annotations

import sympy as sp


def exact(value, name: str, index: int) -> sp.Expr:
    """``value`` as an exact real SymPy number; ``name[index]`` names it in errors.

    Floats (and numpy scalars) are read as their shortest decimal, so 0.1 becomes
    1/10, not the binary fraction nearest to it.

    Raises
    ------
    ValueError
        If the value is not a finite real number.

    Examples
    --------
    >>> exact(0.1, "x", 0), exact(3, "x", 1)
    (1/10, 3)
    """
    if isinstance(value, sp.Basic):
        out = value
    elif isinstance(value, float) or hasattr(value, "dtype"):
        value = float(value)
        if value != value or value in (float("inf"), float("-inf")):
            raise ValueError(f"{name}[{index}] must be a finite real number, got {value!r}")
        # repr of a float is its shortest decimal, so 0.1 becomes 1/10, not 2^-55-ish
        out = sp.Rational(repr(value))
    else:
        out = sp.sympify(value)
    if not (out.is_real and out.is_finite):
        raise ValueError(f"{name}[{index}] must be a finite real number, got {value!r}")
    return out


def solve_linear(equations, unknowns) -> dict:
    """The unique solution of linear ``equations`` for ``unknowns``, as a dict.

    ``sympy.linsolve`` (Gaussian elimination; a tenth of ``sympy.solve``'s time, which
    first classifies the equations); the callers bring the result to their own form
    (:func:`tidy`, ``cancel``). Raises ValueError when the solution is not unique.

    Examples
    --------
    >>> a, b = sp.symbols("a b")
    >>> solve_linear([sp.Eq(a + b, 3), sp.Eq(a - b, 1)], [a, b])
    {a: 2, b: 1}
    """
    unknowns = list(unknowns)
    solutions = sp.linsolve(list(equations), unknowns)
    if not isinstance(solutions, sp.FiniteSet) or len(solutions) != 1:
        raise ValueError(f"equations: no unique solution for {unknowns}, got {solutions}")
    (values,) = solutions
    if any(v.free_symbols & set(unknowns) for v in values):
        raise ValueError(f"equations: no unique solution for {unknowns}, got {solutions}")
    return dict(zip(unknowns, values))


def tidy(expr, terms):
    """Group ``expr`` by ``terms`` so it reads (and evaluates) as the slides write it,
    e.g. (y_{i+1} - y_i)/h_i rather than y_{i+1}/h_i - y_i/h_i.

    Examples
    --------
    >>> a, b, h = sp.symbols("a b h")
    >>> tidy(b / h - a / h, [1 / h])
    (-a + b)/h
    """
    return sp.collect(sp.expand(expr), terms, func=sp.factor_terms)


def check_pieces(n) -> int:
    """``n`` as the number of pieces: an int >= 1 (TypeError / ValueError otherwise)."""
    if isinstance(n, bool) or not isinstance(n, int):
        raise TypeError(f"n must be an integer, got {n!r}")
    if n < 1:
        raise ValueError(f"n must be >= 1 (number of pieces), got {n}")
    return n
