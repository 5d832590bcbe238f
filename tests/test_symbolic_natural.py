"""The natural-spline derivation (lecture_splines.symbolic.natural) against itself,
the textbook algorithm (Burden & Faires, Algorithm 3.4) and scipy."""
import numpy as np
import pytest
import sympy as sp
from scipy.interpolate import CubicSpline

from lecture_splines.symbolic import natural as nat

X = nat.x


def test_piece_is_the_general_form_of_the_slide():
    a, b, c, d, x2 = (sp.Symbol(n, real=True) for n in ("a_2", "b_2", "c_2", "d_2", "x_2"))
    expected = a + b * (X - x2) + c * (X - x2) ** 2 + d * (X - x2) ** 3
    assert sp.expand(nat.natural_spline_piece(2) - expected) == 0
    assert nat.natural_spline_piece().free_symbols == {
        nat.a_i, nat.b_i, nat.symbol("c"), nat.d_i, nat.x_i, X
    }


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_counts(n):
    assert nat.condition_count(n) == {
        "unknowns": 4 * n, "from properties 1-3": 4 * n - 2, "natural": 2
    }
    assert len(nat.natural_spline_conditions(n)) == 4 * n
    groups = nat.condition_groups(n)
    assert [len(groups[g]) for g in ("interpolation", "C1", "C2", "natural")] == [
        2 * n, n - 1, n - 1, 2
    ]
    unknowns = nat.natural_spline_unknowns(n)
    assert len(set(unknowns)) == 4 * n
    assert [u.name for u in unknowns[:4]] == ["a_0", "b_0", "c_0", "d_0"]


def test_condition_names_and_contents():
    eqs = nat.natural_spline_conditions(3)
    names = list(eqs)
    assert names[:2] == ["S_0(x_0) = y_0", "S_0(x_1) = y_1"]
    assert "S_0'(x_1) = S_1'(x_1)" in eqs and "S_1''(x_2) = S_2''(x_2)" in eqs
    assert names[-2:] == ["S''(a) = 0", "S''(b) = 0"]
    s = sp.Symbol
    assert eqs["S''(a) = 0"] == sp.Eq(2 * s("c_0", real=True), 0)
    assert eqs["S_1(x_1) = y_1"] == sp.Eq(s("a_1", real=True), s("y_1", real=True))


def test_exact_solution_satisfies_every_condition():
    xs, ys = [0, sp.Rational(1, 2), 2, sp.Rational(5, 2), 4], [1, -2, 3, 0, 2]
    sol = nat.solve_natural_spline(xs, ys)
    n = len(xs) - 1
    data = {nat.symbol("x", k): xs[k] for k in range(n + 1)}
    data.update({nat.symbol("y", k): ys[k] for k in range(n + 1)})
    data.update(zip(nat.natural_spline_unknowns(n), sol.coefficients))
    for name, eq in nat.natural_spline_conditions(n).items():
        assert sp.simplify(eq.lhs.subs(data) - eq.rhs.subs(data)) == 0, name
    # and the pieces really interpolate and join C2
    for j, piece in enumerate(sol.pieces):
        assert piece.subs(X, xs[j]) == ys[j] and piece.subs(X, xs[j + 1]) == ys[j + 1]
    for j in range(1, n):
        for order in (1, 2):
            left = sp.diff(sol.pieces[j - 1], X, order).subs(X, xs[j])
            assert left == sp.diff(sol.pieces[j], X, order).subs(X, xs[j])
    assert sp.diff(sol.pieces[0], X, 2).subs(X, 0) == 0
    assert sp.diff(sol.pieces[-1], X, 2).subs(X, 4) == 0


def test_exact_solution_matches_scipy():
    xs = [0, 0.5, 2, 2.5, 4]
    ys = [v**3 - 2 * v for v in xs]
    sol = nat.solve_natural_spline(xs, ys)
    assert sol.x[1] == sp.Rational(1, 2)  # floats read as their decimal
    cs = CubicSpline(xs, ys, bc_type="natural")
    table = np.array(sol.coefficients.tolist(), dtype=float)
    assert np.allclose(table, cs.c[::-1].T, rtol=1e-13, atol=1e-13)


def test_coefficient_formulas_are_the_textbook_ones_and_satisfy_their_conditions():
    f = nat.coefficient_formulas()
    h, yi, yj, ci, cj = nat.h_i, nat.y_i, nat.y_ip1, nat.symbol("c"), nat.c_ip1
    assert f[nat.a_i] == yi
    assert sp.simplify(f[nat.b_i] - ((yj - yi) / h - h * (2 * ci + cj) / 3)) == 0
    assert sp.simplify(f[nat.d_i] - (cj - ci) / (3 * h)) == 0
    # substitute back: S_i(x_i) = y_i, S_i(x_i + h_i) = y_{i+1}, S_i''(x_i + h_i) = 2 c_{i+1}
    S = nat.natural_spline_piece().subs(f)
    xi = nat.x_i
    assert sp.simplify(S.subs(X, xi) - yi) == 0
    assert sp.simplify(S.subs(X, xi + h) - yj) == 0
    assert sp.simplify(sp.diff(S, X, 2).subs(X, xi + h) - 2 * cj) == 0


def test_tridiagonal_row_is_the_textbook_row():
    row = nat.tridiagonal_row()
    hm, h = nat.h_im1, nat.h_i
    assert row.lower == hm and row.upper == h
    assert sp.simplify(row.diag - 2 * (hm + h)) == 0
    expected = 3 * (nat.y_ip1 - nat.y_i) / h - 3 * (nat.y_i - nat.y_im1) / hm
    assert sp.simplify(row.rhs - expected) == 0
    assert row.scale == 3


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_system_from_all_conditions_equals_the_general_row(n):
    A, r = nat.tridiagonal_system(n)
    assert A.shape == (n - 1, n - 1) and r.shape == (n - 1, 1)
    assert A == A.T  # symmetric: ptsv applies
    row = nat.tridiagonal_row()
    for k in range(1, n):
        sub = {nat.h_im1: nat.symbol("h", k - 1), nat.h_i: nat.symbol("h", k),
               nat.y_im1: nat.symbol("y", k - 1), nat.y_i: nat.symbol("y", k),
               nat.y_ip1: nat.symbol("y", k + 1)}
        assert sp.simplify(A[k - 1, k - 1] - row.diag.subs(sub)) == 0
        assert sp.simplify(r[k - 1] - row.rhs.subs(sub)) == 0
        if k > 1:
            assert sp.simplify(A[k - 1, k - 2] - row.lower.subs(sub)) == 0
        if k < n - 1:
            assert sp.simplify(A[k - 1, k] - row.upper.subs(sub)) == 0
        for m in range(n - 1):
            if abs(m - (k - 1)) > 1:
                assert A[k - 1, m] == 0


def test_tridiagonal_solution_equals_full_solve():
    xs, ys = [0, 1, 3, 4, 7], [2, -1, 0, 5, 1]
    n = len(xs) - 1
    A, r = nat.tridiagonal_system(n)
    data = {nat.symbol("h", k): xs[k + 1] - xs[k] for k in range(n)}
    data.update({nat.symbol("y", k): ys[k] for k in range(n + 1)})
    c_inner = A.subs(data).LUsolve(r.subs(data))
    full = nat.solve_natural_spline(xs, ys).coefficients
    assert list(full[:, 2]) == [0] + list(c_inner)


def test_tangent_continuation():
    tc = nat.tangent_continuation()
    a, b = sp.symbols("a b", real=True)
    Sa, dSa, Sb, dSb = sp.symbols("S(a) S'(a) S(b) S'(b)", real=True)
    assert sp.expand(tc.left - (Sa + dSa * (X - a))) == 0
    assert sp.expand(tc.right - (Sb + dSb * (X - b))) == 0
    assert sp.diff(tc.left, X, 2) == 0 and sp.diff(tc.right, X, 2) == 0
    assert tc.left_row == (nat.symbol("a", 0), nat.symbol("b", 0), 0, 0)
    n = sp.Symbol("n")
    last = nat.natural_spline_piece(n - 1)
    xl, hl = nat.symbol("x", n - 1), nat.symbol("h", n - 1)
    assert sp.expand(tc.right_row[0] - last.subs(X, xl + hl)) == 0
    assert sp.expand(tc.right_row[1] - sp.diff(last, X).subs(X, xl + hl)) == 0
    assert tc.right_row[2:] == (0, 0)
    assert set(tc.conditions) == {"x < a", "x > b"}


def test_bad_input():
    with pytest.raises(ValueError, match="n must be >= 1"):
        nat.condition_count(0)
    with pytest.raises(TypeError, match="n must be an integer"):
        nat.natural_spline_conditions(1.5)
    with pytest.raises(ValueError, match="at least 2 nodes"):
        nat.solve_natural_spline([0], [1])
    with pytest.raises(ValueError, match="len\\(x\\) = 3"):
        nat.solve_natural_spline([0, 1, 2], [1, 2])
    with pytest.raises(ValueError, match=r"x\[2\] = 1 follows x\[1\] = 1"):
        nat.solve_natural_spline([0, 1, 1], [1, 2, 3])
    with pytest.raises(ValueError, match=r"y\[1\] must be a finite real"):
        nat.solve_natural_spline([0, 1, 2], [1, float("nan"), 3])


def test_slope_form_is_the_same_row_and_b():
    f, row, sf = nat.coefficient_formulas(), nat.tridiagonal_row(), nat.slope_form()
    back = {nat.delta_i: (nat.y_ip1 - nat.y_i) / nat.h_i,
            nat.delta_im1: (nat.y_i - nat.y_im1) / nat.h_im1}
    assert sp.simplify(sf["rhs"].subs(back) - row.rhs) == 0
    assert sp.simplify(sf[nat.b_i].subs(back) - f[nat.b_i]) == 0
    assert sf[nat.d_i] == f[nat.d_i]


def test_solve_linear_gives_the_unique_solution_or_says_there_is_none():
    from lecture_splines.symbolic._common import solve_linear

    a, b = sp.symbols("a b")
    assert solve_linear([sp.Eq(a + b, 3), sp.Eq(a - b, 1)], [a, b]) == {a: 2, b: 1}
    assert solve_linear([a * b - 2], [a]) == {a: 2 / b}
    with pytest.raises(ValueError, match="no unique solution"):
        solve_linear([sp.Eq(a + b, 3)], [a, b])  # a line of solutions
    with pytest.raises(ValueError, match="no unique solution"):
        solve_linear([sp.Eq(a + b, 3), sp.Eq(a + b, 4)], [a, b])  # none


def test_collected_latex_divides_by_the_prefactor_exactly_or_simplifies():
    from lecture_splines.symbolic.display import collected_latex

    p0, p1, t = sp.symbols("p_0 p_1 t")
    # the prefactor divides: a polynomial inside the brackets
    assert collected_latex(2 * t * p1 - 2 * t * p0, [p0, p1], prefactor=2 * t) == r"2 t \left(- p_{0} + p_{1}\right)"
    # it does not divide: the quotient is a rational function, still collected by point
    tex = collected_latex(p0 + p1 * t, [p0, p1], prefactor=t)
    assert tex.startswith(r"t \left(") and r"\frac{1}{t}" in tex and "p_{0}" in tex and "p_{1}" in tex
