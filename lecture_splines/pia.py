r"""Progressive-iterative approximation (PIA): B-spline interpolation by iteration.

Lecture: "Krzywe B-spline jako krzywe interpolacyjne", second half: H. Lin, G. Wang,
C. Dong, "Use Iterative Non-Uniform B-Spline Curve (Surface) to Fitting Given Point
Set", Science in China 33(10), 2003, pp. 912-923 (the Wolfram Demonstration
AlgorithmForCubicNonuniformBSplineCurveInterpolation).

Instead of solving the collocation system N P = Q of :func:`.interpolate_bspline`,
Lin et al. start with the data points as control points and move every control
point by the residual of its data point:

.. math::

    P^0 = Q, \qquad
    P^{k+1}_i = P^k_i + \omega \bigl(Q_i - C^k(u_i)\bigr),
    \qquad\text{i.e.}\qquad P^{k+1} = P^k + \omega (Q - N P^k),

with the parameters u_i and the averaged knots of :func:`.interpolate_bspline`
(The NURBS Book eqs. 9.5 and 9.8), N[k, i] = N_{i,p}(u_k) the collocation matrix.
The residuals obey r^{k+1} = (I - \omega N) r^k, so the iteration converges iff
the spectral radius rho(I - omega N) < 1. The B-spline basis is totally positive
and the averaged knots satisfy the Schoenberg-Whitney condition, so N is a
nonsingular totally positive matrix: its eigenvalues are real and positive, and,
rows being nonnegative with sum 1 (partition of unity), at most ||N||_inf = 1.
Hence every omega in (0, 2) converges, omega = 1 with rate rho = 1 - lambda_min,
and the weighted PIA (Lu 2010) with omega* = 2 / (1 + lambda_min) with rate
(1 - lambda_min) / (1 + lambda_min) (:func:`pia_spectrum`). The limit is the
interpolating curve of :func:`.interpolate_bspline`.

Two paths, tested equal: :func:`pia_fit` (one sparse product per step, all points
at once) and :func:`pia_step` (the teaching version: Lin et al.'s update point by
point). Tests: ``tests/test_pia.py`` (also against a plain loop on
scipy.interpolate.BSpline); notebook ``notebooks/04_bspline_iterative_pia.ipynb``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ._validate import as_points, check_int, check_real, times_pow2
from .i18n import N_, ngettext
from .i18n import gettext as _
from .bspline import (
    BSplineCurve,
    averaged_knots,
    collocation_matrix,
    parameters,
)

try:
    # The kernels behind ``csr_array @ vector`` and ``csr_array @ (n, d) array``
    # (y += A x; Y += A X for d vectors stored point by point), called directly into
    # preallocated buffers: at n ~ 100 scipy's Python-level dispatch and allocation
    # cost more than the product itself. Private, so fall back to the public operator
    # if they move (``_csr_matvec = None`` switches the fallback on; tests do that).
    from scipy.sparse._sparsetools import csr_matvec as _csr_matvec
    from scipy.sparse._sparsetools import csr_matvecs as _csr_matvecs
except ImportError:  # pragma: no cover - depends on the scipy version
    _csr_matvec = _csr_matvecs = None

# From this many points on, _iterate stores coordinates as rows (d, n + 1): d kernel
# calls per step instead of one, but the products and the norms then run over
# contiguous rows of n + 1 numbers: measured 10-30 % faster per step from ~1e3 to
# 1e4 points; below that the saved calls count more.
_BY_ROWS_FROM = 1000

__all__ = ["PIAResult", "PIASpectrum", "pia_fit", "pia_spectrum", "pia_step"]

# The one-line report of a PIAResult: repr() (always English, for code and logs) and
# str() / the notebook display (in the course's language; the same text in English).
# TRANSLATORS: the printed summary of a PIA run (print(pia_fit(...))); PIAResult is the
# class name, tol and omega are parameter names; {n}x{d}: number of points x dimension
_REPORT = N_("PIAResult(converged={converged}, iterations={iterations}, residual={residual:.3e} "
             "(relative {relative:.3e}), tol={tol:g}, omega={omega:.6g}, degree={degree}, "
             "points={n}x{d}, history={history})")


# --------------------------------------------------------------------- results
@dataclass(repr=False, eq=False)
class PIAResult:
    """What :func:`pia_fit` returns.

    Attributes
    ----------
    curve : BSplineCurve
        The last iterate C^k (control points P^k).
    history : ndarray, shape (k + 1, n + 1, d), or None
        ``history[j]`` = P^j, ``history[0]`` the data points; None when
        ``pia_fit(..., keep_history=False)``.
    residuals : ndarray, shape (k + 1,)
        ``residuals[j]`` = max_i ||Q_i - C^j(u_i)||_2, in the units of the data.
    converged : bool
        ``relative_residuals[-1] <= tol`` (the stopping rule of :func:`pia_fit`).
    iterations : int
        Number of updates made, k.
    params, knots : ndarray
        The parameters u_i and the knot vector U (as in interpolate_bspline).
    points : ndarray, shape (n + 1, d)
        The data points Q.
    degree : int
    omega, tol : float
    size : float
        The size of the data the stop measures against: the radius about the
        centroid, max_i ||Q_i - mean(Q)||_2 (0 if all points coincide).
    relative_residuals : ndarray, shape (k + 1,)
        What the stop used: ``residuals / size`` (0 where the residual is 0).
    """

    curve: BSplineCurve
    history: np.ndarray | None
    residuals: np.ndarray
    converged: bool
    iterations: int
    params: np.ndarray
    knots: np.ndarray
    points: np.ndarray
    degree: int
    omega: float
    tol: float
    size: float = 1.0
    relative_residuals: np.ndarray | None = None

    @property
    def control_points(self) -> np.ndarray:
        """P^k, the control points of the last iterate."""
        return self.curve.control_points

    def curve_at(self, k: int) -> BSplineCurve:
        """The iterate C^k (needs the history), 0 <= k <= iterations.

        Examples
        --------
        >>> r = pia_fit([(0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5)], max_iter=3)
        >>> bool(np.allclose(r.curve_at(0).control_points, r.points))
        True
        """
        k = check_int(k, "k", minimum=0)
        if self.history is None:
            raise ValueError("curve_at needs the history; call pia_fit(keep_history=True)")
        if k > self.iterations:
            raise ValueError(f"k must be <= iterations = {self.iterations}, got {k}")
        return self.curve.with_control_points(self.history[k])

    def _report(self, translated: bool) -> str:
        n, d = self.points.shape
        if not translated:
            template, converged = _REPORT, str(self.converged)
            kept = "None" if self.history is None else f"{self.history.shape[0]} iterates"
        else:
            template = _(_REPORT)
            # TRANSLATORS: "converged=True" in the printed summary of a PIA run
            converged = _("True") if self.converged else _("False")
            if self.history is None:
                # TRANSLATORS: "history=None" in the printed summary of a PIA run (not kept)
                kept = _("None")
            else:
                kept = ngettext("{n} iterate", "{n} iterates",
                                self.history.shape[0]).format(n=self.history.shape[0])
        return template.format(
            converged=converged, iterations=self.iterations, residual=self.residuals[-1],
            relative=self.relative_residuals[-1], tol=self.tol, omega=self.omega,
            degree=self.degree, n=n, d=d, history=kept,
        )

    def __repr__(self) -> str:
        return self._report(translated=False)

    def __str__(self) -> str:
        """The report shown to a learner: :func:`print` and the notebook display, in
        the course's language (:func:`.set_language`); in English the same as repr."""
        return self._report(translated=True)

    def _repr_pretty_(self, printer, cycle) -> None:
        printer.text(str(self))


@dataclass(repr=False, eq=False)
class PIASpectrum:
    r"""Eigenvalues of the collocation matrix N and the PIA rates they give.

    Attributes
    ----------
    eigenvalues : ndarray
        Real parts of the eigenvalues of N, ascending (theory: real, in (0, 1]).
    lambda_min, lambda_max : float
        The extreme eigenvalues (lambda_max = 1: the first and last rows of N are
        unit rows because the knots are clamped).
    rho : float
        rho(I - N) = 1 - lambda_min, the rate of plain PIA (omega = 1).
    omega_opt : float
        omega* = 2 / (lambda_min + lambda_max) = 2 / (1 + lambda_min), the weight
        minimizing max |1 - omega lambda| (weighted PIA).
    rho_opt : float
        rho(I - omega* N) = (1 - lambda_min) / (1 + lambda_min).
    """

    eigenvalues: np.ndarray
    lambda_min: float
    lambda_max: float
    rho: float
    omega_opt: float
    rho_opt: float

    def rate(self, omega) -> float:
        """rho(I - omega N) = max |1 - omega lambda| for a weight omega in (0, 2)."""
        omega = _check_omega(omega)
        return float(np.max(np.abs(1.0 - omega * self.eigenvalues)))

    def __repr__(self) -> str:
        return (
            f"PIASpectrum(lambda_min={self.lambda_min:.6g}, "
            f"lambda_max={self.lambda_max:.6g}, rho={self.rho:.6g}, "
            f"omega_opt={self.omega_opt:.6g}, rho_opt={self.rho_opt:.6g}, "
            f"size={self.eigenvalues.size})"
        )


# ---------------------------------------------------------------------- checks
def _check_omega(omega) -> float:
    omega = check_real(omega, "omega")
    if not 0.0 < omega < 2.0:
        raise ValueError(
            f"omega must lie in the open interval (0, 2) (else rho(I - omega N) >= 1 "
            f"and the iteration diverges), got {omega}"
        )
    return omega


def _setup(points, degree, parameterization):
    """Validate as interpolate_bspline does; data points, u, U and the degree."""
    p = check_int(degree, "degree", minimum=1)
    Q = as_points(points, "points", min_count=1)
    if Q.shape[0] <= p:
        raise ValueError(
            f"points must have more than degree = {p} rows (at least {p + 1}), "
            f"got {Q.shape[0]}"
        )
    u = parameters(Q, parameterization)
    return Q, u, averaged_knots(u, p), p


# ------------------------------------------------------------------ the method
def _iterate(N, Q, omega, tol, max_iter, keep_history):
    """The PIA loop: each step one sparse product, a fixed handful of calls.

    Stops at the first k with max_i ||R_i|| <= ``tol`` (an absolute threshold in the
    units of ``Q``; :func:`pia_fit` passes normalized data and ``tol`` itself).

    Every step works in preallocated buffers: R = Q, then R += (-N) P by the CSR
    kernel, the squared norms of the residual vectors and their max (one square
    root per step), P^{k+1} = P^k + omega R. The residual is recomputed from Q each
    step (not updated as r <- r - omega N r): the same cost, and residuals[k] is the
    residual of P^k itself, with no drift. The arrays are (n + 1, d) (one kernel
    call for all coordinates) or, from _BY_ROWS_FROM points on, (d, n + 1)
    (contiguous rows; see there); the arithmetic is the same either way. The history
    is a buffer that doubles when full (amortized O(1) per step, no allocation per
    step; a fresh array per iterate costs an mmap and page faults each time at
    n ~ 1e4).
    """
    m, d = Q.shape
    by_rows = d > 1 and m >= _BY_ROWS_FROM
    Qx = np.ascontiguousarray(Q.T if by_rows else Q, dtype=float)
    axis = 0 if by_rows else 1  # the coordinate axis
    R = np.empty_like(Qx)
    S = np.empty_like(Qx)  # squares of R
    if d == 1:  # (then by_rows is False)
        s = S[:, 0]  # squared norms of the residual vectors
    else:
        s = np.empty(m)
        S0, S1 = (S[0], S[1]) if by_rows else (S[:, 0], S[:, 1])
    if keep_history:
        buf = np.empty((min(max_iter + 1, 64),) + Qx.shape)
        buf[0] = Qx
        P = buf[0]
    else:
        P = Qx.copy()
    fast = _csr_matvec is not None and _csr_matvecs is not None
    if fast:
        negdata = -N.data  # so the kernel's y += A x computes R = Q - N P
        indptr, indices = N.indptr, N.indices
        R_rows = list(R)
    maxreduce = np.maximum.reduce
    residuals = []
    k = 0
    while True:
        if not fast:
            np.subtract(Qx, (N @ P.T).T if by_rows else N @ P, out=R)
        elif by_rows:
            np.copyto(R, Qx)
            for Pc, Rc in zip(P, R_rows):
                _csr_matvec(m, m, indptr, indices, negdata, Pc, Rc)
        else:
            np.copyto(R, Qx)
            _csr_matvecs(m, m, d, indptr, indices, negdata, P, R)
        np.multiply(R, R, out=S)
        if d == 2:
            np.add(S0, S1, out=s)
        elif d > 2:
            np.add.reduce(S, axis=axis, out=s)
        res = math.sqrt(maxreduce(s))
        residuals.append(res)
        if res <= tol or k == max_iter:
            break
        if omega != 1.0:
            R *= omega
        k += 1
        if keep_history:
            if k == buf.shape[0]:
                grow = (min(k, max_iter + 1 - k),) + Qx.shape
                buf = np.concatenate([buf, np.empty(grow)])
            np.add(P, R, out=buf[k])
            P = buf[k]
        else:
            P += R

    if keep_history:
        # (k + 1, n + 1, d); trim the spare rows when they would waste much memory
        history = buf[: k + 1] if 4 * (k + 1) >= 3 * buf.shape[0] else buf[: k + 1].copy()
        if by_rows:
            history = history.transpose(0, 2, 1)
        history.flags.writeable = False
    else:
        history = None
    return (P.T if by_rows else P).copy(), history, np.array(residuals), res <= tol, k


def pia_fit(
    points,
    degree: int = 3,
    parameterization: str = "chord",
    omega: float = 1.0,
    tol: float = 1e-10,
    max_iter: int = 10000,
    keep_history: bool = True,
) -> PIAResult:
    r"""B-spline interpolation by progressive-iterative approximation (Lin et al.).

    P^0 = Q; P^{k+1} = P^k + omega (Q - N P^k), N[k, i] = N_{i,p}(u_k), with the
    parameters (NURBS Book eq. 9.5/9.3/9.6) and averaged knots (eq. 9.8) of
    :func:`.interpolate_bspline`, whose curve is the limit. Stops at the first
    iterate whose residual is at most ``tol`` relative to the size of the data,

    .. math:: \max_i \lVert Q_i - C^k(u_i) \rVert_2 \le
              \mathrm{tol} \cdot \max_i \lVert Q_i - \bar Q \rVert_2,
              \qquad \bar Q = \frac{1}{n+1} \sum_i Q_i

    (the radius of the data about its centroid), or after ``max_iter`` updates
    (then ``converged`` is False; no exception). The rule does not depend on the
    units or the position of the data: points scaled by any factor or shifted by
    any vector stop after the same number of steps, with the control points scaled
    or shifted alike (the loop runs on the centered, normalized points).

    Parameters
    ----------
    points : array_like, shape (n + 1, d)
        Data points Q_0..Q_n, n + 1 > degree.
    degree : int
        p >= 1.
    parameterization : {"uniform", "chord", "centripetal"}
    omega : float
        Weight in the open interval (0, 2); 1 is Lin et al.'s PIA, other values the
        weighted PIA (:func:`pia_spectrum` gives the optimal weight).
    tol : float
        Relative stopping threshold, > 0: stop once the largest residual is at most
        ``tol`` times the radius of the data about its centroid (``size``).
    max_iter : int
        Largest number of updates, >= 0 (0: only the residual of P^0 = Q).
    keep_history : bool
        Keep every iterate's control points in ``history``. They take
        (k + 1) (n + 1) d 8 bytes (grown as the loop runs, not preallocated for
        ``max_iter``): 12 KB for 7 points and 110 steps, but 1.6 GB for 1e4 points
        and 1e4 steps; pass False for large problems (``history`` is then None).

    Returns
    -------
    PIAResult
        ``curve``, ``history``, ``residuals`` (absolute), ``relative_residuals``
        (what the stop used), ``size``, ``converged``, ``iterations``, ``params``,
        ``knots`` (and ``points``, ``degree``, ``omega``, ``tol``).

    Raises
    ------
    ValueError
        omega outside (0, 2), tol <= 0, max_iter < 0, non-finite omega or tol, and
        every input interpolate_bspline rejects (same messages).
    TypeError
        omega or tol not a real number, max_iter not an integer, keep_history not
        a bool.

    Notes
    -----
    Each step costs one sparse product with N (p + 1 nonzeros per row), O(n p d);
    the residual shrinks like rho(I - omega N)^k. Convergence is guaranteed because
    the eigenvalues of N are real and in (0, 1] (totally positive basis), so
    |1 - omega lambda| < 1 for omega in (0, 2).

    Examples
    --------
    The seven points of the lecture's demonstration, cubic, chord length:

    >>> Q = [(0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5), (7, 2), (10, 3)]
    >>> r = pia_fit(Q)
    >>> r.converged, r.iterations
    (True, 101)
    >>> from lecture_splines import interpolate_bspline
    >>> bool(np.allclose(r.control_points, interpolate_bspline(Q).control_points))
    True
    >>> pia_fit(Q, omega=pia_spectrum(Q).omega_opt).iterations
    55
    """
    omega = _check_omega(omega)
    tol = check_real(tol, "tol")
    if not tol > 0:
        raise ValueError(f"tol must be > 0, got {tol}")
    max_iter = check_int(max_iter, "max_iter", minimum=0)
    if not isinstance(keep_history, (bool, np.bool_)):
        raise TypeError(f"keep_history must be a bool, got {keep_history!r}")
    Q, u, U, p = _setup(points, degree, parameterization)
    N = collocation_matrix(u, U, p, format="csr")
    Z, center, e_center, e_size, size = _normalized(Q)
    # Z = (Q - centroid) / 2^e with 2^e ~ size, so |Z| ~ 1: the loop (linear, and
    # translation-equivariant since the rows of N sum to 1) runs on numbers of order
    # one and stops at the threshold tol * size / 2^e, i.e. at max ||R|| <= tol * size.
    size_z = float(np.ldexp(size, -(e_center + e_size))) if size > 0 else 0.0
    Pz, history, res_z, converged, k = _iterate(
        N, Z, omega, tol * size_z, max_iter, bool(keep_history)
    )
    P = _denormalized(Pz, center, e_center, e_size)
    if history is not None:
        history = _denormalized(history, center, e_center, e_size)
        history.flags.writeable = False
    residuals = np.ldexp(res_z, e_center + e_size)
    with np.errstate(divide="ignore", invalid="ignore"):
        relative = np.where(res_z > 0, res_z / size_z, 0.0) if size_z > 0 else np.zeros_like(res_z)
    Q = Q.copy()  # the result keeps its own data points (never the caller's array)
    Q.flags.writeable = False
    return PIAResult(
        curve=BSplineCurve(U, P, p),
        history=history,
        residuals=residuals,
        converged=bool(converged),
        iterations=k,
        params=u,
        knots=U,
        points=Q,
        degree=p,
        omega=omega,
        tol=tol,
        size=size,
        relative_residuals=relative,
    )


def _exponent(value: float) -> int:
    """e with 2^(e-1) <= value < 2^e (0 for value 0): dividing by 2^e is exact."""
    return int(np.frexp(value)[1]) if value > 0 else 0


def _normalized(Q):
    """(Z, centroid, e_c, e_s, size): Z = (Q - centroid) 2^-(e_c + e_s), |Z| <= ~1.

    Computed without overflow or underflow for any finite data: first scaled by a
    power of two 2^e_c ~ max |Q| (exact), centered there, then scaled again by
    2^e_s ~ the radius about the centroid. ``size`` = max_i ||Q_i - centroid||_2,
    in the data's units.
    """
    e_c = _exponent(float(np.max(np.abs(Q))))
    Qs = times_pow2(Q, -e_c)
    center = Qs.mean(axis=0)
    D = Qs - center
    radius = float(np.sqrt(np.max(np.einsum("ij,ij->i", D, D))))
    e_s = _exponent(radius) if radius > 0 else 0
    Z = times_pow2(D, -e_s)
    with np.errstate(over="ignore"):
        size = float(np.ldexp(radius, e_c))
    return Z, center, e_c, e_s, size


def _denormalized(Z, center, e_c, e_s):
    """Inverse of :func:`_normalized` for control points (or a stack of them)."""
    out = times_pow2(Z, e_s)
    out += center
    return times_pow2(out, e_c, out=out)


def pia_spectrum(points, degree: int = 3, parameterization: str = "chord") -> PIASpectrum:
    r"""Eigenvalues of the collocation matrix N and the PIA convergence rates.

    Convergence theory of Lin et al. (2003), as numbers: N is totally positive
    and nonsingular, so its eigenvalues are real and positive; rows are
    nonnegative and sum to 1, so they are at most 1. Plain PIA converges with
    rate rho(I - N) = 1 - lambda_min; the weighted PIA with
    omega* = 2 / (1 + lambda_min) with rate (1 - lambda_min) / (1 + lambda_min).

    Parameters
    ----------
    points, degree, parameterization
        As for :func:`pia_fit` (same validation).

    Returns
    -------
    PIASpectrum
        ``eigenvalues``, ``lambda_min``, ``lambda_max``, ``rho``, ``omega_opt``,
        ``rho_opt`` and ``rate(omega)``.

    Notes
    -----
    A dense eigenvalue solve, O(n^3): meant for teaching sizes (n up to a few
    thousand), not for the hot path.

    Examples
    --------
    >>> s = pia_spectrum([(0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5), (7, 2), (10, 3)])
    >>> print(f"{s.rho:.4f} {s.omega_opt:.4f} {s.rho_opt:.4f}")
    0.8160 1.6891 0.6891
    """
    Q, u, U, p = _setup(points, degree, parameterization)
    N = collocation_matrix(u, U, p, format="dense")
    lam = np.sort(scipy.linalg.eigvals(N).real)
    lo, hi = float(lam[0]), float(lam[-1])
    omega_opt = 2.0 / (lo + hi)
    return PIASpectrum(
        eigenvalues=lam,
        lambda_min=lo,
        lambda_max=hi,
        rho=float(np.max(np.abs(1.0 - lam))),
        omega_opt=omega_opt,
        rho_opt=float(np.max(np.abs(1.0 - omega_opt * lam))),
    )


def pia_step(curve: BSplineCurve, points, params, omega: float = 1.0) -> BSplineCurve:
    r"""One step of Lin et al.'s update, point by point (the teaching version).

    For every data point Q_i: evaluate the current curve at its parameter u_i,
    take the difference vector Delta_i = Q_i - C^k(u_i), and move the control
    point: P_i^{k+1} = P_i^k + omega Delta_i. :func:`pia_fit` does the same for
    all points with one sparse product (tested equal).

    Parameters
    ----------
    curve : BSplineCurve
        The iterate C^k, with as many control points as data points.
    points : array_like, shape (n + 1, d)
        Data points Q.
    params : array_like, shape (n + 1,)
        Their parameters u_i.
    omega : float
        Weight in (0, 2).

    Examples
    --------
    >>> Q = [(0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5)]
    >>> r = pia_fit(Q, max_iter=1)
    >>> c1 = pia_step(r.curve_at(0), Q, r.params)
    >>> bool(np.allclose(c1.control_points, r.history[1]))
    True
    """
    omega = _check_omega(omega)
    Q = as_points(points, "points", min_count=1)
    u = np.asarray(params, dtype=float)
    P = np.array(curve.control_points)
    if not Q.shape == P.shape or u.shape != (Q.shape[0],):
        raise ValueError(
            f"points {Q.shape}, params {u.shape} and the curve's control points "
            f"{P.shape} must have the same number of rows"
        )
    for i in range(Q.shape[0]):
        delta = Q[i] - curve.curve(u[i])
        P[i] = P[i] + omega * delta
    return curve.with_control_points(P)
