"""B-spline curves and global B-spline interpolation.

Lecture: "Krzywe B-spline jako krzywe interpolacyjne" (the Wolfram Demonstration
GlobalBSplineCurveInterpolation); Piegl & Tiller, *The NURBS Book*, 2nd ed.,
chapters 2 and 9 (section 9.2.1, algorithm A9.1).

A degree-p B-spline curve with control points P_0..P_n and knots
U = {U_0 <= ... <= U_m}, m = n + p + 1, is (eq. 3.1)

    C(u) = sum_i N_{i,p}(u) P_i,        U_p <= u <= U_{m-p},

with the basis functions of the Cox-de Boor recursion (eq. 2.5). Interpolating data
points Q_0..Q_n means choosing parameters u_k (eqs. 9.3, 9.5, 9.6), knots by
averaging (eq. 9.8) and solving the banded collocation system N P = Q (section 9.2.1),
N[k, i] = N_{i,p}(u_k).

Two evaluation paths, tested equal:

- the teaching path: :func:`find_span` (A2.1), :func:`basis_funs` (A2.2) and
  :func:`de_boor` (the triangular scheme), each also vectorized over u;
- the fast path used by :meth:`BSplineCurve.curve`: the curve as a table of
  power-basis coefficients per nonzero knot span, built by running the A2.2
  recursion on polynomials (:func:`span_basis_table`), evaluated by Horner's rule.

The SymPy derivation of the basis functions (Cox-de Boor as Piecewise polynomials)
is :mod:`lecture_splines.symbolic.bspline`; ``tests/test_symbolic_bspline.py`` holds
the numeric tables equal to it.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse
from scipy.linalg import get_lapack_funcs

from ._ppoly import bucket_table, horner_rows, locate, power_major
from ._validate import (
    as_points,
    as_real_array,
    check_choice,
    check_finite,
    check_int,
    check_non_decreasing,
    chord_lengths,
)

__all__ = [
    "BSplineCurve",
    "BSplineInterpolant",
    "PARAMETERIZATIONS",
    "averaged_knots",
    "basis_funs",
    "basis_funs_array",
    "collocation_matrix",
    "de_boor",
    "find_span",
    "find_span_array",
    "interpolate_bspline",
    "parameters",
    "span_basis_table",
]

PARAMETERIZATIONS = ("uniform", "chord", "centripetal")

# LAPACK's banded solver, looked up once: scipy.linalg.solve_banded re-validates and
# re-dispatches on every call, which costs more than the whole solve at n ~ 100.
_gbsv = get_lapack_funcs("gbsv", dtype=np.float64)

try:  # the compiled one-pass collocation solve (setup.py; optional: without it, gbsv)
    from . import _sorted_eval as _native
except ImportError:  # pragma: no cover (no C compiler at install time)
    _native = None
if not hasattr(_native, "collocation_solve"):  # (a build older than the source: make venv rebuilds it)
    _native = None


# --------------------------------------------------------------------------- checks
def _check_degree(degree) -> int:
    return check_int(degree, "degree", minimum=1)


_F64 = np.dtype(np.float64)
_all = np.logical_and.reduce


def _points(points, min_count: int) -> np.ndarray:
    """``as_points(points, "points", min_count)``, with a shortcut for the common case.

    A finite float64 ndarray of the right shape is what as_points would return (the
    array itself), accepted here after one isfinite pass, without as_points' dtype
    checks; anything else goes through as_points (its messages).
    """
    if (
        type(points) is np.ndarray
        and points.dtype == _F64
        and points.ndim == 2
        and points.shape[0] >= min_count
        and points.shape[1] >= 1
        and _all(np.isfinite(points), axis=None)
    ):
        return points
    return as_points(points, "points", min_count=min_count)


def _check_knots(knots, n_ctrl: int | None, degree: int) -> np.ndarray:
    """Knots as a finite, non-decreasing float array of the right length."""
    U = as_real_array(knots, "knots")
    if U.ndim != 1:
        raise ValueError(f"knots must be 1-D, got shape {U.shape}")
    check_finite(U, "knots")
    check_non_decreasing(U, "knots")
    if n_ctrl is not None and U.size != n_ctrl + degree + 1:
        raise ValueError(
            f"knots must have len(control_points) + degree + 1 = {n_ctrl + degree + 1} "
            f"entries, got {U.size}"
        )
    if U.size < 2 * degree + 2:
        raise ValueError(
            f"knots must have at least 2 * (degree + 1) = {2 * degree + 2} entries, "
            f"got {U.size}"
        )
    n_ctrl = U.size - degree - 1
    if not U[degree] < U[n_ctrl]:
        raise ValueError(
            f"knots must give a nonempty range [U_p, U_(m-p)]; "
            f"knots[{degree}] = knots[{n_ctrl}] = {U[degree]}"
        )
    return U


def _check_params(params, name: str = "params") -> np.ndarray:
    u = as_real_array(params, name)
    if u.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {u.shape}")
    check_finite(u, name)
    return u


def _check_in_range(u: np.ndarray, a: float, b: float, name: str = "u") -> None:
    if u.size and not (u.min() >= a and u.max() <= b):
        k = int(np.flatnonzero((u < a) | (u > b))[0])
        raise ValueError(
            f"{name} must lie in the knot range [U_p, U_(m-p)] = [{a:g}, {b:g}]; "
            f"got {name}[{k}] = {u.flat[k]}"
        )


# ------------------------------------------------------------------- 9.2.1 set-up
def parameters(points, parameterization: str = "chord") -> np.ndarray:
    """Parameters u_0..u_n of the data points (The NURBS Book, section 9.2.1).

    Parameters
    ----------
    points : array_like, shape (n + 1, d)
        Data points Q_0..Q_n.
    parameterization : {"uniform", "chord", "centripetal"}
        ``"uniform"``: equally spaced, u_k = k / n (eq. 9.3).
        ``"chord"``: chord length, u_k - u_{k-1} = |Q_k - Q_{k-1}| / d (eq. 9.5).
        ``"centripetal"``: u_k - u_{k-1} = sqrt|Q_k - Q_{k-1}| / d (eq. 9.6).

    Returns
    -------
    u : ndarray, shape (n + 1,)
        Non-decreasing, u_0 = 0 and u_n = 1 exactly.

    Raises
    ------
    ValueError
        Two consecutive equal points under ``"chord"`` or ``"centripetal"`` (the
        total length would not determine distinct parameters; geomdl divides by
        zero here), fewer than two points, NaN/inf, unknown parameterization.

    Examples
    --------
    The NURBS Book, Example 9.1 (chord length gives 0, 5/17, 9/17, 14/17, 1):

    >>> Q = [(0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3)]
    >>> parameters(Q) * 17
    array([ 0.,  5.,  9., 14., 17.])
    """
    Q = _points(points, min_count=2)
    check_choice(parameterization, "parameterization", PARAMETERIZATIONS)
    return _parameters(Q, parameterization)


def _parameters(Q, parameterization):
    n = Q.shape[0] - 1
    if parameterization == "uniform":
        return np.arange(n + 1) / n
    d = chord_lengths(Q)[0]  # up to a common power of two: only ratios matter
    if parameterization == "centripetal":
        np.sqrt(d, out=d)
    u = np.empty(n + 1)
    u[0] = 0.0
    np.add.accumulate(d, out=u[1:])  # = cumsum, without its Python wrapper
    u_total = u[-1]
    if u_total > 0:
        u /= u_total
        u[-1] = 1.0
    # else all points are equal (u stays 0): the check below names the first repeat
    # Strictly increasing parameters are what the banded solve relies on; a zero step
    # is a repeated point, or two points so close that their parameters coincide
    # (the step vanishes relative to the whole length).
    if np.count_nonzero(u[1:] > u[:-1]) != n:
        k = int(np.flatnonzero(~(u[1:] > u[:-1]))[0]) + 1
        if (Q[k] == Q[k - 1]).all():
            raise ValueError(
                f"points[{k}] repeats points[{k - 1}] = {Q[k - 1].tolist()}: the "
                f"{parameterization} parameterization needs consecutive points to differ "
                f"(remove the repeat or use parameterization='uniform')"
            )
        raise ValueError(
            f"points[{k}] = {Q[k].tolist()} is too close to points[{k - 1}] = "
            f"{Q[k - 1].tolist()} for the {parameterization} parameterization: their "
            f"parameter step vanishes relative to the whole ({d[k - 1] / u_total:.3g} of "
            f"it); remove one of them or use parameterization='uniform'"
        )
    return u


def averaged_knots(params, degree: int) -> np.ndarray:
    """Knot vector by averaging (The NURBS Book, eq. 9.8).

    U = {a, ..., a, u_{p+1}, ..., u_{m-p-1}, b, ..., b} with a = u_0, b = u_n each
    of multiplicity p + 1 and the interior knots

        U_{j+p} = (1/p) sum_{i=j}^{j+p-1} u_i,      j = 1, ..., n - p.

    Parameters
    ----------
    params : array_like, shape (n + 1,)
        Parameters of the data points, non-decreasing (from :func:`parameters`,
        so a = 0 and b = 1).
    degree : int
        p >= 1, with n >= p.

    Returns
    -------
    U : ndarray, shape (n + p + 2,)

    Examples
    --------
    >>> u = parameters([(0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3)])
    >>> np.round(averaged_knots(u, 3) * 51, 12)    # 28/51 inside, Example 9.1
    array([ 0.,  0.,  0.,  0., 28., 51., 51., 51., 51.])
    """
    p = _check_degree(degree)
    u = _check_params(params)
    n = u.size - 1
    if n < p:
        raise ValueError(
            f"params must have at least degree + 1 = {p + 1} entries, got {u.size}"
        )
    check_non_decreasing(u, "params")
    return _averaged_knots(u, p)


def _averaged_knots(u, p):
    n = u.size - 1
    U = np.empty(n + p + 2)
    U[: p + 1] = u[0]
    U[n + 1 :] = u[-1]
    interior = U[p + 1 : n + 1]
    # p shifted slices: a fixed summation order, no cumsum drift
    if p == 1:
        interior[:] = u[1:n]
        return U
    np.add(u[1 : n - p + 1], u[2 : n - p + 2], out=interior)
    for i in range(2, p):
        interior += u[1 + i : n - p + 1 + i]
    interior /= p
    return U


# ------------------------------------------------------------- A2.1 and A2.2
def find_span(n: int, p: int, u: float, U) -> int:
    """Knot span index (The NURBS Book, algorithm A2.1), one parameter.

    Returns the i with U_i <= u < U_{i+1}, p <= i <= n; at the right end
    u = U_{n+1} it returns n (the last nonempty span), as A2.1 does.

    Parameters
    ----------
    n : int
        Index of the last control point (n + 1 control points).
    p : int
        Degree.
    u : float
        Parameter in [U_p, U_{n+1}].
    U : array_like
        Knot vector, length n + p + 2.

    Examples
    --------
    >>> U = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]   # The NURBS Book, Ex. 2.3
    >>> find_span(7, 2, 2.5, U)
    4
    >>> find_span(7, 2, 5.0, U)
    7
    """
    if not U[p] <= u <= U[n + 1]:
        raise ValueError(f"u must lie in [U_p, U_(n+1)] = [{U[p]}, {U[n + 1]}], got {u}")
    if u == U[n + 1]:
        return n
    low, high = p, n + 1
    mid = (low + high) // 2
    while u < U[mid] or u >= U[mid + 1]:
        if u < U[mid]:
            high = mid
        else:
            low = mid
        mid = (low + high) // 2
    return mid


def find_span_array(n: int, p: int, u, U) -> np.ndarray:
    """:func:`find_span` for an array of parameters (binary search by numpy).

    ``np.searchsorted(U, u, "right") - 1`` is the last i with U_i <= u; clipping it
    to [p, n] handles both ends exactly as A2.1 does.

    Examples
    --------
    >>> U = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]
    >>> find_span_array(7, 2, [0.0, 2.5, 4.0, 5.0], U)
    array([2, 4, 7, 7])
    """
    U = np.asarray(U, dtype=float)
    spans = np.searchsorted(U, np.asarray(u, dtype=float), side="right") - 1
    return np.clip(spans, p, n)


def basis_funs(span: int, u: float, p: int, U) -> np.ndarray:
    """The p + 1 nonzero basis functions at u (The NURBS Book, algorithm A2.2).

    Returns N_{span-p,p}(u), ..., N_{span,p}(u), by the triangular form of the
    Cox-de Boor recursion (eq. 2.5) that never divides by zero.

    Examples
    --------
    >>> U = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]   # Ex. 2.3: N_{2..4,2}(5/2)
    >>> basis_funs(4, 2.5, 2, U)
    array([0.125, 0.75 , 0.125])
    """
    N = np.zeros(p + 1)
    left = np.zeros(p + 1)
    right = np.zeros(p + 1)
    N[0] = 1.0
    for j in range(1, p + 1):
        left[j] = u - U[span + 1 - j]
        right[j] = U[span + j] - u
        saved = 0.0
        for r in range(j):
            temp = N[r] / (right[r + 1] + left[j - r])
            N[r] = saved + right[r + 1] * temp
            saved = left[j - r] * temp
        N[j] = saved
    return N


def basis_funs_array(spans, u, p: int, U) -> np.ndarray:
    """:func:`basis_funs` (A2.2) for arrays of spans and parameters.

    Returns shape (len(u), p + 1): row k holds N_{spans[k]-p..spans[k], p}(u[k]).

    Examples
    --------
    >>> U = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]
    >>> basis_funs_array([4, 7], [2.5, 5.0], 2, U)
    array([[0.125, 0.75 , 0.125],
           [0.   , 0.   , 1.   ]])
    """
    U = np.asarray(U, dtype=float)
    spans = np.asarray(spans)
    u = np.asarray(u, dtype=float)
    return _basis_rows(spans.ravel(), u.ravel(), p, U).reshape(u.shape + (p + 1,))


def _basis_rows(spans, u, p, U):
    """A2.2 over 1-D arrays; returns (len(u), p + 1).

    The inner loop of A2.2 (over r) is done as whole-array operations on the rows
    r = 0..j-1 at once: the same arithmetic (bit for bit) in far fewer numpy calls,
    which is what counts for the ~100-point problems of a lecture.
    """
    return _basis_table(spans, u, p, U).T


_OFFSETS: dict[int, np.ndarray] = {}


def _basis_offsets(p):
    # q + 1 - p for q = 0..2p-1, as a column: one broadcast add gives every knot index
    if p not in _OFFSETS:
        _OFFSETS[p] = np.arange(1 - p, p + 1)[:, None]
    return _OFFSETS[p]


def _basis_table(spans, u, p, U):
    """A2.2 over 1-D arrays, rows first: N[r, k] = N_{spans[k]-p+r, p}(u[k])."""
    # K[q] = U[span - p + 1 + q], q = 0..2p-1; then in place
    # K[p - j] = left_j = u - U[span + 1 - j] and K[p - 1 + j] = right_j = U[span + j] - u,
    # so that step j reads both as forward slices: left_{j-r} = K[p - j + r] and
    # right_{r+1} = K[p + r], r = 0..j-1.
    m = u.size
    if m * p <= 4096:  # small: one 2-D take (fewest calls)
        K = U.take(spans + _basis_offsets(p))
    else:  # large: row by row, no 2-D index array (the 2-D take was 3x slower here)
        K = np.empty((2 * p, m))
        first = spans - (p - 1)
        for q in range(2 * p):
            U[q:].take(first, out=K[q])
    np.subtract(u, K[:p], out=K[:p])
    np.subtract(K[p:], u, out=K[p:])
    N = np.zeros((p + 1, m))
    # Work rows reused by every step: at n ~ 1e4 fresh temporaries are fresh pages.
    work = np.empty((2, p, m))
    # j = 1 (N[0] = 1 before it): temp = 1 / (right_1 + left_1)
    temp, saved = work[0, 0], work[1, 0]
    np.add(K[p], K[p - 1], out=temp)
    np.divide(1.0, temp, out=temp)
    np.multiply(K[p], temp, out=N[0])
    np.multiply(K[p - 1], temp, out=saved)
    N[1] += saved
    for j in range(2, p + 1):
        R, L = K[p : p + j], K[p - j : p]
        temp, saved = work[0, :j], work[1, :j]
        np.add(R, L, out=temp)
        np.divide(N[:j], temp, out=temp)
        np.multiply(L, temp, out=saved)
        np.multiply(R, temp, out=N[:j])
        N[1 : j + 1] += saved
    return N


def de_boor(u, knots, control_points, degree: int, nu: int = 0) -> np.ndarray:
    """C^(nu)(u) by de Boor's algorithm (teaching path; vectorized over u).

    Derivatives use the derivative curve of degree p - 1 with control points
    p (P_{i+1} - P_i) / (U_{i+p+1} - U_{i+1}) (The NURBS Book, eq. 3.7), applied
    ``nu`` times; nu > p gives zeros.

    Examples
    --------
    >>> de_boor([0.5], [0, 0, 1, 1], [(0, 0), (2, 4)], 1)
    array([[1., 2.]])
    """
    U = np.asarray(knots, dtype=float)
    P = np.asarray(control_points, dtype=float)
    p = int(degree)
    u = np.asarray(u, dtype=float)
    shape = u.shape
    u = u.ravel()
    if nu > p:
        return np.zeros(shape + P.shape[1:])
    for _ in range(nu):
        denom = U[p + 1 : p + P.shape[0]] - U[1 : P.shape[0]]
        safe = np.where(denom > 0, denom, 1.0)[:, None]
        P = np.where(denom[:, None] > 0, p * np.diff(P, axis=0) / safe, 0.0)
        U = U[1:-1]
        p -= 1
    n = P.shape[0] - 1
    spans = find_span_array(n, p, u, U)
    d = P[spans[:, None] - p + np.arange(p + 1)]  # (m, p+1, dim)
    for r in range(1, p + 1):
        for j in range(p, r - 1, -1):
            i = spans - p + j
            lo, hi = U[i], U[i + p + 1 - r]
            alpha = ((u - lo) / np.where(hi > lo, hi - lo, 1.0))[:, None]
            d[:, j] = (1.0 - alpha) * d[:, j - 1] + alpha * d[:, j]
    return d[:, p].reshape(shape + P.shape[1:])


# -------------------------------------------------------- per-span power basis
def span_basis_table(knots, degree: int, normalized: bool = False):
    """Power-basis coefficients of the basis functions on every nonzero span.

    On a span [U_i, U_{i+1}) the nonzero functions N_{i-p,p}..N_{i,p} are
    polynomials in the local variable s = u - U_i. Running A2.2 with polynomials
    instead of numbers (every factor ``u - U_j`` becomes ``s + (U_i - U_j)``, every
    denominator is a constant) gives their coefficients, for all spans at once.

    With ``normalized=True`` the local variable is t = (u - U_i) / (U_{i+1} - U_i)
    in [0, 1] instead: the same recursion with every knot difference divided by the
    span's length (the factors h cancel in A2.2's quotients), so the coefficients
    are of order one for knots of any magnitude (in s they grow like h^-k and
    overflow for tiny spans).

    Returns
    -------
    breaks : ndarray, shape (pieces + 1,)
        Distinct knots in [U_p, U_{m-p}].
    spans : ndarray of int, shape (pieces,)
        The span index i of each piece.
    table : ndarray, shape (pieces, p + 1, p + 1)
        ``table[j, r, k]``: coefficient of s**k in N_{spans[j]-p+r, p}.

    Examples
    --------
    >>> breaks, spans, T = span_basis_table([0, 0, 1, 1], 1)
    >>> T[0]            # N_{0,1} = 1 - s, N_{1,1} = s
    array([[ 1., -1.],
           [ 0.,  1.]])
    """
    U = np.asarray(knots, dtype=float)
    p = int(degree)
    n_ctrl = U.size - p - 1
    breaks = np.unique(U[p : n_ctrl + 1])
    spans = np.searchsorted(U, breaks[:-1], side="right") - 1
    Ui = U[spans][:, None]
    a = [None] + [Ui - U[spans + 1 - j][:, None] for j in range(1, p + 1)]  # left = s + a
    b = [None] + [U[spans + j][:, None] - Ui for j in range(1, p + 1)]  # right = b - s
    if normalized:  # left = h (t + a / h), right = h (b / h - t)
        h = np.diff(breaks)[:, None]
        a = [None] + [x / h for x in a[1:]]
        b = [None] + [x / h for x in b[1:]]
    N = np.zeros((p + 1, spans.size, p + 1))
    N[0, :, 0] = 1.0

    def times_s(c):  # multiply a polynomial (ascending coefficients) by s
        out = np.zeros_like(c)
        out[:, 1:] = c[:, :-1]
        return out

    for j in range(1, p + 1):
        saved = 0.0
        for r in range(j):
            temp = N[r] / (b[r + 1] + a[j - r])
            ts = times_s(temp)
            N[r] = saved + b[r + 1] * temp - ts
            saved = a[j - r] * temp + ts
        N[j] = saved
    return breaks, spans, np.moveaxis(N, 0, 1)


# ------------------------------------------------------------------- the curve
# From this many parameters on, :meth:`BSplineCurve.curve` finds their spans by the
# bucket search (_ppoly.locate; its table is built once per curve) rather than by
# np.searchsorted, whose fewer calls win for small arrays.
_BUCKET_SEARCH_FROM = 4096


class BSplineCurve:
    """A B-spline curve C(u) = sum_i N_{i,p}(u) P_i (The NURBS Book, eq. 3.1).

    Parameters
    ----------
    knots : array_like, shape (n + p + 2,)
        Non-decreasing, finite knot vector U.
    control_points : array_like, shape (n + 1, d)
        Control points P_0..P_n.
    degree : int
        p >= 1.

    Attributes
    ----------
    knots, control_points, degree
        As given (read-only arrays).
    domain : tuple of float
        (U_p, U_{m-p}), the range where the curve is defined.
    breaks, local_coefficients
        The fast-path table: distinct knots in the domain and
        ``local_coefficients[j, k, :]``, the coefficient of t**k on piece j, in the
        span's own variable t = (u - breaks[j]) / (breaks[j + 1] - breaks[j])
        (built on first evaluation, from ``span_basis_table(..., normalized=True)``).
    coefficients
        The same pieces in powers of u - breaks[j]: ``local_coefficients[j, k]``
        divided by the span length to the k-th power (for display; with spans
        below ~1e-100 these overflow, while evaluation, which uses the local table,
        does not).

    Notes
    -----
    :meth:`curve` evaluates the per-span power-basis table in the normalized local
    variable t by Horner's rule, so it gives the same values for knots of any
    magnitude (knots in [0, 1] or the same knots times 1e105 or 1e-103); the
    teaching path :func:`de_boor` gives the same numbers (tested). Derivatives of
    order nu > p are identically zero and returned as zeros.

    Examples
    --------
    >>> c = BSplineCurve([0, 0, 0, 1, 1, 1], [(0, 0), (1, 2), (2, 0)], 2)
    >>> c.curve([0.0, 0.5, 1.0])
    array([[0., 0.],
           [1., 1.],
           [2., 0.]])
    >>> c.curve(0.5, nu=1)
    array([2., 0.])
    """

    def __init__(self, knots, control_points, degree):
        p = _check_degree(degree)
        P = as_points(control_points, "control_points", min_count=p + 1)
        U = _check_knots(knots, P.shape[0], p)
        self._set(U, P, p)

    def _set(self, U, P, p, basis=None, copy=True):
        self.knots = np.array(U, dtype=float) if copy else U
        self.control_points = np.array(P, dtype=float) if copy else P
        self.knots.setflags(write=False)
        self.control_points.setflags(write=False)
        self.degree = p
        self.domain = (float(U[p]), float(U[U.size - p - 1]))
        self._basis = basis  # (breaks, spans, table in t, span lengths), depends on the knots only
        self._coef = None
        self._dcoef = {}
        self._buckets = None

    @classmethod
    def _trusted(cls, U, P, p, basis=None, **extra):
        """Build without re-validating (inputs produced by this module)."""
        self = cls.__new__(cls)
        self._set(U, P, p, basis, copy=False)
        self.__dict__.update(extra)
        return self

    def with_control_points(self, control_points) -> "BSplineCurve":
        """The same knots and degree with new control points (reuses the basis table).

        Examples
        --------
        >>> c = BSplineCurve([0, 0, 1, 1], [(0, 0), (1, 1)], 1)
        >>> c.with_control_points([(0, 0), (2, 2)]).curve(0.5)
        array([1., 1.])
        """
        P = as_points(control_points, "control_points", min_count=self.degree + 1)
        if P.shape[0] != self.control_points.shape[0]:
            raise ValueError(
                f"control_points must have {self.control_points.shape[0]} rows, "
                f"got {P.shape[0]}"
            )
        new = BSplineCurve._trusted(self.knots, P.copy(), self.degree, self._basis)
        new._buckets = self._buckets  # (depends on the knots only)
        return new

    # The table is built on first use: interpolation and PIA iterations that only
    # need control points do not pay for it.
    def _table(self):
        if self._basis is None:
            breaks, spans, T = span_basis_table(self.knots, self.degree, normalized=True)
            self._basis = breaks, spans, T, np.diff(breaks)
        return self._basis

    @property
    def breaks(self) -> np.ndarray:
        return self._table()[0]

    @property
    def local_coefficients(self) -> np.ndarray:
        if self._coef is None:
            breaks, spans, T, _ = self._table()
            idx = spans[:, None] - self.degree + np.arange(self.degree + 1)
            # sum over r of T[j, r, k] * P[idx[j, r], :]
            self._coef = np.einsum("jrk,jrd->jkd", T, self.control_points[idx])
        return self._coef

    @property
    def coefficients(self) -> np.ndarray:
        local = self.local_coefficients
        h = self._table()[3][:, None, None]
        out = local.copy()
        with np.errstate(over="ignore", under="ignore"):
            for k in range(2, out.shape[1] + 1):  # power k - 1 ... p: divide by h again
                out[:, k - 1 :] /= h
        return out

    def curve(self, u, nu: int = 0) -> np.ndarray:
        """C^(nu)(u), shape u.shape + (d,).

        Parameters
        ----------
        u : array_like
            Parameters in the domain [U_p, U_{m-p}].
        nu : int
            Derivative order >= 0; nu > degree gives zeros.

        Examples
        --------
        >>> c = BSplineCurve([0, 0, 1, 1], [(0, 0), (2, 4)], 1)
        >>> c.curve([[0.25, 0.5]]).shape
        (1, 2, 2)
        """
        nu = check_int(nu, "nu", minimum=0)
        u = as_real_array(u, "u")
        a, b = self.domain
        # (u.min() >= a and u.max() <= b mean finite u: both propagate a NaN)
        if u.size and not (u.min() >= a and u.max() <= b):
            check_finite(u, "u")
            _check_in_range(u, a, b)
        d = self.control_points.shape[1]
        if nu > self.degree:
            return np.zeros(u.shape + (d,))
        breaks, _, _, h = self._table()
        if nu not in self._dcoef:
            self._dcoef[nu] = _evaluation_table(self.local_coefficients, h, nu)
        table, in_s = self._dcoef[nu]
        flat = u.ravel()
        if flat.size < _BUCKET_SEARCH_FROM:
            piece = np.searchsorted(breaks[1:-1], flat, side="right")
        else:  # the bucket search: O(1) per point, the same pieces bit for bit
            if self._buckets is None:
                self._buckets = bucket_table(breaks[1:-1], a, b)
            piece = locate(self._buckets, breaks[1:-1], flat)
        t = flat - breaks.take(piece)
        if not in_s:
            t /= h.take(piece)
        out = horner_rows(table, piece, t)
        return out.reshape(u.shape + (d,))

    __call__ = curve

    def __repr__(self) -> str:
        knots = np.array2string(self.knots, precision=4, threshold=12, separator=", ")
        n, d = self.control_points.shape
        return (
            f"{type(self).__name__}(degree={self.degree}, control_points={n}x{d}, "
            f"knots={knots})"
        )


def _evaluation_table(local, h, nu):
    """(table, in_s): the power-major table of C^(nu) per span, and its variable.

    d/du = (1/h) d/dt on each span, applied nu times (never h**nu: it overflows).
    When dividing the coefficient of t^k by h^k keeps every entry a normal float
    (knots of ordinary size), the table is returned in s = u - U_i, which saves a
    division per point; otherwise (spans ~1e-100 or ~1e100) in t = s / h, where
    the coefficients are of the size of the control points whatever the knots.
    Both come from the same normalized coefficients, so they agree to rounding.
    """
    table = power_major(local, nu)
    wide = h.reshape((-1,) + (1,) * (table.ndim - 2))
    with np.errstate(over="ignore", under="ignore"):
        for _ in range(nu):
            table /= wide
        in_s = table.copy()
        for k in range(1, in_s.shape[0]):
            in_s[k:] /= wide
        nonzero = table != 0
        ok = np.isfinite(in_s).all() and bool(
            (np.abs(in_s[nonzero]) >= np.finfo(float).tiny).all()
        )
    return (in_s, True) if ok else (table, False)


class BSplineInterpolant(BSplineCurve):
    """A :class:`BSplineCurve` through data points, from :func:`interpolate_bspline`.

    Extra attributes: ``params`` (the u_k), ``points`` (the data points Q_k) and
    ``parameterization``.
    """


# ------------------------------------------------------------ collocation, A9.1
def _bands(spans, B, p):
    """Lower and upper bandwidth of the collocation matrix (structural nonzeros)."""
    m = spans.size
    offset = spans[:, None] - p + np.arange(p + 1) - np.arange(m)[:, None]  # j - k
    nz = B != 0
    return int(max(0, -offset[nz].min())), int(max(0, offset[nz].max()))


def _collocation(params, knots, degree):
    p = _check_degree(degree)
    u = _check_params(params)
    U = _check_knots(knots, None, p)
    n_ctrl = U.size - p - 1
    _check_in_range(u, U[p], U[n_ctrl], "params")
    spans = find_span_array(n_ctrl - 1, p, u, U)
    return u, U, p, n_ctrl, spans, basis_funs_array(spans, u, p, U)


def collocation_matrix(params, knots, degree: int, format: str = "banded"):
    """The collocation matrix N[k, i] = N_{i,p}(u_k) (The NURBS Book, section 9.2.1).

    Rows are data points (parameters u_k), columns control points.

    Parameters
    ----------
    params : array_like, shape (m,)
        Parameters in [U_p, U_{m-p}].
    knots : array_like
        Knot vector U.
    degree : int
        p >= 1.
    format : {"banded", "csr", "dense"}
        ``"dense"``: an ndarray (m, n + 1). ``"csr"``: a scipy.sparse.csr_array.
        ``"banded"`` (square systems only): a pair ``((l, u), ab)`` ready for
        ``scipy.linalg.solve_banded((l, u), ab, Q)``; ``ab[u + k - i, i] = N[k, i]``,
        l and u the lower and upper bandwidths of the nonzero entries.

    Examples
    --------
    >>> u = parameters([(0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3)])
    >>> U = averaged_knots(u, 3)
    >>> (l, up), ab = collocation_matrix(u, U, 3)
    >>> l, up, ab.shape
    (2, 2, (5, 5))
    >>> from scipy.linalg import solve_banded
    >>> P = solve_banded((l, up), ab, [(0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3)])
    """
    check_choice(format, "format", ("banded", "csr", "dense"))
    u, U, p, n_ctrl, spans, B = _collocation(params, knots, degree)
    m = u.size
    cols = spans[:, None] - p + np.arange(p + 1)
    if format == "dense":
        N = np.zeros((m, n_ctrl))
        np.put_along_axis(N, cols, B, axis=1)
        return N
    if format == "csr":
        N = scipy.sparse.csr_array(
            (B.ravel(), cols.ravel(), np.arange(0, m * (p + 1) + 1, p + 1)),
            shape=(m, n_ctrl),
        )
        N.eliminate_zeros()
        return N
    if m != n_ctrl:
        raise ValueError(
            f"format='banded' needs a square matrix (len(params) = len(knots) - degree "
            f"- 1 = {n_ctrl}), got len(params) = {m}"
        )
    lo, up = _bands(spans, B, p)
    return (lo, up), _banded_storage(spans, B, p, lo, up, extra=0)


def _banded_storage(spans, B, p, lo, up, extra):
    """LAPACK band storage ab[extra + up + k - i, i] = N[k, i] (extra rows for gbsv)."""
    m = spans.size
    ab = np.zeros((extra + lo + up + 1, m))
    k = np.repeat(np.arange(m), p + 1)
    i = (spans[:, None] - p + np.arange(p + 1)).ravel()
    row = extra + up + k - i
    keep = (row >= extra) & (row < ab.shape[0])  # only zeros fall outside the band
    ab[row[keep], i[keep]] = B.ravel()[keep]
    return ab


def interpolate_bspline(points, degree: int = 3, parameterization: str = "chord"):
    """Global B-spline curve interpolation (The NURBS Book, section 9.2.1, A9.1).

    1. parameters u_k (eq. 9.3, 9.5 or 9.6: :func:`parameters`);
    2. knots by averaging (eq. 9.8: :func:`averaged_knots`);
    3. the collocation system N P = Q (section 9.2.1), banded with bandwidth < p, solved
       by LAPACK's banded LU (gbsv): O(n p^2), never a dense O(n^3) solve.

    Parameters
    ----------
    points : array_like, shape (n + 1, d)
        Data points Q_0..Q_n, n + 1 > degree.
    degree : int
        p >= 1.
    parameterization : {"uniform", "chord", "centripetal"}

    Returns
    -------
    BSplineInterpolant
        A :class:`BSplineCurve` with C(u_k) = Q_k and the extra attributes
        ``params``, ``points``, ``parameterization``.

    Examples
    --------
    The NURBS Book, Example 9.1:

    >>> Q = [(0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3)]
    >>> c = interpolate_bspline(Q, degree=3)
    >>> bool(np.allclose(c.curve(c.params), Q))
    True
    >>> round(float(c.knots[4]) * 51, 12)
    28.0
    """
    p = degree if type(degree) is int and degree >= 1 else _check_degree(degree)
    Q = _points(points, min_count=1)
    if Q.shape[0] <= p:
        raise ValueError(
            f"points must have more than degree = {p} rows (at least {p + 1}), "
            f"got {Q.shape[0]}"
        )
    check_choice(parameterization, "parameterization", PARAMETERIZATIONS)
    u = _parameters(Q, parameterization)
    U = _averaged_knots(u, p)
    Q = Q.copy()  # the result keeps its own data points (never the caller's array)
    P = Q.copy() if p == 1 else _solve_collocation(u, U, p, Q)
    Q.flags.writeable = False
    return BSplineInterpolant._trusted(
        U, P, p, params=u, points=Q, parameterization=parameterization
    )


_NATIVE_MAX_DEGREE = 64  # (the C routine's fixed work rows)


def _solve_collocation(u, U, p, Q):
    """Control points of the square system N P = Q, p >= 2 (C-contiguous Q).

    By the compiled ``_sorted_eval.collocation_solve`` when it is built: the basis
    functions of every row (A2.2, the same numbers as :func:`_basis_table`) and
    Gaussian elimination without pivoting in one pass, which is safe for the totally
    positive collocation matrix (de Boor and Pinkus 1977; see the C source). It
    gives up on a pivot that is not positive (not expected), and then, as without
    the build, :func:`_solve_collocation_lapack` solves by LAPACK's gbsv with partial
    pivoting. ``tests/test_bspline.py`` holds the two equal.
    """
    if _native is not None and p <= _NATIVE_MAX_DEGREE:
        P = np.empty_like(Q)
        if _native.collocation_solve(u, U, Q, P, p) == 0:
            return P
    return _solve_collocation_lapack(u, U, p, Q)


def _solve_collocation_lapack(u, U, p, Q):
    """Control points of the square system N P = Q for averaged knots, p >= 2.

    With strictly increasing u and knots (9.8), U_{k+1} <= u_k < U_{k+p} for the
    interior rows, so their span is k+1 .. k+p-1 and N has bandwidth p - 1 on both
    sides; rows 0 and n are unit rows (C(0) = P_0, C(1) = P_n). The span is found by
    counting knots, not by a search.
    """
    n = u.size - 1
    ui = u[1:n]
    spans = np.arange(2, n + 1)  # k + 1 for the interior rows k = 1..n-1
    for j in range(2, p):
        spans += U[1 + j : n + j] <= ui  # U[k + j] <= u_k
    B = _basis_table(spans, ui, p, U)  # B[r, k - 1] = N[k, spans - p + r]
    lo = up = p - 1
    L = 2 * lo + up + 1  # gbsv wants lo extra rows for the fill-in of pivoting
    flat = np.zeros(L * (n + 1))
    ab = flat.reshape(n + 1, L).T  # Fortran order: ab[row, col] is flat[col * L + row]
    # N[k, col] goes to ab[2 lo + k - col, col] (LAPACK band storage, lo extra rows),
    # i.e. flat[col (L - 1) + k + 2 lo] with col = spans - p + r
    spans *= L - 1
    spans += np.arange(2 * lo + 1 - p * (L - 1), 2 * lo + n - p * (L - 1))
    for r in range(p + 1):  # one shifted 1-D scatter per r: no 2-D index array
        flat[r * (L - 1) :][spans] = B[r]
    flat[2 * lo] = flat[n * L + 2 * lo] = 1.0
    _, _, P, info = _gbsv(lo, up, ab, Q, overwrite_ab=True, overwrite_b=False)
    if info != 0:  # averaged knots satisfy Schoenberg-Whitney: not expected
        raise ValueError(
            f"points give a singular collocation matrix (LAPACK gbsv info = {info})"
        )
    return P
