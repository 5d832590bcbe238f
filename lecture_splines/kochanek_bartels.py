r"""Kochanek-Bartels (TCB) curves: the lecture's tau rule with tension, continuity, bias.

Segment j joins ``p_j`` (u = 0) and ``p_{j+1}`` (u = 1) for t in [j, j + 1] and is the
cubic with :math:`p'(0) = d^{out}_j`, :math:`p'(1) = d^{in}_{j+1}`, where

.. math:: d^{out,in}_i = \frac{1 - T_i}{2}\big[(1 + B_i)(1 \pm C_i)(p_i - p_{i-1})
          + (1 - B_i)(1 \mp C_i)(p_{i+1} - p_i)\big].

With C = B = 0 and T = 1 - 2 tau this is :class:`~lecture_splines.CatmullRom`
(tested exactly). The per-segment matrix and the tangent rules are derived in
:mod:`lecture_splines.symbolic.kochanek_bartels`; the end rules (phantom points) and
the evaluator are the ones of :mod:`lecture_splines.catmull_rom`.
Tests: ``tests/test_kochanek_bartels.py``.
"""
from __future__ import annotations

import numpy as np

from . import codegen
from ._ppoly import horner_rows, power_major
from ._validate import as_points, as_real_array, check_choice, check_finite, check_nu, exponent
from .catmull_rom import (
    ENDS,
    _checked_parameters,
    _checked_table,
    _extended_points,
    _readonly,
    _stack,
    _uniform_pieces,
)

__all__ = ["KochanekBartels"]


@codegen.builder
def _functions():
    """Numeric (matrix, outgoing, incoming) from the derivation, built once per process.

    ``matrix(T0, C0, B0, T1, C1, B1)`` -> the 16 entries of M row by row;
    ``outgoing(q_{-1}, q_0, q_1, T, C, B)`` and ``incoming(...)`` the tangent rules.
    """
    from .symbolic import kochanek_bartels as kb

    matrix = codegen.lambdify((*kb.tcb_start, *kb.tcb_end), list(kb.kb_matrix()))
    args = (kb.q_m, kb.q_0, kb.q_p, kb.T, kb.C, kb.B)
    rules = [eq.rhs for eq in kb.kb_tangent_rules().values()]  # (out, in)
    outgoing, incoming = (codegen.lambdify(args, r) for r in rules)
    return matrix, outgoing, incoming


def _check_tcb(tcb, count: int) -> np.ndarray:
    """One (T, C, B) triple for every point, shape (count, 3)."""
    arr = as_real_array(tcb, "tcb")
    if arr.shape == (3,):
        arr = np.broadcast_to(arr, (count, 3))
    elif arr.shape != (count, 3):
        raise ValueError(
            f"tcb must be one triple (T, C, B) of shape (3,) or one per point of shape "
            f"(n + 1, 3) = ({count}, 3), got shape {arr.shape}"
        )
    check_finite(arr, "tcb")
    return np.array(arr, dtype=float)


class KochanekBartels:
    r"""Kochanek-Bartels curve through ``points`` with tension, continuity, bias per point.

    Parameters
    ----------
    points : array_like, shape (n + 1, d)
        The points :math:`p_0, \dots, p_n`, n + 1 >= 2, any d >= 1.
    tcb : array_like, shape (3,) or (n + 1, 3), optional
        (T, C, B) for every point, or one triple for all. T = C = B = 0 is the
        Catmull-Rom curve with tau = 1/2. T -> 1 tightens (zero tangents), T < 0
        loosens; C != 0 gives a corner (incoming != outgoing tangent); B tilts the
        tangent towards the previous (B > 0) or the next (B < 0) chord. Any finite
        values are accepted; the usual range is [-1, 1].
    ends : {"lecture", "closed", "reflected"}, optional
        The end rules of :class:`~lecture_splines.CatmullRom` (phantom points
        :math:`p_{-1} = p_0` / reflected / cyclic); the end points' own TCB values
        apply to the phantom neighbours too, so ``"lecture"`` gives
        :math:`d^{out}_0 = \frac{(1-T_0)(1-B_0)(1-C_0)}{2} (p_1 - p_0)`.

    Attributes
    ----------
    points : ndarray, shape (n + 1, d)
    tcb : ndarray, shape (n + 1, 3)
    ends : str
    incoming, outgoing : ndarray, shape (n + 1, d)
        :math:`d^{in}_i` (end of the segment arriving at :math:`p_i`) and
        :math:`d^{out}_i` (start of the segment leaving it), derivatives in t.
    basis_matrix : ndarray, shape (n_segments, 4, 4)
        The derived :math:`M(T_j, C_j, B_j, T_{j+1}, C_{j+1}, B_{j+1})` of every segment.
    coefficients : ndarray, shape (n_segments, 4, d)
        c_k of each segment in powers of the local u = t - j.
    n_segments : int
    domain : tuple of float
        ``(0, n_segments)``.

    Examples
    --------
    >>> kb = KochanekBartels([[0, 0], [1, 2], [3, 3], [4, 1]], tcb=(0, 0.5, 0))
    >>> kb.outgoing[1], kb.incoming[1]
    (array([1.25, 1.75]), array([1.75, 1.25]))
    >>> kb(1.5)
    array([2.   , 2.875])
    """

    def __init__(self, points, tcb=(0, 0, 0), ends="lecture"):
        points = as_points(points, "points", min_count=2).copy()
        self.ends = check_choice(ends, "ends", ENDS)
        self.tcb = _readonly(_check_tcb(tcb, len(points)))
        self.points = _readonly(points)
        count = len(points)
        # From the points divided by 2^e ~ max |p| (exact), then scaled back (see
        # CatmullRom): an overflow is the tension's or the points' own, and named.
        e = exponent(float(np.max(np.abs(points))))
        ext = _extended_points(np.ldexp(points, -e), self.ends)
        n_seg = count if self.ends == "closed" else count - 1
        matrix, outgoing, incoming = _functions()
        # Segment j starts at p_j (its outgoing tangent) and ends at p_{j+1}.
        start = self.tcb[np.arange(n_seg)]
        end = self.tcb[(np.arange(n_seg) + 1) % count]
        windows = np.stack([ext[k : k + n_seg] for k in range(4)], axis=1)
        T, C, B = (self.tcb[:, k, None] for k in range(3))
        neighbours = (ext[:count], ext[1 : count + 1], ext[2 : count + 2])
        with np.errstate(over="ignore", invalid="ignore"):
            M = _stack(matrix(*start.T, *end.T), (n_seg,)).reshape(n_seg, 4, 4)
            coefficients = np.einsum("jkl,jld->jkd", M, windows)
            tangents = [np.broadcast_to(rule(*neighbours, T, C, B), points.shape)
                        for rule in (outgoing, incoming)]
        culprit = f"tcb: (T, C, B) up to {np.max(np.abs(self.tcb)):g} in size are too large"
        self.coefficients, (self.outgoing, self.incoming) = _checked_table(
            coefficients, tangents, ext, e, [0, 0], culprit
        )
        if not np.isfinite(M).all():
            raise ValueError(f"{culprit} (the basis matrices overflow)")
        self.basis_matrix = _readonly(M)
        self.n_segments = n_seg
        self.domain = (0.0, float(n_seg))
        self._by_power = {}

    def __repr__(self) -> str:
        count, dim = self.points.shape
        return (
            f"KochanekBartels({count} points in {dim}-D, ends={self.ends!r}, "
            f"{self.n_segments} segments, t in [0, {self.n_segments}])"
        )

    def _table(self, nu: int) -> np.ndarray:
        if nu not in self._by_power:
            self._by_power[nu] = power_major(self.coefficients, nu)
        return self._by_power[nu]

    def __call__(self, t, nu=0):
        """Values (``nu=0``) or derivatives with respect to t (``nu=1, 2, 3``).

        As :meth:`CatmullRom.__call__ <lecture_splines.CatmullRom.__call__>`: t in
        ``[0, n_segments]``; at a joint the segment starting there is used, which
        for nu = 1 means the outgoing tangent (with C != 0 the curve is only C0).
        """
        nu = check_nu(nu, 3)
        t, flat = _checked_parameters(t, self.n_segments, self.n_segments)
        piece, u = _uniform_pieces(flat, self.n_segments)
        out = horner_rows(self._table(nu), piece, u)
        return out.reshape(t.shape + (self.points.shape[1],))
