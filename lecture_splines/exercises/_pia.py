"""Checkers for the PIA exercises (notebooks/exercises/04_bspline_iterative_pia_exercises).

Answers are held against :mod:`lecture_splines.pia`: :func:`pia_fit` (its history of
control points) and :func:`pia_spectrum` (eigenvalues of N, rho(I - N), omega*).
The numbers asked for are rounded by students, so rates are compared to 1e-3.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .. import bspline as bs
from .. import pia
from ..i18n import N_, Number
from ..i18n import gettext as _
from ._core import DIGITS, checker, like, precision, significant, task_data, to_array

__all__ = ["PIA_POINTS", "pia_iterations", "pia_optimal_weight", "pia_rate", "pia_step"]

#: The seven points of the lecture's demonstration (also in pia_fit's docstring).
PIA_POINTS = ((0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5), (7, 2), (10, 3))
RTOL = 1e-3


@lru_cache(maxsize=None)
def _spectrum(points: tuple, degree: int):
    return pia.pia_spectrum(np.asarray(points, dtype=float), degree)


def _key(points):
    return tuple(tuple(float(v) for v in row) for row in points)


def _number(answer, what):
    return float(to_array(answer, (), what))


def _near(a, b):
    return math.isclose(a, b, rel_tol=RTOL, abs_tol=1e-6)


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("PIA, task 1: one PIA step"))
def pia_step(answer, points=PIA_POINTS, degree=3):
    """Check P^1 = P^0 + (Q - N P^0), P^0 = Q, for chord parameters and averaged knots."""
    with task_data("points, degree"):
        Q = np.asarray(points, dtype=float)
        u = bs.parameters(Q, "chord")
        N = bs.collocation_matrix(u, bs.averaged_knots(u, degree), degree, format="dense")
        correct = pia.pia_fit(Q, degree, max_iter=1, tol=1e-300).history[1]
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    values = to_array(answer, Q.shape, _("your P^1"))
    if significant(values, correct, DIGITS):
        return True, _("this is P^1, the control points after one PIA step.")
    if (near := precision(values, correct, DIGITS)) is not None:
        return near
    if like(values, Q):
        return False, _("that is P^0 = Q; one step moves every control point by its residual.")
    if like(values, Q - (Q - N @ Q)):
        return False, _("wrong direction: the step adds the residual Q_i - C(u_i), moving each "
                        "control point towards its data point.")
    if like(values, N @ Q):
        return False, _("that is the curve at the parameters, C^0(u_i) = N P^0; the new control "
                        "points are P^0 plus the residuals Q - N P^0.")
    if like(values, Q + (Q - N.T @ Q)):
        return False, _("you used N transposed: row i of N gives the curve point C(u_i).")
    return False, _("not P^1: compute the curve points C^0(u_i) = N P^0, the residuals "
                    "Q - C^0(u_i), and add them to P^0.")


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("PIA, task 2: the PIA rate"))
def pia_rate(answer, points=PIA_POINTS, degree=3):
    """Check rho(I - N), the rate of plain PIA (at least 3 significant digits)."""
    with task_data("points, degree"):
        s = _spectrum(_key(points), degree)
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    value = _number(answer, _("your rate"))
    if _near(value, s.rho):
        return True, _("this is rho(I - N); the residual shrinks "
                       "by this factor per step.")
    if (near := precision(value, s.rho, 3)) is not None:
        return near
    if _near(value, s.lambda_max) or _near(value, max(abs(s.eigenvalues))):
        return False, _("that is the spectral radius of N itself; the error of PIA is multiplied "
                        "by I - N each step, so take the eigenvalues of I - N.")
    if _near(value, s.lambda_min):
        return False, _("that is the smallest eigenvalue of N; the rate is the spectral radius "
                        "of I - N, whose eigenvalues are 1 - lambda.")
    if _near(value, s.rho_opt):
        return False, _("that is the rate of the weighted PIA with omega*; this task asks for "
                        "omega = 1.")
    if value >= 1 or value < 0:
        return False, _("a spectral radius is >= 0, and PIA converges, so rho(I - N) < 1: take "
                        "the largest |1 - lambda| over the eigenvalues lambda of N.")
    return False, _("not rho(I - N): compute the eigenvalues lambda of N "
                    "and take the largest |1 - lambda|.")


def smallest_steps(rho: float, factor: float) -> int:
    """The smallest whole k >= 0 with rho**k <= factor (0 < rho < 1, 0 < factor < 1)."""
    k = max(0, math.ceil(math.log(factor) / math.log(rho) - 1e-12))
    while k > 0 and rho ** (k - 1) <= factor:  # guard the rounding of the logarithms
        k -= 1
    while rho ** k > factor:
        k += 1
    return k


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("PIA, task 3: predicted number of steps"))
def pia_iterations(answer, points=PIA_POINTS, degree=3, factor=1e-6):
    """Check the smallest whole k with rho^k <= factor (rho = rho(I - N)); only that
    integer passes."""
    with task_data("points, degree, factor"):
        if not 0 < factor < 1:
            raise ValueError(f"factor must be in (0, 1), got {factor!r}")
        s = _spectrum(_key(points), degree)
        k = smallest_steps(s.rho, factor)
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    value = _number(answer, _("your number of steps"))
    if value != math.floor(value):
        return False, _("a number of steps is a whole number: round the ratio of logarithms "
                        "up to the next integer.")
    value = int(value)
    if value == k:
        return True, _("rho^k <= {factor:g} needs k = log({factor:g}) / log(rho) steps, rounded "
                       "up (the PIA demo shows how close the prediction is).").format(factor=Number(factor))
    if value < 0:
        return False, _("a negative count: log(rho) < 0, so dividing by it flips the "
                        "inequality rho^k <= factor.")
    if value == k - 1:
        return False, _("one step short: with this k, rho^k is still larger than {factor:g}; "
                        "round the ratio of logarithms up, not down.").format(factor=Number(factor))
    if value > k and s.rho ** (value - 1) <= factor:
        return False, _("that many steps are enough, but fewer are too: the task asks for the "
                        "smallest k with rho^k <= {factor:g}.").format(factor=Number(factor))
    mixed = (math.log(factor) / math.log10(s.rho), math.log10(factor) / math.log(s.rho))
    if any(abs(value - m) <= 1 for m in mixed):
        return False, _("you mixed logarithm bases: use the same logarithm above and below.")
    if abs(value - math.log(factor) / math.log(s.rho_opt)) <= 1:
        return False, _("that is the count for the weighted PIA (rho of omega*); use rho(I - N) "
                        "of task 2.")
    return False, _("solve rho^k <= {factor:g} for k with logarithms, with rho = rho(I - N) "
                    "from task 2.").format(factor=Number(factor))


# TRANSLATORS: the task's name, shown in brackets in the heading of the check's feedback
@checker(N_("PIA, task 4: the optimal weight"))
def pia_optimal_weight(answer, points=PIA_POINTS, degree=3):
    """Check omega* minimising rho(I - omega N) (at least 3 significant digits)."""
    with task_data("points, degree"):
        s = _spectrum(_key(points), degree)
    # TRANSLATORS: the subject of _core's messages about an unreadable answer,
    # e.g. "{what} should have shape ..."
    value = _number(answer, _("your omega"))
    if _near(value, s.omega_opt):
        return True, _("this is the optimal weight omega*; the rate drops "
                       "from {rho:.4f} to {rho_opt:.4f}.").format(rho=Number(s.rho), rho_opt=Number(s.rho_opt))
    if (near := precision(value, s.omega_opt, 3)) is not None:
        return near
    if not 0 < value < 2:
        return False, _("with omega outside (0, 2) PIA diverges: |1 - omega lambda_max| >= 1 "
                        "since lambda_max = 1.")
    if _near(value, 1 / s.lambda_min):
        return False, _("that makes 1 - omega lambda_min zero but makes |1 - omega lambda_max| "
                        "large; the best omega balances the two extreme eigenvalues.")
    if _near(value, 1.0):
        return False, _("omega = 1 is plain PIA; a larger weight does better here.")
    rate = s.rate(value)
    return False, _("with your omega the rate is {rate:.4f}, but it can be smaller: choose "
                    "omega so that |1 - omega lambda_min| = |1 - omega lambda_max|.").format(
                        rate=Number(rate))


