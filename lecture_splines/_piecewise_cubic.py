r"""The machinery shared by the cubic splines of a function: :class:`PiecewiseCubic`.

:class:`~lecture_splines.NaturalCubicSpline` (the lecture's spline, module
:mod:`lecture_splines.natural`) and :class:`~lecture_splines.CubicSpline` (other end
conditions, :mod:`lecture_splines.cubic_spline`) differ only in how they find
:math:`c_i = S''(x_i)/2` and in how S continues beyond [a, b]. Everything else is
here, once: validation of x and y, the pieces

.. math::  S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3

with :math:`a_i, b_i, d_i` from :math:`c_i, c_{i+1}` (these formulas,
:func:`lecture_splines.symbolic.natural.coefficient_formulas`, follow from
interpolation and C2 alone, so they hold for every end condition), the coefficient
table, the interval search and the evaluation of S, S', S'', S'''.

A subclass implements the protected interface (all of it is called from
:meth:`PiecewiseCubic.__init__` / :meth:`PiecewiseCubic.__call__`):

``_solve_second_derivatives(h, delta, y)`` (required)
    Return :math:`c_0, \dots, c_n`, shape ``(n + 1,) + y.shape[1:]``, from the steps
    ``h`` (shape (n,)), the divided differences ``delta`` (shape of ``y[1:]``) and the
    values ``y``. Called once x and y have been validated, with floating-point
    overflow warnings off (an overflow is reported afterwards as one clear error).
    For data of extreme scale the three are in normalized units, x / 2^ex and
    y / 2^ey (``self._units = (ex, ey)``, both 0 for moderate data): anything else
    in data units (clamped slopes) must be scaled by 2^(ex - ey) alike.
``_continuation(first, last, h_last)`` (required)
    S beyond [a, b]: ``first`` = (a_0, b_0, c_0, d_0), ``last`` =
    (a_{n-1}, b_{n-1}, c_{n-1}, d_{n-1}); return ``(left, right)``, each four
    coefficients of the powers of x - a (left) and x - b (right).
``_wrap_points(t)`` (optional)
    The (finite, flat) query points as they are to be evaluated; default unchanged.
    A periodic spline folds points outside [a, b] back into it here.
``_repr_extra()`` (optional)
    Extra ``", name=value"`` text for the repr.

The layout of the table is private to this module (subclasses never see it):
``_table[power, piece]``, power-major so that every power is one contiguous column
for the evaluator; piece 0 is the continuation left of a, pieces 1..n are S_0..S_{n-1},
piece n + 1 the point b alone and piece n + 2 the continuation right of b.

Exact at the nodes: S(x_i) = y_i bit for bit. Each node x_0..x_{n-1} is the origin of
its piece (s = 0, so S = a_i = y_i); b has a piece of its own (S_{n-1} re-expanded
about b, constant term y_n, the derivatives the last piece's), since the last piece's
sum a + b h + c h^2 + d h^3 at b may cancel badly (nodes 1e-15 apart: 2.875 for 3).
The constant terms are the values y themselves, not values rescaled from the
normalized units (which may have lost bits to underflow); where the table has to stay
normalized and a value cannot be held there exactly, construction raises.

Units: nothing depends on the scale of the data. x and y far from 1 (beyond 2^+-64)
are divided by powers of two 2^ex ~ b - a and 2^ey ~ max |y| (exact), the spline is
computed there, and the table is scaled back when that is lossless; otherwise (nodes
1e-300 apart with values 1e300, ...) the normalized table is kept and evaluation
rescales s = x - x_i and the result.

Tests: ``tests/test_natural.py`` (search, evaluation), ``tests/test_cubic_spline.py``,
``tests/test_scale_invariance.py``.
"""
from __future__ import annotations

import math

import numpy as np

from . import codegen
from ._ppoly import bucket_table, derivative_coefficients, locate
from ._validate import as_real_array, check_finite, check_nu, check_strictly_increasing, times_pow2

try:  # the compiled sorted-points evaluator (setup.py; optional: without it, numpy)
    from . import _sorted_eval as _native
except ImportError:  # pragma: no cover (no C compiler at install time)
    _native = None

__all__ = ["PiecewiseCubic", "check_data"]

# Evaluation works on blocks of this many points: the dozen temporaries of one block
# stay in the L2 cache, which makes the numpy passes about twice as fast as on
# whole 1e6-point arrays.
_CHUNK = 16384
# Bucket search: buckets per breakpoint, and the most breakpoints one bucket may hold
# before np.searchsorted is the faster choice (strongly clustered nodes).
_BUCKETS_PER_BREAKPOINT = 4
_MAX_BUCKET_LOAD = 8


class PiecewiseCubic:
    r"""Base class: a cubic spline of a function given by its :math:`c_i = S''(x_i)/2`.

    Not used directly; subclasses implement :meth:`_solve_second_derivatives` and
    :meth:`_continuation` (see the module docstring for the whole protected
    interface).

    Parameters
    ----------
    x : array_like, shape (n + 1,)
        Nodes :math:`a = x_0 < \dots < x_n = b`, strictly increasing, n >= 1.
    y : array_like, shape (n + 1,) or (n + 1, k)
        Values at the nodes (k values per node for vector data).

    Attributes
    ----------
    x, y : ndarray
        The nodes and values (read-only copies).
    coefficients : ndarray, shape (n, 4) or (n, 4, k)
        Row i holds a_i, b_i, c_i, d_i of
        :math:`S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3`.
    """

    def __init__(self, x, y):
        x, y, y_min, y_max = _check_data(x, y)
        self._x, self._y = x, y
        # Units: the spline is computed for x / 2^ex and y / 2^ey, with 2^ex ~ b - a
        # and 2^ey ~ max |y| (exact scalings), so nothing depends on the data's units:
        # the same data in metres or nanometres gives the same numbers, scaled.
        # Moderate scales (within 2^+-64) need no normalization: nothing can overflow
        # on the way there, and the numbers are the same, scaled (exact scalings).
        ex = _exponent(x[-1] / 2 - x[0] / 2) + 1  # (b - a itself may overflow)
        size = max(y_max, -y_min)
        other = self._value_size(x, y)
        ey = _exponent(max(size, other))
        ex, ey = (ex if abs(ex) > _MODERATE else 0), (ey if abs(ey) > _MODERATE else 0)
        self._units = ex, ey
        xs = times_pow2(x, -ex) if ex else x
        h = xs[1:] - xs[:-1]  # (np.diff, without its wrapper)
        ys = times_pow2(y, -ey) if ey else y
        wide = (slice(None),) + (None,) * (y.ndim - 1)  # h against vector y
        # Overflow (nodes extremely close relative to [a, b]) is reported below.
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            delta = ys[1:] - ys[:-1]
            delta /= h[wide]
            c = self._solve_second_derivatives(h, delta, ys)
            table = _table(h[wide], ys, delta, c)
            left, right = self._continuation(tuple(table[:, 1]), tuple(table[:, -3]), h[-1])
            for k in range(4):
                table[k, 0], table[k, -1] = left[k], right[k]
            _node_b(table, h[-1])
            # S(x_i) = y_i exactly: the constant terms of the pieces that hold the nodes
            # (and of the continuations, which start at a and b) are the values themselves.
            table[0, -2:] = ys[-1]  # (pieces 0..n already hold y_0..y_{n-1}: a_i = y_i)
            # One pass: a finite sum means finite coefficients (an inf or a NaN
            # propagates); only a sum that overflows needs the elementwise check.
            finite = np.isfinite(np.add.reduce(table, axis=None)) or np.isfinite(table).all()
        if not finite:
            i = int(np.argmin(h))
            raise ValueError(
                f"x: the nodes x[{i}] = {float(x[i])!r} and x[{i + 1}] = {float(x[i + 1])!r} are too close "
                f"relative to [a, b] = [{x[0]:g}, {x[-1]:g}] (spacing {h[i] / h.sum():.3g} of "
                f"b - a) for the values y: the spline's coefficients overflow"
            )
        # Back to the data's units when every coefficient stays a normal float
        # (then evaluation needs no rescaling); else keep the normalized table and
        # rescale at evaluation (nodes ~1e-300 apart, values ~1e300, ...).
        if ex == ey == 0:
            self._units = None
        else:
            raw = np.empty_like(table)
            with np.errstate(over="ignore", under="ignore"):
                for k in range(4):
                    times_pow2(table[k], ey - ex * k, out=raw[k])
                lossless = all(np.array_equal(times_pow2(raw[k], ex * k - ey), table[k])
                               for k in range(4))
            # (and headroom for the derivative tables, 3 d and 6 d)
            if lossless and np.abs(raw).max() < np.finfo(float).max / 8:
                # (y itself, not y / 2^ey scaled back: that may have lost bits to underflow)
                raw[0, :2], raw[0, 2:-2], raw[0, -2:] = y[0], y[1:-1], y[-1]
                table, self._units = raw, None
            elif not np.array_equal(times_pow2(ys, ey), y):
                lost = times_pow2(ys, ey) != y
                i = int(np.flatnonzero(lost if y.ndim == 1 else lost.any(axis=1))[0])
                if other > size:  # (the clamped slopes set the scale)
                    raise ValueError(
                        f"{self._value_size_name}: {self._value_size_text()} are too large beside "
                        f"the values y (max |y| = {size:g}) on [a, b] = [{x[0]:g}, {x[-1]:g}]: "
                        f"the spline could not return y[{i}] = {y[i].tolist()!r} at x[{i}] exactly"
                    )
                j = int(np.argmin(h))
                raise ValueError(
                    f"y: the value y[{i}] = {y[i].tolist()!r} is too small beside max |y| = "
                    f"{size:g} to be kept exactly with nodes as close as x[{j}] = "
                    f"{float(x[j])!r} and x[{j + 1}] = {float(x[j + 1])!r}: the spline could not "
                    f"return it at x[{i}]"
                )
        table.flags.writeable = False
        self._table = table
        self._origin = np.concatenate(([x[0]], x, [x[-1]]))
        # Piece p (in the extended table) holds t iff p = #(breakpoints <= t): b is a
        # breakpoint and the last one is just above b, so that b has a piece of its
        # own (S(b) = y_n exactly, the derivatives from the last piece).
        self._breaks = np.concatenate((x, [np.nextafter(x[-1], np.inf)]))
        self._columns = {}
        self._stacks = {}  # number of columns -> all of them in one array (compiled path)
        self._buckets = None

    # -- the protected interface for subclasses ---------------------------------------

    def _solve_second_derivatives(self, h, delta, y):
        """c_0..c_n, shape ``(n + 1,) + y.shape[1:]`` (see the module docstring)."""
        raise NotImplementedError(f"{type(self).__name__} must define _solve_second_derivatives")

    def _continuation(self, first, last, h_last):
        """``(left, right)``: S beyond a and b (see the module docstring)."""
        raise NotImplementedError(f"{type(self).__name__} must define _continuation")

    #: The argument behind :meth:`_value_size`, for error messages.
    _value_size_name = ""

    def _value_size(self, x, y) -> float:
        """Size of other data in units of y (clamped slopes times b - a), for the
        normalization of y; default 0 (max |y| alone)."""
        return 0.0

    def _value_size_text(self) -> str:
        """That argument's value as an error message shows it."""
        return ""

    def _wrap_points(self, t):
        """The query points as evaluated; default: unchanged."""
        return t

    def _repr_extra(self) -> str:
        return ""

    # -- public -----------------------------------------------------------------------

    @property
    def x(self) -> np.ndarray:
        """The nodes x_0..x_n."""
        return self._x

    @property
    def y(self) -> np.ndarray:
        """The values y_0..y_n."""
        return self._y

    @property
    def coefficients(self) -> np.ndarray:
        """a_i, b_i, c_i, d_i of each piece, shape (n, 4) or (n, 4, k).

        In powers of x - x_i. For extreme node spacings (b - a below ~1e-100 or
        above ~1e100 against the values) some of these are not representable
        (inf or 0), while evaluation, which uses a normalized table, is exact.
        """
        table = self._table[:, 1:-2]
        if self._units is not None:
            ex, ey = self._units
            powers = np.arange(4).reshape((4,) + (1,) * (table.ndim - 1))
            with np.errstate(over="ignore", under="ignore"):
                table = np.ldexp(table, ey - ex * powers)
        return np.moveaxis(table, 0, 1)

    def __repr__(self):
        k = "" if self._y.ndim == 1 else f", k={self._y.shape[1]}"
        return (f"{type(self).__name__}(n={self._x.size - 1}{k}{self._repr_extra()}, "
                f"[a, b] = [{self._x[0]:g}, {self._x[-1]:g}])")

    def __call__(self, xq, nu=0):
        """Values (``nu = 0``) or the ``nu``-th derivative (0..3) at ``xq``.

        Parameters
        ----------
        xq : array_like
            Points, any shape; outside [a, b] the continuation is used (see the class).
        nu : int, optional
            Derivative order 0, 1, 2 or 3.

        Returns
        -------
        ndarray
            Shape ``xq.shape`` for 1-D y, ``xq.shape + (k,)`` for vector y.
        """
        nu = check_nu(nu, 3)
        arr = as_real_array(xq, "xq")
        t = arr.ravel()
        # Sorted (plots) is checked first: then a NaN is impossible (every comparison
        # with it is False) and an infinity can only be an end point, so two values
        # tell finiteness instead of two passes (min and max) over all points.
        ordered = t.size > _CHUNK and bool((t[1:] >= t[:-1]).all())
        if ordered:
            if not (np.isfinite(t[0]) and np.isfinite(t[-1])):
                check_finite(arr, "xq")
        elif t.size and not (np.isfinite(t.min()) and np.isfinite(t.max())):
            check_finite(arr, "xq")
        wrapped = self._wrap_points(t)
        if wrapped is not t:  # (a periodic spline folded points back into [a, b])
            t = wrapped
            ordered = t.size > _CHUNK and bool((t[1:] >= t[:-1]).all())
        columns = self._derivative_columns(nu)
        trailing = self._y.shape[1:]
        out = np.empty(t.shape + trailing)
        if ordered:
            self._evaluate_sorted(t, out, columns)
        else:
            for lo in range(0, t.size, _CHUNK):
                self._evaluate_block(t[lo:lo + _CHUNK], out[lo:lo + _CHUNK], columns)
        if self._units is not None:  # the normalized table: back to the data's units
            ex, ey = self._units
            with np.errstate(over="ignore", under="ignore"):
                np.ldexp(out, ey - nu * ex, out=out)
        return out.reshape(arr.shape + trailing)

    # -- evaluation internals (private to this module) --------------------------------

    def _derivative_columns(self, nu):
        """Coefficient columns (power 0 first) of S^(nu), contiguous for np.take."""
        if nu not in self._columns:
            if nu == 0:
                self._columns[0] = list(self._table)
            else:
                d = derivative_coefficients(np.moveaxis(self._table, 0, 1), nu)
                self._columns[nu] = [np.ascontiguousarray(d[:, k]) for k in range(d.shape[1])]
        return self._columns[nu]

    def _evaluate_sorted(self, t, out, columns):
        """Sorted points (plots), by superblocks of _SUPER windows of _SAMPLE points.

        Each piece holds a run of consecutive points, so ``np.repeat`` replaces the
        per-point search (and, for long runs, the gathers). The runs come from the
        positions of the breakpoints among the points:

        1. the piece of every _SAMPLE-th point by the bucket search (:meth:`_locate`),
           P_i = #(breakpoints <= t[i _SAMPLE]), once for all points;
        2. then superblock by superblock (about 65 000 points, 0.5 MB, so that the
           point values stay in the L2 cache for both steps that follow): each
           breakpoint g with P_i <= g < P_(i+1) lies in (t[i _SAMPLE], t[(i+1) _SAMPLE]],
           so its count #(t < g) is one of _SAMPLE candidates, which
           log2(_SAMPLE) = 7 branchless halvings find (:func:`_count_below`);
        3. the pieces of the superblock evaluated from their runs
           (:meth:`_evaluate_runs` / :meth:`_evaluate_pieces`).

        Counting the breakpoints where the points are about to be evaluated, rather
        than over all points first, is what makes this faster than scipy: the
        gathers of each breakpoint's halvings read t from the cache, not from memory
        (1.4-2 ms less, 12-14 %, at n = 1e5 and 1e6 points, measured side by side
        against counting first).
        Same numbers as :meth:`_evaluate_block`, bit for bit.

        When the compiled module ``lecture_splines._sorted_eval`` is built (setup.py),
        it does all of this in one pass instead (the piece index only moves forward
        along sorted points; Horner's rule in the same operations): 0.35-0.4x scipy's
        time against 0.9-1.0x for the numpy path at n = 1e5, 1e6 points. The numpy
        path stays the readable reference and the fallback; tests run both.
        """
        if _native is not None:
            self._evaluate_native(t, out, columns)
            return
        m = t.size
        at = np.arange(0, m + _SAMPLE - 1, _SAMPLE)
        at[-1] = m - 1  # the last point closes the last window
        P = self._locate(t[at])  # P[0] = piece of t[0], P[-1] = piece of t[-1]
        windows = at.size - 1
        breaks = self._breaks
        # Long runs on average (few breakpoints): their count is cheap from memory
        # too, and superblocks would only add their overhead (~0.1 ms each).
        span = windows if (P[-1] - P[0] + 1) * _LONG_RUNS <= m else _SUPER
        for i0 in range(0, windows, span):
            i1 = min(i0 + span, windows)
            lo = at[i0]
            hi = at[i1] if i1 < windows else m  # the last superblock ends with t[-1]
            first, last = int(P[i0]), int(P[i1])
            # bounds[j] .. bounds[j + 1] - 1: the points (from lo) of piece first + j
            bounds = np.empty(last - first + 2, dtype=np.intp)
            bounds[0], bounds[-1] = 0, hi - lo
            start = np.repeat(at[i0:i1] + (1 - lo), np.diff(P[i0:i1 + 1]))
            bounds[1:-1] = _count_below(t[lo:hi], breaks[first:last], start)
            runs = np.diff(bounds)
            if hi - lo >= _LONG_RUNS * runs.size:
                self._evaluate_runs(t[lo:hi], out[lo:hi], columns, first, bounds, runs)
            else:
                self._evaluate_pieces(t[lo:hi], out[lo:hi], columns, first, bounds, runs)

    def _evaluate_native(self, t, out, columns):
        """:meth:`_evaluate_sorted` by the compiled ``_sorted_eval.evaluate_sorted``."""
        stack = self._stacks.get(len(columns))
        if stack is None:
            stack = self._stacks[len(columns)] = np.ascontiguousarray(np.stack(columns))
        t = np.ascontiguousarray(t)
        piece = int(np.searchsorted(self._breaks, t[0], side="right"))
        width = int(np.prod(out.shape[1:], dtype=np.intp))
        shift = 0 if self._units is None else int(self._units[0])
        _native.evaluate_sorted(t, out, self._breaks, self._origin, stack, piece, len(columns), width, shift)

    @staticmethod
    def _steps(bounds):
        """Blocks of whole pieces, about _CHUNK points each: (j, k, lo, hi, step) for
        the pieces j..k-1 (of the superblock) and their points lo..hi-1; ``step`` is
        the most pieces of one block."""
        pieces = bounds.size - 1
        blocks = max(1, round(int(bounds[-1]) / _CHUNK))
        step = -(-pieces // blocks)  # (no short block left over at the end)
        for j in range(0, pieces, step):
            k = min(j + step, pieces)
            lo, hi = bounds[j], bounds[k]
            if lo != hi:
                yield j, k, lo, hi, step

    def _evaluate_pieces(self, t, out, columns, first, bounds, runs):
        """:meth:`_evaluate_sorted` for short runs: one np.repeat for the (local)
        piece of every point, then np.take from the block's rows. np.repeat's copy
        loop runs as often as each count says and so mispredicts at every piece;
        doing that once, not for each of the five columns, saves a third of the time
        (measured, random nodes)."""
        origin, units = self._origin, self._units
        local = None
        s_buffer, g_buffer = np.empty(t.size), np.empty(out.shape)  # (no allocation per block)
        for j, k, lo, hi, step in self._steps(bounds):
            if local is None:
                local = np.arange(step)
            piece = np.repeat(local[: k - j], runs[j:k])
            rows = slice(first + j, first + k)
            block = out[lo:hi]
            s = s_buffer[: hi - lo]
            origin[rows].take(piece, out=s, mode="wrap")
            np.subtract(t[lo:hi], s, out=s)
            if units is not None:
                np.ldexp(s, -units[0], out=s)
            if block.ndim > 1:
                s = s[:, None]
            gathered = g_buffer[: hi - lo]
            columns[-1][rows].take(piece, axis=0, out=block, mode="wrap")
            for col in columns[-2::-1]:  # Horner
                block *= s
                col[rows].take(piece, axis=0, out=gathered, mode="wrap")
                block += gathered

    def _evaluate_runs(self, t, out, columns, first, bounds, runs):
        """:meth:`_evaluate_sorted` for long runs (many points per piece): np.repeat
        of every column, whose copy loop then hardly ever mispredicts. Horner sums
        into the repeated arrays and the last sum straight into ``out`` (no copy of
        the top column into ``out`` first: 0.2-0.5 ms less at n = 1e3, 1e6 points)."""
        origin, units = self._origin, self._units
        for j, k, lo, hi, _ in self._steps(bounds):
            r = runs[j:k]
            rows = slice(first + j, first + k)
            block = out[lo:hi]
            s = np.repeat(origin[rows], r)
            np.subtract(t[lo:hi], s, out=s)
            if units is not None:
                np.ldexp(s, -units[0], out=s)
            if block.ndim > 1:
                s = s[:, None]
            acc = np.repeat(columns[-1][rows], r, axis=0)
            if len(columns) == 1:
                block[...] = acc
                continue
            for i in range(len(columns) - 2, -1, -1):  # Horner; the last sum into out
                acc *= s
                np.add(acc, np.repeat(columns[i][rows], r, axis=0), out=block if i == 0 else acc)

    def _evaluate_block(self, t, out, columns):
        size = t.size
        if size > 1 and not (t[1:] >= t[:-1]).all():
            piece = self._locate(t)
            gather = lambda col: np.take(col, piece, axis=0)  # noqa: E731
        else:
            # Sorted points (plots): each piece holds a run of consecutive points, so
            # np.repeat of the table slice replaces the per-point search and gathers.
            first, last = np.searchsorted(self._breaks, t[[0, -1]], side="right")
            bounds = np.searchsorted(t, self._breaks[first:last], side="left")
            runs = np.diff(bounds, prepend=0, append=size)
            rows = slice(first, last + 1)
            gather = lambda col: np.repeat(col[rows], runs, axis=0)  # noqa: E731
        s = t - gather(self._origin)
        if self._units is not None:
            s = np.ldexp(s, -self._units[0])
        if out.ndim > 1:
            s = s[:, None]
        out[...] = gather(columns[-1])
        for col in columns[-2::-1]:  # Horner
            out *= s
            out += gather(col)

    def _locate(self, t):
        """Extended-table piece of each point: #(breakpoints <= t), exactly
        (:func:`lecture_splines._ppoly.locate`, the bucket search; same answer as
        ``np.searchsorted(breaks, t, side="right")``, bit for bit)."""
        if self._buckets is None:
            self._buckets = self._bucket_table()
        return locate(self._buckets, self._breaks, t)

    def _bucket_table(self):
        return bucket_table(self._breaks, self._x[0], self._x[-1],
                            _BUCKETS_PER_BREAKPOINT, _MAX_BUCKET_LOAD)


# From this many points per piece on (on average), sorted evaluation repeats the
# columns themselves rather than a piece index, and counts the (few) breakpoints
# among all points at once rather than by superblocks (see _evaluate_sorted).
_LONG_RUNS = 32
# Data scales 2^e with |e| <= _MODERATE are used as they are (see __init__).
_MODERATE = 64
# Sorted evaluation locates every _SAMPLE-th point (a power of two) by the bucket
# search and evaluates superblocks of _SUPER such windows (65 536 points, 512 kB of
# point values, which stay in the L2 cache while the superblock's breakpoints are
# counted and its points evaluated). Chosen side by side at n = 1e5, 1e6 sorted
# points (random and uniform nodes): windows of 32 / 64 / 128 / 256 points took
# 11.9 / 10.0 / 9.5 / 9.6 ms, superblocks of 32k / 64k / 128k / 256k points
# 9.7 / 9.5 / 9.5 / 10.6 ms (scipy 12.1 ms).
_SAMPLE = 128
_SUPER = 512


def _count_below(t, keys, lo):
    """``np.searchsorted(t, keys, side="left")`` for sorted t and keys, given for each
    key the first of its _SAMPLE candidate counts: ``lo`` (modified in place) with
    t[lo - 1] < key <= t[lo + _SAMPLE - 1] (beyond the end of t: t[-1] >= key).
    Branchless halvings: log2(_SAMPLE) gathers and comparisons per key."""
    value = np.empty(keys.size)
    below = np.empty(keys.size, dtype=bool)
    step = np.empty_like(lo)
    half = _SAMPLE // 2
    while half >= 1:  # lower bound among the _SAMPLE candidates
        if half > t.size:  # (a short last superblock) every probe lo + half - 1 >= t.size
            half //= 2
            continue
        # t[half - 1:][lo] = t[lo + half - 1]; past the end: t[-1] >= every key
        t[half - 1:].take(lo, out=value, mode="clip")
        np.less(value, keys, out=below)
        np.multiply(below, half, out=step)
        lo += step
        half //= 2
    return lo


def _exponent(value: float) -> int:
    """e with 2^(e-1) <= value < 2^e (0 for 0): dividing by 2^e is exact."""
    return math.frexp(value)[1] if value > 0 else 0  # (math: a tenth of np.frexp's cost)


def _table(h, y, delta, c):
    """The extended table ``[power, piece]`` with pieces 1..n filled (a, b, d from c by
    the generated :func:`~lecture_splines.symbolic.natural.coefficient_formulas`);
    ``h`` is already shaped against ``y``. Piece n + 1 (the point b) and pieces 0 and
    n + 2 (the continuations) are filled by the caller."""
    n = delta.shape[0]
    table = np.empty((4, n + 3) + y.shape[1:])
    table[2, 1:-2] = c[:-1]
    coefficients = codegen.natural_coefficient_function()
    table[0, 1:-2], table[1, 1:-2], table[3, 1:-2] = coefficients(h, y[:-1], delta, c[:-1], c[1:])
    return table


def _node_b(table, h):
    """Piece n + 1 of ``table``, the point b alone: S_{n-1} re-expanded about b, with
    the derivatives that Horner's rule gives at s = h_{n-1} (so the first, second and
    third derivative at b are the last piece's, bit for bit, as before b had a piece
    of its own). Its constant term, y_n, is set by the caller."""
    _, b, c, d = table[:, -3]
    table[1, -2] = ((d * 3) * h + c * 2) * h + b  # S'(b)
    table[2, -2] = ((d * 6) * h + c * 2) / 2  # S''(b) / 2
    table[3, -2] = d


def check_data(x, y):
    """Validated read-only float copies of the nodes ``x`` and the values ``y``.

    Raises ValueError / TypeError naming the argument: x not 1-D, fewer than 2
    nodes, not finite, not strictly increasing; y not of shape (n + 1,) or (n + 1, k)
    with k >= 1, not finite; non-real input.
    """
    return _check_data(x, y)[:2]


def _check_data(x, y):
    """:func:`check_data`, and min y, max y (floats) as well.

    The passes over the data are shared: strictly increasing x is finite when its
    two ends are (a NaN fails every comparison); y is finite when its min and max
    are (both propagate a NaN). Only bad data take the passes that name the entry.
    """
    x = as_real_array(x, "x")
    if x.ndim != 1:
        raise ValueError(f"x must be a 1-D array of nodes, got shape {x.shape}")
    if x.size < 2:
        raise ValueError(f"x must have at least 2 nodes, got {x.size}")
    if not (np.isfinite(x[0]) and np.isfinite(x[-1]) and (x[1:] > x[:-1]).all()):
        check_finite(x, "x")
        check_strictly_increasing(x, "x")
    y = as_real_array(y, "y")
    if y.ndim not in (1, 2):
        raise ValueError(f"y must have shape (n + 1,) or (n + 1, k), got shape {y.shape}")
    if y.shape[0] != x.size:
        raise ValueError(
            f"y must have len(x) = {x.size} rows (one per node), got {y.shape[0]}"
        )
    if y.ndim == 2 and y.shape[1] == 0:
        raise ValueError(f"y must have at least one column, got shape {y.shape}")
    y_min, y_max = float(y.min()), float(y.max())
    if not (np.isfinite(y_min) and np.isfinite(y_max)):
        check_finite(y, "y")
    x = np.array(x, dtype=float)
    y = np.array(y, dtype=float)
    x.flags.writeable = False
    y.flags.writeable = False
    return x, y, y_min, y_max
