"""Checkers for the global-interpolation exercises (notebooks/exercises/03_...).

Answers are held against :mod:`lecture_splines.bspline`: :func:`parameters` (NURBS
Book eqs. 9.3, 9.5, 9.6), :func:`averaged_knots` (eq. 9.8), :func:`collocation_matrix`
(section 9.2.1) and :func:`interpolate_bspline` (A9.1). Typical mistakes (uniform or
centripetal instead of chord parameters, forgetting to normalise, averaging over the
wrong number of parameters, the transposed system) are recognised by computing them.
"""
from __future__ import annotations

import numpy as np

from .. import bspline as bs
from ..i18n import N_, Number, ngettext
from ..i18n import gettext as _
from ._core import DIGITS, checker, join_names, like, precision, significant, task_data, to_array

__all__ = [
    "BSPLINE_POINTS",
    "KNOT_PARAMS",
    "averaged_knots",
    "chord_parameters",
    "collocation_row",
    "control_points",
]

#: The NURBS Book, Example 9.1: chord lengths 5, 4, 5, 3 (total 17).
BSPLINE_POINTS = ((0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3))
#: Parameters of task 2 (seven data points, so degree 3 has three interior knots).
KNOT_PARAMS = (0, 0.1, 0.3, 0.5, 0.6, 0.8, 1)


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("global interpolation, task 1: chord-length parameters"))
def chord_parameters(answer, points=BSPLINE_POINTS):
    """Check the chord-length parameters u_0..u_n of ``points`` (eq. 9.5)."""
    with task_data("points"):
        Q = np.asarray(points, dtype=float)
        correct = bs.parameters(Q, "chord")
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    values = to_array(answer, (len(Q),), _("your parameters"))
    if significant(values, correct, DIGITS):
        return True, _("these are the chord-length parameters u_k (NURBS Book eq. 9.5).")
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    if like(values, bs.parameters(Q, "uniform")):
        return False, _("these are equally spaced (uniform) parameters; chord length spaces "
                        "u_k like the distances |Q_k - Q_{k-1}| between the points.")
    if like(values, bs.parameters(Q, "centripetal")):
        return False, _("these are centripetal parameters (square roots of the distances); "
                        "chord length uses the distances themselves.")
    d = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    if like(values / values[-1] if values[-1] else values, correct):
        return False, _("right spacing, but not normalised: divide by the total length so that "
                        "u_0 = 0 and u_n = 1.")
    if values[0] != 0 or not np.isclose(values[-1], 1):
        return False, _("parameters run from u_0 = 0 to u_n = 1.")
    if np.any(np.diff(values) <= 0):
        return False, _("parameters must increase along the points.")
    sq = np.concatenate([[0], np.cumsum(d**2)])
    if like(values, sq / sq[-1]):
        return False, _("you used squared distances; chord length uses |Q_k - Q_{k-1}| itself.")
    return False, _("not the chord-length parameters: u_k - u_{k-1} = |Q_k - Q_{k-1}| / d, "
                    "d the total length of the polygon.")


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("global interpolation, task 2: averaged knots"))
def averaged_knots(answer, params=KNOT_PARAMS, degree=3):
    """Check the knot vector by averaging (eq. 9.8) for ``params`` and ``degree``."""
    with task_data("params, degree"):
        u = np.asarray(params, dtype=float)
        n, p = u.size - 1, degree
        correct = bs.averaged_knots(u, p)
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    values = to_array(answer, None, _("your knot vector")).ravel()
    if values.size == n - p and significant(values, correct[p + 1 : n + 1], DIGITS):
        return True, _("these are the interior knots by averaging (NURBS Book eq. 9.8); the "
                       "full vector adds {copies} copies of u_0 in front and of u_n at the "
                       "end.").format(copies=p + 1)
    if values.size == n - p and (near := precision(values, correct[p + 1 : n + 1], DIGITS)):
        return near
    if values.size != correct.size:
        width = _window(values, u, p)
        if width is not None:
            return False, _("you averaged {width} consecutive parameters; average p = {p} "
                            "of them.").format(width=width, p=p)
        if values.size == u.size + 2 * p:
            return False, _("your vector has the parameters inside instead of averages: with "
                            "n + 1 = {count} parameters and degree {p} there are only n - p = "
                            "{inner} interior knots, each the average of {p} consecutive "
                            "u's.").format(count=n + 1, p=p, inner=n - p)
        return False, _("a clamped knot vector for n + 1 = {count} points and degree {p} has "
                        "n + p + 2 = {knots} knots; yours has {yours}.").format(
                            count=n + 1, p=p, knots=n + p + 2, yours=values.size)
    if significant(values, correct, DIGITS):
        return True, _("this is the knot vector by averaging (NURBS Book eq. 9.8).")
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    msgs = []
    if not (like(values[: p + 1], np.full(p + 1, u[0]))
            and like(values[n + 1 :], np.full(values.size - n - 1, u[-1]))):
        msgs.append(_("the ends: a clamped vector repeats u_0 and u_n {copies} = p + 1 "
                      "times").format(copies=p + 1))
    inner = values[p + 1 : n + 1]
    want = correct[p + 1 : n + 1]
    if not significant(inner, want, DIGITS):
        msgs.append(_interior_hint(inner, u, p))
    return False, "; ".join(msgs) + "."


def _window(values, u, p):
    """The window width w != p whose averages are the student's interior knots, if any
    (with or without the repeated end knots around them)."""
    n = u.size - 1
    inner = values[(values > u[0] + 1e-9) & (values < u[-1] - 1e-9)]
    for width in range(2, n + 1):  # width 1: the parameters themselves (a hint of its own)
        if width == p:
            continue
        cand = np.array([u[j : j + width].mean() for j in range(1, n - width + 1)])
        if cand.size and inner.size == cand.size and like(inner, cand):
            return width
    return None


def _interior_hint(inner, u, p):
    m = inner.size  # n - p interior knots
    n = u.size - 1
    for j0 in range(n + 1 - m + 1):
        if like(inner, u[j0 : j0 + m]):
            return _("the interior knots are parameters themselves; each interior knot is the "
                     "average of p = {p} consecutive parameters").format(p=p)
    for width in range(1, p + 3):
        for start in range(0, 3):
            if m - 1 + start + width > u.size:  # the last window would run off the end
                continue
            cand = [u[j + start : j + start + width].mean() for j in range(m)]
            if like(inner, cand):
                if width != p:
                    return _("you averaged {width} consecutive parameters; average p = {p} "
                             "of them").format(width=width, p=p)
                return _("right idea, wrong windows: the first interior knot averages "
                         "u_1..u_{p}, the next u_2..u_{p1}, and so on").format(p=p, p1=p + 1)
    return _("the interior knots are off: knot U_(j+p) is the mean of u_j..u_(j+p-1) for "
             "j = 1..n-p (n = {n}, p = {p})").format(n=n, p=p)


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("global interpolation, task 3: a row of the collocation matrix"))
def collocation_row(answer, points=BSPLINE_POINTS, k=1, degree=3):
    """Check row k of N (N[k, i] = N_{i,p}(u_k)) for chord parameters and averaged knots."""
    with task_data("points, k, degree"):
        Q = np.asarray(points, dtype=float)
        u = bs.parameters(Q, "chord")
        U = bs.averaged_knots(u, degree)
        N = bs.collocation_matrix(u, U, degree, format="dense")
        if not 0 <= k < N.shape[0]:
            raise ValueError(f"k must be in 0..{N.shape[0] - 1}, got {k!r}")
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    values = to_array(answer, (N.shape[1],), _("your row {k}").format(k=k))
    if significant(values, N[k], DIGITS):
        return True, _("this is row {k} of the collocation matrix N (NURBS Book section "
                       "9.2.1).").format(k=k)
    if (near := precision(values, N[k], DIGITS)) is not None:
        return near
    others = [j for j in range(N.shape[0]) if j != k and like(values, N[j])]
    if others:
        return False, _("that is row {j}, the one of u_{j}; row {k} is for u_{k}.").format(
            j=others[0], k=k)
    if like(values, N[:, k]):
        return False, _("that is a column: row k holds N_{0,p}(u_k), ..., N_{n,p}(u_k), all "
                        "basis functions at one parameter.")
    uniform = bs.parameters(Q, "uniform")[k]
    if like(values, bs.collocation_matrix([uniform], U, degree, format="dense")[0]):
        return False, _("you evaluated at the uniform parameter u = {uniform:g}; this task "
                        "uses the chord-length parameters of task 1.").format(uniform=Number(uniform))
    if np.allclose(values, 0) and np.isclose(u[k], U[-1]):
        return False, _("a row of zeros: at u_{k} = {value:g} = U_m, the last knot, every "
                        "half-open interval [U_j, U_(j+1)) of the Cox-de Boor recursion misses "
                        "u, so all N_{{i,0}} are 0. The curve still has a point there: use the "
                        "last nonempty span (NURBS Book A2.1 FindSpan returns it for u = U_m), "
                        "or take the limit u -> 1 from the left.").format(k=k, value=Number(u[k]))
    if np.allclose(values, 0):
        return False, _("a row of zeros: some N_{i,0} must be 1 at u_k (the one whose "
                        "interval [U_i, U_(i+1)) holds u_k); find that span first.")
    if abs(values.sum() - 1) > 5e-3:
        return False, _("your row adds up to {total:.6g}; B-spline basis functions form "
                        "a partition of unity, so every row adds up to 1.").format(
                            total=Number(values.sum()))
    if np.any(values < -1e-12):
        return False, _("B-spline basis functions are never negative on their knot range.")
    if np.count_nonzero(np.abs(values) > 1e-12) > degree + 1:
        return False, _("at most p + 1 = {count} basis functions are nonzero at one u "
                        "(find the knot span first).").format(count=degree + 1)
    return False, _("the values are off: find the span U_s <= u_k < U_(s+1), then run the "
                    "Cox-de Boor recursion N_{i,0} -> N_{i,p} (NURBS Book A2.2).")


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("global interpolation, task 4: the control points"))
def control_points(answer, points=BSPLINE_POINTS, degree=3):
    """Check the control points P of the interpolating curve (solve N P = Q)."""
    with task_data("points, degree"):
        Q = np.asarray(points, dtype=float)
        curve = bs.interpolate_bspline(Q, degree=degree)
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    values = to_array(answer, Q.shape, _("your control points"))
    correct = curve.control_points
    if significant(values, correct, DIGITS):
        return True, _("these are the control points P of the interpolating curve: N P = Q (NURBS Book "
                       "A9.1).")
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    if like(values, Q):
        return False, _("these are the data points: a B-spline curve does not pass through its "
                        "control points, so P comes from solving N P = Q.")
    if like(values, bs.interpolate_bspline(Q, degree, "uniform").control_points):
        return False, _("you used uniform parameters; this task uses chord-length parameters "
                        "(task 1) and their averaged knots.")
    u, U = curve.params, curve.knots
    N = bs.collocation_matrix(u, U, degree, format="dense")
    if like(values, np.linalg.solve(N.T, Q)):
        return False, _("you solved with N transposed: row k of N belongs to data point Q_k.")
    bad = [f"P_{i}" for i in range(len(Q)) if not significant(values[i], correct[i], DIGITS)]
    return False, ngettext("{names} is off: the curve through your P misses the data points; "
                           "solve N P = Q with N from task 3.",
                           "{names} are off: the curve through your P misses the data points; "
                           "solve N P = Q with N from task 3.", len(bad)).format(
                               names=join_names(bad))

