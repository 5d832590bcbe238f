"""Checkers of the Catmull-Rom tasks where the student writes the algorithm (02, tasks 9-11).

Each checker draws its inputs (fixed corner cases and fresh random ones), calls the
student's function (:func:`._functions.call_each`; while graded, in a sandbox without the
package), and compares with the derivation's basis matrix M(tau)
(:func:`lecture_splines.symbolic.catmull_rom.catmull_rom_matrix`) and with
:class:`lecture_splines.CatmullRom`, to 9 significant digits. Typical mistakes (the
printed slide's p(1) = p_{i+1}, a tension fixed at 0.5, p(u) for p'(u), the ends'
phantom points) are recognised by computing the mistake and comparing; the message
names the kind of input, never the right numbers.
"""
from __future__ import annotations

import numpy as np

from ..codegen import catmull_rom_matrix
from ..i18n import N_
from ._core import checker
from ._natural_functions import _first_wrong, _paused_body, _rng

__all__ = ["catmull_rom_coefficients_function", "catmull_rom_tangent_function",
           "catmull_rom_curve_function"]


def _M(tau: float) -> np.ndarray:
    """M(tau), generated from the derivation (:func:`lecture_splines.codegen.catmull_rom_matrix`)."""
    return catmull_rom_matrix(tau)


def _hermite(start, end, t0, t1) -> np.ndarray:
    """c0..c3 of the cubic with p(0) = start, p(1) = end, p'(0) = t0, p'(1) = t1."""
    return np.array([start, t0, 3 * (end - start) - 2 * t0 - t1, 2 * (start - end) + t0 + t1])


def _four(rng, dim=2, scale=3.0):
    return rng.uniform(-scale, scale, (4, dim))


def _tension(rng) -> float:
    tau = 0.5
    while abs(tau - 0.5) < 0.05:
        tau = float(rng.uniform(0.1, 1.5))
    return tau


def _point_cases(rng):
    """(what, four points, tau) of tasks 9 and 10."""
    line = np.outer(np.arange(4.0), rng.uniform(0.5, 2, 2)) + rng.uniform(-2, 2, 2)
    return [(N_("the classic tension τ = 0.5"), _four(rng), 0.5),
            (N_("the tension τ = 0 (zero tangents)"), _four(rng), 0.0),
            (N_("a tension other than 0.5"), _four(rng), _tension(rng)),
            (N_("equally spaced points on a straight line"), line, _tension(rng)),
            (N_("points in space (three coordinates)"), _four(rng, 3), _tension(rng)),
            (N_("random points and tension"), _four(rng, int(rng.integers(1, 4))),
             float(rng.uniform(-0.5, 2.0)))]


def _coefficient_mistakes(P, tau):
    a, b, c, d = P
    return [
        (_hermite(b, d, tau * (c - a), tau * (d - b)),
         N_("the segment ends at p_i: p(1) = p_i (the printed slide's line with p_{i+1} is a "
            "misprint)")),
        (_M(0.5) @ P, N_("your coefficients do not change with τ; the tangents are τ times "
                         "the chords")),
        ((_M(tau) @ P)[::-1], N_("the rows come out in reverse order: return c0 first, "
                                 "c3 last")),
        (_hermite(b, c, tau * (a - c), tau * (b - d)),
         N_("check the sign of the tangents: p'(0) = τ (p_i - p_{i-2}), p'(1) = "
            "τ (p_{i+1} - p_{i-1})")),
        ((_M(tau) @ P).T, N_("return one row per coefficient (c0, c1, c2, c3), each a point "
                             "with the points' coordinates")),
    ]


@checker(N_("Catmull-Rom, task 9: c0..c3 of one segment"))
@_paused_body
def catmull_rom_coefficients_function(answer):
    """Check ``segment_coefficients(p_im2, p_im1, p_i, p_ip1, tau)``: c0..c3 as 4 rows."""
    rng = _rng()
    cases = []
    for what, P, tau in _point_cases(rng):
        want = _M(tau) @ P
        cases.append((what, [*(p.tolist() for p in P), tau], want,
                      _coefficient_mistakes(P, tau)))
    return _first_wrong(answer, cases, [])


@checker(N_("Catmull-Rom, task 10: the tangent p'(u)"))
@_paused_body
def catmull_rom_tangent_function(answer):
    """Check ``segment_tangent(p_im2, p_im1, p_i, p_ip1, tau, u)``: the vector p'(u)."""
    rng = _rng()
    groups = [(N_("u = 0 (the tangent there is τ (p_i - p_{i-2}))"), _four(rng), _tension(rng),
               0.0),
              (N_("u = 1 (the tangent there is τ (p_{i+1} - p_{i-1}))"), _four(rng),
               _tension(rng), 1.0)]
    groups += [(what, P, tau, float(rng.uniform(0.05, 0.95)))
               for what, P, tau in _point_cases(rng)]
    cases = []
    for what, P, tau, u in groups:
        C = _M(tau) @ P
        want = C[1] + 2 * C[2] * u + 3 * C[3] * u**2
        mistakes = [
            (C[0] + C[1] * u + C[2] * u**2 + C[3] * u**3,
             N_("that is the point p(u); the task asks for the tangent p'(u)")),
            (C[1] + C[2] * u + C[3] * u**2,
             N_("differentiate every power: (u^k)' = k u^(k-1), so p'(u) = c1 + 2 c2 u + "
                "3 c3 u^2")),
            (-want, N_("the tangent has the wrong sign")),
        ]
        cases.append((what, [*(p.tolist() for p in P), tau, u], want, mistakes))
    return _first_wrong(answer, cases, [])


@checker(N_("Catmull-Rom, task 11: the whole curve"))
@_paused_body
def catmull_rom_curve_function(answer):
    """Check ``curve(points, tau, t)``: the points of the curve at the global parameters t."""
    from ..catmull_rom import CatmullRom

    rng = _rng()
    m = int(rng.integers(5, 9))  # points P_0 .. P_{m-1}, segments 0 .. m-2
    points = np.cumsum(rng.uniform(-1, 2, (m, 2)), axis=0)
    tau = _tension(rng)
    n = m - 1
    curve = CatmullRom(points, tau)
    reflected = CatmullRom(points, tau, ends="reflected")
    inner = np.sort(rng.uniform(1, n - 1, 6))
    inner = inner[np.abs(inner - np.round(inner)) > 1e-3]
    groups = [(N_("points inside the inner segments"), inner),
              (N_("the joints t = 1, ..., n - 1 (a joint belongs to the segment that starts "
                  "there)"), np.arange(1.0, n)),
              (N_("the first and the last segment (at the ends the lecture takes "
                  "p_{-1} = p_0 and p_{n+1} = p_n)"),
               np.array([rng.uniform(0.1, 0.9), n - rng.uniform(0.1, 0.9)])),
              (N_("t = 0 and t = n (the first and the last point)"), np.array([0.0, float(n)]))]
    cases = []
    for what, t in groups:
        mistakes = [(reflected(t), N_("at the ends the lecture's rule is p_{-1} = p_0 and "
                                      "p_{n+1} = p_n (tangent τ (p_1 - p_0) at p_0)"))]
        cases.append((what, [points.tolist(), tau, t.tolist()], curve(t), mistakes))
    return _first_wrong(answer, cases, [])
