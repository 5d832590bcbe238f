r"""Kochanek-Bartels (TCB) segment, derived as a generalisation of the lecture's tau rule.

The lecture's tangent at :math:`p_i` is :math:`\tau (p_{i+1} - p_{i-1}) = \tau (v_- + v_+)`
with the two chords :math:`v_- = p_i - p_{i-1}` and :math:`v_+ = p_{i+1} - p_i`
("Krzywe sklejane Catmulla-Roma"). Kochanek and Bartels (SIGGRAPH 1984) give every
point three parameters that reweight the two chords:

- tension T scales both: :math:`(1 - T)/2` in place of :math:`\tau`, so
  :math:`\tau = (1 - T)/2` and T = 0 is the classical Catmull-Rom curve;
- bias B tilts towards one chord: :math:`1 + B` on :math:`v_-`, :math:`1 - B` on
  :math:`v_+`;
- continuity C splits the tangent in two: the outgoing one (start of the next
  segment) puts :math:`1 + C` on :math:`v_-` and :math:`1 - C` on :math:`v_+`, the
  incoming one (end of the previous segment) the other way round, so C != 0 breaks
  C1 at the point.

Segment i joins :math:`p_{i-1}` (u = 0) and :math:`p_i` (u = 1), as in
:mod:`.catmull_rom`: :math:`p(0) = p_{i-1}`, :math:`p(1) = p_i`,
:math:`p'(0) = d^{out}_{i-1}`, :math:`p'(1) = d^{in}_i`. Solving gives c0..c3 and the
matrix :math:`M(T_{i-1}, C_{i-1}, B_{i-1}, T_i, C_i, B_i)`; with C = B = 0 and
T = 1 - 2 tau at both points it is the lecture's :math:`M(\tau)`
(:func:`reduces_to_catmull_rom`). Numeric code: :mod:`lecture_splines.kochanek_bartels`.
"""
from __future__ import annotations

import sympy as sp

from ._store import derivation
from .catmull_rom import (
    basis_of,
    catmull_rom_matrix,
    points,
    segment,
    solve_segment,
    tau,
    u,
    weight_matrix,
)

__all__ = [
    "kb_basis_functions",
    "kb_coefficients",
    "kb_conditions",
    "kb_matrix",
    "kb_tangent_rules",
    "reduces_to_catmull_rom",
    "tangent_jump",
]

p_im2, p_im1, p_i, p_ip1 = points
#: Tension, continuity, bias of a generic point (used by the tangent rules).
T, C, B = sp.symbols("T C B", real=True)
#: The generic point q_0 and its neighbours (as in :func:`.catmull_rom.nonuniform_tangent`).
q_m, q_0, q_p = sp.symbols("q_{-1} q_0 q_1")
#: TCB of the segment's start point p_{i-1} and end point p_i.
tcb_start = sp.symbols("T_{i-1} C_{i-1} B_{i-1}", real=True)
tcb_end = sp.symbols("T_i C_i B_i", real=True)
d_in, d_out = sp.symbols("d^in d^out")


@derivation
def _tangent_rules() -> tuple[tuple[str, sp.Eq], ...]:
    v_minus, v_plus = q_0 - q_m, q_p - q_0
    scale = (1 - T) / 2
    return (
        ("d^out = (1-T)/2 [(1+B)(1+C) v_- + (1-B)(1-C) v_+]",
         sp.Eq(d_out, scale * ((1 + B) * (1 + C) * v_minus + (1 - B) * (1 - C) * v_plus))),
        ("d^in = (1-T)/2 [(1+B)(1-C) v_- + (1-B)(1+C) v_+]",
         sp.Eq(d_in, scale * ((1 + B) * (1 - C) * v_minus + (1 - B) * (1 + C) * v_plus))),
    )


def kb_tangent_rules() -> dict[str, sp.Eq]:
    """The two tangents at a point q_0 with neighbours q_{-1}, q_1 and its T, C, B.

    Examples
    --------
    >>> rules = kb_tangent_rules()
    >>> [sp.expand(r.rhs.subs({T: 0, C: 0, B: 0})) for r in rules.values()]
    [q_1/2 - q_{-1}/2, q_1/2 - q_{-1}/2]
    """
    return dict(_tangent_rules())


def _tangent(which: str, prev, mid, nxt, tcb) -> sp.Expr:
    rule = dict(_tangent_rules())
    expr = next(eq.rhs for name, eq in rule.items() if name.startswith(which))
    return expr.subs(dict(zip((q_m, q_0, q_p, T, C, B), (prev, mid, nxt, *tcb))), simultaneous=True)


@derivation
def _conditions() -> tuple[tuple[str, sp.Eq], ...]:
    p = segment()
    dp = sp.diff(p, u)
    start = _tangent("d^out", p_im2, p_im1, p_i, tcb_start)
    end = _tangent("d^in", p_im1, p_i, p_ip1, tcb_end)
    return (
        ("p(0) = p_{i-1}", sp.Eq(p.subs(u, 0), p_im1)),
        ("p(1) = p_i", sp.Eq(p.subs(u, 1), p_i)),
        ("p'(0) = d^out_{i-1}", sp.Eq(dp.subs(u, 0), start)),
        ("p'(1) = d^in_i", sp.Eq(dp.subs(u, 1), end)),
    )


def kb_conditions() -> dict[str, sp.Eq]:
    """The four conditions of segment i: the Hermite data with the TCB tangents."""
    return dict(_conditions())


@derivation
def kb_coefficients() -> dict[sp.Symbol, sp.Expr]:
    """c0..c3 of segment i solved from :func:`kb_conditions`."""
    return solve_segment(eq for _, eq in _conditions())


@derivation
def kb_matrix() -> sp.ImmutableMatrix:
    """Row k: the weights of p_{i-2}, p_{i-1}, p_i, p_{i+1} in c_k (free symbols: the
    six TCB values of the segment's two points)."""
    return sp.ImmutableMatrix(weight_matrix(kb_coefficients()).applyfunc(sp.factor))


@derivation
def kb_basis_functions() -> tuple[sp.Expr, ...]:
    """b1..b4(u): M^T [1, u, u^2, u^3]^T."""
    return tuple(sp.expand(e) for e in basis_of(kb_matrix()))


@derivation
def reduces_to_catmull_rom() -> sp.ImmutableMatrix:
    """M with C = B = 0 and T = 1 - 2 tau at both points, minus M(tau): the zero matrix.

    Examples
    --------
    >>> reduces_to_catmull_rom() == sp.zeros(4, 4)
    True
    """
    sub = {tcb_start[0]: 1 - 2 * tau, tcb_end[0]: 1 - 2 * tau,
           tcb_start[1]: 0, tcb_end[1]: 0, tcb_start[2]: 0, tcb_end[2]: 0}
    diff = kb_matrix().subs(sub) - catmull_rom_matrix()
    return sp.ImmutableMatrix(diff.applyfunc(sp.cancel))


@derivation
def tangent_jump() -> sp.Expr:
    """d^out - d^in at a point: (1 - T) C [(1 + B) v_- - (1 - B) v_+]; zero (C1) iff
    C = 0, T = 1 or (1 + B) v_- = (1 - B) v_+.

    Examples
    --------
    >>> tangent_jump()
    -C*(T - 1)*(B*q_1 - B*q_{-1} + 2*q_0 - q_1 - q_{-1})
    """
    rules = dict(_tangent_rules())
    out, inc = (next(eq.rhs for n, eq in rules.items() if n.startswith(w)) for w in ("d^out", "d^in"))
    return sp.factor(out - inc)
