"""Checkers of the B-spline tasks where the student writes the algorithm (03, tasks 8-10).

Each checker draws knot vectors and parameters (fixed corner cases: u at a knot, at a
repeated knot, u = 0 and u = 1, degrees 0-3; and fresh random ones), calls the
student's function (:func:`._functions.call_each`; while graded, in a sandbox without the
package), and compares with :mod:`lecture_splines.bspline` (A2.1 ``find_span``, the
collocation matrix of A2.2, eq. 9.8 ``averaged_knots``). Typical mistakes (the first
copy of a repeated knot, u = 1 outside every span, the averaging window one too wide or
narrow, the interior knots alone) are recognised by computing them; the message names the
kind of input, never the right numbers.
"""
from __future__ import annotations

import numpy as np

from ..i18n import N_
from ._core import checker
from ._natural_functions import _first_wrong, _paused_body, _rng

__all__ = ["find_span_function", "bspline_basis_function", "averaged_knots_function"]


def _clamped(rng, p: int, inner: int, double: bool = False) -> np.ndarray:
    """A clamped knot vector on [0, 1] with ``inner`` interior knots (one of them twice)."""
    knots = np.sort(np.round(rng.uniform(0.05, 0.95, inner), 3))
    while inner and np.min(np.diff(np.r_[0.0, knots, 1.0])) < 0.02:
        knots = np.sort(np.round(rng.uniform(0.05, 0.95, inner), 3))
    if double and inner:
        k = int(rng.integers(0, inner))
        knots = np.sort(np.r_[knots, knots[k]])
    return np.r_[np.zeros(p + 1), knots, np.ones(p + 1)]


def _interior(U, p):
    return U[p + 1:len(U) - p - 1]


def _span(U, p, u) -> int:
    from ..bspline import find_span

    return find_span(len(U) - p - 2, p, float(u), U)


def _row(U, p, u) -> np.ndarray:
    from ..bspline import collocation_matrix

    if p == 0:  # the indicator of u's span (the package's matrix starts at degree 1)
        row = np.zeros(len(U) - 1)
        row[_span(U, 0, u)] = 1.0
        return row
    return collocation_matrix(np.array([float(u)]), U, p, format="dense")[0]


def _span_cases(rng):
    """(what, knots, p, u): the kinds of input of tasks 8 and 9."""
    p = 3
    U = _clamped(rng, p, 4)
    inside = _interior(U, p)
    Ud = _clamped(rng, 2, 3, double=True)
    twice = _interior(Ud, 2)
    twice = twice[np.r_[np.diff(twice) == 0, False]][0]
    Ur = _clamped(rng, int(rng.integers(1, 4)), int(rng.integers(2, 7)))
    pr = int(np.sum(Ur == 0.0)) - 1  # its degree: p + 1 zeros
    a, b = sorted(rng.choice(np.unique(U), 2, replace=False))
    return [(N_("u inside a knot span"), U, p, float(a + (b - a) * rng.uniform(0.2, 0.8))),
            (N_("u at an interior knot"), U, p, float(rng.choice(inside))),
            (N_("u at a repeated (double) interior knot"), Ud, 2, float(twice)),
            (N_("u = 0, the first knot"), U, p, 0.0),
            (N_("u = 1, the last knot"), U, p, 1.0),
            (N_("degree 1"), _clamped(rng, 1, 3), 1, float(rng.uniform(0, 1))),
            (N_("a random knot vector and degree"), Ur, pr, float(rng.uniform(0, 1)))]


@checker(N_("B-spline, task 8: the knot span"))
@_paused_body
def find_span_function(answer):
    """Check ``find_span(knots, p, u)``: the s with U_s <= u < U_{s+1} (A2.1)."""
    rng = _rng()
    cases = []
    for what, U, p, u in _span_cases(rng):
        s = _span(U, p, u)
        last_copy = int(np.searchsorted(U, u, side="right")) - 1
        first_copy = int(np.searchsorted(U, u, side="left"))
        mistakes = []
        if u == 1.0:
            mistakes += [(last_copy, N_("at u = 1 no half-open span [U_s, U_{s+1}) holds u; "
                                        "the lecture takes the last nonempty span, s = n")),
                         (first_copy, N_("at u = 1 take the last nonempty span, s = n"))]
        elif u in U:
            mistakes += [(first_copy - 1, N_("at a knot, u belongs to the span that starts "
                                             "there (U_s <= u < U_{s+1}), not to the one that "
                                             "ends there")),
                         (first_copy, N_("that span is empty (U_s = U_{s+1}); at a repeated "
                                         "knot, u belongs to the span after its last copy"))]
        mistakes += [(s - 1, N_("one span too far left: U_s <= u < U_{s+1}")),
                     (s + 1, N_("one span too far right: U_s <= u < U_{s+1}"))]
        cases.append((what, [U.tolist(), p, u], [s], mistakes))
    return _first_wrong(answer, cases, [])


@checker(N_("B-spline, task 9: N_{i,p}(u) by Cox–de Boor"))
@_paused_body
def bspline_basis_function(answer):
    """Check ``basis(knots, p, u)``: N_{0,p}(u), ..., N_{n,p}(u) (Cox–de Boor)."""
    rng = _rng()
    cases = [(N_("degree 0"), _clamped(rng, 0, 4), 0, float(rng.uniform(0, 1)))]
    cases_in = _span_cases(rng)
    out = []
    for what, U, p, u in cases + cases_in:
        want = _row(U, p, u)
        mistakes = []
        if u == 1.0:
            mistakes.append((np.zeros_like(want),
                             N_("at u = 1 every half-open span [U_i, U_{i+1}) misses u; take "
                                "the limit from the left, so N_{n,p}(1) = 1")))
        mistakes.append((want[::-1], N_("the functions come out in reverse order: "
                                        "N_{0,p} first")))
        out.append((what, [U.tolist(), p, u], want, mistakes))
    hints = [(lambda g, w: abs(np.sum(g) - 1) > 1e-6,
              N_("the values do not add up to 1 (the B-splines are a partition of unity)"))]
    return _first_wrong(answer, out, hints)


@checker(N_("B-spline, task 10: averaged knots for any degree"))
@_paused_body
def averaged_knots_function(answer):
    """Check ``averaged_knots(params, p)``: the whole clamped knot vector (eq. 9.8)."""
    from ..bspline import averaged_knots

    rng = _rng()

    def params(count):
        steps = rng.uniform(0.2, 2.0, count - 1)
        return np.r_[0.0, np.cumsum(steps) / np.sum(steps)]

    groups = [(N_("degree 3 and seven parameters"), params(7), 3),
              (N_("degree 2"), params(int(rng.integers(5, 9))), 2),
              (N_("degree 1 (the interior knots are u_1, ..., u_{n-1})"),
               params(int(rng.integers(4, 8))), 1),
              (N_("as many parameters as the degree allows with no interior knot (n = p)"),
               params(4), 3),
              (N_("random parameters and degree"), params(int(rng.integers(6, 12))),
               int(rng.integers(1, 5)))]
    cases = []
    for what, u, p in groups:
        want = averaged_knots(u, p)
        n = len(u) - 1
        mistakes = []
        for width, hint in ((p + 1, N_("each interior knot averages p parameters, not p + 1")),
                            (p - 1, N_("each interior knot averages p parameters, not p - 1"))):
            if width >= 1:
                inner = [np.mean(u[j:j + width]) for j in range(1, n - p + 1)]
                mistakes.append((np.r_[np.zeros(p + 1), inner, np.ones(p + 1)], hint))
        inner = want[p + 1:len(want) - p - 1]
        mistakes += [
            (np.r_[np.zeros(p + 1), [np.mean(u[j - 1:j - 1 + p]) for j in range(1, n - p + 1)],
                   np.ones(p + 1)],
             N_("the first interior knot averages u_1, ..., u_p (u_0 is left out)")),
            (inner, N_("return the whole knot vector: p + 1 zeros, the interior knots, "
                       "p + 1 ones")),
            (np.r_[np.zeros(p), inner, np.ones(p)],
             N_("a clamped knot vector repeats 0 and 1 p + 1 times, not p")),
        ]
        cases.append((what, [u.tolist(), p], want, mistakes))
    return _first_wrong(answer, cases, [])
