"""Checkers for the Catmull-Rom exercises (notebooks/exercises/02_catmull_rom_exercises).

Every answer is held against :mod:`lecture_splines.symbolic.catmull_rom` (c0..c3,
M(tau), basis functions) and :class:`lecture_splines.CatmullRom`; typical mistakes
(the printed slide's p(1) = p_{i+1}, a tangent's sign, a dropped tau) are recognised
by solving the *wrong* conditions the same way and comparing.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from ..symbolic import catmull_rom as cr
from ..i18n import N_, ngettext, number
from ..i18n import gettext as _
from ._parse import NotAnAnswer, parse_answer
from ._core import (DIGITS, AnswerError, checker, close, join_names, like, precision, same,
                    significant, task_data, to_array, to_expr)

__all__ = [
    "CR_POINTS",
    "catmull_rom_basis_values",
    "catmull_rom_c2",
    "catmull_rom_c3",
    "catmull_rom_matrix",
    "catmull_rom_point",
]

#: The points of task 4 (also printed in the notebook).
CR_POINTS = ((0, 0), (1, 2), (3, 3), (4, 1), (6, 2))

#: What a student types -> the derivation's symbols.
NAMES = {"p_im2": cr.p_im2, "p_im1": cr.p_im1, "p_i": cr.p_i, "p_ip1": cr.p_ip1,
         "tau": cr.tau}
ALIASES = {"p_{i-2}": "p_im2", "p_{i-1}": "p_im1", "p_{i}": "p_i", "p_{i+1}": "p_ip1"}
COEFF_NAMES = {f"c{k}": ck for k, ck in enumerate(cr.c)}

#: The slide's conditions, in the order of catmull_rom_system(), with their points.
CONDITIONS = (
    ("p(0) = p_{i-1}", {cr.p_im1}),
    ("p(1) = p_i", {cr.p_i}),
    ("p'(0) = tau (p_i - p_{i-2})", {cr.p_i, cr.p_im2}),
    ("p'(1) = tau (p_{i+1} - p_{i-1})", {cr.p_ip1, cr.p_im1}),
)


@lru_cache(maxsize=None)
def _variants() -> tuple[tuple[str, dict], ...]:
    """c0..c3 solved from typical *wrong* conditions, with the hint for each."""
    A, b = cr.catmull_rom_system()
    tau, p_im2, p_im1, p_i, p_ip1 = cr.tau, cr.p_im2, cr.p_im1, cr.p_i, cr.p_ip1
    wrong_rhs = [
        (1, p_ip1,
         N_("you used p(1) = p_{i+1}, as the printed slide's line \"c0 + c1 + c2 + c3 = "
            "p_{i+1}\" does; that line is a misprint: the segment ends at p_i, so use the "
            "condition p(1) = p_i")),
        (2, tau * (p_im2 - p_i),
         N_("check the sign of the tangent in p'(0) = tau (p_i - p_{i-2})")),
        (3, tau * (p_im1 - p_ip1),
         N_("check the sign of the tangent in p'(1) = tau (p_{i+1} - p_{i-1})")),
    ]
    out = []
    for row, rhs, hint in wrong_rhs:
        b2 = sp.Matrix(b)
        b2[row] = rhs
        out.append((hint, _solve(A, b2)))
    return tuple(out)


def _solve(A, b) -> dict:
    sol = sp.Matrix(A).LUsolve(sp.Matrix(b))
    return {ck: sp.expand(sol[k]) for k, ck in enumerate(cr.c)}


def _weights(expr: sp.Expr, what: str) -> dict:
    """The weight of each point in a linear combination of the points."""
    expr = sp.expand(expr)
    if cr.u in expr.free_symbols:
        raise AnswerError(_("{what} depends on u; a coefficient c_k is a number (a weight "
                            "per point), not a function of u").format(what=what))
    try:
        poly = sp.Poly(expr, *cr.points)
    except sp.PolynomialError:
        raise AnswerError(_("{what} must be a linear combination of p_{{i-2}}, p_{{i-1}}, "
                            "p_i, p_{{i+1}} (with weights in tau)").format(what=what)) from None
    if poly.total_degree() > 1:
        raise AnswerError(_("{what} is not linear in the points (it has a product or a power "
                            "of points); every term should be (a weight) * (one point)").format(
            what=what))
    weights = {p: poly.coeff_monomial(p) for p in cr.points}
    weights[1] = poly.coeff_monomial(1)
    return weights


def _point_name(p) -> str:
    return p.name


def _weight_report(k: int, answer: dict, correct: dict) -> str:
    """Which weights are right, which are off, and which condition to look at."""
    wrong = [p for p in cr.points if not same(answer[p], correct[p])]
    right = [p for p in cr.points if p not in wrong]
    name = f"c{k}"
    parts = []
    if answer[1] != 0:
        parts.append(_("your {name} has a term without any point in it; every term must "
                       "contain exactly one of the four points").format(name=name))
    if not wrong:
        return "; ".join(parts) + "."
    # TRANSLATORS: a point's weight, e.g. "p_i's" (weight); Polish: the name alone
    off = join_names([_("{point}'s").format(point=_point_name(p)) for p in wrong])
    if right:
        good = join_names([_point_name(p) for p in right])
        has = ngettext("your {name} has the right weight of {points}",
                       "your {name} has the right weights of {points}",
                       len(right)).format(name=name, points=good)
        bad = ngettext("{points} weight is off", "{points} weights are off",
                       len(wrong)).format(points=off)
        parts.append(_("{right}, but {wrong}").format(right=has, wrong=bad))
    else:
        parts.append(_("all four weights of your {name} are off").format(name=name))
    strong = [cond for cond, pts in CONDITIONS if pts <= set(wrong)]
    weak = [cond for cond, pts in CONDITIONS if pts & set(wrong)]
    suspects = strong or weak
    parts.append(_("check condition {conditions}").format(
        conditions=_(" and condition ").join(suspects)))
    tau_free = [p for p in wrong if not sp.S(answer[p]).has(cr.tau)
                and sp.S(correct[p]).has(cr.tau)]
    at_half = [p for p in wrong if same(sp.S(answer[p]), correct[p].subs(cr.tau, sp.Rational(1, 2)))]
    if tau_free and len(at_half) == len(wrong):
        parts.append(_("your weights are right only for tau = 1/2: keep tau as a symbol"))
    elif tau_free:
        # TRANSLATORS: the same English for one point or several
        parts.append(ngettext("{points} should have a weight that depends on tau",
                              "{points} should have a weight that depends on tau",
                              len(tau_free)).format(
            points=join_names([_point_name(p) for p in tau_free])))
    return "; ".join(parts) + "."


def _with_tension(k: int, answer, tau):
    """c_k at the task's tension: the weights are numbers (4 significant digits)."""
    what = _("your c{k}").format(k=k)
    t = sp.nsimplify(tau)
    names = dict(NAMES)
    names.update({f"c{j}": cr.c[j] for j in range(k)})
    with task_data("the derivation, tau"):
        derived = {c: sp.expand(e.subs(cr.tau, t))
                   for c, e in cr.catmull_rom_coefficients().items()}
        variants = [(hint, {c: sp.expand(e.subs(cr.tau, t)) for c, e in v.items()})
                    for hint, v in _variants()]
        at_half = {c: sp.expand(e.subs(cr.tau, sp.Rational(1, 2)))
                   for c, e in cr.catmull_rom_coefficients().items()}
    expr = to_expr(answer, names, ALIASES, what)
    if expr.has(cr.tau):
        raise AnswerError(_("put your tension tau = {tau} in: the weights of c{k} are "
                            "numbers").format(tau=number(tau), k=k))
    expr = sp.expand(expr.subs({cr.c[j]: derived[cr.c[j]] for j in range(k)}))
    weights = _weights(expr, what)
    correct = _weights(derived[cr.c[k]], "c")
    vals = np.array([float(weights[p]) for p in cr.points])
    want = np.array([float(correct[p]) for p in cr.points])
    if weights[1].free_symbols or abs(float(weights[1])) > 1e-12:
        return False, _("your {name} has a term without any point in it; every term must "
                        "contain exactly one of the four points.").format(name=f"c{k}")
    if significant(vals, want, DIGITS):
        return True, _("c{k} agrees with the derivation from the four conditions of the "
                       "segment, at tau = {tau}.").format(k=k, tau=number(tau))
    if (near := precision(vals, want, DIGITS)) is not None:
        return near
    if like(vals, -want):
        return False, _("{what} has the opposite sign: check the signs when you "
                        "eliminate.").format(what=what)
    for hint, variant in variants:
        w = _weights(variant[cr.c[k]], "c")
        if like(vals, np.array([float(w[p]) for p in cr.points])):
            return False, _("{what} is not right: {hint}.").format(what=what, hint=_(hint))
    half = _weights(at_half[cr.c[k]], "c")
    if like(vals, np.array([float(half[p]) for p in cr.points])):
        return False, _("these are the weights for tau = 1/2; this task has tau = "
                        "{tau}.").format(tau=number(tau))
    wrong = [p.name for p, v, w in zip(cr.points, vals, want) if not significant(v, w, DIGITS)]
    return False, ngettext("the weight of {points} is off; solve the four conditions with "
                           "your tau and read off the weight of each point.",
                           "the weights of {points} are off; solve the four conditions with "
                           "your tau and read off the weight of each point.",
                           len(wrong)).format(points=join_names(wrong))


def _check_coefficient(k: int, answer, tau=None):
    if tau is not None:
        return _with_tension(k, answer, tau)
    what = _("your c{k}").format(k=k)
    names = dict(NAMES)
    names.update({f"c{j}": cr.c[j] for j in range(k)})  # earlier c's may be used
    names["u"] = cr.u  # only to say that c_k must not depend on it
    with task_data("the derivation"):
        derived = cr.catmull_rom_coefficients()
        _variants()
        correct_weights = _weights(derived[cr.c[k]], "c")
    expr = to_expr(answer, names, ALIASES, what)
    expr = sp.expand(expr.subs({cr.c[j]: derived[cr.c[j]] for j in range(k)}))
    correct = derived[cr.c[k]]
    weights = _weights(expr, what)  # says so first if the answer has the wrong form
    if same(expr, correct):
        return True, _("c{k} = {expr} agrees with the derivation "
                       "from the four conditions of the segment.").format(
            k=k, expr=sp.factor_terms(sp.collect(expr, cr.points)))
    if same(expr, -correct):
        return False, _("{what} has the opposite sign: check the signs when you "
                        "eliminate.").format(what=what)
    for hint, variant in _variants():
        if same(expr, variant[cr.c[k]]):
            return False, _("{what} is not right: {hint}.").format(what=what, hint=_(hint))
    if not expr.has(cr.tau):
        return False, _("{what} does not contain tau, but c{k} should: the tangent "
                        "conditions p'(0) and p'(1) bring tau in.").format(what=what, k=k)
    return False, _weight_report(k, weights, correct_weights)


@checker(N_("Catmull-Rom, task 1: c2"))
def catmull_rom_c2(answer, tau=None):
    """Check c2 of a Catmull-Rom segment: an expression in p_im2, p_im1, p_i, p_ip1, tau
    (c0, c1 allowed). With a number ``tau`` the weights are numbers at that tension."""
    return _check_coefficient(2, answer, tau)


@checker(N_("Catmull-Rom, task 2: c3"))
def catmull_rom_c3(answer, tau=None):
    """Check c3 of a Catmull-Rom segment: an expression in p_im2, p_im1, p_i, p_ip1, tau
    (c0, c1, c2 allowed). With a number ``tau`` the weights are numbers at that tension."""
    return _check_coefficient(3, answer, tau)


def _matrix_entries(answer) -> list[list[sp.Expr]]:
    if isinstance(answer, str):
        answer = to_expr_list(answer)
    if isinstance(answer, sp.MatrixBase):
        answer = answer.tolist()
    if isinstance(answer, np.ndarray):
        answer = answer.tolist()
    if not isinstance(answer, (list, tuple)) or len(answer) != 4 or any(
        not isinstance(r, (list, tuple)) or len(r) != 4 for r in answer
    ):
        raise AnswerError(_("M should be 4 rows of 4 entries (rows c0..c3, columns "
                            "p_{i-2}, p_{i-1}, p_i, p_{i+1}), e.g. a list of 4 lists"))
    names = {"tau": cr.tau}
    return [[to_expr(e, names, what=_("entry ({i}, {j})").format(i=i, j=j))
             for j, e in enumerate(row)]
            for i, row in enumerate(answer)]


def to_expr_list(text: str):
    """A matrix written as text, read by the whitelisted grammar (never evaluated)."""
    try:
        return parse_answer(text, {"tau": cr.tau})
    except NotAnAnswer as exc:
        raise AnswerError(_("M could not be read ({error}); write it as "
                            "\"[[a, b, c, d], [...], [...], [...]]\"").format(error=exc)) from None


@checker(N_("Catmull-Rom, task 3: the basis matrix M(tau)"))
def catmull_rom_matrix(answer, tau=None):
    """Check M(tau): 4x4, row k the weights of p_{i-2}..p_{i+1} in c_k; entries may be
    SymPy expressions in tau, strings or numbers. With a number ``tau`` the task asks
    for M at that tension (entries are numbers)."""
    with task_data("tau"):
        M = cr.catmull_rom_matrix()
        if tau is not None:
            M = M.subs(cr.tau, sp.nsimplify(tau))
    rows = _matrix_entries(answer)
    A = sp.Matrix(rows)
    eq = same
    if tau is not None:
        A = A.subs(cr.tau, sp.nsimplify(tau))
        if A.free_symbols:
            raise AnswerError(_("with a number for tau, M has number entries"))

        def eq(a, b):
            return significant(float(a), float(b), DIGITS)
    if all(eq(A[i, j], M[i, j]) for i in range(4) for j in range(4)):
        return True, _("M(tau) agrees with the derivation from the four conditions of a segment.")
    if tau is not None:
        near = precision(np.array(A.tolist(), dtype=float), np.array(M.tolist(), dtype=float),
                         DIGITS)
        if near is not None:
            return near
    if all(eq(A[j, i], M[i, j]) for i in range(4) for j in range(4)):
        return False, _("this is M transposed: row k must hold the weights of c_k, and "
                        "column j the weight of the j-th point p_{i-2}, p_{i-1}, p_i, p_{i+1}.")
    cols = [p.name for p in cr.points]
    bad_rows = []
    notes = []
    for i in range(4):
        bad = [j for j in range(4) if not eq(A[i, j], M[i, j])]
        if bad:
            bad_rows.append(_("row c{i} ({columns})").format(
                i=i, columns=join_names([cols[j] for j in bad])))
            for j in bad:
                if tau is None and M[i, j].has(cr.tau) and not A[i, j].has(cr.tau):
                    notes.append(_("entry (c{i}, {column}) should depend on tau").format(
                        i=i, column=cols[j]))
    sums = [float(sp.expand(sum(A[i, j] for j in range(4))).subs(cr.tau, sp.Rational(1, 3)))
            for i in range(4)]
    msg = _("these entries are off: {rows}. Row k holds the weights of c_k: write each c_k "
            "as a combination of the four points and read off the weights").format(
        rows="; ".join(bad_rows))
    if notes:
        msg += _(" ({notes} — the printed slide lost some tau's, derive it yourself)").format(
            notes="; ".join(notes))
    if abs(sums[0] - 1) > 1e-3:
        msg += _(". Note: row c0 must add up to 1, because p(0) = p_{i-1}")
    elif np.max(np.abs(sums[1:])) > 1e-3:
        msg += _(". Note: rows c1..c3 must add up to 0 (moving all four points by the same "
                 "vector only moves c0)")
    return False, msg + "."


def _basis_at(u, tau) -> np.ndarray:
    subs = {cr.u: sp.nsimplify(u), cr.tau: sp.nsimplify(tau)}
    return np.array([float(b.subs(subs)) for b in cr.catmull_rom_basis_functions()])


@checker(N_("Catmull-Rom, task 4: basis functions at one parameter"))
def catmull_rom_basis_values(answer, u=0.5, tau=0.5):
    """Check [b1, b2, b3, b4] at parameter ``u`` for tension ``tau`` (four numbers)."""
    with task_data("u, tau"):
        correct = _basis_at(u, tau)
        others = {o: _basis_at(u, o) for o in (0, 0.5, 1) if o != tau}
    values = to_array(answer, (4,), _("your [b1, b2, b3, b4]"))
    if significant(values, correct, DIGITS):
        return True, _("b1..b4 at u = {u}, tau = {tau} agree with "
                       "the basis functions of the lecture.").format(u=number(u), tau=number(tau))
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    if like(values[::-1], correct) and not close(correct[::-1], correct):
        return False, _("the right numbers in the wrong order: b1 is the weight of p_{i-2}, b4 "
                        "of p_{i+1}.")
    for other, vals in others.items():
        if like(values, vals):
            return False, _("these are the values for tau = {other}; this task has tau = "
                            "{tau}.").format(other=number(other), tau=number(tau))
    total = values.sum()
    hint = _("evaluate M(tau)^T [1, u, u^2, u^3]^T at u = {u} and tau = {tau} "
             "(b_j is column j of M, read as a polynomial in u)").format(u=number(u), tau=number(tau))
    if abs(total - 1) > 5e-3:
        return False, _("your four weights add up to {total}, but they must add up to 1 "
                        "(a point of the curve is an affine combination of the points); "
                        "{hint}.").format(total=number(total, ".6g"), hint=hint)
    wrong = [f"b{j + 1}" for j in range(4) if not significant(values[j], correct[j], DIGITS)]
    return False, ngettext("{names} is off; {hint}.", "{names} are off; {hint}.",
                           len(wrong)).format(names=join_names(wrong), hint=hint)


@checker(N_("Catmull-Rom, task 5: a point on the curve"))
def catmull_rom_point(answer, points=CR_POINTS, tau=0.5, t=1.5):
    """Check the curve point at global parameter ``t`` (default: the middle of the
    segment from p_1 to p_2) of ``CatmullRom(points, tau)``."""
    from ..catmull_rom import CatmullRom

    with task_data("points, tau, t"):
        P = np.asarray(points, dtype=float)
        curve = CatmullRom(P, tau=tau)
        correct = curve(t)
    value = to_array(answer, (P.shape[1],), _("your point"))
    if significant(value, correct, DIGITS):
        return True, _("this is the point p({t}) of the Catmull-Rom curve with tension tau = {tau}.").format(
            t=number(t), tau=number(tau))
    j = int(min(np.floor(t), curve.n_segments - 1))
    if (near := precision(value, correct, DIGITS)) is not None:
        return near
    if like(value, (P[j] + P[j + 1]) / 2):
        return False, _("that is the midpoint of the chord between the two points; the curve "
                        "bends: use the four points p_{i-2}..p_{i+1} of the segment and M(tau).")
    for other in range(curve.n_segments):
        if other != j and like(value, curve(other + t - j)):
            return False, _("that is the middle of another segment: the segment from p_{j} to "
                            "p_{next} is the one with p_{{i-1}} = p_{j} and p_i = "
                            "p_{next}.").format(j=j, next=j + 1)
    return False, _("not the curve point: with p_{{i-2}}..p_{{i+1}} the four points around the "
                    "segment, compute sum_j b_j p_j with the b_j at u = {u}.").format(u=number(t - j))
