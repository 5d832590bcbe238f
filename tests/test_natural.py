"""NaturalCubicSpline against scipy, the SymPy derivation, `splines`, and its own
invariants (interpolation, C2, natural ends, tangent continuation, O(h^4))."""
import contextlib
import os
from unittest import mock

import numpy as np
import pytest
import splines
import sympy as sp
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

from lecture_splines import NaturalCubicSpline, codegen
from lecture_splines import _piecewise_cubic
from lecture_splines.cubic_spline import CubicSpline as EndConditionSpline
from lecture_splines.natural import PiecewiseCubic, interior_rows, natural_c, ptsv, tangent_lines, thomas
from lecture_splines.symbolic import natural as nat

RNG = np.random.default_rng(20240611)
X5 = np.array([0.0, 0.5, 2.0, 2.5, 4.0])
Y5 = X5**3 - 2 * X5


def nonuniform(n, seed=0):
    rng = np.random.default_rng(seed)
    return np.cumsum(np.concatenate(([-1.0], rng.uniform(0.05, 1.5, n))))


def inside_points(x, m=400, seed=1):
    rng = np.random.default_rng(seed)
    return np.concatenate((x, rng.uniform(x[0], x[-1], m)))


# --- against scipy -----------------------------------------------------------------


@pytest.mark.parametrize("nu", [0, 1, 2, 3])
@pytest.mark.parametrize("n", [1, 2, 3, 10, 57])
def test_matches_scipy_inside(n, nu):
    x = nonuniform(n, seed=n)
    y = np.cos(x) + x**2
    s = NaturalCubicSpline(x, y)
    ref = CubicSpline(x, y, bc_type="natural")
    t = inside_points(x)
    assert np.allclose(s(t, nu), ref(t, nu), rtol=1e-11, atol=1e-11 * (1 + abs(y).max()))


@pytest.mark.parametrize("nu", [0, 1, 2, 3])
def test_matches_scipy_vector_data(nu):
    x = nonuniform(12, seed=3)
    y = np.stack([np.sin(x), x**3, np.exp(-x)], axis=1)
    s = NaturalCubicSpline(x, y)
    ref = CubicSpline(x, y, bc_type="natural")
    t = inside_points(x, m=401).reshape(-1, 2)
    out = s(t, nu)
    assert out.shape == t.shape + (3,)
    assert np.allclose(out, ref(t, nu), rtol=1e-11, atol=1e-10)
    assert s.coefficients.shape == (12, 4, 3)
    for k in range(3):  # each column is the spline of that column
        assert np.allclose(NaturalCubicSpline(x, y[:, k]).coefficients, s.coefficients[..., k])


def test_coefficients_are_scipys_in_ascending_powers():
    s = NaturalCubicSpline(X5, Y5)
    ref = CubicSpline(X5, Y5, bc_type="natural")
    assert s.coefficients.shape == (4, 4)
    assert np.allclose(s.coefficients, ref.c[::-1].T, rtol=1e-13, atol=1e-13)


def test_splines_package_natural_is_wrong_on_nonuniform_grids_ours_agrees_with_scipy():
    # splines.Natural(vertices, grid) parameterizes by ``grid``; with vertices = y and
    # grid = x it is a function of x. Its natural start row uses delta[1] where the
    # derivation gives delta[0] (2 v0 + v1 = 3 (y1 - y0) / delta0), so S''(a) != 0
    # whenever the first two steps differ.
    ref = CubicSpline(X5, Y5, bc_type="natural")
    t = np.linspace(0, 4, 81)
    theirs = splines.Natural(Y5, grid=X5)
    assert np.abs(theirs.evaluate(t) - ref(t)).max() > 0.1
    assert abs(theirs.evaluate(0.0, 2)) > 1.0  # S''(a) should be 0
    ours = NaturalCubicSpline(X5, Y5)
    assert np.allclose(ours(t), ref(t), rtol=1e-13, atol=1e-12)
    assert abs(ours(0.0, 2)) < 1e-12
    # on a uniform grid the package is right, which shows the parameterization is used
    # as intended
    xu = np.arange(5.0)
    yu = xu**3 - 2 * xu
    uniform = splines.Natural(yu, grid=xu)
    assert np.allclose(uniform.evaluate(t), NaturalCubicSpline(xu, yu)(t), atol=1e-12)


# --- property 4: the tangent continuation -------------------------------------------


@pytest.mark.parametrize("vector", [False, True])
def test_tangent_line_outside(vector):
    y = np.stack([Y5, np.sin(X5)], axis=1) if vector else Y5
    s = NaturalCubicSpline(X5, y)
    ref = CubicSpline(X5, y, bc_type="natural")
    a, b = X5[0], X5[-1]
    for end, t in ((a, np.array([-3.0, -0.5, -1e-9])), (b, np.array([4 + 1e-9, 5.0, 40.0]))):
        dt = (t - end)[:, None] if vector else t - end
        expected = ref(end) + ref(end, 1) * dt
        assert np.allclose(s(t), expected, rtol=1e-12, atol=1e-10)
        assert np.allclose(s(t, 1), np.broadcast_to(ref(end, 1), expected.shape), rtol=1e-12)
        assert np.all(s(t, 2) == 0) and np.all(s(t, 3) == 0)
    # continuous at a and b (the value from inside equals the tangent's)
    assert np.allclose(s(np.nextafter(a, -np.inf)), s(a)) and np.allclose(s(np.nextafter(b, np.inf)), s(b))


def test_endpoints_belong_to_the_pieces():
    s = NaturalCubicSpline(X5, Y5)
    ref = CubicSpline(X5, Y5, bc_type="natural")
    assert s(X5[-1], 3) == pytest.approx(ref(X5[-1], 3)) and s(X5[-1], 3) != 0
    assert s(X5[0], 3) == pytest.approx(ref(X5[0], 3))


def test_two_nodes_give_a_straight_line():
    s = NaturalCubicSpline([1.0, 3.0], [2.0, 6.0])
    assert np.allclose(s.coefficients, [[2.0, 2.0, 0.0, 0.0]])
    t = np.array([-1.0, 1.0, 2.0, 3.0, 7.0])
    assert np.allclose(s(t), 2 * t)
    assert np.allclose(s(t, 1), 2.0)
    assert np.all(s(t, 2) == 0) and np.all(s(t, 3) == 0)
    assert np.allclose(NaturalCubicSpline([1.0, 3.0], [2.0, 6.0], solver="thomas").coefficients,
                       s.coefficients)


def test_coefficient_table_reproduces_s():
    x = nonuniform(9, seed=5)
    y = np.sin(3 * x)
    s = NaturalCubicSpline(x, y)
    t = inside_points(x, seed=6)
    j = np.clip(np.searchsorted(x, t, side="right") - 1, 0, x.size - 2)
    a, b, c, d = s.coefficients[j].T
    u = t - x[j]
    assert np.allclose(a + b * u + c * u**2 + d * u**3, s(t), rtol=1e-13, atol=1e-13)
    assert np.allclose(b + 2 * c * u + 3 * d * u**2, s(t, 1), rtol=1e-12, atol=1e-12)


def test_shapes_and_attributes():
    s = NaturalCubicSpline(X5, Y5)
    assert s(1.0).shape == () and s(np.float32(1.0)).dtype == float
    assert s(np.zeros((2, 3, 4))).shape == (2, 3, 4)
    assert s(np.array([])).shape == (0,)
    assert s([1, 2]).shape == (2,)  # integers are fine
    assert np.array_equal(s.x, X5) and np.array_equal(s.y, Y5)
    for arr in (s.x, s.y, s.coefficients):
        with pytest.raises(ValueError):
            arr[0] = 1.0  # read-only: the evaluator relies on them
    assert "n=4" in repr(s)


# --- numeric == symbolic ---------------------------------------------------------------


def test_numeric_equals_exact_sympy_solution():
    xs = [0, 0.25, 1, 1.5, 3, 3.25]
    ys = [1, -0.5, 2, 0, 0.75, 3]
    sol = nat.solve_natural_spline(xs, ys)
    exact = np.array(sol.coefficients.tolist(), dtype=float)
    s = NaturalCubicSpline(xs, ys)
    assert np.allclose(s.coefficients, exact, rtol=1e-13, atol=1e-13)
    t = np.linspace(0, 3.25, 27)
    pieces = [sp.lambdify(nat.x, p) for p in sol.pieces]
    j = np.clip(np.searchsorted(xs, t, side="right") - 1, 0, len(xs) - 2)
    assert np.allclose(s(t), [pieces[k](v) for k, v in zip(j, t)], rtol=1e-13, atol=1e-13)


def test_generated_row_equals_the_derived_system():
    x = np.array([0.0, 0.5, 2.0, 2.25, 4.0])
    y = np.array([1.0, -1.0, 3.0, 0.5, 2.0])
    n = x.size - 1
    A, r = nat.tridiagonal_system(n)
    h = np.diff(x)
    data = {nat.symbol("h", k): h[k] for k in range(n)}
    data.update({nat.symbol("y", k): y[k] for k in range(n + 1)})
    A_num = np.array(A.subs(data).tolist(), dtype=float)
    r_num = np.array(r.subs(data).tolist(), dtype=float).ravel()
    delta = np.diff(y) / h
    lower, diag, upper, rhs = codegen.natural_row_function()(h[:-1], h[1:], delta[:-1], delta[1:])
    assert np.allclose(np.diag(A_num), diag, rtol=1e-14)
    assert np.allclose(np.diag(A_num, 1), upper[:-1], rtol=1e-14)
    assert np.allclose(np.diag(A_num, -1), lower[1:], rtol=1e-14)
    assert np.allclose(r_num, rhs, rtol=1e-13)
    c = np.concatenate(([0.0], np.linalg.solve(A_num, r_num), [0.0]))
    assert np.allclose(NaturalCubicSpline(x, y).coefficients[:, 2], c[:-1], rtol=1e-12)


def test_generated_coefficients_and_tangents_equal_the_derivation():
    f = nat.coefficient_formulas()
    vals = {nat.h_i: 0.7, nat.y_i: 1.25, nat.y_ip1: -0.5, nat.symbol("c"): 0.3, nat.c_ip1: -1.1}
    delta = (-0.5 - 1.25) / 0.7
    got = codegen.natural_coefficient_function()(0.7, 1.25, delta, 0.3, -1.1)
    assert np.allclose(got, [float(f[k].subs(vals)) for k in (nat.a_i, nat.b_i, nat.d_i)])
    tc = nat.tangent_continuation()
    n = sp.Symbol("n")
    last = [nat.symbol(c, n - 1) for c in "abcd"] + [nat.symbol("h", n - 1)]
    numbers = [0.5, -2.0, 1.5, 0.25, 0.8]
    _, right = codegen.natural_tangent_functions()
    expected = [float(sp.sympify(e).subs(dict(zip(last, numbers)))) for e in tc.right_row]
    assert np.allclose(right(*numbers), expected)


# --- the two solvers ---------------------------------------------------------------------


@pytest.mark.parametrize("m", [1, 2, 3, 50])
@pytest.mark.parametrize("k", [None, 3])
def test_thomas_equals_lapack(m, k):
    rng = np.random.default_rng(m)
    off = rng.uniform(0.1, 1.0, m)
    diag = 2 * (off + np.roll(off, 1)) + rng.uniform(0, 1, m)
    rhs = rng.normal(size=(m,) if k is None else (m, k))
    lower = np.concatenate(([0.0], off[:-1]))
    upper = np.concatenate((off[:-1], [0.0]))
    u_thomas = thomas(lower, diag, upper, rhs)
    u_lapack = ptsv(diag, off[:-1], rhs)
    assert np.allclose(u_thomas, u_lapack, rtol=1e-12, atol=1e-12)
    dense = np.diag(diag) + np.diag(off[:-1], 1) + np.diag(off[:-1], -1)
    assert np.allclose(dense @ u_thomas, rhs)


@pytest.mark.parametrize("m", [2, 3, 4, 5, 50, 51, 20001])
@pytest.mark.parametrize("k", [None, 1, 3])
def test_compiled_tridiagonal_solve_equals_dptsv(m, k):
    """The two-ended compiled sweep (both halves side by side) and LAPACK dptsv agree
    to rounding, for one and for several right-hand sides, with and without ``out``."""
    from lecture_splines import natural

    rng = np.random.default_rng(m)
    h = rng.uniform(1e-3, 1.0, m + 1)
    diag, off = 2 * (h[:-1] + h[1:]), h[1:-1].copy()
    rhs = rng.normal(size=(m,) if k is None else (m, k))
    with sorted_path("compiled"):
        fast = ptsv(diag, off, rhs)
        into = np.empty_like(rhs)
        assert ptsv(diag, off, rhs, out=into) is into
    with mock.patch.object(natural, "_native", None):
        ref = ptsv(diag, off, rhs)
    assert np.array_equal(into, fast)
    np.testing.assert_allclose(fast, ref, rtol=0, atol=64 * np.finfo(float).eps * np.abs(ref).max())
    assert np.array_equal(ptsv(diag[:1], off[:0], rhs[:1], out=into[:1]), rhs[:1] / diag[0])


@pytest.mark.parametrize("m", [2, 3, 4, 5, 6, 7, 50, 51, 20001])
def test_compiled_one_column_solve_is_the_several_column_one_bit_for_bit(m):
    """The compiled solve keeps one right-hand side's sweeps in registers (its own
    loops); it gives the same numbers as the general loops, which a second, equal
    column takes, and names the same pivot for a matrix that is not positive definite."""
    from lecture_splines import natural

    native = natural._native
    if native is None:
        sorted_path("compiled")
    rng = np.random.default_rng(m)
    h = rng.uniform(1e-3, 1.0, m + 1)
    diag, off = 2 * (h[:-1] + h[1:]), h[1:-1].copy()
    b = rng.normal(size=m)
    one, two = np.empty(m), np.empty((m, 2))
    assert native.spd_tridiagonal_solve(diag, off, b, one) == 0
    assert native.spd_tridiagonal_solve(diag, off, np.stack([b, b], axis=1), two) == 0
    assert np.array_equal(one, two[:, 0]) and np.array_equal(one, two[:, 1])
    for bad in sorted({0, m // 3, m // 2, m - 1}):  # a pivot <= 0 in either sweep or the middle
        d = diag.copy()
        d[bad] = -1.0
        found = native.spd_tridiagonal_solve(d, off, b, one)
        assert found > 0
        assert found == native.spd_tridiagonal_solve(d, off, np.stack([b, b], axis=1), two)


def test_compiled_tridiagonal_solve_refuses_and_falls_back():
    """A matrix that is not positive definite: the compiled sweep returns the pivot
    and ptsv reports it through dptsv; inconsistent sizes raise."""
    from lecture_splines import natural

    native = natural._native
    if native is None:
        sorted_path("compiled")
    d, e, b = np.array([1.0, -5.0, 2.0]), np.array([1.0, 1.0]), np.ones(3)
    assert native.spd_tridiagonal_solve(d, e, b, np.empty(3)) != 0
    with pytest.raises(ValueError, match="not positive definite"):
        ptsv(d, e, b)
    for args in [(d, e[:1], b, np.empty(3)), (d, e, b, np.empty(2)), (d[:1], e[:0], b[:1], np.empty(1)),
                 (d, e, np.ones(4), np.empty(4))]:
        with pytest.raises(ValueError, match="inconsistent array sizes"):
            native.spd_tridiagonal_solve(*args)


def test_spline_without_the_compiled_solve_is_the_same():
    from lecture_splines import natural

    x = nonuniform(300, seed=3)
    y = np.stack([np.sin(x), np.cos(2 * x)], axis=1)
    fast = NaturalCubicSpline(x, y)
    with mock.patch.object(natural, "_native", None):
        slow = NaturalCubicSpline(x, y)
    np.testing.assert_allclose(fast.coefficients, slow.coefficients, rtol=1e-12, atol=1e-13)
    assert np.array_equal(fast(x), y)


def test_thomas_trace():
    sweep = thomas([0, 1, 1], [4, 4, 4], [1, 1, 0], [5, 6, 5], trace=True)
    assert np.allclose(sweep.upper_prime, [1 / 4, 4 / 15, 0])
    assert np.allclose(sweep.rhs_prime, [5 / 4, (6 - 5 / 4) / (15 / 4), 1.0])
    assert np.allclose(sweep.solution, [1, 1, 1])


@pytest.mark.parametrize("vector", [False, True])
def test_spline_solvers_agree(vector):
    x = nonuniform(40, seed=8)
    y = np.stack([np.sin(x), np.cos(2 * x)], axis=1) if vector else np.sin(x)
    fast = NaturalCubicSpline(x, y)
    slow = NaturalCubicSpline(x, y, solver="thomas")
    assert np.allclose(fast.coefficients, slow.coefficients, rtol=1e-12, atol=1e-13)


def test_thomas_bad_input():
    with pytest.raises(ValueError, match="zero pivot in row 0"):
        thomas([0, 1], [0, 1], [1, 0], [1, 1])
    with pytest.raises(ValueError, match="zero pivot in row 1"):
        thomas([0, 1], [1, 1], [1, 0], [1, 1])
    with pytest.raises(ValueError, match=r"upper must have shape \(2,\)"):
        thomas([0, 1], [1, 1], [1, 0, 0], [1, 1])
    with pytest.raises(ValueError, match="rhs must have shape"):
        thomas([0, 1], [1, 1], [1, 0], [1, 1, 1])
    with pytest.raises(ValueError, match="diag must be a non-empty"):
        thomas([], [], [], [])
    with pytest.raises(ValueError, match=r"lower must be finite; lower\[1\] = nan"):
        thomas([0, np.nan], [1, 1], [1, 0], [1, 1])
    with pytest.raises(ValueError, match="not positive definite"):
        ptsv([1.0, -5.0], [1.0], [1.0, 1.0])


# --- the shared machinery: PiecewiseCubic and its protected interface ---------------------


def test_natural_spline_is_a_piecewise_cubic_and_not_every_spline_is_natural():
    s = NaturalCubicSpline(X5, Y5)
    assert isinstance(s, PiecewiseCubic)
    clamped = EndConditionSpline(X5, Y5, bc="clamped")
    assert isinstance(clamped, PiecewiseCubic)
    assert not isinstance(clamped, NaturalCubicSpline)
    assert not issubclass(EndConditionSpline, NaturalCubicSpline)


def test_the_protected_interface_alone_rebuilds_the_natural_spline_bit_for_bit():
    # A subclass that only supplies the documented hooks with the public pieces of
    # natural.py gives exactly NaturalCubicSpline: nothing else is needed.
    class Natural(PiecewiseCubic):
        def _solve_second_derivatives(self, h, delta, y):
            return natural_c(h, delta)

        def _continuation(self, first, last, h_last):
            return tangent_lines(first, last, h_last)

    for y in (Y5, np.stack([Y5, np.cos(X5)], axis=1)):
        ours, ref = Natural(X5, y), NaturalCubicSpline(X5, y)
        assert np.array_equal(ours.coefficients, ref.coefficients)
        t = np.linspace(X5[0] - 1, X5[-1] + 1, 301)
        for nu in range(4):
            assert np.array_equal(ours(t, nu), ref(t, nu))
    assert repr(Natural([0, 1], [0, 1])) == "Natural(n=1, [a, b] = [0, 1])"


def test_base_class_without_hooks_says_what_is_missing():
    with pytest.raises(NotImplementedError, match="PiecewiseCubic must define _solve_second_derivatives"):
        PiecewiseCubic([0, 1], [0, 1])

    class NoContinuation(PiecewiseCubic):
        def _solve_second_derivatives(self, h, delta, y):
            return natural_c(h, delta)

    with pytest.raises(NotImplementedError, match="NoContinuation must define _continuation"):
        NoContinuation([0, 1], [0, 1])


@pytest.mark.parametrize("k", [None, 2])
def test_public_pieces_of_the_natural_system(k):
    x = nonuniform(9, seed=5)
    y = np.sin(x) if k is None else np.stack([np.sin(x), x**2], axis=1)
    h = np.diff(x)
    delta = np.diff(y, axis=0) / (h if k is None else h[:, None])
    lower, diag, upper, rhs = interior_rows(h, delta)
    assert lower.shape == diag.shape == upper.shape == (8,) and rhs.shape == y[2:].shape
    assert np.array_equal(lower, h[:-1]) and np.array_equal(upper, h[1:])
    assert np.allclose(diag, 2 * (h[:-1] + h[1:]), rtol=1e-15)
    c = natural_c(h, delta)
    assert c.shape == y.shape and not c[0].any() and not c[-1].any()
    assert np.array_equal(c[:-1], NaturalCubicSpline(x, y).coefficients[:, 2])
    assert np.allclose(natural_c(h, delta, "thomas"), c, rtol=1e-12, atol=1e-13)
    ref = CubicSpline(x, y, bc_type="natural")
    assert np.allclose(c[:-1], ref.c[1], rtol=1e-11, atol=1e-12)  # scipy: c_i = S''/2
    with pytest.raises(ValueError, match="solver must be one of 'lapack', 'thomas'"):
        natural_c(h, delta, "lu")


def test_tangent_lines_are_the_tangents_at_a_and_b():
    s = NaturalCubicSpline(X5, Y5)
    C = s.coefficients
    left, right = tangent_lines(C[0], C[-1], X5[-1] - X5[-2])
    a, b = X5[0], X5[-1]
    assert np.allclose(left, [s(a), s(a, 1), 0, 0], rtol=1e-14, atol=1e-14)
    assert np.allclose(right, [s(b), s(b, 1), 0, 0], rtol=1e-14, atol=1e-14)


# --- the interval search -------------------------------------------------------------------


def _queries(x, seed):
    rng = np.random.default_rng(seed)
    a, b = x[0], x[-1]
    near = np.concatenate((x, np.nextafter(x, -np.inf), np.nextafter(x, np.inf)))
    return np.concatenate((near, rng.uniform(a - 1, b + 1, 5000), [a - 1e300, b + 1e300]))


@pytest.mark.parametrize(
    "x",
    [
        np.linspace(0, 1, 1001),
        np.sort(np.random.default_rng(3).uniform(-5, 5, 2000)),
        np.linspace(0, 1, 7) ** 3,
        np.arange(30) * 0.1 + 1e6,
    ],
    ids=["uniform", "random", "cubed", "offset"],
)
def test_bucket_search_is_exact(x):
    s = NaturalCubicSpline(x, np.sin(x))
    t = _queries(x, seed=x.size)
    assert np.array_equal(s._locate(t), np.searchsorted(s._breaks, t, side="right"))
    assert s._buckets is not False  # the bucket path was the one tested


def test_clustered_nodes_fall_back_to_searchsorted_and_stay_exact():
    x = np.concatenate((np.linspace(0, 1, 50), 1 + 1e-9 * np.arange(1, 200), [2.0]))
    s = NaturalCubicSpline(x, np.cos(x))
    t = _queries(x, seed=1)
    assert np.array_equal(s._locate(t), np.searchsorted(s._breaks, t, side="right"))
    assert s._buckets is False


def sorted_path(name):
    """Evaluate sorted points by the compiled module ("compiled"; skipped where it is
    not built, a failure in CI) or by the numpy path ("numpy")."""
    if name == "numpy":
        return mock.patch.object(_piecewise_cubic, "_native", None)
    if _piecewise_cubic._native is None:
        message = "lecture_splines._sorted_eval is not built (no C compiler at install time?)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return contextlib.nullcontext()


PATHS = pytest.mark.parametrize("path", ["compiled", "numpy"])


@PATHS
def test_sorted_and_unsorted_evaluation_agree_bit_for_bit(path):
    x = nonuniform(300, seed=4)
    s = NaturalCubicSpline(x, np.sin(x))
    t = np.sort(RNG.uniform(x[0] - 2, x[-1] + 2, 3 * _piecewise_cubic._CHUNK + 17))
    shuffled = RNG.permutation(t.size)
    with sorted_path(path):
        for nu in range(4):
            assert np.array_equal(s(t, nu)[shuffled], s(t[shuffled], nu))
    ref = CubicSpline(x, np.sin(x), bc_type="natural")
    inside = (t >= x[0]) & (t <= x[-1])
    assert np.allclose(s(t)[inside], ref(t[inside]), rtol=1e-12, atol=1e-12)



def _by_piece(s, t, nu=0):
    """Reference for sorted evaluation: each point's piece by np.searchsorted and the
    same Horner steps as the evaluator, so equal to it bit for bit."""
    piece = np.searchsorted(s._breaks, t, side="right")
    columns = s._derivative_columns(nu)
    u = t - s._origin[piece]
    if s._units is not None:
        u = np.ldexp(u, -s._units[0])
    if s.y.ndim > 1:
        u = u[:, None]
    out = columns[-1][piece]
    for col in columns[-2::-1]:
        out = out * u + col[piece]
    if s._units is not None:
        with np.errstate(over="ignore", under="ignore"):  # (the third derivative may be inf)
            out = np.ldexp(out, s._units[1] - nu * s._units[0])
    return out


def _spy_sorted(s, monkeypatch):
    """Count the calls of the sorted-points path (so a test knows it ran)."""
    calls = []
    inner = s._evaluate_sorted
    monkeypatch.setattr(s, "_evaluate_sorted", lambda *a: (calls.append(a[0].size), inner(*a))[1])
    return calls


def _tricky_sorted(x, m, rng):
    """m sorted points: the nodes, their neighbours, repeats, points beyond [a, b]."""
    a, b = x[0], x[-1]
    near = np.concatenate((x, np.nextafter(x, -np.inf), np.nextafter(x, np.inf), x[::7], x[::7]))
    t = np.concatenate((near, rng.uniform(a - 1, b + 1, max(0, m - near.size))))
    return np.sort(t[:m])


@pytest.mark.parametrize(
    "n, m",
    [
        (300, 3 * _piecewise_cubic._SUPER * _piecewise_cubic._SAMPLE + 17),  # several superblocks
        (200_000, 70_000),  # many breakpoints per point (empty runs)
        (10, 70_000),  # long runs: one superblock for all points
    ],
    ids=["superblocks", "dense-nodes", "long-runs"],
)
@PATHS
def test_sorted_evaluation_is_exact_across_superblocks(n, m, path, monkeypatch):
    x = nonuniform(n, seed=n)
    s = NaturalCubicSpline(x, np.sin(3 * x))
    t = _tricky_sorted(x, m, np.random.default_rng(m))
    calls = _spy_sorted(s, monkeypatch)
    with sorted_path(path):
        for nu in range(4):
            assert np.array_equal(s(t, nu), _by_piece(s, t, nu))
    assert calls == [t.size] * 4


@PATHS
def test_sorted_evaluation_short_last_superblock(path):
    """The last superblock holds one window of 2 points with a node between them
    (the halvings must not probe beyond its end)."""
    x = np.linspace(0, 1, 3001)  # short runs, so superblocks are used
    s = NaturalCubicSpline(x, np.sin(x))
    m = _piecewise_cubic._SUPER * _piecewise_cubic._SAMPLE + 2
    t = np.linspace(0, x[-2] - 1e-6, m)
    t[-1] = 1.0  # the node x[-2] lies between t[-2] and t[-1]
    with sorted_path(path):
        assert np.array_equal(s(t), _by_piece(s, t))


@PATHS
def test_sorted_evaluation_mixed_density_vector_values_and_units(path):
    """Clustered nodes (dense and sparse superblocks), vector y, and data so extreme
    that the table stays normalized (evaluation rescales)."""
    rng = np.random.default_rng(7)
    x = np.unique(np.concatenate((rng.uniform(0, 1, 30_000), rng.uniform(1, 100, 20))))
    y = np.column_stack((np.sin(x), np.cos(x)))
    m = 2 * _piecewise_cubic._SUPER * _piecewise_cubic._SAMPLE + 5
    for sx, sy in [(1.0, 1.0), (1e-300, 1e300), (1e200, 1e-200)]:
        s = NaturalCubicSpline(x * sx, y * sy)
        assert (s._units is None) == (sx == 1.0)
        t = np.sort(rng.uniform(-1, 101, m)) * sx
        with sorted_path(path):
            for nu in range(4):
                assert np.array_equal(s(t, nu), _by_piece(s, t, nu))


@PATHS
def test_sorted_evaluation_periodic_and_clustered(path):
    x = np.concatenate((np.linspace(0, 1, 50), 1 + 1e-9 * np.arange(1, 200), [2.0]))
    y = np.cos(np.pi * x)
    y[-1] = y[0]
    m = _piecewise_cubic._SUPER * _piecewise_cubic._SAMPLE + 300
    s = EndConditionSpline(x, y, bc="periodic")
    t = np.sort(np.random.default_rng(2).uniform(-3, 5, m))
    shuffled = np.random.default_rng(3).permutation(m)
    n = NaturalCubicSpline(x, y)
    with sorted_path(path):
        assert np.array_equal(s(t)[shuffled], s(t[shuffled]))
        assert np.array_equal(n(t), _by_piece(n, t))
    n(t[shuffled])
    assert n._buckets is False  # the clustered nodes: located by searchsorted


def test_compiled_evaluator_checks_its_arrays():
    """The compiled module refuses arrays of inconsistent sizes (never reads or
    writes past them): a ValueError, not a crash."""
    native = _piecewise_cubic._native
    if native is None:
        sorted_path("compiled")  # skips (or fails in CI)
    breaks, origin = np.array([0.0, 1.0]), np.zeros(3)
    coef = np.zeros(4 * 3)
    t, out = np.linspace(0, 1, 5), np.empty(5)
    native.evaluate_sorted(t, out, breaks, origin, coef, 0, 4, 1, 0)  # consistent: fine
    bad = [
        (t, np.empty(4), breaks, origin, coef, 0, 4, 1, 0),  # out too short
        (t, out, breaks, np.zeros(2), coef, 0, 4, 1, 0),  # origin too short
        (t, out, breaks, origin, coef[:-1], 0, 4, 1, 0),  # coefficients too short
        (t, out, breaks, origin, coef, 3, 4, 1, 0),  # first piece beyond the table
        (t, out, breaks, origin, coef, 0, 4, 2, 0),  # width 2 needs twice the values
    ]
    for args in bad:
        with pytest.raises(ValueError, match="inconsistent array sizes"):
            native.evaluate_sorted(*args)
    with pytest.raises(TypeError):
        native.evaluate_sorted(t, t.copy(), breaks, origin, coef.astype(np.float32).tobytes(), 0)


@pytest.mark.parametrize("columns, width, coef_size", [
    (4, 2**61 + 1, 12),  # 5 points x (2**61 + 1) x 8 bytes wraps around to 40 = out's size
    (2**61 + 1, 1, 3),  # (2**61 + 1) x 3 pieces x 8 bytes wraps around to 24 = coef's size
    (2**62, 2**62, 12),
], ids=["width", "columns", "both"])
def test_compiled_evaluator_size_check_cannot_overflow(columns, width, coef_size):
    """Sizes whose product wraps around Py_ssize_t to the buffers' real sizes are
    refused (they used to pass the check, and the process crashed)."""
    native = _piecewise_cubic._native
    if native is None:
        sorted_path("compiled")
    breaks, origin = np.array([0.0, 1.0]), np.zeros(3)
    t, out = np.linspace(0, 1, 5), np.empty(5)
    with pytest.raises(ValueError, match="inconsistent array sizes"):
        native.evaluate_sorted(t, out, breaks, origin, np.zeros(coef_size), 0, columns, width, 0)


@st.composite
def sorted_queries(draw):
    x = np.unique(draw(st.lists(st.integers(-80, 80), min_size=2, max_size=40, unique=True))) / 8.0
    pool = np.concatenate((x, np.nextafter(x, -np.inf), np.nextafter(x, np.inf), [x[0] - 1, x[-1] + 1]))
    picks = draw(st.lists(st.one_of(st.sampled_from(list(pool)), st.floats(-12, 12)), min_size=9, max_size=300))
    return x, np.sort(np.array(picks))


@PATHS
@given(xt=sorted_queries())
@example(xt=(np.arange(5) / 2, np.append(np.linspace(0, 0.4, 17), 1.7)))  # nodes in a last superblock of 2 points
def test_property_sorted_evaluation_is_exact_for_every_layout(path, xt):
    """With windows of 8 points, superblocks of 2 windows and blocks of 8 points,
    small arrays cross every boundary of the sorted path (ties, repeats, empty runs,
    short last superblocks)."""
    x, t = xt
    s = NaturalCubicSpline(x, np.sin(x) + x)
    with sorted_path(path), mock.patch.multiple(_piecewise_cubic, _SAMPLE=8, _SUPER=2, _CHUNK=8):
        for nu in range(4):
            assert np.array_equal(s(t, nu), _by_piece(s, t, nu))


# --- property tests ------------------------------------------------------------------------

steps = st.lists(st.floats(0.01, 10.0), min_size=1, max_size=25)
values = st.floats(-100.0, 100.0)


@st.composite
def data(draw):
    h = np.array(draw(steps))
    x = np.concatenate(([0.0], np.cumsum(h))) + draw(st.floats(-50.0, 50.0))
    y = np.array(draw(st.lists(values, min_size=x.size, max_size=x.size)))
    return x, y


@given(data())
def test_property_interpolates_is_c2_and_natural(xy):
    x, y = xy
    s = NaturalCubicSpline(x, y)
    scale = 1 + np.abs(y).max()
    assert np.allclose(s(x), y, rtol=1e-10, atol=1e-10 * scale)
    coef = s.coefficients
    h = np.diff(x)
    # derivatives 0..2 of piece j at its right end == of piece j+1 at its left end
    at_right = [
        coef[:, 0] + coef[:, 1] * h + coef[:, 2] * h**2 + coef[:, 3] * h**3,
        coef[:, 1] + 2 * coef[:, 2] * h + 3 * coef[:, 3] * h**2,
        2 * coef[:, 2] + 6 * coef[:, 3] * h,
    ]
    at_left = [coef[:, 0], coef[:, 1], 2 * coef[:, 2]]
    tol = 1e-8 * scale / min(1.0, h.min()) ** 2
    for r, l in zip(at_right, at_left):
        assert np.allclose(r[:-1], l[1:], rtol=1e-9, atol=tol)
    assert abs(s(x[0], 2)) <= tol and abs(at_right[2][-1]) <= tol  # S''(a) = S''(b) = 0


@given(data())
def test_property_agrees_with_scipy(xy):
    x, y = xy
    s = NaturalCubicSpline(x, y)
    ref = CubicSpline(x, y, bc_type="natural")
    t = np.linspace(x[0], x[-1], 50)
    scale = 1 + np.abs(y).max()
    assert np.allclose(s(t), ref(t), rtol=1e-9, atol=1e-9 * scale)


@pytest.mark.parametrize("f, a, b", [(np.sin, 0.0, 2 * np.pi), (lambda t: np.sin(t) + 2 * t, 0.0, np.pi)])
@pytest.mark.parametrize("grid", ["uniform", "graded"])
def test_convergence_is_fourth_order(f, a, b, grid):
    # f''(a) = f''(b) = 0 for both functions, so the natural end conditions are exact
    # and the error is O(h^4) up to the ends.
    errors, sizes = [], [8, 16, 32, 64]
    dense = np.linspace(a, b, 4001)
    for n in sizes:
        u = np.linspace(0, 1, n + 1)
        x = a + (b - a) * (u if grid == "uniform" else u + 0.15 * np.sin(2 * np.pi * u) / np.pi)
        errors.append(np.abs(NaturalCubicSpline(x, f(x))(dense) - f(dense)).max())
    slopes = -np.diff(np.log(errors)) / np.diff(np.log(sizes))
    assert np.all(slopes > 3.7) and np.all(slopes < 4.4), slopes


# --- bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "x, y, match",
    [
        ([0.0], [1.0], "x must have at least 2 nodes, got 1"),
        ([], [], "x must have at least 2 nodes, got 0"),
        ([0, 1, 2, 1.0, 3], [0] * 5, r"x must be strictly increasing; x\[3\] = 1.0 follows x\[2\] = 2.0"),
        ([0, 1, 1.0, 3], [0] * 4, r"x must be strictly increasing; x\[2\] = 1.0 follows x\[1\] = 1.0"),
        ([0, 1, 2], [0, 1], r"y must have len\(x\) = 3 rows"),
        ([0, np.nan, 2], [0, 1, 2], r"x must be finite; x\[1\] = nan"),
        ([0, 1, np.inf], [0, 1, 2], r"x must be finite; x\[2\] = inf"),
        ([0, 1, 2], [0, -np.inf, 2], r"y must be finite; y\[1\] = -inf"),
        ([0, 1, 2], [[0, 1], [1, np.nan], [2, 3]], r"y must be finite; y\[\(1, 1\)\] = nan"),
        ([[0, 1], [2, 3]], [0, 1], "x must be a 1-D array"),
        ([0, 1], np.zeros((2, 2, 2)), r"y must have shape \(n \+ 1,\) or \(n \+ 1, k\)"),
        ([0, 1], np.zeros((2, 0)), "y must have at least one column"),
    ],
)
def test_bad_data(x, y, match):
    with pytest.raises(ValueError, match=match):
        NaturalCubicSpline(x, y)


def test_bad_types_and_options():
    with pytest.raises(TypeError, match="x must be an array of real numbers"):
        NaturalCubicSpline(["a", "b"], [0, 1])
    with pytest.raises(TypeError, match="y must be real"):
        NaturalCubicSpline([0, 1], [1j, 2])
    with pytest.raises(ValueError, match="solver must be one of 'lapack', 'thomas'"):
        NaturalCubicSpline([0, 1], [0, 1], solver="lu")
    # nodes 1e-300 apart on [0, 1] with values 1e300: the slopes are not representable
    with pytest.raises(ValueError, match=r"x: the nodes x\[0\] = 0.0 and x\[1\] = 1e-300 "
                       r"are too close relative to \[a, b\] = \[0, 1\].*coefficients overflow"):
        NaturalCubicSpline([0, 1e-300, 1], [0, 1e300, 0])
    # the same shape on subnormal nodes is fine: only relative spacing matters
    d = 2.0**-1070  # subnormal
    s = NaturalCubicSpline([0, d, 2 * d], [0, 1e300, 0])
    np.testing.assert_allclose(s([d / 2 * k for k in range(5)]),
                               NaturalCubicSpline([0, 1, 2], [0, 1e300, 0])([0, .5, 1, 1.5, 2]),
                               rtol=1e-15)


def test_bad_evaluation_input():
    s = NaturalCubicSpline(X5, Y5)
    with pytest.raises(ValueError, match=r"xq must be finite; xq\[2\] = nan"):
        s([0.0, 1.0, np.nan])
    with pytest.raises(ValueError, match=r"xq must be finite; xq\[\(0, 1\)\] = inf"):
        s([[0.0, np.inf]])
    with pytest.raises(ValueError, match="nu must be between 0 and 3, got 4"):
        s(1.0, nu=4)
    with pytest.raises(ValueError, match="nu must be between 0 and 3, got -1"):
        s(1.0, nu=-1)
    with pytest.raises(TypeError, match="nu must be an integer"):
        s(1.0, nu=1.5)
    with pytest.raises(TypeError, match="xq must be an array of real numbers"):
        s("x")


@pytest.mark.parametrize("where, value", [(0, -np.inf), (-1, np.inf), (-1, np.nan),
                                          (0, np.nan), (12345, np.nan), (12345, np.inf)])
def test_bad_points_in_long_sorted_input(where, value):
    """Long input is checked for order first; finiteness then comes from the ends
    (a NaN anywhere breaks the order, an infinity can only be an end)."""
    s = NaturalCubicSpline(X5, Y5)
    t = np.linspace(0.0, 4.0, 50_000)
    t[where] = value
    index = where % t.size
    with pytest.raises(ValueError, match=rf"xq must be finite; xq\[{index}\] = {value}"):
        s(t)
    with pytest.raises(ValueError, match=rf"xq must be finite; xq\[\(0, {index}\)\] = {value}"):
        s(t[None, :])
