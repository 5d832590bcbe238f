"""Every formula printed in the lecture, checked against the SymPy derivation.

``check_lecture()`` returns one :class:`LectureCheck` per formula or statement the
slides print (``shared/lecture/cubic-splines-lecture.pl.txt`` beside the repository,
the extracted Polish slide text). Each
check keeps

- ``printed``: the formula as the extracted slide text prints it (copied verbatim),
- ``printed_expr``: that formula typed into SymPy AS PRINTED (never corrected),
- ``derived``: what the derivation in :mod:`lecture_splines.symbolic` gives,
- ``holds``: whether the two agree (``sp.simplify(a - b) == 0``, entry by entry for
  matrices and tuples, set equality for index ranges),

and a ``note`` saying, for every mismatch, what is wrong and what the correct form is.
Where the text of the slide probably lost a symbol in extraction (rather than the
slide being wrong) the note says so, and ``likely_meant`` holds the reading with the
symbol restored; ``holds`` still reports what is printed.

The printed formulas live in :data:`PRINTED_EXPRESSIONS` (name -> function building
the SymPy form), so a test can replace one by a wrong formula and watch its check
fail. Notebook: ``notebooks/05_lecture_formula_checks.ipynb``; tests:
``tests/test_lecture_checks.py``.

Examples
--------
>>> from lecture_splines import check_lecture
>>> checks = check_lecture()
>>> [c.name for c in checks if not c.holds][:2]
['natural.property3_index_range', 'natural.property3_determinacy']
"""
from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
import sympy as sp

from .i18n import N_, ngettext
from .i18n import gettext as _
from .symbolic import catmull_rom as cr
from .symbolic import natural as nt

__all__ = [
    "LectureCheck",
    "LectureChecks",
    "PRINTED_EXPRESSIONS",
    "agree",
    "check_lecture",
    "joint_values",
    "matrix_row3_readings",
    "printed_system_coefficients",
    "property3_as_printed",
]

SLIDE_NATURAL = "Funkcje sklejane trzeciego stopnia"
SLIDE_GENERAL_FORM = "Ogólna postać funkcji sklejanych stopnia trzeciego"
SLIDE_CONDITIONS = "Warunki wynikające z 1.-3."
SLIDE_ALGORITHM = "Algorytm znajdowania funkcji sklejanych stopnia trzeciego"
SLIDE_CR = "Krzywe sklejane Catmulla-Roma"
SLIDE_BSPLINE = "Krzywe B-spline jako krzywe interpolacyjne"


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class LectureCheck:
    """One printed formula held against its derivation.

    Attributes
    ----------
    name : str
        Stable dotted name, e.g. ``"catmull_rom.system.p_at_1"``.
    slide : str
        The Polish slide title.
    printed : str
        The formula as the extracted slide text prints it.
    printed_expr : SymPy object
        The printed formula typed into SymPy as printed.
    derived : SymPy object
        What the derivation gives, in the same form.
    holds : bool
        Whether ``printed_expr`` and ``derived`` agree.
    note : str
        For a mismatch: what is wrong and the correct form. In the language in use
        when :func:`check_lecture` ran (:func:`lecture_splines.set_language`).
    likely_meant : SymPy object or None
        Where extraction probably lost a symbol, or the slide has an obvious slip:
        the smallest change of the printed formula that agrees; ``None`` otherwise.
    lost_in_extraction : bool
        True when the slide's formula was an image missing from the text: ``printed``
        then quotes the slide's heading and ``printed_expr`` the standard statement the
        lecture README renders there.
    """

    name: str
    slide: str
    printed: str
    printed_expr: Any
    derived: Any
    holds: bool
    note: str = ""
    likely_meant: Any = None
    lost_in_extraction: bool = False

    @property
    def mark(self) -> str:
        return "✓" if self.holds else "✗"

    def __repr__(self) -> str:
        return f"LectureCheck({self.mark} {self.name}: {self.printed!r})"

    def _repr_latex_(self) -> str:
        if isinstance(self.printed_expr, sp.Equality):  # "a = b \neq c = d" misleads
            # TRANSLATORS: between the printed and the derived equation (LaTeX \text{...})
            relation = r"\quad\text{" + _("vs.") + r"}\quad{}"  # {}: "\quadc_{0}" unknown macro
        else:
            relation = r"\;=\;" if self.holds else r"\;\neq\;"
        mark = r"\checkmark" if self.holds else r"\times"
        return (
            rf"$\displaystyle {mark}\ \texttt{{{_tex_name(self.name)}}}:\quad "
            rf"{_latex(self.printed_expr)}{relation}{_latex(self.derived)}$"
        )

    def _repr_html_(self) -> str:
        slide = _("(slide “{slide}”)").format(slide=html.escape(self.slide))
        # TRANSLATORS: the formula as the slide prints it (lecture check report)
        printed = _("printed:")
        return (
            f"<p><b>{self.mark} {html.escape(self.name)}</b> {slide}<br>"
            f"{html.escape(printed)} <code>{html.escape(self.printed)}</code><br>"
            f"{html.escape(self.note)}</p>"
        )


class LectureChecks(list):
    """The list :func:`check_lecture` returns, with a table view."""

    def get(self, name: str) -> LectureCheck:
        """The check called ``name`` (KeyError naming it if there is none)."""
        for check in self:
            if check.name == name:
                return check
        raise KeyError(f"no lecture check named {name!r}")

    def failed(self) -> list[LectureCheck]:
        return [check for check in self if not check.holds]

    def table(self) -> str:
        """A plain-text table: mark, name, printed formula (one line each), in the
        language in use (:func:`lecture_splines.set_language`).

        Examples
        --------
        >>> from lecture_splines import check_lecture, set_language
        >>> print(check_lecture(only=["catmull_rom.system.p_at_1"]).table())
          check                      printed (slide text)
        ✗ catmull_rom.system.p_at_1  c0 + c1 + c2 + c3 = pi+1
        1 check, 1 disagrees with the derivation
        >>> set_language("pl")
        'pl'
        >>> print(check_lecture(only=["catmull_rom.system.p_at_1"]).table())
          sprawdzenie                zapis na slajdzie (wyodrębniony tekst)
        ✗ catmull_rom.system.p_at_1  c0 + c1 + c2 + c3 = pi+1
        1 sprawdzenie, 1 niezgodne z wyprowadzeniem
        >>> set_language("en")
        'en'
        """
        # TRANSLATORS: column header: the name of a lecture check (a formula checked)
        head = _("check")
        width = max([len(check.name) for check in self] + [len(head)])
        lines = [f"{'':2}{head:<{width}}  " + _("printed (slide text)")]
        for check in self:
            printed = " ".join(check.printed.split())
            lines.append(f"{check.mark:2}{check.name:<{width}}  {printed}")
        n, failed = len(self), len(self.failed())
        lines.append(
            ngettext("{n} check", "{n} checks", n).format(n=n) + ", "
            + ngettext("{n} disagrees with the derivation", "{n} disagree with the derivation",
                       failed).format(n=failed)
        )
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{c.mark}</td><td><code>{html.escape(c.name)}</code></td>"
            f"<td>{html.escape(c.slide)}</td>"
            f"<td><code>{html.escape(' '.join(c.printed.split()))}</code></td></tr>"
            for c in self
        )
        # TRANSLATORS: column headers of the lecture checks table: check, slide, printed
        labels = (_("check"), _("slide"), _("printed"))
        heads = "".join(f"<th>{html.escape(h)}</th>" for h in labels)
        return f"<table><tr><th></th>{heads}</tr>{rows}</table>"


def _tex_name(name: str) -> str:
    return name.replace("_", r"\_")


def _latex(obj) -> str:
    if isinstance(obj, (set, frozenset)):
        obj = sp.FiniteSet(*obj)
    if isinstance(obj, (tuple, list)):
        obj = sp.Tuple(*obj)
    return sp.latex(obj)


# ------------------------------------------------------------------------ comparison


def _is_zero(expr) -> bool:
    expr = sp.sympify(expr)
    return bool(sp.expand(expr) == 0 or sp.simplify(expr) == 0)


def agree(a, b) -> bool:
    """Symbolic agreement of two SymPy objects of the same kind.

    Equations agree when ``lhs - rhs`` agree (up to sign), matrices and tuples entry by
    entry, sets and booleans by equality, expressions when their difference simplifies
    to zero.
    """
    booleans = (bool, np.bool_, sp.logic.boolalg.BooleanAtom)
    if isinstance(a, booleans) or isinstance(b, booleans):
        return bool(sp.sympify(bool(a) if isinstance(a, np.bool_) else a)
                    == sp.sympify(bool(b) if isinstance(b, np.bool_) else b))
    if isinstance(a, sp.Equality) and isinstance(b, sp.Equality):
        d = (a.lhs - a.rhs) - (b.lhs - b.rhs)
        s = (a.lhs - a.rhs) + (b.lhs - b.rhs)
        return _is_zero(d) or _is_zero(s)
    if isinstance(a, sp.Equality) or isinstance(b, sp.Equality):
        return False
    if isinstance(a, sp.MatrixBase) or isinstance(b, sp.MatrixBase):
        a, b = sp.ImmutableMatrix(a), sp.ImmutableMatrix(b)
        return a.shape == b.shape and all(agree(x, y) for x, y in zip(a, b))
    if isinstance(a, (set, frozenset, sp.Set)) or isinstance(b, (set, frozenset, sp.Set)):
        return set(a) == set(b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(agree(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list, sp.Tuple)) or isinstance(b, (tuple, list, sp.Tuple)):
        return len(a) == len(b) and all(agree(x, y) for x, y in zip(a, b))
    return _is_zero(sp.sympify(a) - sp.sympify(b))


def _agree_numerically(a, b, tol=1e-12) -> bool:
    a = np.asarray(sp.Matrix(a).evalf(), dtype=float)
    b = np.asarray(sp.Matrix(b).evalf(), dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol * (1 + np.abs(b))))


# --------------------------------------------------------------------------- registry


@dataclass(frozen=True)
class _Spec:
    name: str
    slide: str
    printed: str
    derive: Callable[[], Any]
    note_holds: str
    note_fails: str
    compare: Callable[[Any, Any], bool] = agree
    likely_meant: Callable[[], Any] | None = None
    lost_in_extraction: bool = False
    #: A check whose derivation needs code that may not exist yet (numeric API).
    optional: bool = False


#: name -> function returning the SymPy form of the printed formula, typed AS PRINTED.
PRINTED_EXPRESSIONS: dict[str, Callable[[], Any]] = {}
_SPECS: list[_Spec] = []


def _check(name, slide, printed, *, printed_expr, derived, holds_note="", fails_note="",
           **options):
    """Register a check: ``printed_expr`` and ``derived`` are zero-argument callables."""
    assert name not in PRINTED_EXPRESSIONS, name
    PRINTED_EXPRESSIONS[name] = printed_expr
    _SPECS.append(_Spec(name, slide, printed, derived, holds_note, fails_note, **options))


class _Unavailable(Exception):
    """The numeric code an optional check needs is not written yet."""


def _run(spec: _Spec) -> LectureCheck:
    printed_expr = PRINTED_EXPRESSIONS[spec.name]()
    derived = spec.derive()
    holds = bool(spec.compare(printed_expr, derived))
    # the note in the language in use now (English, the msgid, by default)
    if holds:
        note = _(spec.note_holds or N_("Agrees with the derivation."))
    elif spec.note_fails:
        note = _(spec.note_fails)
    else:
        note = _("Disagrees with the derivation: printed {printed}, derived {derived}.").format(
            printed=sp.sstr(printed_expr), derived=sp.sstr(derived))
    likely = spec.likely_meant() if spec.likely_meant is not None else None
    return LectureCheck(
        name=spec.name,
        slide=spec.slide,
        printed=spec.printed,
        printed_expr=printed_expr,
        derived=derived,
        holds=holds,
        note=note,
        likely_meant=likely,
        lost_in_extraction=spec.lost_in_extraction,
    )


def check_lecture(only=None) -> LectureChecks:
    """Check every formula the lecture prints; one :class:`LectureCheck` each.

    Parameters
    ----------
    only : iterable of str, optional
        Run only the checks with these names (in slide order); all by default.

    Returns
    -------
    LectureChecks
        A list (in the order of the slides) with ``.table()``, ``.failed()`` and
        ``.get(name)``.

    Examples
    --------
    >>> from lecture_splines import check_lecture
    >>> checks = check_lecture()
    >>> checks.get("catmull_rom.system.p_at_1").holds
    False
    >>> checks.get("catmull_rom.coefficients.c2").holds
    True
    """
    specs = _SPECS
    if only is not None:
        if isinstance(only, str):
            raise TypeError(f"only must be an iterable of check names, got the string {only!r}")
        try:
            wanted = list(only)
        except TypeError:
            raise TypeError(f"only must be an iterable of check names, got {only!r}") from None
        for name in wanted:
            if not isinstance(name, str):
                raise TypeError(f"only must hold check names (str), got {name!r}")
        known = {spec.name for spec in _SPECS}
        unknown = [name for name in wanted if name not in known]
        if unknown:
            raise ValueError(f"only must name lecture checks; unknown: {unknown[0]!r}")
        specs = [spec for spec in _SPECS if spec.name in set(wanted)]
    results = LectureChecks()
    for spec in specs:
        try:
            results.append(_run(spec))
        except _Unavailable:
            if not spec.optional:
                raise
    return results


# ------------------------------------------------------------- natural spline slides
# The derivation: lecture_splines.symbolic.natural. Index-range statements are compared
# as sets of node / piece indices for a small n (N_PIECES); the spline itself on a
# small data set with exact rational arithmetic.

N_PIECES = 3
#: Sample data for the checks that need a concrete spline (exact rationals).
SAMPLE_X, SAMPLE_Y = (0, 1, 3, 4), (1, 2, 0, 1)
n_sym = sp.Symbol("n", integer=True, positive=True)
_x = nt.x
_a, _b = sp.symbols("a b", real=True)
_Sa, _dSa, _Sb, _dSb = sp.symbols("S(a) S'(a) S(b) S'(b)", real=True)


def _subscript(symbol: sp.Symbol) -> int:
    """3 for ``y_3`` or ``y_{3}``."""
    return int(symbol.name.split("_", 1)[1].strip("{}"))


def _interpolated_nodes(n: int) -> frozenset:
    """The node indices k with a condition S_j(x_k) = y_k in the derivation."""
    return frozenset(_subscript(eq.rhs) for eq in nt.condition_groups(n)["interpolation"].values())


def _as_printed_property3(n: int) -> dict[str, sp.Eq]:
    """The derivation's conditions with interpolation only for i = 0..n-1, as printed.

    Dropping S(x_n) = y_n leaves S_{n-1}(x_n) = y_n out; the interpolation at the
    interior nodes from both sides (continuity of S) stays.
    """
    conds = nt.natural_spline_conditions(n)
    return {name: eq for name, eq in conds.items() if not (
        eq in nt.condition_groups(n)["interpolation"].values() and _subscript(eq.rhs) == n
    )}


def property3_as_printed(xs=SAMPLE_X, ys=SAMPLE_Y):
    """The splines allowed by property 3 as printed (interpolation for i = 0..n-1 only).

    Returns ``(pieces, free)``: the pieces S_j(x) of the general solution of the system
    without S(x_n) = y_n (the value ``ys[-1]`` is not used), and the unknowns left
    free. With the full property 3 there are none.

    Examples
    --------
    >>> pieces, free = property3_as_printed([0, 1, 2], [0, 1, 0])
    >>> free
    (d_1,)
    """
    n = len(xs) - 1
    data = {nt.symbol("x", k): sp.nsimplify(v) for k, v in enumerate(xs)}
    data.update({nt.symbol("y", k): sp.nsimplify(v) for k, v in enumerate(ys)})
    unknowns = nt.natural_spline_unknowns(n)
    eqs = [(e.lhs - e.rhs).subs(data) for e in _as_printed_property3(n).values()]
    (solution,) = sp.linsolve(eqs, unknowns)
    values = dict(zip(unknowns, solution))
    free = tuple(sorted(set().union(*(sp.sympify(v).free_symbols for v in solution)),
                        key=lambda s: unknowns.index(s)))
    pieces = tuple(
        sp.expand(nt.natural_spline_piece(j).subs(data).subs(values)) for j in range(n)
    )
    return pieces, free


def _determinacy(conditions: dict, n: int) -> sp.Tuple:
    """(number of conditions from 1.-3., number of free parameters left) for sample data."""
    xs, ys = SAMPLE_X[: n + 1], SAMPLE_Y[: n + 1]
    data = {nt.symbol("x", k): v for k, v in enumerate(xs)}
    data.update({nt.symbol("y", k): v for k, v in enumerate(ys)})
    eqs = [(e.lhs - e.rhs).subs(data) for e in conditions.values()]
    A, _ = sp.linear_eq_to_matrix(eqs, nt.natural_spline_unknowns(n))
    natural = len(nt.condition_groups(n)["natural"])
    return sp.Tuple(len(conditions) - natural, 4 * n - A.rank())


def _sample_spline():
    return nt.solve_natural_spline(SAMPLE_X, SAMPLE_Y)


def _continuity_orders(max_order: int = 2) -> frozenset:
    """(derivative order k, interior node j) where the sample spline's S^(k) is continuous."""
    sol = _sample_spline()
    out = set()
    for j in range(1, len(sol.x) - 1):
        for k in range(max_order + 1):
            left = sp.diff(sol.pieces[j - 1], _x, k).subs(_x, sol.x[j])
            right = sp.diff(sol.pieces[j], _x, k).subs(_x, sol.x[j])
            if sp.simplify(left - right) == 0:
                out.add((k, j))
    return frozenset(out)


_check(
    "natural.nodes", SLIDE_NATURAL,
    "x0 = a, x1, x2,...,xn = b takie że f (x0) = y0, f (x1) = y1, f (x2) = y2,..., f (xn) = yn",
    # the data indices, n = N_PIECES
    printed_expr=lambda: frozenset(range(N_PIECES + 1)),
    derived=lambda: _interpolated_nodes(N_PIECES),
    holds_note=N_("n + 1 nodes x_0 = a .. x_n = b (n pieces); the derivation interpolates "
    "at every one of them."),
)
_check(
    "natural.interpolation_problem", SLIDE_NATURAL,
    "Należy znaleźć funkcję interpolującą S która w węzłach przyjmuje takie same "
    "wartości jak f",
    printed_expr=lambda: sp.Tuple(*SAMPLE_Y),
    # the solved sample spline at every node (the last node from the last piece)
    derived=lambda: sp.Tuple(
        *(_sample_spline().pieces[min(k, len(SAMPLE_X) - 2)].subs(_x, xk)
          for k, xk in enumerate(SAMPLE_X))
    ),
    holds_note=N_("solve_natural_spline(x=(0, 1, 3, 4), y=(1, 2, 0, 1)), solved exactly, "
    "takes the value y_k at every node x_k."),
)
_check(
    "natural.property1_C2", SLIDE_NATURAL, "S jest klasy C2 w [a, b]",
    # (derivative order, interior node) pairs where S^(order) must be continuous
    printed_expr=lambda: frozenset(
        (k, j) for k in range(3) for j in range(1, len(SAMPLE_X) - 1)
    ),
    derived=_continuity_orders,
    holds_note=N_("The sample spline's S, S', S'' are continuous at every interior node "
    "(S''' jumps: C2 is all a cubic spline has)."),
)
_check(
    "natural.property2_cubic_pieces", SLIDE_NATURAL,
    "S jest wielomianem trzeciego stopnia w każdym podprzedziale [xi , xi+1], "
    "i = 0, 1, ..., n − 1",
    # (piece index, degree) for n = N_PIECES
    printed_expr=lambda: frozenset((j, 3) for j in range(N_PIECES)),
    derived=lambda: frozenset(
        (j, sp.degree(nt.natural_spline_piece(j), _x))
        for j in {_subscript(s) for s in nt.natural_spline_unknowns(N_PIECES)}
    ),
    holds_note=N_("n pieces S_0 .. S_{n-1}, one per subinterval [x_i, x_{i+1}], "
    "i = 0..n−1, each of degree 3: this index range is right."),
)
_check(
    "natural.property3_index_range", SLIDE_NATURAL, "S(xi ) = yi , i = 0, 1, ..., n − 1",
    # the node indices where S must interpolate, n = N_PIECES
    printed_expr=lambda: frozenset(range(N_PIECES)),
    derived=lambda: _interpolated_nodes(N_PIECES),
    likely_meant=lambda: frozenset(range(N_PIECES + 1)),
    fails_note=N_("The range must be i = 0, 1, ..., n (n + 1 nodes, as the slide's first "
    "line lists f(x0) = y0 .. f(xn) = yn): with i = 0..n−1 the condition S(x_n) = y_n "
    "is missing and the spline need not pass through the last point (it looks like "
    "the range was copied from property 2, where n − 1 is right)."),
)
_check(
    "natural.property3_determinacy", SLIDE_NATURAL, "S(xi ) = yi , i = 0, 1, ..., n − 1",
    # (conditions from 1.-3., free parameters left) with property 3 as printed, n = 2
    printed_expr=lambda: _determinacy(_as_printed_property3(2), 2),
    derived=lambda: _determinacy(nt.natural_spline_conditions(2), 2),
    likely_meant=lambda: sp.Tuple(4 * 2 - 2, 0),
    fails_note=N_("With i = 0..n−1 only, properties 1.–3. give 4n − 3 conditions instead "
    "of 4n − 2 (n = 2: 5 instead of 6), so with the two natural conditions 4n − 1 "
    "equations remain for 4n unknowns and a one-parameter family of splines is left "
    "(the value at x_n is free); with i = 0..n the spline is unique."),
)
_check(
    "natural.property4.tangent_gives_zero_second_derivative", SLIDE_NATURAL,
    "Dla x < a i x > b S jest reprezentowana przez styczną do S w punktach odpowiednio "
    "x = a i x = b (czyli druga pochodna poza przedziałem interpolacji znika)",
    # S'' for x < a and x > b, as the slide's "czyli" claims
    printed_expr=lambda: sp.Tuple(0, 0),
    # (=>) S is the tangent line at a (at b) there: differentiate it twice
    derived=lambda: sp.Tuple(
        sp.diff(_Sa + _dSa * (_x - _a), _x, 2), sp.diff(_Sb + _dSb * (_x - _b), _x, 2)
    ),
    holds_note=N_("(⇒) The tangent lines S(a) + S'(a)(x − a) and S(b) + S'(b)(x − b) have "
    "zero second derivative."),
)
_check(
    "natural.property4.zero_second_derivative_gives_tangent", SLIDE_NATURAL,
    "Dla x < a i x > b S jest reprezentowana przez styczną do S w punktach odpowiednio "
    "x = a i x = b (czyli druga pochodna poza przedziałem interpolacji znika)",
    # the printed continuation: the tangent to S at a and at b
    printed_expr=lambda: sp.Tuple(_Sa + _dSa * (_x - _a), _Sb + _dSb * (_x - _b)),
    # (<=) a cubic with E'' = 0 beyond the ends, joined C1 (symbolic.natural)
    derived=lambda: sp.Tuple(nt.tangent_continuation().left, nt.tangent_continuation().right),
    holds_note=N_("(⇐) A continuation with E'' ≡ 0 beyond a (b) that joins S with "
    "matching value and slope (property 1 carried across a and b) is exactly the "
    "tangent line: tangent_continuation() in lecture_splines.symbolic.natural."),
)
_check(
    "natural.property4.natural_end_conditions", SLIDE_NATURAL,
    "są to tzw. naturalne funkcje sklejane",
    # C2 across a and b with S'' = 0 outside: S_0''(x_0) = 0 and S_{n-1}''(x_n) = 0
    printed_expr=lambda: sp.Tuple(
        sp.Eq(sp.diff(nt.natural_spline_piece(0), _x, 2).subs(_x, nt.symbol("x", 0)),
              sp.diff(nt.tangent_continuation().left, _x, 2)),
        sp.Eq(sp.diff(nt.natural_spline_piece(N_PIECES - 1), _x, 2)
              .subs(_x, nt.symbol("x", N_PIECES)),
              sp.diff(nt.tangent_continuation().right, _x, 2)),
    ),
    derived=lambda: sp.Tuple(*nt.condition_groups(N_PIECES)["natural"].values()),
    holds_note=N_("With S'' = 0 beyond the ends and S'' continuous across them, "
    "S''(a) = S''(b) = 0: the two natural conditions the derivation adds."),
)
_check(
    "natural.general_form", SLIDE_GENERAL_FORM, "Ogólna postać funkcji sklejanych stopnia trzeciego",
    printed_expr=lambda: (
        nt.a_i + nt.b_i * (_x - nt.x_i) + nt.symbol("c") * (_x - nt.x_i) ** 2
        + nt.d_i * (_x - nt.x_i) ** 3
    ),
    derived=nt.natural_spline_piece,
    lost_in_extraction=True,
    holds_note=N_("The formula is an image missing from the text; checked: the usual piecewise "
    "form S_i(x) = a_i + b_i(x − x_i) + c_i(x − x_i)² + d_i(x − x_i)³ of the lecture's notes, "
    "which is the derivation's natural_spline_piece(i)."),
)
_check(
    "natural.condition_count", SLIDE_CONDITIONS, "Warunki wynikające z 1.-3.",
    # unknowns, conditions from 1.-3., natural conditions, as functions of n
    printed_expr=lambda: sp.Tuple(4 * n_sym, 4 * n_sym - 2, 2),
    # counted in the derivation for n = 1..5 and interpolated in n
    derived=lambda: sp.Tuple(*(
        sp.expand(sp.interpolate([(k, nt.condition_count(k)[key]) for k in range(1, 6)], n_sym))
        for key in ("unknowns", "from properties 1-3", "natural")
    )),
    lost_in_extraction=True,
    holds_note=N_("The conditions are an image missing from the text; checked: the "
    "standard count — 4n unknowns (4 per piece), 4n − 2 conditions from 1.–3. (2n "
    "interpolation at both ends of each piece, n − 1 each for C1 and C2), 2 natural — "
    "counted in the derivation for n = 1..5. With property 3 as printed it would be "
    "4n − 3 (see natural.property3_determinacy)."),
)
_check(
    "natural.algorithm_tridiagonal", SLIDE_ALGORITHM,
    "Algorytm znajdowania funkcji sklejanych stopnia trzeciego",
    # the classical row i of the tridiagonal system for c_i = S''(x_i)/2
    printed_expr=lambda: sp.Eq(
        nt.h_im1 * nt.c_im1 + 2 * (nt.h_im1 + nt.h_i) * nt.c_i + nt.h_i * nt.c_ip1,
        3 * (nt.y_ip1 - nt.y_i) / nt.h_i - 3 * (nt.y_i - nt.y_im1) / nt.h_im1,
    ),
    derived=lambda: sp.Eq(
        nt.tridiagonal_row().lower * nt.c_im1 + nt.tridiagonal_row().diag * nt.c_i
        + nt.tridiagonal_row().upper * nt.c_ip1,
        nt.tridiagonal_row().rhs,
    ),
    lost_in_extraction=True,
    holds_note=N_("The algorithm is an image missing from the text; checked: the classical "
    "tridiagonal row h_{i−1}c_{i−1} + 2(h_{i−1} + h_i)c_i + h_i c_{i+1} = "
    "3(y_{i+1} − y_i)/h_i − 3(y_i − y_{i−1})/h_{i−1} (i = 1..n−1, c_0 = c_n = 0) "
    "equals the row derived from the C1 condition (tridiagonal_row())."),
)

# ----------------------------------------------------------------- Catmull-Rom slides

tau, u = cr.tau, cr.u
c0, c1, c2, c3 = cr.c
p_im2, p_im1, p_i, p_ip1 = cr.points
p_ip2 = sp.Symbol("p_{i+2}")
#: End points and the phantom points beyond them.
p_0, p_1, p_nm1, p_n = sp.symbols("p_0 p_1 p_{n-1} p_n")
p_m1, p_np1 = sp.symbols("p_{-1} p_{n+1}")
_U = sp.ImmutableMatrix([1, u, u**2, u**3])
_P = sp.ImmutableMatrix(cr.points)


def _rule(before, after):
    """The slide's tangent rule at a point: tau (next - previous)."""
    return tau * (after - before)


def _solved_segment():
    return sp.expand(cr.segment().subs(cr.catmull_rom_coefficients()))


def _next_segment():
    """The segment after the one ending at p_i: its points are p_{i-1} .. p_{i+2}."""
    shift = {p_im2: p_im1, p_im1: p_i, p_i: p_ip1, p_ip1: p_ip2}
    return _solved_segment().subs(shift, simultaneous=True)


def joint_values():
    """[(left, right)] for the value, p' and p'' of the two segments meeting at p_i.

    The left segment (points p_{i-2}..p_{i+1}) at u = 1, the right one (p_{i-1}..p_{i+2})
    at u = 0, both from the derived coefficients.
    """
    left, right = _solved_segment(), _next_segment()
    return [
        (sp.diff(left, u, k).subs(u, 1), sp.diff(right, u, k).subs(u, 0)) for k in range(3)
    ]


_check(
    "catmull_rom.interpolates", SLIDE_CR, "interpolujących ciąg punktów (pi )",
    # (degree in u, start point, end point) of one segment
    printed_expr=lambda: sp.Tuple(3, p_im1, p_i),
    derived=lambda: sp.Tuple(
        sp.degree(_solved_segment(), u),
        _solved_segment().subs(u, 0),
        _solved_segment().subs(u, 1),
    ),
    holds_note=N_("Each segment is a cubic in u from p_{i-1} (u = 0) to p_i (u = 1), so "
    "the curve passes through every point it is built from."),
)
_check(
    "catmull_rom.tangent_rule", SLIDE_CR, "τ(pi+1 − pi−1)",
    # the tangent at p_i, seen from the segment ending there and the one starting there
    printed_expr=lambda: sp.Tuple(_rule(p_im1, p_ip1), _rule(p_im1, p_ip1)),
    derived=lambda: sp.Tuple(joint_values()[1][0], joint_values()[1][1]),
    holds_note=N_("The segment ending at p_i has p'(1) = τ(p_{i+1} − p_{i−1}) and the next "
    "segment has p'(0) = the same vector: the segment conditions are this rule applied "
    "at both ends of every segment."),
)
_check(
    "catmull_rom.c1_continuity", SLIDE_CR,
    "w punktach interpolacji krzywe te mają ciągłość geometryczną C1",
    # jumps of the value and of the first derivative at an interpolation point
    printed_expr=lambda: sp.Tuple(0, 0),
    derived=lambda: sp.Tuple(*(sp.expand(l - r) for l, r in joint_values()[:2])),
    holds_note=N_("Value and first derivative agree at every joint for every τ: the curve "
    "is parametrically C1, hence G1 wherever the tangent τ(p_{i+1} − p_{i−1}) is "
    "non-zero (for τ = 0 or p_{i+1} = p_{i−1} it vanishes and the curve can turn a "
    "corner there). The second derivative jumps in general: C1, not C2."),
)
_check(
    "catmull_rom.tau_role", SLIDE_CR,
    "parametr τ określa siłę nachylenia krzywej w punkcie interpolacji",
    # d/dtau of (the point p(1), the tangent p'(1)): the point stays, the tangent scales
    printed_expr=lambda: sp.Tuple(0, p_ip1 - p_im1),
    derived=lambda: sp.Tuple(
        sp.diff(_solved_segment().subs(u, 1), tau),
        sp.diff(sp.diff(_solved_segment(), u).subs(u, 1), tau),
    ),
    holds_note=N_("τ does not move the interpolation point and scales the tangent there "
    "linearly (tangent = τ(p_{i+1} − p_{i−1})): a larger τ pulls the curve further "
    "along the chord direction."),
)
_check(
    "catmull_rom.end_tangents", SLIDE_CR, "τ(p1 − p0), τ(pn − pn−1)",
    printed_expr=lambda: sp.Tuple(tau * (p_1 - p_0), tau * (p_n - p_nm1)),
    # the interior rule at p_0 and p_n with phantom points p_{-1} = p_0, p_{n+1} = p_n
    derived=lambda: sp.Tuple(
        _rule(p_m1, p_1).subs(p_m1, p_0), _rule(p_nm1, p_np1).subs(p_np1, p_n)
    ),
    holds_note=N_("These are the interior rule τ(p_{i+1} − p_{i−1}) at i = 0 and i = n with "
    "the phantom points p_{−1} = p_0 and p_{n+1} = p_n (CatmullRom(ends=\"lecture\")); "
    "for τ = 1/2 they are half the end chords."),
)


def _sample_curve_points():
    return np.array([[0, 0], [1, 2], [3, 3], [4, 1], [6, 2]], dtype=float)


def _numeric_end_tangents():
    try:
        from .catmull_rom import CatmullRom

        curve = CatmullRom(_sample_curve_points(), tau=0.5, ends="lecture")
    except NotImplementedError as exc:  # pragma: no cover - while being written
        raise _Unavailable from exc
    n = curve.n_segments
    # the stored tangents and the derivative of the evaluated curve at both ends
    return sp.ImmutableMatrix(np.vstack([curve.tangents[[0, -1]], curve([0, n], nu=1)]))


def _printed_end_tangents_sample():
    pts = sp.Matrix(_sample_curve_points().astype(int))
    half = sp.Rational(1, 2)
    first, last = half * (pts.row(1) - pts.row(0)), half * (pts.row(-1) - pts.row(-2))
    return sp.ImmutableMatrix(sp.Matrix.vstack(first, last, first, last))


_check(
    "catmull_rom.end_tangents_numeric", SLIDE_CR, "τ(p1 − p0), τ(pn − pn−1)",
    printed_expr=_printed_end_tangents_sample,
    derived=_numeric_end_tangents,
    compare=_agree_numerically,
    optional=True,
    holds_note=N_("CatmullRom(points, tau=0.5, ends=\"lecture\") on 5 points: its tangents "
    "and the curve's derivative at t = 0 and t = n equal τ(p1 − p0) and τ(pn − pn−1)."),
)
_check(
    "catmull_rom.general_form", SLIDE_CR, "p(u) = 3∑ k=0 cku k",
    printed_expr=lambda: sum(ck * u**k for k, ck in enumerate(cr.c)),
    derived=cr.segment,
    holds_note=N_("p(u) = Σ_{k=0}^{3} c_k u^k; the extraction moved the limits of the sum "
    "and the exponent k onto their own lines."),
)

_CONDITION_KEYS = {
    "p_at_0": "p(0) = p_{i-1}",
    "p_at_1": "p(1) = p_i",
    "dp_at_0": "p'(0) = tau (p_i - p_{i-2})",
    "dp_at_1": "p'(1) = tau (p_{i+1} - p_{i-1})",
}
_p = cr.segment()
_dp = sp.diff(_p, u)
for _key, _printed, _expr in [
    ("p_at_0", "p(0) = pi−1", lambda: sp.Eq(_p.subs(u, 0), p_im1)),
    ("p_at_1", "p(1) = pi", lambda: sp.Eq(_p.subs(u, 1), p_i)),
    ("dp_at_0", "p′(0) = τ(pi − pi−2)", lambda: sp.Eq(_dp.subs(u, 0), tau * (p_i - p_im2))),
    ("dp_at_1", "p′(1) = τ(pi+1 − pi−1)",
     lambda: sp.Eq(_dp.subs(u, 1), tau * (p_ip1 - p_im1))),
]:
    _check(
        f"catmull_rom.conditions.{_key}", SLIDE_CR, _printed,
        printed_expr=_expr,
        derived=lambda key=_key: cr.catmull_rom_conditions()[_CONDITION_KEYS[key]],
        holds_note=N_("One of the four segment conditions of "
        "lecture_splines.symbolic.catmull_rom: the segment joins p_{i−1} and p_i with "
        "the tangent rule τ(next − previous) at both ends."),
    )


def _system_row(k):
    A, b = cr.catmull_rom_system()
    return sp.Eq((A * sp.Matrix(cr.c))[k], b[k])


def _printed_system():
    return [PRINTED_EXPRESSIONS[f"catmull_rom.system.{key}"]() for key in _CONDITION_KEYS]


_check(
    "catmull_rom.system.p_at_0", SLIDE_CR, "c0 = pi−1",
    printed_expr=lambda: sp.Eq(c0, p_im1),
    derived=lambda: _system_row(0),
)
_check(
    "catmull_rom.system.p_at_1", SLIDE_CR, "c0 + c1 + c2 + c3 = pi+1",
    printed_expr=lambda: sp.Eq(c0 + c1 + c2 + c3, p_ip1),
    derived=lambda: _system_row(1),
    likely_meant=lambda: sp.Eq(c0 + c1 + c2 + c3, p_i),
    fails_note=N_("Misprint on the slide (the text is clean here, not an extraction loss): "
    "p(1) = c0 + c1 + c2 + c3 must equal p_i, as the slide's own condition p(1) = p_i "
    "says. With p_{i+1} the segment would end at p_{i+1} and miss p_i; the printed "
    "coefficients c2, c3 are the correct ones, i.e. they do not follow from this "
    "printed system."),
)
_check(
    "catmull_rom.system.dp_at_0", SLIDE_CR, "c1 = τ(pi − pi−2)",
    printed_expr=lambda: sp.Eq(c1, tau * (p_i - p_im2)),
    derived=lambda: _system_row(2),
)
_check(
    "catmull_rom.system.dp_at_1", SLIDE_CR, "c1 + 2c2 + 3c3 = τ(pi+1 − pi−1)",
    printed_expr=lambda: sp.Eq(c1 + 2 * c2 + 3 * c3, tau * (p_ip1 - p_im1)),
    derived=lambda: _system_row(3),
)

_PRINTED_COEFFICIENTS = {
    "c0": ("c0 = pi−1", lambda: p_im1),
    "c1": ("c1 = τ(pi − pi−2)", lambda: tau * (p_i - p_im2)),
    "c2": (
        "c2 = 3(pi − pi−1)− τ(pi+1 − pi−1)− 2τ(pi − pi−2)",
        lambda: 3 * (p_i - p_im1) - tau * (p_ip1 - p_im1) - 2 * tau * (p_i - p_im2),
    ),
    "c3": (
        "c3 = −2(pi − pi−1) + τ(pi+1 − pi−1) + τ(pi − pi−2)",
        lambda: -2 * (p_i - p_im1) + tau * (p_ip1 - p_im1) + tau * (p_i - p_im2),
    ),
}
for _k, (_key, (_printed, _expr)) in enumerate(_PRINTED_COEFFICIENTS.items()):
    _check(
        f"catmull_rom.coefficients.{_key}", SLIDE_CR, _printed,
        printed_expr=_expr,
        derived=lambda k=_k: cr.catmull_rom_coefficients()[cr.c[k]],
    )


def printed_system_coefficients() -> dict[sp.Symbol, sp.Expr]:
    """c0..c3 solved from the system AS PRINTED (with its misprint), for the notebook.

    Examples
    --------
    >>> from lecture_splines.lecture_checks import printed_system_coefficients
    >>> from lecture_splines.symbolic.catmull_rom import c
    >>> printed_system_coefficients()[c[0]]
    p_{i-1}
    """
    eqs = [e.lhs - e.rhs for e in _printed_system()]
    A, b = sp.linear_eq_to_matrix(eqs, cr.c)
    sol = A.LUsolve(b)
    return {ck: sp.expand(sol[k]) for k, ck in enumerate(cr.c)}


_check(
    "catmull_rom.coefficients.implied_by_printed_system", SLIDE_CR,
    "Proste przekształcenia implikują",
    # the printed c0..c3, held against what solving the printed system gives
    printed_expr=lambda: sp.Tuple(
        *(PRINTED_EXPRESSIONS[f"catmull_rom.coefficients.{k}"]() for k in _PRINTED_COEFFICIENTS)
    ),
    derived=lambda: sp.Tuple(*printed_system_coefficients().values()),
    fails_note=N_("The printed c0..c3 (which are right) do not follow from the printed "
    "system: solving it gives c2 = 3(p_{i+1} − p_{i−1}) − 2τ(p_i − p_{i−2}) − "
    "τ(p_{i+1} − p_{i−1}) and c3 = −2(p_{i+1} − p_{i−1}) + τ(p_i − p_{i−2}) + "
    "τ(p_{i+1} − p_{i−1}), a segment ending at p_{i+1}. The consequence of the misprint "
    "c0 + c1 + c2 + c3 = p_{i+1}; fixing that equation to p_i makes this hold (the "
    "fix belongs to the equation p(1) = p_i, not to the coefficients)."),
)

_PRINTED_COMBINATIONS = {
    "c0": ("c0 = 0pi−2 + pi−1 + 0pi + 0pi+1", lambda: 0 * p_im2 + p_im1 + 0 * p_i + 0 * p_ip1),
    "c1": ("c1 = −τpi−2 + 0pi−1 + τpi + 0pi+1",
           lambda: -tau * p_im2 + 0 * p_im1 + tau * p_i + 0 * p_ip1),
    "c2": ("c2 = 2τpi−2 + (τ − 3)pi−1 + (3− 2τ)pi − τpi+1",
           lambda: 2 * tau * p_im2 + (tau - 3) * p_im1 + (3 - 2 * tau) * p_i - tau * p_ip1),
    "c3": ("c3 = −τpi−2 + (2− τ)pi−1 + (τ − 2)pi + τpi+1",
           lambda: -tau * p_im2 + (2 - tau) * p_im1 + (tau - 2) * p_i + tau * p_ip1),
}
for _k, (_key, (_printed, _expr)) in enumerate(_PRINTED_COMBINATIONS.items()):
    _check(
        f"catmull_rom.linear_combination.{_key}", SLIDE_CR, _printed,
        printed_expr=_expr,
        derived=lambda k=_k: cr.catmull_rom_coefficients()[cr.c[k]],
    )

_check(
    "catmull_rom.matrix_form", SLIDE_CR, "p(u) = uTMp := [1 u u2 u3]",
    # the form itself, with the derived M (its printed rows are checked one by one)
    printed_expr=lambda: sp.expand((_U.T * cr.catmull_rom_matrix() * _P)[0]),
    derived=_solved_segment,
    holds_note=N_("[1 u u² u³] · M · [p_{i−2} p_{i−1} p_i p_{i+1}]^T with row k of M the "
    "weights of c_k is the segment Σ c_k u^k (checked with the derived M; its printed "
    "rows are checked one by one)."),
)


def matrix_row3_readings() -> dict[str, sp.ImmutableMatrix]:
    """Row 3 of M as extracted ("2 τ − 3 3− 2τ −τ") and with the lost τ restored.

    The keys are English (they are keys); show one translated: ``tr(key)``.
    """
    return {
        N_("as extracted: 2, τ − 3, 3 − 2τ, −τ"): sp.ImmutableMatrix(
            [[2, tau - 3, 3 - 2 * tau, -tau]]
        ),
        N_("τ restored: 2τ, τ − 3, 3 − 2τ, −τ"): sp.ImmutableMatrix(
            [[2 * tau, tau - 3, 3 - 2 * tau, -tau]]
        ),
    }


_PRINTED_ROWS = [
    ("0 1 0 0", lambda: sp.ImmutableMatrix([[0, 1, 0, 0]])),
    ("−τ 0 τ 0", lambda: sp.ImmutableMatrix([[-tau, 0, tau, 0]])),
    ("2 τ − 3 3− 2τ −τ", lambda: matrix_row3_readings()["as extracted: 2, τ − 3, 3 − 2τ, −τ"]),
    ("−τ 2− τ τ − 2 τ", lambda: sp.ImmutableMatrix([[-tau, 2 - tau, tau - 2, tau]])),
]
for _k, (_printed, _expr) in enumerate(_PRINTED_ROWS):
    _check(
        f"catmull_rom.matrix.row{_k + 1}", SLIDE_CR, _printed,
        printed_expr=_expr,
        derived=lambda k=_k: sp.ImmutableMatrix(cr.catmull_rom_matrix().row(k)),
        **(
            dict(
                likely_meant=lambda: matrix_row3_readings()["τ restored: 2τ, τ − 3, 3 − 2τ, −τ"],
                fails_note=N_("As extracted the row has the four entries 2, τ − 3, 3 − 2τ, −τ; "
                "the first must be 2τ (the weight of p_{i−2} in c2, printed correctly as "
                "2τ on the previous slide): as printed, M would make the curve depend on "
                "p_{i−2} even for τ = 0. Likely an extraction loss: the text has \"2 τ\" "
                "with a column gap where \"2τ τ − 3\" stood; with the τ restored the row "
                "agrees. The slide image is not available to rule out a slip on the slide."),
            )
            if _k == 2
            else {}
        ),
    )

_check(
    "catmull_rom.basis_functions", SLIDE_CR, "Mu = [b1 b2 b3 b4]T",
    printed_expr=lambda: sp.ImmutableMatrix(sp.expand(cr.catmull_rom_matrix() * _U)),
    derived=lambda: sp.ImmutableMatrix(cr.catmull_rom_basis_functions()),
    likely_meant=lambda: sp.ImmutableMatrix(sp.expand(cr.catmull_rom_matrix().T * _U)),
    fails_note=N_("With p(u) = u^T M p (the slide's own definition) the weight of p_{i−2}.."
    "p_{i+1} is the column (u^T M)^T = M^T u, so the basis functions are "
    "[b1 b2 b3 b4]^T = M^T u. Entry k of M u is c_k with the points replaced by "
    "1, u, u², u³, not the weight of a point (e.g. it gives b1 = u, b2 = τ(u² − 1)): "
    "the slide "
    "writes M u: wrong unless M there means the transposed matrix (the lecture's notes "
    "write it as M^T u)."),
)
_check(
    "catmull_rom.partition_of_unity", SLIDE_CR,
    "Funkcje bazowe krzywej Catmulla-Roma 3-go stopnia dla τ = 0.5",
    # basis functions of an affine-invariant interpolating curve sum to one
    printed_expr=lambda: sp.Integer(1),
    derived=lambda: sp.simplify(sum(cr.catmull_rom_basis_functions())),
    holds_note=N_("b1 + b2 + b3 + b4 = 1 for every u and every τ (so also for the τ = 0.5 "
    "of Fig. 2): the curve is affine invariant, moving all points moves the curve."),
)


# ------------------------------------------------------------------ B-spline slides
#: The seven data points of the lecture's demonstrations (cubic, chord length).
DEMO_POINTS = ((0, 0), (1, 2), (3, 3), (4, 1), (5, sp.Rational(1, 2)), (7, 2), (10, 3))


def _demo_points_float() -> np.ndarray:
    return np.array(DEMO_POINTS, dtype=float)


def _interpolant():
    try:
        from .bspline import interpolate_bspline

        return interpolate_bspline(_demo_points_float(), degree=3, parameterization="chord")
    except NotImplementedError as exc:  # pragma: no cover - while being written
        raise _Unavailable from exc


def _pia_control_points():
    try:
        from .pia import pia_fit

        result = pia_fit(_demo_points_float(), degree=3, parameterization="chord", tol=1e-13)
    except NotImplementedError as exc:  # pragma: no cover - while being written
        raise _Unavailable from exc
    if not result.converged:
        return sp.ImmutableMatrix([[sp.nan]])
    return sp.ImmutableMatrix(result.control_points)


_check(
    "bspline.global_interpolation", SLIDE_BSPLINE, "GlobalBSplineCurveInterpolation",
    # the curve passes through every data point: C(u_k) = Q_k
    printed_expr=lambda: sp.ImmutableMatrix(DEMO_POINTS),
    derived=lambda: sp.ImmutableMatrix(_interpolant().curve(_interpolant().params)),
    compare=lambda a, b: _agree_numerically(a, b, tol=1e-12),
    optional=True,
    holds_note=N_("interpolate_bspline (NURBS Book A9.1, cubic, chord length) on the seven "
    "demonstration points: C(u_k) = Q_k to 1e-12 at every point."),
)
_check(
    "bspline.pia_converges", SLIDE_BSPLINE,
    "Use Iterative Non-Uniform B-Spline Curve (Surface) to Fitting Given Point Set",
    # the limit of Lin et al.'s iteration: the control points of the interpolating curve
    printed_expr=lambda: sp.ImmutableMatrix(_interpolant().control_points),
    derived=_pia_control_points,
    compare=lambda a, b: _agree_numerically(a, b, tol=1e-9),
    optional=True,
    holds_note=N_("pia_fit on the same seven points converges (residual < 1e-13) to the "
    "control points of interpolate_bspline, to 1e-9."),
)

# loop variables of the registrations above
del _k, _key, _printed, _expr
