"""Catmull-Rom segment, derived (lecture: "Krzywe sklejane Catmulla-Roma").

One segment joins p_{i-1} (u = 0) and p_i (u = 1) and is the cubic

    p(u) = c0 + c1 u + c2 u^2 + c3 u^3

with the four conditions of the slide

    p(0) = p_{i-1},   p(1) = p_i,
    p'(0) = tau (p_i - p_{i-2}),   p'(1) = tau (p_{i+1} - p_{i-1}).

Solving them gives c0..c3 as linear combinations of p_{i-2}, p_{i-1}, p_i, p_{i+1};
their weights form the basis matrix M(tau) (rows c0..c3) and the basis functions are
M^T [1, u, u^2, u^3]^T. The points are scalar symbols: the formulas are linear, so they
hold coordinate by coordinate in any dimension.
"""
from __future__ import annotations

import sympy as sp

from ._store import derivation

tau = sp.Symbol("tau", real=True)
u = sp.Symbol("u", real=True)
c = sp.symbols("c0:4")
#: p_{i-2}, p_{i-1}, p_i, p_{i+1}: the four points a segment depends on.
points = sp.symbols("p_{i-2} p_{i-1} p_i p_{i+1}")
p_im2, p_im1, p_i, p_ip1 = points

__all__ = [
    "catmull_rom_basis_functions",
    "catmull_rom_coefficients",
    "catmull_rom_conditions",
    "catmull_rom_matrix",
    "catmull_rom_system",
    "segment",
]


def segment() -> sp.Expr:
    """p(u) = sum_k c_k u^k, the general cubic segment."""
    return sum(ck * u**k for k, ck in enumerate(c))


# --- shared by every cubic segment derived from four conditions (here, the
# non-uniform variant below and :mod:`.kochanek_bartels`) ---------------------------


def solve_segment(conditions) -> dict[sp.Symbol, sp.Expr]:
    """c0..c3 solved from four conditions (sp.Eq) that are linear in them."""
    A, b = sp.linear_eq_to_matrix([e.lhs - e.rhs for e in conditions], c)
    sol = A.LUsolve(b)
    return {ck: sp.expand(sol[k]) for k, ck in enumerate(c)}


def weight_matrix(coefficients: dict[sp.Symbol, sp.Expr]) -> sp.Matrix:
    """Row k: the weights of p_{i-2}, p_{i-1}, p_i, p_{i+1} in c_k."""
    M, rest = sp.linear_eq_to_matrix([coefficients[ck] for ck in c], points)
    assert rest == sp.zeros(4, 1), "c_k must be linear in the points"
    return M


def basis_of(M: sp.MatrixBase) -> sp.Matrix:
    """The basis functions of a weight matrix: M^T [1, u, u^2, u^3]^T."""
    return M.T * sp.Matrix([1, u, u**2, u**3])


@derivation
def _conditions() -> tuple[tuple[str, sp.Eq], ...]:
    p = segment()
    dp = sp.diff(p, u)
    return (
        ("p(0) = p_{i-1}", sp.Eq(p.subs(u, 0), p_im1)),
        ("p(1) = p_i", sp.Eq(p.subs(u, 1), p_i)),
        ("p'(0) = tau (p_i - p_{i-2})", sp.Eq(dp.subs(u, 0), tau * (p_i - p_im2))),
        ("p'(1) = tau (p_{i+1} - p_{i-1})", sp.Eq(dp.subs(u, 1), tau * (p_ip1 - p_im1))),
    )


def catmull_rom_conditions() -> dict[str, sp.Eq]:
    """The four conditions of the slide, named as the slide writes them."""
    # A fresh dict each call: editing it (say, to try the slide's misprint) must not
    # change the cached derivation for the rest of the session.
    return dict(_conditions())


@derivation
def catmull_rom_system() -> tuple[sp.ImmutableMatrix, sp.ImmutableMatrix]:
    """The conditions as a linear system A c = b in the unknowns c0..c3."""
    eqs = [e.lhs - e.rhs for _, e in _conditions()]
    A, b = sp.linear_eq_to_matrix(eqs, c)
    # Immutable, because the cached objects are shared by every caller.
    return sp.ImmutableMatrix(A), sp.ImmutableMatrix(b)


@derivation
def catmull_rom_coefficients() -> dict[sp.Symbol, sp.Expr]:
    """c0..c3 solved from the four conditions, as expanded expressions in the points."""
    A, b = catmull_rom_system()
    sol = A.LUsolve(b)
    return {ck: sp.expand(sol[k]) for k, ck in enumerate(c)}


@derivation
def catmull_rom_matrix() -> sp.Matrix:
    """M(tau): row k holds the weights of p_{i-2}, p_{i-1}, p_i, p_{i+1} in c_k.

    Its only free symbol is ``tau``; ``p(u) = [1 u u^2 u^3] M [p_{i-2} .. p_{i+1}]^T``.
    """
    return sp.ImmutableMatrix(weight_matrix(catmull_rom_coefficients()))


@derivation
def catmull_rom_basis_functions() -> tuple[sp.Expr, ...]:
    """b1..b4(u): the weights of p_{i-2}..p_{i+1}, i.e. M^T [1, u, u^2, u^3]^T."""
    return tuple(sp.expand(e) for e in basis_of(catmull_rom_matrix()))


# --- non-uniform parameters (issue 8: centripetal and chordal Catmull-Rom) ---------
#
# The knots t_j are the cumulative |p_{j+1} - p_j|^alpha (alpha = 0 uniform, 1/2
# centripetal, 1 chordal; Yuksel, Schaefer & Keyser 2011). Segment i still joins
# p_{i-1} and p_i, now for t in [t_{i-1}, t_i] with local u = (t - t_{i-1}) / Delta_{i-1}.

#: Knot intervals Delta_{i-2} = t_{i-1} - t_{i-2}, Delta_{i-1} (the segment's own),
#: Delta_i = t_{i+1} - t_i.
deltas = sp.symbols("Delta_{i-2} Delta_{i-1} Delta_i", positive=True)
delta_im2, delta_im1, delta_i = deltas
#: The generic point q_0 with its neighbours q_{-1}, q_1 and intervals Delta_-, Delta_+
#: (for the tangent rule, stated once and applied at both ends of the segment).
tangent_points = sp.symbols("q_{-1} q_0 q_1")
tangent_deltas = sp.symbols("Delta_- Delta_+", positive=True)
s = sp.Symbol("s", real=True)  # t - t_j, the parameter measured from the point
e = sp.symbols("e0:3")

__all__ += [
    "nonuniform_basis_functions",
    "nonuniform_coefficients",
    "nonuniform_conditions",
    "nonuniform_matrix",
    "nonuniform_tangent",
    "nonuniform_tangent_conditions",
]


@derivation
def _tangent_conditions() -> tuple[tuple[str, sp.Eq], ...]:
    q = e[0] + e[1] * s + e[2] * s**2
    (qm, q0, qp), (dm, dp) = tangent_points, tangent_deltas
    return (
        ("q(-Delta_-) = q_{-1}", sp.Eq(q.subs(s, -dm), qm)),
        ("q(0) = q_0", sp.Eq(q.subs(s, 0), q0)),
        ("q(Delta_+) = q_1", sp.Eq(q.subs(s, dp), qp)),
    )


def nonuniform_tangent_conditions() -> dict[str, sp.Eq]:
    """The parabola q(s) = e0 + e1 s + e2 s^2 (s = t - t_j) through the point and its
    two neighbours at their knots: the tangent rule is 2 tau q'(0)."""
    return dict(_tangent_conditions())


@derivation
def nonuniform_tangent() -> sp.Expr:
    r"""The tangent (d/dt) at q_0: :math:`2\tau\, q'(0)` of the parabola through the
    three points at their knots.

    The parabola's slope at the middle point is the interval-weighted mean of the
    chord slopes, :math:`(\Delta_+ v_- + \Delta_- v_+)/(\Delta_- + \Delta_+)` with
    :math:`v_\mp` the chord over its interval. For :math:`\Delta_\pm = 1` it is
    :math:`(q_1 - q_{-1})/2`, so :math:`2\tau q'(0)` is the lecture's
    :math:`\tau (p_{i+1} - p_{i-1})`; for tau = 1/2 it is the tangent of
    Barry-Goldman's pyramid and of ``splines.CatmullRom(alpha=...)``. Symbols:
    ``tangent_points`` (q_{-1}, q_0, q_1), ``tangent_deltas`` (Delta_-, Delta_+), ``tau``.
    """
    sol = sp.solve([eq for _, eq in _tangent_conditions()], e, dict=True)[0]
    return sp.factor(2 * tau * sol[e[1]])


def _tangent_at(prev, mid, nxt, d_prev, d_next) -> sp.Expr:
    mapping = dict(zip(tangent_points + tangent_deltas, (prev, mid, nxt, d_prev, d_next)))
    return nonuniform_tangent().subs(mapping, simultaneous=True)


@derivation
def _nonuniform_conditions() -> tuple[tuple[str, sp.Eq], ...]:
    p = segment()
    dp = sp.diff(p, u)  # d/du = Delta_{i-1} d/dt on this segment
    m_start = _tangent_at(p_im2, p_im1, p_i, delta_im2, delta_im1)
    m_end = _tangent_at(p_im1, p_i, p_ip1, delta_im1, delta_i)
    return (
        ("p(0) = p_{i-1}", sp.Eq(p.subs(u, 0), p_im1)),
        ("p(1) = p_i", sp.Eq(p.subs(u, 1), p_i)),
        ("p'(0) = Delta_{i-1} m_{i-1}", sp.Eq(dp.subs(u, 0), delta_im1 * m_start)),
        ("p'(1) = Delta_{i-1} m_i", sp.Eq(dp.subs(u, 1), delta_im1 * m_end)),
    )


def nonuniform_conditions() -> dict[str, sp.Eq]:
    """The four Hermite conditions of segment i in its local u (' = d/du).

    m_{i-1}, m_i are :func:`nonuniform_tangent` at p_{i-1} and p_i (derivatives in t);
    d/du = Delta_{i-1} d/dt because u = (t - t_{i-1}) / Delta_{i-1}.
    """
    return dict(_nonuniform_conditions())


@derivation
def nonuniform_coefficients() -> dict[sp.Symbol, sp.Expr]:
    """c0..c3 (powers of the local u) solved from :func:`nonuniform_conditions`."""
    return solve_segment(eq for _, eq in _nonuniform_conditions())


@derivation
def nonuniform_matrix() -> sp.ImmutableMatrix:
    """M(tau, Delta_{i-2}, Delta_{i-1}, Delta_i): row k = weights of p_{i-2}..p_{i+1} in c_k.

    With all three intervals 1 it is :func:`catmull_rom_matrix` (tested).
    """
    return sp.ImmutableMatrix(weight_matrix(nonuniform_coefficients()).applyfunc(sp.factor))


@derivation
def nonuniform_basis_functions() -> tuple[sp.Expr, ...]:
    """b1..b4(u) of the non-uniform segment: M^T [1, u, u^2, u^3]^T."""
    return tuple(sp.factor(e_) for e_ in basis_of(nonuniform_matrix()))
