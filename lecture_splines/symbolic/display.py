r"""SymPy results written the way a person writes them: collected by given terms.

SymPy prints a sum in its own order (``-2*p_i*tau + 3*p_i - p_{i+1}*tau + ...``); the
slides collect it by point (:math:`p_{i-2}, \dots, p_{i+1}`) or by power of
:math:`u`. :func:`collected_latex` gives that form as LaTeX for
``IPython.display.Math``; the expression itself is not changed.

Examples
--------
>>> import sympy as sp
>>> a, b, t = sp.symbols("a b t")
>>> collected_latex(3*a*t - a + 2*b - b*t, [a, b])
'\\left(3 t - 1\\right) a + \\left(2 - t\\right) b'
>>> collected_latex(t**2 + 2*t + 1 - a*t, [1, t, t**2])
'1 + \\left(2 - a\\right) t + t^{2}'
>>> collected_latex(1 - 2*(a - 1)*t**2, [1, t, t**2])
'1 + \\left(2 - 2 a\\right) t^{2}'
"""
from __future__ import annotations

import sympy as sp

__all__ = ["collected_latex"]


def collected_latex(expr, terms, prefactor=None, coefficient=sp.factor, prefactor_latex=None,
                    **latex_settings) -> str:
    r"""LaTeX of ``expr`` as :math:`\sum_k \mathrm{coefficient}_k \cdot \mathrm{term}_k`,
    the terms in the order given.

    Parameters
    ----------
    expr : SymPy expression
        A sum that is linear in ``terms`` (points) or a polynomial in them (powers).
    terms : sequence of SymPy expressions
        The terms to collect by, in the order to write them; ``1`` stands for the
        part free of them (written last when ``1`` is not among ``terms``).
    prefactor : SymPy expression, optional
        Written in front, with ``expr / prefactor`` collected in brackets.
    coefficient : callable
        Applied to each coefficient (default ``sympy.factor``).
    prefactor_latex : str, optional
        How to write ``prefactor`` (default: ``sympy.latex`` of it).
    **latex_settings
        Passed to ``sympy.latex`` (e.g. ``symbol_names``).

    Examples
    --------
    >>> import sympy as sp
    >>> p0, p1, tau = sp.symbols("p_0 p_1 tau")
    >>> collected_latex(tau * (p1 - p0), [p0, p1], prefactor=tau)
    '\\tau \\left(- p_{0} + p_{1}\\right)'
    """
    tex = lambda e: sp.latex(e, **latex_settings)  # noqa: E731
    if prefactor is not None:
        quotient = sp.cancel(expr / prefactor)  # (a polynomial: simplify's cost is not needed)
        if not sp.fraction(quotient)[1].is_number:
            quotient = sp.simplify(quotient)
        inner = collected_latex(sp.expand(quotient), terms, None, coefficient, **latex_settings)
        front = rf"\left({tex(prefactor)}\right)" if isinstance(prefactor, sp.Add) else tex(prefactor)
        front = front if prefactor_latex is None else prefactor_latex
        return rf"{front} \left({inner}\right)"
    terms = [sp.sympify(t) for t in terms]
    symbols = [t for t in terms if t != 1]
    groups = sp.collect(sp.expand(expr), symbols, evaluate=False)
    order = terms if sp.S.One in terms else terms + [sp.S.One]
    pieces = []
    for term in order:
        c = groups.get(term, 0)
        if c == 0:
            continue
        c = coefficient(c)
        negative = c.could_extract_minus_sign()
        flipped = sp.expand(c)
        if negative and isinstance(flipped, sp.Add) and len(flipped.args) <= 2 and not all(
                t.could_extract_minus_sign() for t in flipped.args):
            c, negative = flipped, False  # -(t - 2) reads better as (2 - t), -2(t - 1) as (2 - 2t)
        elif negative:
            c = -c
        if term == 1:
            body = tex(c)
        elif c == 1:
            body = tex(term)
        elif isinstance(c, sp.Add):
            body = rf"\left({tex(c)}\right) {tex(term)}"
        else:
            body = f"{tex(c)} {tex(term)}"
        pieces.append((negative, body))
    if not pieces:
        return "0"
    out = ("- " if pieces[0][0] else "") + pieces[0][1]
    for negative, body in pieces[1:]:
        out += (" - " if negative else " + ") + body
    return out
