r"""Natural cubic spline of a function (lecture: "Funkcje sklejane trzeciego stopnia").

Given nodes :math:`a = x_0 < x_1 < \dots < x_n = b` and values :math:`y_i`, the
spline is, on :math:`[x_i, x_{i+1}]`,

.. math::  S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3

("Ogólna postać funkcji sklejanych stopnia trzeciego"), with
:math:`c_i = S''(x_i)/2` solved from the symmetric positive definite tridiagonal
system (h_i = x_{i+1} - x_i, c_0 = c_n = 0)

.. math::  h_{i-1} c_{i-1} + 2 (h_{i-1} + h_i) c_i + h_i c_{i+1}
           = 3 \left(\frac{y_{i+1} - y_i}{h_i} - \frac{y_i - y_{i-1}}{h_{i-1}}\right),
           \quad i = 1, \dots, n-1,

and then :math:`a_i = y_i`, :math:`b_i = (y_{i+1}-y_i)/h_i - h_i (2c_i + c_{i+1})/3`,
:math:`d_i = (c_{i+1} - c_i)/(3 h_i)` ("Algorytm znajdowania funkcji sklejanych
stopnia trzeciego"). Beyond [a, b] S is its tangent line (property 4).

None of these formulas is typed here: the row of the system, a_i, b_i, d_i and the
tangent lines come from :mod:`lecture_splines.symbolic.natural` through
:mod:`lecture_splines.codegen`. What this module adds to the shared
:class:`~lecture_splines._piecewise_cubic.PiecewiseCubic` (validation, table,
interval search, evaluation) is the natural system (:func:`interior_rows`,
:func:`natural_c`, solved by :func:`ptsv` or :func:`thomas`) and the tangent lines
(:func:`tangent_lines`); :mod:`lecture_splines.cubic_spline` reuses the first and the
last of these. Tests: ``tests/test_natural.py``.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.linalg import lapack

from . import codegen
from ._piecewise_cubic import PiecewiseCubic
from ._validate import as_real_array, check_choice, check_finite

try:  # the compiled solves (setup.py; optional: without it, LAPACK)
    from . import _sorted_eval as _native
except ImportError:  # pragma: no cover (no C compiler at install time)
    _native = None
if not hasattr(_native, "spd_tridiagonal_solve"):  # (a build older than the source: make venv rebuilds it)
    _native = None

__all__ = [
    "NaturalCubicSpline",
    "PiecewiseCubic",
    "ThomasSweep",
    "interior_rows",
    "natural_c",
    "ptsv",
    "tangent_lines",
    "thomas",
]


class ThomasSweep(NamedTuple):
    """The Thomas algorithm's intermediate values (``thomas(..., trace=True)``).

    ``upper_prime[i]`` = c'_i and ``rhs_prime[i]`` = d'_i of the forward sweep,
    ``solution`` the result of the back substitution.
    """

    upper_prime: np.ndarray
    rhs_prime: np.ndarray
    solution: np.ndarray


def _tridiagonal_arrays(lower, diag, upper, rhs):
    diag = as_real_array(diag, "diag")
    if diag.ndim != 1 or diag.size == 0:
        raise ValueError(f"diag must be a non-empty 1-D array, got shape {diag.shape}")
    m = diag.size
    out = [diag]
    for name, arr in (("lower", lower), ("upper", upper), ("rhs", rhs)):
        arr = as_real_array(arr, name)
        ok = arr.ndim == 1 if name != "rhs" else arr.ndim in (1, 2)
        if not ok or arr.shape[0] != m:
            want = f"({m},)" if name != "rhs" else f"({m},) or ({m}, k)"
            raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
        check_finite(arr, name)
        out.append(arr)
    check_finite(diag, "diag")
    diag, lower, upper, rhs = out
    return lower, diag, upper, rhs


def thomas(lower, diag, upper, rhs, *, trace=False):
    """Solve a tridiagonal system by the Thomas algorithm, step by step.

    Row i reads ``lower[i] u[i-1] + diag[i] u[i] + upper[i] u[i+1] = rhs[i]``;
    ``lower[0]`` and ``upper[-1]`` are not used (for the spline they multiply
    c_0 = c_n = 0). No pivoting: meant for diagonally dominant matrices such as the
    spline's. This is the teaching version; the spline uses :func:`ptsv` by default
    and ``tests/test_natural.py`` holds the two equal.

    Parameters
    ----------
    lower, diag, upper : array_like, shape (m,)
    rhs : array_like, shape (m,) or (m, k)
    trace : bool, optional
        Also return the forward sweep's c'_i and d'_i.

    Returns
    -------
    ndarray or ThomasSweep
        The solution u, or ``ThomasSweep(upper_prime, rhs_prime, solution)``.

    Raises
    ------
    ValueError
        For mismatched shapes, non-finite entries, or a zero pivot.

    Examples
    --------
    >>> thomas([0, 1, 1], [4, 4, 4], [1, 1, 0], [5, 6, 5])
    array([1., 1., 1.])
    """
    lower, diag, upper, rhs = _tridiagonal_arrays(lower, diag, upper, rhs)
    m = diag.size
    cp = np.zeros(m)
    dp = np.zeros(rhs.shape)
    for i in range(m):
        # Forward sweep: eliminate lower[i] with the row above, already normalized.
        pivot = diag[i] - (lower[i] * cp[i - 1] if i else 0.0)
        if pivot == 0:
            raise ValueError(f"diag: zero pivot in row {i}; the matrix needs pivoting")
        cp[i] = upper[i] / pivot if i < m - 1 else 0.0
        dp[i] = (rhs[i] - (lower[i] * dp[i - 1] if i else 0.0)) / pivot
    u = np.zeros(rhs.shape)
    u[m - 1] = dp[m - 1]
    for i in range(m - 2, -1, -1):  # back substitution
        u[i] = dp[i] - cp[i] * u[i + 1]
    return ThomasSweep(cp, dp, u) if trace else u


def ptsv(diag, offdiag, rhs, *, overwrite=False, out=None):
    """Solve a symmetric positive definite tridiagonal system (LDL^T, as LAPACK ``?ptsv``).

    By the compiled ``_sorted_eval.spd_tridiagonal_solve`` when it is built: the same
    elimination run from both ends towards the middle row, whose two halves the
    processor overlaps, with one right-hand side's sweeps in registers (1e5 rows in
    about 0.25x the time of ``dptsv``); else, and for a pivot that is not positive
    (which ``dptsv`` then reports), LAPACK ``dptsv``. Both
    are backward stable without pivoting for a positive definite matrix and agree to
    rounding (``tests/test_natural.py``).

    Parameters
    ----------
    diag : array_like, shape (m,)
    offdiag : array_like, shape (m - 1,)
        The sub- (= super-) diagonal.
    rhs : array_like, shape (m,) or (m, k)
    overwrite : bool, optional
        Let LAPACK overwrite ``diag`` and ``rhs`` (float arrays the caller no longer
        needs); saves two copies. ``offdiag`` is never overwritten.
    out : ndarray, optional
        A C-contiguous float array of the shape of ``rhs`` to hold the solution
        (returned); saves a copy.

    Examples
    --------
    >>> ptsv([4, 4, 4], [1, 1], [5, 6, 5])
    array([1., 1., 1.])
    """
    diag = np.asarray(diag, dtype=float)
    offdiag = np.asarray(offdiag, dtype=float)
    if _native is not None and diag.size > 1:
        rhs = np.ascontiguousarray(rhs, dtype=float)
        if (diag.ndim == offdiag.ndim == 1 and offdiag.size == diag.size - 1
                and rhs.shape[:1] == diag.shape and rhs.size):
            fits = out is not None and out.dtype == float and out.shape == rhs.shape and out.flags.c_contiguous
            target = out if fits else np.empty_like(rhs)
            if _native.spd_tridiagonal_solve(
                np.ascontiguousarray(diag), np.ascontiguousarray(offdiag), rhs, target
            ) == 0:
                if out is not None and target is not out:
                    out[...] = target
                return out if out is not None else target
            # a pivot that is not positive: dptsv below reports it
    if diag.size == 1:  # dptsv refuses an empty off-diagonal
        rhs = np.asarray(rhs, dtype=float)
        if not diag[0] > 0:
            raise ValueError(f"diag: the matrix is not positive definite (diag[0] = {diag[0]})")
        return _into(out, rhs / diag[0])
    _, _, u, info = lapack.dptsv(
        diag, offdiag, np.asarray(rhs, dtype=float), overwrite_d=overwrite, overwrite_b=overwrite
    )
    if info != 0:
        # Cannot happen for a spline (strictly increasing x makes the matrix
        # diagonally dominant); say so rather than return garbage.
        raise ValueError(f"diag: the matrix is not positive definite (LAPACK dptsv info={info})")
    return _into(out, u)


def _into(out, value):
    if out is None:
        return value
    out[...] = value
    return out


def interior_rows(h, delta):
    r"""Rows 1..n-1 of the system for c (every end condition shares them).

    Row i is :math:`h_{i-1} c_{i-1} + 2 (h_{i-1} + h_i) c_i + h_i c_{i+1} =
    3 (\delta_i - \delta_{i-1})`, generated from
    :func:`lecture_splines.symbolic.natural.tridiagonal_row` (with
    :func:`~lecture_splines.symbolic.natural.slope_form`).

    Parameters
    ----------
    h : ndarray, shape (n,)
        The steps h_i = x_{i+1} - x_i, n >= 2.
    delta : ndarray, shape (n,) or (n, k)
        The divided differences (y_{i+1} - y_i)/h_i.

    Returns
    -------
    lower, diag, upper : ndarray, shape (n - 1,)
        Coefficients of c_{i-1}, c_i, c_{i+1} in rows i = 1..n-1 (may be read-only
        views).
    rhs : ndarray, shape (n - 1,) or (n - 1, k)

    Examples
    --------
    >>> lower, diag, upper, rhs = interior_rows(np.array([1.0, 2.0]), np.array([1.0, -0.5]))
    >>> lower, diag, upper, rhs
    (array([1.]), array([6.]), array([2.]), array([-4.5]))
    """
    m = h.size - 1
    wide = (slice(None),) + (None,) * (delta.ndim - 1)  # h against vector y
    row = codegen.natural_row_function()
    lower, diag, upper, rhs = row(h[:-1][wide], h[1:][wide], delta[:-1], delta[1:])
    return (_per_row(lower, m), _per_row(diag, m), _per_row(upper, m),
            np.asarray(rhs, dtype=float))


def natural_c(h, delta, solver="lapack"):
    r"""c_0..c_n (:math:`c_i = S''(x_i)/2`) of the natural spline: c_0 = c_n = 0 and
    :func:`interior_rows` solved for c_1..c_{n-1}.

    Parameters
    ----------
    h : ndarray, shape (n,)
        The steps h_i = x_{i+1} - x_i (positive).
    delta : ndarray, shape (n,) or (n, k)
        The divided differences (y_{i+1} - y_i)/h_i.
    solver : {"lapack", "thomas"}, optional
        :func:`ptsv` (LAPACK ``dptsv``) or the step-by-step :func:`thomas`.

    Returns
    -------
    ndarray, shape (n + 1,) or (n + 1, k)

    Examples
    --------
    >>> natural_c(np.array([1.0, 1.0]), np.array([1.0, -1.0]))
    array([ 0. , -1.5,  0. ])
    """
    solver = check_choice(solver, "solver", ("lapack", "thomas"))
    n = h.size
    c = np.zeros((n + 1,) + delta.shape[1:])
    if n > 1:
        lower, diag, upper, rhs = interior_rows(h, delta)
        if solver == "lapack":
            ptsv(diag, upper[:-1], rhs, overwrite=True, out=c[1:-1])
        else:
            c[1:-1] = thomas(lower, diag, upper, rhs)
    return c


def tangent_lines(first, last, h_last):
    """Property 4: the tangent lines at a and b, from the first and the last piece.

    Parameters
    ----------
    first, last : sequence of 4 arrays
        (a, b, c, d) of the first and of the last piece (about x_0 and x_{n-1}).
    h_last : float
        h_{n-1} = x_n - x_{n-1}.

    Returns
    -------
    left, right : lists of 4 arrays
        Coefficients of the powers of x - a and of x - b (the last two are 0),
        generated from :func:`lecture_splines.symbolic.natural.tangent_continuation`.

    Examples
    --------
    >>> tangent_lines((0.0, 1.5, 0.0, -0.5), (1.0, 0.0, -1.5, 0.5), 1.0)
    ([0.0, 1.5, 0, 0], [0.0, -1.5, 0, 0])
    """
    left, right = codegen.natural_tangent_functions()
    return left(*first), right(*last, h_last)


class NaturalCubicSpline(PiecewiseCubic):
    r"""Natural cubic spline interpolating ``y`` at the nodes ``x``.

    Parameters
    ----------
    x : array_like, shape (n + 1,)
        Nodes :math:`a = x_0 < \dots < x_n = b`, strictly increasing, n >= 1.
    y : array_like, shape (n + 1,) or (n + 1, k)
        Values at the nodes (k values per node for vector data).
    solver : {"lapack", "thomas"}, optional
        How to solve the tridiagonal system for c: LAPACK ``dptsv`` (default, fast)
        or the step-by-step :func:`thomas`.

    Attributes
    ----------
    x, y : ndarray
        The nodes and values (read-only copies).
    coefficients : ndarray, shape (n, 4) or (n, 4, k)
        Row i holds a_i, b_i, c_i, d_i of
        :math:`S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3`.

    Notes
    -----
    Two nodes (n = 1) give the straight line through them. Outside [a, b] the spline
    is continued by its tangent lines at a and b (lecture property 4), so the second
    and third derivatives are 0 there. The derivation is
    :mod:`lecture_splines.symbolic.natural`; validation, the coefficient table, the
    interval search and the evaluation are the shared
    :class:`~lecture_splines._piecewise_cubic.PiecewiseCubic` (this class supplies
    :func:`natural_c` and :func:`tangent_lines`).

    Examples
    --------
    >>> s = NaturalCubicSpline([0, 1, 2], [0, 1, 0])
    >>> s.coefficients
    array([[ 0. ,  1.5,  0. , -0.5],
           [ 1. ,  0. , -1.5,  0.5]])
    >>> s([0.5, 1.5, 3.0])
    array([ 0.6875,  0.6875, -1.5   ])
    >>> s(3.0, nu=2)
    array(0.)
    """

    def __init__(self, x, y, solver="lapack"):
        self._solver = check_choice(solver, "solver", ("lapack", "thomas"))
        super().__init__(x, y)

    # -- the PiecewiseCubic hooks -------------------------------------------------------

    def _solve_second_derivatives(self, h, delta, y):
        return natural_c(h, delta, self._solver)

    def _continuation(self, first, last, h_last):
        return tangent_lines(first, last, h_last)


def _per_row(values, m):
    """A row quantity as shape (m,), whether generated as scalar, (m,) or (m, 1)."""
    if type(values) is np.ndarray and values.shape == (m,) and values.dtype == float:
        return values  # (the common case, without broadcast_to's overhead)
    values = np.asarray(values, dtype=float)
    return np.broadcast_to(values.reshape(values.shape[:1] or (1,)), (m,))
