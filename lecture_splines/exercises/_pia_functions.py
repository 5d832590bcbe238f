"""Checkers of the PIA tasks where the student writes the algorithm (04, tasks 8-10).

The inputs are collocation matrices N of cubic B-splines through fresh random points
(chord parameters, averaged knots: :mod:`lecture_splines.bspline`), the points Q and
control points P; the checkers call the student's function (:func:`._functions.call_each`;
while graded, in a sandbox without the package) and compare with the formulas of the
lecture in numpy, to 9 significant digits (the step count exactly). Typical mistakes (ω
left out, the sign of the step, Q - P for Q - N P, squared distances, one step more or
less) are recognised by computing them; the message names the kind of input.
"""
from __future__ import annotations

import numpy as np

from ..i18n import N_
from ._core import checker
from ._natural_functions import _first_wrong, _paused_body, _rng

__all__ = ["pia_residuals_function", "pia_step_function", "pia_steps_function"]

MAX_STEPS = 10000


def _problem(rng, m=None, dim=2):
    """(N, Q) for m random points in dim coordinates."""
    from ..bspline import averaged_knots, collocation_matrix, parameters

    m = int(rng.integers(6, 11)) if m is None else m
    Q = np.cumsum(rng.uniform(0.3, 2.0, (m, dim)) * rng.choice([-1, 1], (1, dim)), axis=0)
    Q[:, -1] = rng.uniform(-2, 2, m)
    u = parameters(Q, "chord")
    N = collocation_matrix(u, averaged_knots(u, 3), 3, format="dense")
    return N, Q


def _distances(D) -> np.ndarray:
    return np.sqrt(np.sum(D**2, axis=1))


@checker(N_("PIA, task 8: the residuals"))
@_paused_body
def pia_residuals_function(answer):
    """Check ``residuals(N, Q, P)``: |Q_j - C(u_j)| for every j, C(u_j) = row j of N P."""
    rng = _rng()
    groups = []
    N, Q = _problem(rng)
    groups.append((N_("the start P = Q"), N, Q, Q.copy()))
    N, Q = _problem(rng)
    groups.append((N_("the control points of the interpolating curve (all residuals 0)"), N, Q,
                   np.linalg.solve(N, Q)))
    N, Q = _problem(rng)
    groups.append((N_("control points near the data"), N, Q, Q + rng.normal(0, 0.3, Q.shape)))
    N, Q = _problem(rng, dim=3)
    groups.append((N_("points in space (three coordinates)"), N, Q,
                   Q + rng.normal(0, 0.3, Q.shape)))
    cases = []
    for what, N, Q, P in groups:
        D = Q - N @ P
        want = _distances(D)
        mistakes = [(np.sum(D**2, axis=1), N_("the residual is the distance |Q_j - C(u_j)|, "
                                               "the square root of the sum of squares")),
                    (np.max(np.abs(D), axis=1), N_("the residual is the distance "
                                                   "|Q_j - C(u_j)|, not the largest "
                                                   "coordinate difference")),
                    (_distances(Q - P), N_("the curve point at u_j is row j of N P, not the "
                                           "control point P_j")),
                    (np.abs(D).reshape(-1), N_("return one distance per data point"))]
        cases.append((what, [N.tolist(), Q.tolist(), P.tolist()], want, mistakes))
    return _first_wrong(answer, cases, [])


@checker(N_("PIA, task 9: one weighted step"))
@_paused_body
def pia_step_function(answer):
    """Check ``pia_step(N, Q, P, omega)``: P + omega (Q - N P)."""
    rng = _rng()
    groups = []
    N, Q = _problem(rng)
    groups.append((N_("ω = 1 from the start P = Q"), N, Q, Q.copy(), 1.0))
    N, Q = _problem(rng)
    groups.append((N_("ω = 1 from another start"), N, Q, Q + rng.normal(0, 0.5, Q.shape), 1.0))
    N, Q = _problem(rng)
    groups.append((N_("a weight ω other than 1"), N, Q, Q + rng.normal(0, 0.5, Q.shape),
                   float(rng.uniform(1.1, 1.9))))
    N, Q = _problem(rng, dim=3)
    groups.append((N_("points in space (three coordinates)"), N, Q,
                   Q + rng.normal(0, 0.5, Q.shape), float(rng.uniform(0.3, 1.9))))
    cases = []
    for what, N, Q, P, w in groups:
        want = P + w * (Q - N @ P)
        mistakes = [(P + (Q - N @ P), N_("the step is multiplied by the weight ω")),
                    (P - w * (Q - N @ P), N_("the step adds ω times the residual vector "
                                             "Q - N P (data minus curve points)")),
                    (P + w * (Q - P), N_("the correction is Q - N P, the data minus the curve "
                                         "points, not Q - P")),
                    (Q + w * (Q - N @ P), N_("the step starts from the given P, not from Q"))]
        cases.append((what, [N.tolist(), Q.tolist(), P.tolist(), w], want, mistakes))
    return _first_wrong(answer, cases, [])


def _steps(N, Q, w, tol, measure=_distances) -> int:
    P = Q.copy()
    for k in range(MAX_STEPS + 1):
        if np.max(measure(Q - N @ P)) <= tol:
            return k
        P = P + w * (Q - N @ P)
    return -1


def _coordinate(D):
    return np.max(np.abs(D), axis=1)


@checker(N_("PIA, task 10: the number of steps"))
@_paused_body
def pia_steps_function(answer):
    """Check ``pia_steps(N, Q, omega, tol)``: the first k with max_k |Q_j - C(u_j)| <= tol."""
    rng = _rng()
    groups = []
    N, Q = _problem(rng)
    groups.append((N_("a tolerance that P^0 = Q already meets"), N, Q, 1.0,
                   float(np.max(_distances(Q - N @ Q)) * 1.5)))
    N, Q = _problem(rng)
    groups.append((N_("plain PIA (ω = 1)"), N, Q, 1.0, float(10.0 ** -rng.uniform(3, 6))))
    N, Q = _problem(rng)
    lam = np.linalg.eigvals(N).real
    best = 2 / (lam.min() + lam.max())
    groups.append((N_("a weight ω near its best value"), N, Q,
                   float(round(best * rng.uniform(0.95, 1.0), 3)),
                   float(10.0 ** -rng.uniform(4, 8))))
    N, Q = _problem(rng, dim=3)
    groups.append((N_("points in space (three coordinates)"), N, Q,
                   float(rng.uniform(0.8, 1.4)), float(10.0 ** -rng.uniform(3, 6))))
    cases = []
    for what, N, Q, w, tol in groups:
        k = _steps(N, Q, w, tol)
        other = _steps(N, Q, w, tol, _coordinate)
        mistakes = []
        if other != k:
            mistakes.append(([other], N_("the residual of a point is its distance "
                                         "|Q_j - C(u_j)|, not its largest coordinate")))
        mistakes += [([k + 1], N_("one step too many: k = 0 when P^0 = Q already meets the "
                                  "tolerance, and stop at the first P^k that does")),
                     ([k - 1], N_("one step too few: count the steps from P^0 = Q to the first "
                                  "P^k whose largest residual is at most tol"))]
        cases.append((what, [N.tolist(), Q.tolist(), w, tol], [k], mistakes))
    return _first_wrong(answer, cases, [])
