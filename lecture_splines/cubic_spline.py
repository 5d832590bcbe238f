r"""Cubic spline of a function with a choice of end conditions (beyond the lecture).

``CubicSpline(x, y, bc)`` is the spline of :class:`~lecture_splines.NaturalCubicSpline`
with the first and the last row of the tridiagonal system for :math:`c_i = S''(x_i)/2`
replaced (periodic: a cyclic system). Both derive from the shared
:class:`~lecture_splines._piecewise_cubic.PiecewiseCubic` (validation, the coefficient
table of rows a_i, b_i, c_i, d_i, a_i, b_i, d_i from c, the interval search and the
evaluation); this module supplies its hooks: the c_i of each end condition and the
continuation beyond [a, b]. A clamped spline is not a natural one, so ``CubicSpline``
is not a ``NaturalCubicSpline``. The rows are derived in
:mod:`lecture_splines.symbolic.end_conditions` (interior rows,
:func:`lecture_splines.natural.interior_rows`, and ``bc="natural"``,
:func:`lecture_splines.natural.natural_c`, from :mod:`lecture_splines.symbolic.natural`)
and generated here.

Beyond [a, b]:

- ``"natural"``: the tangent lines (lecture property 4), exactly as
  ``NaturalCubicSpline`` (C2 there, since S'' = 0 at a and b);
- ``"clamped"``, ``"not-a-knot"``: the first and the last cubic continued, as
  ``scipy.interpolate.CubicSpline(extrapolate=True)`` (a tangent line would break C2
  at a and b, where S'' != 0);
- ``"periodic"``: periodic continuation, as scipy's ``extrapolate="periodic"``.

Tests: ``tests/test_cubic_spline.py`` (scipy as reference).
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from . import codegen
from ._piecewise_cubic import PiecewiseCubic
from ._validate import as_real_array, check_choice, check_finite
from .natural import interior_rows, natural_c, ptsv, tangent_lines

__all__ = ["BC", "CubicSpline"]

#: The end conditions (scipy's ``bc_type`` names).
BC = ("natural", "clamped", "not-a-knot", "periodic")


@codegen.builder
def _row_functions():
    """Generated boundary rows, once per process.

    ``first(h_0, h_1, y_0, y_1, y_2, s_0)`` -> (diag, upper, rhs) of row 0 and
    ``last(h_{n-2}, h_{n-1}, y_{n-2}, y_{n-1}, y_n, s_n)`` -> (lower, diag, rhs) of row
    n, for "clamped" and "not-a-knot"; ``periodic(h_{n-1}, h_0, y_{n-1}, y_0, y_1)`` ->
    (corner, diag, upper, rhs) of the cyclic row 0; ``continuation(a, b, c, d, h)`` ->
    the last piece about x_n.
    """
    from .symbolic import end_conditions as ec
    from .symbolic.natural import symbol

    n = ec.n
    first_args = (symbol("h", 0), symbol("h", 1), *(symbol("y", k) for k in range(3)), ec.s_0)
    last_args = (symbol("h", n, -2), symbol("h", n, -1), *(symbol("y", n, -k) for k in (2, 1, 0)), ec.s_n)
    rows = {}
    for bc in ("clamped", "not-a-knot"):
        first, last = ec.boundary_rows(bc)
        rows[bc] = (
            codegen.lambdify(first_args, [first.coefficients[ec.c0], first.coefficients[ec.c1], first.rhs]),
            codegen.lambdify(last_args, [last.coefficients[ec.cn1], last.coefficients[ec.cn], last.rhs]),
        )
    row = ec.periodic_row()
    periodic = codegen.lambdify(
        (symbol("h", n, -1), symbol("h", 0), symbol("y", n, -1), symbol("y", 0), symbol("y", 1)),
        [row.coefficients[ec.cn1], row.coefficients[ec.c0], row.coefficients[ec.c1], row.rhs],
    )
    continuation = codegen.lambdify([symbol(b, n, -1) for b in "abcdh"], list(ec.polynomial_continuation()))
    return rows, periodic, continuation


class CubicSpline(PiecewiseCubic):
    r"""Cubic spline interpolating ``y`` at ``x`` with the end condition ``bc``.

    Parameters
    ----------
    x : array_like, shape (n + 1,)
        Strictly increasing nodes, n >= 1.
    y : array_like, shape (n + 1,) or (n + 1, k)
    bc : {"natural", "clamped", "not-a-knot", "periodic"}, optional
        - ``"natural"``: :math:`S''(a) = S''(b) = 0`, the lecture's spline (equal to
          ``NaturalCubicSpline(x, y)``, bit for bit);
        - ``"clamped"``: :math:`S'(a) = s_0`, :math:`S'(b) = s_n` from ``slopes``
          (scipy's ``bc_type=((1, s0), (1, sn))``);
        - ``"not-a-knot"``: :math:`S'''` continuous at :math:`x_1` and
          :math:`x_{n-1}` (scipy's default); with 4 nodes the one cubic through them, with 3
          the parabola, with 2 the line;
        - ``"periodic"``: S, S', S'' equal at a and b; needs ``y[0] == y[-1]``.
    slopes : array_like, shape (2,) or (2, k), optional
        :math:`(s_0, s_n)` for ``"clamped"``; default zero slopes (scipy's
        ``"clamped"``). Only allowed with ``bc="clamped"``.

    Attributes
    ----------
    x, y, coefficients
        As :class:`NaturalCubicSpline` (both derive from
        :class:`~lecture_splines._piecewise_cubic.PiecewiseCubic`):
        ``coefficients[i]`` = (a_i, b_i, c_i, d_i).
    bc : str
    slopes : ndarray or None
        The clamped slopes, shape (2,) or (2, k).

    Notes
    -----
    Outside [a, b]: tangent lines (natural), the end cubics continued (clamped,
    not-a-knot; scipy's ``extrapolate=True``), periodic continuation (periodic). The
    clamped system is symmetric positive definite (LAPACK ``dptsv``, as natural);
    not-a-knot is tridiagonal but not symmetric (``dgtsv``, partial pivoting);
    periodic is cyclic (Sherman-Morrison: two ``dptsv`` solves).

    Examples
    --------
    >>> s = CubicSpline([0, 1, 2, 3], [0, 1, 0, 1], bc="clamped", slopes=(1, 1))
    >>> s(0.0, nu=1), s(3.0, nu=1)
    (array(1.), array(1.))
    >>> p = CubicSpline([0, 1, 2, 3], [0, 1, -1, 0], bc="periodic")
    >>> bool(np.allclose(p([-0.5, 2.5]), p([2.5, -0.5])))
    True
    """

    def __init__(self, x, y, bc="natural", slopes=None):
        self.bc = check_choice(bc, "bc", BC)
        if slopes is not None and self.bc != "clamped":
            raise ValueError(f"slopes is only used with bc='clamped', got bc={self.bc!r}")
        self._slopes_given = slopes
        self.slopes = None
        # PiecewiseCubic validates x and y, then calls the hooks below.
        super().__init__(x, y)

    # -- the PiecewiseCubic hooks -------------------------------------------------------

    def _repr_extra(self):
        return f", bc={self.bc!r}"

    _value_size_name = "slopes"

    def _value_size_text(self):
        return repr(np.asarray(self._slopes_given, dtype=float).tolist())

    def _value_size(self, x, y):
        """Clamped slopes count as values of size |s| (b - a) for the y units."""
        if self.bc != "clamped" or self._slopes_given is None:
            return 0.0
        slopes = _check_slopes(self._slopes_given, y)
        with np.errstate(over="ignore"):
            size = float(np.max(np.abs(slopes))) * (x[-1] / 2 - x[0] / 2) * 2
        return size if np.isfinite(size) else float(np.finfo(float).max)

    def _solve_second_derivatives(self, h, delta, y):
        """c_0..c_n of ``self.bc`` (validates ``slopes`` for "clamped")."""
        if self.bc == "natural":
            return natural_c(h, delta)
        if self.bc == "clamped":
            self.slopes = _check_slopes(self._slopes_given, y)
            self.slopes.flags.writeable = False
            ex, ey = self._units  # h, delta, y are in units of 2^ex and 2^ey
            with np.errstate(over="ignore", under="ignore"):
                slopes = np.ldexp(self.slopes, ex - ey)
            if not np.isfinite(slopes).all():
                raise ValueError(
                    f"slopes: {self.slopes.tolist()} are too large for nodes x spanning "
                    f"{self.x[-1] - self.x[0]:g} and values y of size {np.max(np.abs(y)):g}"
                    f" (the spline's coefficients overflow)"
                )
            return self._clamped(h, delta, y, slopes)
        if self.bc == "not-a-knot":
            return self._not_a_knot(h, delta, y)
        return self._periodic(h, delta, y)

    def _continuation(self, first, last, h_last):
        """Tangent lines (natural); otherwise the first cubic as it is (same origin
        x_0) and the last one re-expanded about x_n. Periodic folds the points back
        into [a, b] (:meth:`_wrap_points`), so its continuation is never evaluated."""
        if self.bc == "natural":
            return tangent_lines(first, last, h_last)
        return first, _row_functions()[2](*last, h_last)

    def _wrap_points(self, t):
        if self.bc != "periodic":
            return t
        a, b = self.x[0], self.x[-1]
        outside = (t < a) | (t > b)
        if outside.any():  # points inside keep their exact value
            t = np.where(outside, a + np.mod(t - a, b - a), t)
        return t

    # -- the systems for c -------------------------------------------------------------

    def _boundary(self, h, delta, y, s0, sn):
        """The full (n + 1)-row tridiagonal system of "clamped" / "not-a-knot"."""
        first, last = _row_functions()[0][self.bc]
        n = h.size
        h1 = h[1] if n > 1 else h[0]  # not used by clamped; not-a-knot has n >= 3 here
        hm2 = h[-2] if n > 1 else h[-1]
        y2 = y[2] if n > 1 else y[1]
        ym2 = y[-3] if n > 1 else y[0]
        d0, u0, r0 = first(h[0], h1, y[0], y[1], y2, s0)
        ln, dn, rn = last(hm2, h[-1], ym2, y[-2], y[-1], sn)
        lower = np.zeros(n + 1)
        diag = np.empty(n + 1)
        upper = np.zeros(n + 1)
        rhs = np.empty(y.shape)
        diag[0], upper[0], rhs[0] = d0, u0, r0
        lower[n], diag[n], rhs[n] = ln, dn, rn
        if n > 1:
            lower[1:n], diag[1:n], upper[1:n], rhs[1:n] = interior_rows(h, delta)
        return lower, diag, upper, rhs

    def _clamped(self, h, delta, y, slopes):
        s0, sn = slopes[0], slopes[1]
        _, diag, upper, rhs = self._boundary(h, delta, y, s0, sn)
        return ptsv(diag, upper[:-1], rhs)  # symmetric: lower[1:] == upper[:-1]

    def _not_a_knot(self, h, delta, y):
        n = h.size
        if n < 3:
            # n = 2: the parabola (c constant, d = 0); n = 1: the line. As scipy.
            c = np.zeros(y.shape)
            if n == 2:
                lower, diag, upper, rhs = interior_rows(h, delta)
                c[:] = rhs[0] / (lower[0] + diag[0] + upper[0])
            return c
        if n == 3:
            return _cubic_through_four(h, delta)
        lower, diag, upper, rhs = self._boundary(h, delta, y, 0.0, 0.0)
        *_, c, info = lapack.dgtsv(lower[1:], diag, upper[:-1], rhs)
        if info != 0 or not np.isfinite(c).all():
            # Not for well separated nodes; name the closest pair (relative to [a, b]).
            i = int(np.argmin(h))
            raise ValueError(
                f"x: the nodes x[{i}] = {float(self.x[i])!r} and x[{i + 1}] = {float(self.x[i + 1])!r} "
                f"are too close (spacing {h[i] / h.sum():.3g} of b - a) for the not-a-knot "
                f"conditions: their system is numerically singular"
            )
        return c

    def _periodic(self, h, delta, y):
        # Equal up to rounding relative to the size of y (y is normalized, max |y| ~ 1)
        if not (np.abs(y[0] - y[-1]) <= 4 * np.finfo(float).eps * np.max(np.abs(y))).all():
            raise ValueError(
                f"y must satisfy y[0] == y[-1] for bc='periodic'; y[0] = {self.y[0].tolist()}, "
                f"y[-1] = {self.y[-1].tolist()} (equal up to rounding relative to max |y|)"
            )
        n = h.size
        c = np.zeros(y.shape)
        if n == 1:  # a single piece with S(a) = S(b), S' and S'' periodic: a constant
            return c
        corner, d0, u0, r0 = _row_functions()[1](h[-1], h[0], y[-2], y[0], y[1])
        _, diag, upper, rhs = interior_rows(h, delta)
        # Unknowns c_0..c_{n-1}; row i couples c_{i-1}, c_i, c_{i+1} cyclically.
        diag = np.concatenate([[float(d0)], diag])
        off = np.concatenate([[float(u0)], upper[:-1]])  # (i, i+1) for i = 0..n-2
        rhs = np.concatenate([np.asarray(r0, dtype=float)[None], rhs])
        c[:-1] = _cyclic_solve(diag, off, float(corner), rhs)
        c[-1] = c[0]
        return c


def _cubic_through_four(h, delta):
    r"""c_0..c_3 (S''/2 at the nodes) of the one cubic through four points.

    Not-a-knot with n = 3 makes S''' continuous at x_1 and x_2, so S is a single
    cubic: from Newton's divided differences f[x_0, x_1, x_2], f[x_1, x_2, x_3] and
    f[x_0, .., x_3], S''(x)/2 = f[x_0, x_1, x_2] + f[x_0, .., x_3] ((x - x_0) +
    (x - x_1) + (x - x_2)) (and the same about x_1, x_2, x_3), each end from its
    own side. Accurate also for nearly coincident nodes, where the tridiagonal form
    of the not-a-knot rows is numerically singular.
    """
    h0, h1, h2 = h
    f012 = (delta[1] - delta[0]) / (h0 + h1)
    f123 = (delta[2] - delta[1]) / (h1 + h2)
    f0123 = (f123 - f012) / (h0 + h1 + h2)
    return np.stack([
        f012 - f0123 * (2 * h0 + h1),
        f012 + f0123 * (h0 - h1),
        f123 + f0123 * (h1 - h2),
        f123 + f0123 * (h1 + 2 * h2),
    ])


def _cyclic_solve(diag, off, corner, rhs):
    """Symmetric cyclic tridiagonal solve: off[i] at (i, i+1), ``corner`` at (0, m-1).

    Sherman-Morrison: A = T + w w^T / g with g = -diag[0] and w = (g, 0, ..., corner);
    T (diag[0] - g, diag[m-1] - corner^2 / g) is tridiagonal and positive definite,
    so two ``dptsv`` solves and one correction give the solution.
    """
    m = diag.size
    if m == 2:  # both couplings sit on the same off-diagonal entry
        A = np.array([[diag[0], off[0] + corner], [off[0] + corner, diag[1]]])
        return np.linalg.solve(A, rhs)
    g = -diag[0]
    T = diag.copy()
    T[0] -= g
    T[-1] -= corner * corner / g
    w = np.zeros(m)
    w[0], w[-1] = g, corner
    both = ptsv(T, off, np.column_stack([rhs.reshape(m, -1), w]))
    z, q = both[:, :-1], both[:, -1]
    v = w / g  # A = T + w v^T
    correction = (v @ z) / (1 + v @ q)
    return (z - np.outer(q, correction)).reshape(rhs.shape)


def _check_slopes(slopes, y):
    trailing = y.shape[1:]
    if slopes is None:
        return np.zeros((2,) + trailing)
    arr = as_real_array(slopes, "slopes")
    if arr.shape != (2,) + trailing:
        raise ValueError(
            f"slopes must have shape {(2,) + trailing} (s_0 and s_n, one per column of y), "
            f"got {arr.shape}"
        )
    check_finite(arr, "slopes")
    return np.array(arr, dtype=float)
