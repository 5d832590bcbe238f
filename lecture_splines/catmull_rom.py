"""Catmull-Rom curves with tension tau (lecture: "Krzywe sklejane Catmulla-Roma").

Segment j of the curve joins ``p_j`` (local u = 0) and ``p_{j+1}`` (u = 1) and is

    p(u) = [1 u u^2 u^3] M(tau) [p_{j-1} p_j p_{j+1} p_{j+2}]^T,

the cubic with p'(0) = tau (p_{j+1} - p_{j-1}) and p'(1) = tau (p_{j+2} - p_j).
M(tau) is derived in :mod:`lecture_splines.symbolic.catmull_rom` (the derivation's
segment "i" is our segment j = i - 1) and turned into numbers by
:func:`lecture_splines.codegen.catmull_rom_matrix`; it is never typed here.

The end rules only choose the two phantom points p_{-1} and p_{n+1} that the first
and the last segment need (or, for a closed curve, wrap the indices around).

With ``alpha > 0`` (centripetal 0.5, chordal 1) the knots are the cumulative
|p_{j+1} - p_j|^alpha and every segment has its own matrix
M(tau, Delta_{j-1}, Delta_j, Delta_{j+1}), derived in
:func:`lecture_splines.symbolic.catmull_rom.nonuniform_matrix` (a Hermite segment
whose tangents are 2 tau times the slope of the parabola through the point and its
neighbours at their knots). Tests: ``tests/test_catmull_rom.py`` (uniform) and
``tests/test_catmull_rom_alpha.py`` (alpha).
"""
from __future__ import annotations

import numpy as np

from . import codegen
from .i18n import get_language, ngettext
from .i18n import gettext as _
from ._ppoly import derivative_coefficients, horner_rows
from ._validate import (
    as_points,
    as_real_array,
    check_choice,
    check_nu,
    check_real,
    chord_lengths,
    exponent,
)

__all__ = ["CatmullRom"]

#: The end rules and the phantom points they use (p_{-1}, p_{n+1}).
ENDS = ("lecture", "closed", "reflected")


def _extended_points(points: np.ndarray, ends: str) -> np.ndarray:
    """The points with one phantom point before and two or one after, per end rule.

    Row j of the result is p_{j-1}, so segment j uses rows j..j+3.
    """
    if ends == "closed":
        # p_{-1} = p_n, p_{n+1} = p_0, p_{n+2} = p_1: n + 1 segments, the last closing.
        return np.concatenate([points[-1:], points, points[:2]])
    if ends == "lecture":
        # p_{-1} = p_0 gives the slide's end tangent tau (p_1 - p_0).
        first, last = points[0], points[-1]
    else:  # reflected: p_{-1} = 2 p_0 - p_1 gives the tangent 2 tau (p_1 - p_0)
        first = 2 * points[0] - points[1]
        last = 2 * points[-1] - points[-2]
    return np.concatenate([first[None], points, last[None]])


def _check_alpha(alpha) -> float:
    """alpha = None or 0: uniform; otherwise a finite real number >= 0."""
    if alpha is None:
        return 0.0
    alpha = check_real(alpha, "alpha")
    if alpha < 0:
        raise ValueError(f"alpha must be >= 0 (0 uniform, 0.5 centripetal, 1 chordal), got {alpha}")
    return alpha


def _knot_intervals(points: np.ndarray, alpha: float, closed: bool) -> np.ndarray:
    """Delta_j = |p_{j+1} - p_j|^alpha for every segment (closed: also p_n -> p_0).

    Without overflow or underflow on the way (:func:`~lecture_splines._validate.
    chord_lengths`, then the power taken on mantissa and exponent separately), so
    points 1e-300 apart or coordinates near 1e300 work whenever Delta_j itself is
    representable.
    """
    ends = np.concatenate([points, points[:1]]) if closed else points
    d, e = chord_lengths(ends)  # |p_{j+1} - p_j| = d_j 2^e
    with np.errstate(over="ignore", under="ignore", divide="ignore"):
        if e == 0:
            delta = d**alpha
        else:  # (m 2^k)^alpha = m^alpha 2^(alpha k), k = e + exponent of d_j
            m, k = np.frexp(d)
            z = alpha * (k + e)
            zi = np.floor(z)
            delta = np.ldexp(m**alpha * np.exp2(z - zi), zi.astype(int))
            delta[d == 0] = 0.0
    # (min > 0 and max < inf fail for NaN too: both reductions propagate it)
    if not (delta.min() > 0 and delta.max() < np.inf):
        j = int(np.flatnonzero(~(delta > 0) | ~np.isfinite(delta))[0])
        k = (j + 1) % len(points)
        if (points[j] == points[k]).all():
            raise ValueError(
                f"points must not repeat consecutively when alpha > 0 (the knot interval "
                f"|p_{{j+1}} - p_j|^alpha would be 0); points[{k}] = points[{j}] = "
                f"{points[j].tolist()}"
            )
        if delta[j] == 0:
            raise ValueError(
                f"points[{k}] and points[{j}] are too close for alpha = {alpha}: the knot "
                f"interval |points[{k}] - points[{j}]|^alpha underflows to 0"
            )
        raise ValueError(
            f"points: the knot interval |points[{k}] - points[{j}]|^alpha overflows "
            f"for alpha = {alpha}"
        )
    return delta


def _extended_intervals(delta: np.ndarray, ends: str) -> np.ndarray:
    """Intervals matching ``_extended_points``: entry j is Delta_{j-1}.

    The phantom points of the open end rules get the interval of their neighbour
    segment, so the tangent rule gives tau (p_1 - p_0) / Delta_0 ("lecture") and
    2 tau (p_1 - p_0) / Delta_0 ("reflected"): the uniform rules with the chord
    divided by its interval.
    """
    if ends == "closed":
        return np.concatenate([delta[-1:], delta, delta[:1]])
    return np.concatenate([delta[:1], delta, delta[-1:]])


@codegen.builder
def _nonuniform_functions():
    """Numeric (matrix, tangent) from the derivation, built once per process.

    ``matrix(tau, D_{j-1}, D_j, D_{j+1})`` -> 16 entries of M row by row;
    ``tangent(tau, q_{-1}, q_0, q_1, D_-, D_+)``. (The basis functions, which only
    :meth:`CatmullRom.evaluate_by_basis` needs, are :func:`_nonuniform_basis_function`:
    deriving them in Horner form is most of the SymPy work, so a curve does not pay it.)
    """
    from .symbolic import catmull_rom as sym

    matrix = codegen.lambdify((sym.tau, *sym.deltas), list(sym.nonuniform_matrix()))
    tangent = codegen.lambdify((sym.tau, *sym.tangent_points, *sym.tangent_deltas), sym.nonuniform_tangent())
    return matrix, tangent


@codegen.builder
def _nonuniform_basis_function():
    """``basis(u, tau, D_{j-1}, D_j, D_{j+1})`` -> b1..b4 (Horner in u), once per process."""
    from .symbolic import catmull_rom as sym

    return codegen.lambdify_horner((sym.u, sym.tau, *sym.deltas),
                                   sym.nonuniform_basis_functions(), wrt=sym.u)


def _stack(values, shape) -> np.ndarray:
    """Generated entries (scalars for constant ones, arrays otherwise) as one array,
    shape ``shape + (len(values),)`` (each entry broadcast into its column)."""
    out = np.empty((len(values),) + tuple(shape))
    for k, v in enumerate(values):  # (a seventh of np.stack of broadcast_to's time)
        out[k] = v
    return np.ascontiguousarray(np.moveaxis(out, 0, -1))


def _checked_parameters(t, hi, shown):
    """t as an array and its flat view, all within [0, hi] (``shown`` in the message)."""
    t = as_real_array(t, "t")
    flat = t.ravel()
    # Written so that NaN fails too.
    bad = ~((flat >= 0) & (flat <= hi))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        if t.ndim == 0:
            where = "t"
        elif t.ndim == 1:
            where = f"t[{i}]"
        else:
            where = f"t[{tuple(int(k) for k in np.unravel_index(i, t.shape))}]"
        raise ValueError(f"t must be within the parameter range [0, {shown}]; {where} = {flat[i]}")
    return t, flat


def _uniform_pieces(flat, n_segments):
    """Segment index and local u for the knots 0, 1, 2, ...: the segment is floor(t),
    no search needed; t = n belongs to the last segment (u = 1)."""
    piece = np.minimum(flat.astype(np.intp), n_segments - 1)
    return piece, flat - piece


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr.flags.writeable = False
    return arr


# A curve whose coefficients c_1..c_3 exceed _GROWTH times the extent of its points
# cannot be evaluated faithfully: Horner's rounding errors, ~eps sum |c_k|, would be
# above ~1e-7 of the extent, so the curve would miss the very points it joins.
_GROWTH = 1e9
# With alpha > 0 the culprit is tau beyond this, else the intervals.
_TAU_MAX = 1e6
_EPS, _TINY = float(np.finfo(float).eps), float(np.finfo(float).tiny)


def _checked_table(coefficients, tangents, ext, e, shifts, culprit):
    """Coefficients and tangents (computed for the points divided by 2^e) in the
    points' units, read-only; a ValueError naming the argument at fault when they
    overflow or when evaluation could not reproduce the points.

    ``tangents`` is a list of arrays, entry i in units of 2^(e + shifts[i]);
    ``culprit`` begins the message for coefficients that are too large for the
    (normalized) points, i.e. the fault of the tension (or of the intervals).
    """
    with np.errstate(over="ignore", invalid="ignore"):
        # (never below the rounding level of the coordinates themselves)
        extent = max(float((ext.max(axis=0) - ext.min(axis=0)).max()),
                     _EPS * float(np.abs(ext).max()), _TINY)
        growth = np.abs(coefficients[:, 1:]).sum(axis=1)
        ok = bool(np.isfinite(growth).all()) and all(np.isfinite(t).all() for t in tangents)
    if not ok or growth.max(initial=0.0) > _GROWTH * extent:
        ratio = growth.max() / extent if ok else np.inf
        raise ValueError(
            f"{culprit}: the curve's coefficients are {ratio:.3g} times the extent of the "
            f"points (at most {_GROWTH:g}), so evaluation could not reproduce the points"
        )
    with np.errstate(over="ignore"):
        c = np.ldexp(coefficients, e)
        bound = np.abs(c).sum(axis=1)  # Horner stays finite for |u| <= 1
        out = [np.ldexp(t, e + shift) for t, shift in zip(tangents, shifts)]
    if not (np.isfinite(bound).all() and all(np.isfinite(t).all() for t in out)):
        raise ValueError(
            f"points: coordinates up to {np.ldexp(np.max(np.abs(ext)), e):.3g} make the "
            f"curve overflow (its coefficients or tangents exceed the floating-point range)"
        )
    return _readonly(c), [_readonly(np.array(t)) for t in out]


class CatmullRom:
    r"""Catmull-Rom curve through ``points`` with tension ``tau``, uniform or not.

    The tangent at every inner point is :math:`\tau (p_{i+1} - p_{i-1})`; segment j
    is the cubic joining ``points[j]`` and ``points[j + 1]`` for the global parameter
    :math:`t \in [j, j + 1]` (local :math:`u = t - j`), built from the derived basis
    matrix :math:`M(\tau)` (lecture, slide "Krzywe sklejane Catmulla-Roma").

    Parameters
    ----------
    points : array_like, shape (n + 1, d)
        The points :math:`p_0, \dots, p_n` to interpolate, n + 1 >= 2, any d >= 1.
    tau : float, optional
        Tension. 0.5 is the classical Catmull-Rom curve; 0 gives zero tangents
        (the curve stops at every point); tau < 0 or tau > 1 are allowed and show
        what goes wrong (loops, overshoot).
    ends : {"lecture", "closed", "reflected"}, optional
        End rule.

        - ``"lecture"``: tangents :math:`\tau (p_1 - p_0)` and
          :math:`\tau (p_n - p_{n-1})` at the ends, as the slide says (the derived
          formula with phantom points :math:`p_{-1} = p_0`, :math:`p_{n+1} = p_n`).
        - ``"closed"``: a closed curve with n + 1 segments, t in [0, n + 1], the last
          segment joining :math:`p_n` back to :math:`p_0`; indices are cyclic, so
          every tangent is :math:`\tau (p_{i+1} - p_{i-1})`. With two points the
          cyclic neighbours coincide, so both tangents are zero and the curve runs
          along the chord from p0 to p1 and back.
        - ``"reflected"``: phantom points :math:`2 p_0 - p_1` and
          :math:`2 p_n - p_{n-1}` (mirror images of the neighbours), giving the end
          tangents :math:`2\tau (p_1 - p_0)` and :math:`2\tau (p_n - p_{n-1})`. With
          tau = 0.5 these are the chords, so equally spaced points on a line give
          that line at uniform speed.

        With alpha > 0 the phantom points get the interval of their neighbour, so
        the end tangents are the same rules with the chord divided by its
        interval: :math:`\tau (p_1 - p_0)/\Delta_0` and twice that.
    alpha : float or None, optional
        Parameterization. None or 0: uniform (t in [0, n], the lecture's curve,
        computed exactly as without ``alpha``); 0.5 centripetal; 1 chordal. For
        alpha > 0 the knots are :math:`t_0 = 0`,
        :math:`t_{j+1} = t_j + \Delta_j`, :math:`\Delta_j = |p_{j+1} - p_j|^\alpha`
        (closed curves add :math:`|p_0 - p_n|^\alpha`), the global parameter t runs
        over ``grid`` and segment j is the cubic on :math:`[t_j, t_{j+1}]` with
        :math:`u = (t - t_j)/\Delta_j`. The tangent at :math:`p_i` (a derivative
        in t) is :math:`2\tau` times the slope of the parabola through
        :math:`p_{i-1}, p_i, p_{i+1}` at their knots,

        .. math:: m_i = 2\tau\,\frac{\Delta_i v_{i-1} + \Delta_{i-1} v_i}
                  {\Delta_{i-1} + \Delta_i}, \qquad
                  v_j = \frac{p_{j+1} - p_j}{\Delta_j},

        which is :math:`\tau (p_{i+1} - p_{i-1})` for unit intervals; for
        tau = 1/2 it is the curve of Barry and Goldman's pyramid and of
        ``splines.CatmullRom(alpha=...)``. Consecutive points must differ.

    Attributes
    ----------
    points : ndarray, shape (n + 1, d)
    tau : float
    ends : str
    alpha : float
        0.0 for the uniform curve (``alpha=None`` or 0).
    grid : ndarray, shape (n_segments + 1,)
        The knots :math:`t_j`: 0, 1, ..., n_segments for the uniform curve.
    basis_matrix : ndarray, shape (4, 4) or (n_segments, 4, 4)
        :math:`M(\tau)`; row k holds the weights of
        :math:`p_{j-1}, p_j, p_{j+1}, p_{j+2}` in :math:`c_k`. For alpha > 0 each
        segment has its own matrix :math:`M(\tau, \Delta_{j-1}, \Delta_j, \Delta_{j+1})`.
    coefficients : ndarray, shape (n_segments, 4, d)
        ``coefficients[j, k]`` is :math:`c_k` of segment j, so segment j is
        :math:`\sum_k c_k u^k` (ascending powers of the local u, as in the lecture).
    tangents : ndarray, shape (n + 1, d)
        The tangent (derivative with respect to t) at every point.
    n_segments : int
        n for open curves, n + 1 for closed ones.
    domain : tuple of float
        The parameter range ``(grid[0], grid[-1])``: ``(0, n_segments)`` if uniform.

    Notes
    -----
    The arrays are read-only: a curve is built once; build a new one for new points.
    Evaluation uses the coefficient table and Horner's rule;
    :meth:`evaluate_by_basis` is the lecture's :math:`u^T M p` form, kept for
    teaching and tested equal.

    Examples
    --------
    >>> import numpy as np
    >>> from lecture_splines import CatmullRom
    >>> cr = CatmullRom([[0, 0], [1, 2], [3, 3], [4, 1], [6, 2]], tau=0.5)
    >>> cr.domain
    (0.0, 4.0)
    >>> cr([0, 1, 1.5])
    array([[0.  , 0.  ],
           [1.  , 2.  ],
           [2.  , 2.75]])
    >>> cr(1, nu=1)          # tau (p2 - p0)
    array([1.5, 1.5])
    >>> cr.coefficients.shape
    (4, 4, 2)
    >>> cc = CatmullRom([[0, 0], [1, 0], [1, 4], [2, 4]], alpha=0.5)   # centripetal
    >>> cc.grid
    array([0., 1., 3., 4.])
    >>> cc(cc.grid[1:3])
    array([[1., 0.],
           [1., 4.]])
    """

    def __init__(self, points, tau=0.5, ends="lecture", alpha=None):
        points = as_points(points, "points", min_count=2).copy()
        self.tau = check_real(tau, "tau")
        self.ends = check_choice(ends, "ends", ENDS)
        self.alpha = _check_alpha(alpha)
        self.points = _readonly(points)

        # Built from the points divided by 2^e ~ max |p| (exact), then scaled back:
        # nothing overflows unless the curve itself does, whatever the units.
        self._e = exponent(float(np.abs(points).max()))
        ext = _extended_points(np.ldexp(points, -self._e), self.ends)
        n_seg = len(points) if self.ends == "closed" else len(points) - 1
        # windows[j] = (p_{j-1}, p_j, p_{j+1}, p_{j+2}): the four points of segment j.
        windows = np.stack([ext[k : k + n_seg] for k in range(4)], axis=1)
        self.n_segments = n_seg
        self._by_power = {}  # nu -> derivative table, power-major, built on first use
        if self.alpha == 0:
            self._uniform(ext, windows)
        else:
            self._nonuniform(ext, windows)

    def _uniform(self, ext, windows):
        """The lecture's curve: one M(tau) for all segments, knots 0, 1, ..., n."""
        n_seg = self.n_segments
        self.basis_matrix = _readonly(codegen.catmull_rom_matrix(self.tau))
        # c = M p for every segment at once; einsum keeps BLAS (and its threads) out.
        with np.errstate(over="ignore", invalid="ignore"):
            coefficients = np.einsum("kl,jld->jkd", self.basis_matrix, windows)
            # The tangent rule itself, from the same phantom points (tests hold it equal
            # to the derivative of the coefficient table at every joint).
            count = len(self.points)
            tangents = self.tau * (ext[2 : count + 2] - ext[:count])
        culprit = f"tau: |tau| = {abs(self.tau):g} is too large"
        self.coefficients, (self.tangents,) = _checked_table(
            coefficients, [tangents], ext, self._e, [0], culprit
        )
        self.grid = _readonly(np.arange(n_seg + 1, dtype=float))
        self.domain = (0.0, float(n_seg))
        self._intervals = None

    def _nonuniform(self, ext, windows):
        """Knots from |p_{j+1} - p_j|^alpha; one derived M(tau, Deltas) per segment."""
        n_seg, count = self.n_segments, len(self.points)
        delta = _knot_intervals(self.points, self.alpha, self.ends == "closed")
        # M is homogeneous of degree 0 in the intervals and the tangents of degree -1,
        # so both are formed from the intervals divided by 2^g ~ max Delta (exact).
        g = exponent(float(delta.max()))
        ext_delta = _extended_intervals(np.ldexp(delta, -g), self.ends)
        matrix, tangent = _nonuniform_functions()
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            # M[j] = M(tau, Delta_{j-1}, Delta_j, Delta_{j+1}), shape (n_seg, 4, 4).
            entries = matrix(self.tau, *(ext_delta[k : k + n_seg] for k in range(3)))
            M = _stack(entries, (n_seg,)).reshape(n_seg, 4, 4)
            coefficients = np.einsum("jkl,jld->jkd", M, windows)
            tangents = tangent(
                self.tau, ext[:count], ext[1 : count + 1], ext[2 : count + 2],
                ext_delta[:count, None], ext_delta[1 : count + 1, None],
            )
            if tangents.shape != self.points.shape:
                tangents = np.broadcast_to(tangents, self.points.shape)
        if abs(self.tau) > _TAU_MAX:
            culprit = f"tau: |tau| = {abs(self.tau):g} is too large"
        else:
            culprit = (f"points: the knot intervals |p_(j+1) - p_j|^alpha are too uneven "
                       f"for alpha = {self.alpha:g}")
        self.coefficients, (self.tangents,) = _checked_table(
            coefficients, [tangents], ext, self._e, [-g], culprit
        )
        if not np.isfinite(M).all():
            raise ValueError(f"{culprit} (the basis matrices overflow)")
        self.basis_matrix = _readonly(M)
        grid = np.empty(len(delta) + 1)
        grid[0] = 0.0
        np.cumsum(delta, out=grid[1:])
        if not np.isfinite(grid[-1]):
            raise ValueError(
                f"points: the knots (cumulative |p_(j+1) - p_j|^alpha) overflow for "
                f"alpha = {self.alpha:g}"
            )
        if not (grid[1:] > grid[:-1]).all():
            j = int(np.flatnonzero(~(grid[1:] > grid[:-1]))[0])
            k = (j + 1) % count
            raise ValueError(
                f"points[{k}] is too close to points[{j}] for alpha = {self.alpha:g}: their "
                f"knot interval {delta[j]:.3g} vanishes next to the knot t_{j} = {grid[j]:.3g}"
            )
        self.grid = _readonly(grid)
        self.domain = (0.0, float(self.grid[-1]))
        self._intervals = delta
        self._ext_intervals = ext_delta

    def _table(self, nu: int) -> np.ndarray:
        if nu not in self._by_power:
            c = derivative_coefficients(self.coefficients, nu)
            if self._intervals is not None and nu:
                # d/dt = (1 / Delta_j) d/du on segment j (divided nu times: Delta**nu
                # may overflow where the derivative does not).
                c = c.copy()
                with np.errstate(over="ignore", under="ignore"):
                    for _ in range(nu):
                        c /= self._intervals[:, None, None]
            self._by_power[nu] = np.ascontiguousarray(c.transpose(1, 0, 2))
        return self._by_power[nu]

    def __repr__(self) -> str:
        count, dim = self.points.shape
        if self._intervals is None:
            return (
                f"CatmullRom({count} points in {dim}-D, tau={self.tau:g}, ends={self.ends!r}, "
                f"{self.n_segments} segments, t in [0, {self.n_segments}])"
            )
        return (
            f"CatmullRom({count} points in {dim}-D, tau={self.tau:g}, ends={self.ends!r}, "
            f"alpha={self.alpha:g}, {self.n_segments} segments, t in [0, {self.domain[1]:.6g}])"
        )

    def __str__(self) -> str:
        """What :func:`print` and the notebook show: the repr's summary in the course's
        language (:func:`.set_language`); in English the repr itself."""
        if get_language() == "en":
            return repr(self)
        count, dim = self.points.shape
        parts = [ngettext("{n} point in {d}-D", "{n} points in {d}-D", count).format(n=count, d=dim),
                 f"tau={self.tau:g}", f"ends={self.ends!r}"]
        end = self.n_segments if self._intervals is None else self.domain[1]
        if self._intervals is not None:
            parts.append(f"alpha={self.alpha:g}")
        parts.append(ngettext("{n} segment", "{n} segments", self.n_segments).format(n=self.n_segments))
        parts.append(_("t in [0, {end}]").format(end=f"{end:.6g}"))
        return f"CatmullRom({', '.join(parts)})"

    def _repr_pretty_(self, printer, cycle) -> None:
        printer.text(str(self))

    def _locate(self, t):
        """Validated t -> (t array, segment index, local u), all flattened."""
        if self._intervals is None:
            t, flat = _checked_parameters(t, self.n_segments, self.n_segments)
            return (t, *_uniform_pieces(flat, self.n_segments))
        hi = self.domain[1]
        t, flat = _checked_parameters(t, hi, f"{hi:.10g}")
        piece = np.searchsorted(self.grid, flat, side="right") - 1
        np.clip(piece, 0, self.n_segments - 1, out=piece)
        return t, piece, (flat - self.grid[piece]) / self._intervals[piece]

    def __call__(self, t, nu=0):
        """Values (``nu=0``) or derivatives with respect to t (``nu=1, 2, 3``).

        Parameters
        ----------
        t : float or array_like
            Parameters in ``[0, n_segments]`` (uniform) or ``[0, grid[-1]]``.
        nu : int, optional
            Derivative order 0..3. At a joint t = t_j the segment starting there is
            used; this matters only for nu = 2, 3 (the curve is C1, not C2).

        Returns
        -------
        ndarray, shape ``t.shape + (d,)``
        """
        nu = check_nu(nu, 3)
        t, piece, u = self._locate(t)
        out = horner_rows(self._table(nu), piece, u)
        return out.reshape(t.shape + (self.points.shape[1],))

    def evaluate_by_basis(self, t):
        """Values via the basis functions: p(u) = b1 p_{j-1} + b2 p_j + b3 p_{j+1} + b4 p_{j+2}.

        The lecture's form ``[1 u u^2 u^3] M p`` with b1..b4 from
        :func:`lecture_splines.codegen.catmull_rom_basis` (alpha > 0: the derived
        :func:`~lecture_splines.symbolic.catmull_rom.nonuniform_basis_functions`);
        slower than ``self(t)``, which it equals.
        """
        t, piece, u = self._locate(t)
        ext = _extended_points(self.points, self.ends)
        if self._intervals is None:
            weights = codegen.catmull_rom_basis(u, self.tau)  # (m, 4)
        else:
            basis = _nonuniform_basis_function()
            d = self._ext_intervals
            weights = _stack(basis(u, self.tau, d[piece], d[piece + 1], d[piece + 2]), u.shape)
        out = sum(weights[:, k, None] * ext[piece + k] for k in range(4))
        return out.reshape(t.shape + (self.points.shape[1],))
