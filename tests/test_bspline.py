"""B-spline curves and global interpolation (lecture_splines.bspline).

References: The NURBS Book Examples 2.3 and 9.1 (exact rationals), scipy
(make_interp_spline, BSpline), geomdl (fitting.interpolate_curve); hypothesis for
the invariants (interpolation, partition of unity, non-negativity, C^(p-1) joints).
"""
from fractions import Fraction

import numpy as np
import pytest
import scipy.sparse
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import BSpline, make_interp_spline
from scipy.linalg import solve_banded

import lecture_splines
from lecture_splines.bspline import (
    BSplineCurve,
    BSplineInterpolant,
    averaged_knots,
    basis_funs,
    basis_funs_array,
    collocation_matrix,
    de_boor,
    find_span,
    find_span_array,
    interpolate_bspline,
    parameters,
    span_basis_table,
)

Q91 = np.array([(0, 0), (3, 4), (-1, 4), (-4, 0), (-4, -3)], dtype=float)
U23 = [0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5]  # The NURBS Book, Example 2.3


def random_points(n, d=2, seed=0):
    return np.random.default_rng(seed).normal(size=(n, d))


# ---------------------------------------------------------------- Example 9.1
def test_public_names():
    assert lecture_splines.BSplineCurve is BSplineCurve
    assert lecture_splines.interpolate_bspline is interpolate_bspline


def test_example_9_1_parameters_exact():
    expected = [Fraction(0), Fraction(5, 17), Fraction(9, 17), Fraction(14, 17), Fraction(1)]
    u = parameters(Q91, "chord")
    assert u[0] == 0 and u[-1] == 1
    np.testing.assert_allclose(u, [float(f) for f in expected], rtol=0, atol=1e-15)


def test_example_9_1_knots_exact():
    expected = [Fraction(0)] * 4 + [Fraction(28, 51)] + [Fraction(1)] * 4
    U = averaged_knots(parameters(Q91), 3)
    np.testing.assert_allclose(U, [float(f) for f in expected], rtol=0, atol=1e-15)


def test_example_9_1_interpolation():
    c = interpolate_bspline(Q91, degree=3)
    assert isinstance(c, BSplineInterpolant) and isinstance(c, BSplineCurve)
    assert c.degree == 3 and c.control_points.shape == (5, 2)
    np.testing.assert_allclose(c.curve(c.params), Q91, atol=1e-13)
    np.testing.assert_array_equal(c.control_points[[0, -1]], Q91[[0, -1]])


def test_uniform_and_centripetal_parameters():
    np.testing.assert_array_equal(parameters(Q91, "uniform"), [0, 0.25, 0.5, 0.75, 1])
    d = np.sqrt(np.linalg.norm(np.diff(Q91, axis=0), axis=1))  # 5, 5, 5, 5 -> sqrt
    np.testing.assert_allclose(
        parameters(Q91, "centripetal"), np.r_[0, np.cumsum(d)] / d.sum(), atol=1e-15
    )


def test_averaged_knots_general_formula():
    u = np.sort(np.random.default_rng(1).uniform(size=12))
    u[0], u[-1] = 0, 1
    for p in range(1, 6):
        U = averaged_knots(u, p)
        n = u.size - 1
        assert U.size == n + p + 2
        assert (U[: p + 1] == 0).all() and (U[-p - 1 :] == 1).all()
        for j in range(1, n - p + 1):
            assert U[j + p] == pytest.approx(u[j : j + p].mean(), abs=1e-15)


# ---------------------------------------------------------------- A2.1, A2.2
def test_find_span_example_2_3():
    assert find_span(7, 2, 2.5, U23) == 4
    assert find_span(7, 2, 0.0, U23) == 2
    assert find_span(7, 2, 4.0, U23) == 7  # knot of multiplicity 2
    assert find_span(7, 2, 5.0, U23) == 7  # right end
    u = np.linspace(0, 5, 101)
    np.testing.assert_array_equal(
        find_span_array(7, 2, u, U23), [find_span(7, 2, x, U23) for x in u]
    )
    with pytest.raises(ValueError, match="u must lie in"):
        find_span(7, 2, 5.5, U23)


def test_basis_funs_example_2_3():
    # The NURBS Book p. 55: N_{2,2}(5/2) = 1/8, N_{3,2} = 6/8, N_{4,2} = 1/8
    np.testing.assert_allclose(basis_funs(4, 2.5, 2, U23), [1 / 8, 6 / 8, 1 / 8])
    u = np.linspace(0, 5, 57)
    spans = find_span_array(7, 2, u, U23)
    np.testing.assert_allclose(
        basis_funs_array(spans, u, 2, U23),
        [basis_funs(s, x, 2, U23) for s, x in zip(spans, u)],
        atol=1e-15,
    )


@pytest.mark.parametrize("p", [1, 2, 3, 4, 5])
def test_basis_against_scipy_design_matrix(p):
    u = np.sort(np.random.default_rng(p).uniform(size=15))
    u[0], u[-1] = 0, 1
    U = averaged_knots(u, p)
    x = np.linspace(0, 1, 301)
    ours = collocation_matrix(x, U, p, format="dense")
    ref = BSpline.design_matrix(x, U, p).toarray()
    np.testing.assert_allclose(ours, ref, atol=1e-14)


# ---------------------------------------------------------------- collocation
def test_collocation_formats_agree():
    u = parameters(Q91)
    U = averaged_knots(u, 3)
    N = collocation_matrix(u, U, 3, format="dense")
    csr = collocation_matrix(u, U, 3, format="csr")
    assert isinstance(csr, scipy.sparse.csr_array)
    np.testing.assert_array_equal(csr.toarray(), N)
    (lo, up), ab = collocation_matrix(u, U, 3)
    assert lo < 3 and up < 3  # bandwidth below p (The NURBS Book, p. 367)
    for k in range(5):
        for i in range(5):
            if -lo <= i - k <= up:
                assert ab[up + k - i, i] == N[k, i]
            else:
                assert N[k, i] == 0
    P = solve_banded((lo, up), ab, Q91)
    np.testing.assert_allclose(P, interpolate_bspline(Q91).control_points, atol=1e-13)
    np.testing.assert_allclose(N.sum(axis=1), 1, atol=1e-15)


def test_collocation_rectangular_and_errors():
    U = averaged_knots(parameters(Q91), 3)
    x = np.linspace(0, 1, 9)
    assert collocation_matrix(x, U, 3, format="dense").shape == (9, 5)
    assert collocation_matrix(x, U, 3, format="csr").shape == (9, 5)
    with pytest.raises(ValueError, match="format='banded' needs a square"):
        collocation_matrix(x, U, 3)
    with pytest.raises(ValueError, match="format must be one of"):
        collocation_matrix(x, U, 3, format="coo")
    with pytest.raises(ValueError, match="params must lie in the knot range"):
        collocation_matrix([0, 1.5], U, 3, format="dense")
    with pytest.raises(ValueError, match="params must be finite"):
        collocation_matrix([0, np.nan], U, 3, format="dense")


# ------------------------------------------------------------- references
@pytest.mark.parametrize("p", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("parameterization", ["uniform", "chord", "centripetal"])
def test_against_scipy_make_interp_spline(p, parameterization):
    Q = random_points(23, 3, seed=p)
    c = interpolate_bspline(Q, degree=p, parameterization=parameterization)
    ref = make_interp_spline(c.params, Q, k=p, t=c.knots)
    np.testing.assert_allclose(c.control_points, ref.c, rtol=0, atol=1e-12)
    x = np.linspace(0, 1, 500)
    for nu in range(p + 1):
        np.testing.assert_allclose(c.curve(x, nu=nu), ref(x, nu=nu), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("p", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("centripetal", [False, True])
def test_against_geomdl(p, centripetal):
    from geomdl import fitting

    Q = random_points(12, 2, seed=10 + p)
    ref = fitting.interpolate_curve(Q.tolist(), p, centripetal=centripetal)
    c = interpolate_bspline(Q, p, "centripetal" if centripetal else "chord")
    np.testing.assert_allclose(c.knots, ref.knotvector, atol=1e-14)
    np.testing.assert_allclose(c.control_points, ref.ctrlpts, atol=1e-9)
    x = np.linspace(0, 1, 37)
    np.testing.assert_allclose(c.curve(x), ref.evaluate_list(x.tolist()), atol=1e-9)


@pytest.mark.parametrize("p", [1, 2, 3, 4, 5])
def test_curve_against_scipy_bspline_general_knots(p):
    rng = np.random.default_rng(100 + p)
    n_ctrl = 14
    inner = np.sort(rng.uniform(-2, 3, size=n_ctrl - p - 1))
    inner[3] = inner[4] = inner[2]  # a knot of multiplicity 3
    U = np.r_[[-2.0] * (p + 1), inner, [3.0] * (p + 1)]
    P = rng.normal(size=(n_ctrl, 2))
    c = BSplineCurve(U, P, p)
    ref = BSpline(U, P, p)
    x = np.r_[rng.uniform(-2, 3, size=400), U[p:-p]]
    for nu in range(p + 1):
        np.testing.assert_allclose(c.curve(x, nu), ref(x, nu), rtol=1e-11, atol=1e-9)
        np.testing.assert_allclose(de_boor(x, U, P, p, nu), ref(x, nu), rtol=1e-11, atol=1e-9)
    np.testing.assert_array_equal(c.curve(x, p + 1), 0)
    np.testing.assert_array_equal(de_boor(x, U, P, p, p + 1), 0)


def test_unclamped_knots_against_scipy():
    U = np.arange(10.0)  # uniform, unclamped, p = 3: domain [3, 6]
    P = random_points(6, 2, seed=3)
    c = BSplineCurve(U, P, 3)
    assert c.domain == (3.0, 6.0)
    x = np.linspace(3, 6, 50)
    np.testing.assert_allclose(c.curve(x), BSpline(U, P, 3)(x), atol=1e-13)


def test_fast_path_equals_teaching_path():
    c = interpolate_bspline(random_points(40, 2, seed=7), degree=4)
    x = np.random.default_rng(0).uniform(size=1000)
    for nu in range(5):
        np.testing.assert_allclose(
            c.curve(x, nu), de_boor(x, c.knots, c.control_points, 4, nu), rtol=1e-10, atol=1e-8
        )


def test_span_basis_table_equals_basis_funs():
    U = np.array(U23, dtype=float)
    breaks, spans, T = span_basis_table(U, 2)
    np.testing.assert_array_equal(breaks, [0, 1, 2, 3, 4, 5])
    np.testing.assert_array_equal(spans, [2, 3, 4, 5, 7])
    for j, i in enumerate(spans):
        for x in np.linspace(breaks[j], breaks[j + 1], 7):
            s = x - breaks[j]
            values = np.polynomial.polynomial.polyval(s, T[j].T)
            np.testing.assert_allclose(values, basis_funs(i, x, 2, U), atol=1e-14)


@pytest.mark.parametrize("knots", ["averaged", "multiple", "clustered"])
def test_bucket_search_gives_the_same_curve_bit_for_bit(knots):
    """Many parameters are located by the bucket search (_ppoly.locate), few by
    np.searchsorted: the same spans, so the same numbers bit for bit, at the knots,
    next to them, at both ends, with a knot of multiplicity 3 and with clustered
    knots (where the bucket table gives way to np.searchsorted)."""
    from lecture_splines import bspline

    rng = np.random.default_rng(5)
    if knots == "averaged":
        c = interpolate_bspline(random_points(300, 2, seed=5), degree=3)
    else:
        inner = np.sort(rng.uniform(0, 1, 200))
        if knots == "multiple":
            inner[50] = inner[51] = inner[49]
        else:
            inner[100:180] = inner[100] + 1e-9 * np.arange(80)
        U = np.r_[[0.0] * 4, inner, [1.0] * 4]
        c = BSplineCurve(U, rng.normal(size=(U.size - 4, 2)), 3)
    inside = c.knots[3:-3]
    u = np.concatenate((inside, np.nextafter(inside, 2)[:-1], np.nextafter(inside, -1)[1:],
                        rng.uniform(0, 1, 3 * bspline._BUCKET_SEARCH_FROM)))
    u = rng.permutation(u)
    small = bspline._BUCKET_SEARCH_FROM - 1
    for nu in range(4):
        by_buckets = c.curve(u, nu)
        by_search = np.concatenate([c.curve(u[i : i + small], nu) for i in range(0, u.size, small)])
        np.testing.assert_array_equal(by_buckets, by_search)
    assert (c._buckets is False) == (knots == "clustered")
    np.testing.assert_allclose(c.curve(u), BSpline(c.knots, c.control_points, 3)(u), rtol=1e-12, atol=1e-9)


# ---------------------------------------------------------------- the curve API
def test_curve_shapes_and_repr():
    c = interpolate_bspline(Q91)
    assert c.curve(0.5).shape == (2,)
    assert c.curve(np.zeros((3, 4))).shape == (3, 4, 2)
    assert c.curve([]).shape == (0, 2)
    np.testing.assert_array_equal(c(0.25), c.curve(0.25))
    r = repr(c)
    assert r.startswith("BSplineInterpolant(degree=3, control_points=5x2") and "0.549" in r
    assert repr(BSplineCurve([0, 0, 1, 1], [(0,), (1,)], 1)).startswith("BSplineCurve(")
    assert not c.control_points.flags.writeable and not c.knots.flags.writeable


def test_with_control_points():
    c = interpolate_bspline(Q91)
    c2 = c.with_control_points(2 * c.control_points)
    np.testing.assert_allclose(c2.curve(c.params), 2 * Q91, atol=1e-12)
    with pytest.raises(ValueError, match="control_points must have 5 rows"):
        c.with_control_points(Q91[:4])


def test_one_dimensional_and_3d_points():
    y = np.array([[0.0], [1.0], [0.0], [2.0]])
    c = interpolate_bspline(y, degree=2, parameterization="uniform")
    np.testing.assert_allclose(c.curve(c.params), y, atol=1e-14)
    Q = random_points(9, 3)
    np.testing.assert_allclose(interpolate_bspline(Q).curve(parameters(Q)), Q, atol=1e-12)


def test_minimum_points_is_bezier():
    # n + 1 = p + 1 points: no interior knots, the curve is a Bezier curve
    Q = random_points(4, 2, seed=5)
    c = interpolate_bspline(Q, degree=3)
    assert c.knots.tolist() == [0, 0, 0, 0, 1, 1, 1, 1]
    np.testing.assert_allclose(c.curve(c.params), Q, atol=1e-12)


def test_uniform_allows_repeated_points():
    Q = np.array([(0, 0), (1, 1), (1, 1), (2, 0), (3, 1)], dtype=float)
    c = interpolate_bspline(Q, 3, "uniform")
    np.testing.assert_allclose(c.curve(c.params), Q, atol=1e-12)


def test_large_n_is_banded_and_accurate():
    t = np.linspace(0, 20 * np.pi, 20001)
    Q = np.c_[np.cos(t) * (1 + t), np.sin(t) * (1 + t)]
    c = interpolate_bspline(Q)
    np.testing.assert_allclose(c.curve(c.params), Q, atol=1e-9)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("parameterization", ["chord", "centripetal"])
def test_repeated_points_name_index(parameterization):
    Q = [(0, 0), (1, 1), (2, 0), (2, 0), (3, 1)]
    with pytest.raises(ValueError, match=r"points\[3\] repeats points\[2\]"):
        interpolate_bspline(Q, 3, parameterization)
    with pytest.raises(ValueError, match=r"points\[3\] repeats points\[2\]"):
        parameters(Q, parameterization)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(points=Q91[:3], degree=3), ValueError, "points must have more than degree = 3"),
        (dict(points=Q91, degree=0), ValueError, "degree must be >= 1"),
        (dict(points=Q91, degree=2.0), TypeError, "degree must be an integer"),
        (dict(points=Q91, degree=True), TypeError, "degree must be an integer"),
        (dict(points=Q91, parameterization="arc"), ValueError, "parameterization must be one of"),
        (dict(points=Q91, parameterization=None), ValueError, "parameterization must be one of"),
        (dict(points=[(0, 0), (1, np.nan), (2, 0), (3, 0)]), ValueError, r"points must be finite; points\[\(1, 1\)\]"),
        (dict(points=[(0, 0), (1, np.inf), (2, 0), (3, 0)]), ValueError, "points must be finite"),
        (dict(points=[0.0, 1.0, 2.0, 3.0, 4.0]), ValueError, "points must be a 2-D array"),
        (dict(points=np.zeros((5, 0))), ValueError, "points must have dimension"),
        (dict(points=[["a", "b"]] * 5), TypeError, "points must be an array of real numbers"),
        (dict(points=[[0, 0], [1]]), ValueError, "points must be an array of real numbers"),
    ],
)
def test_interpolate_bad_input(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        interpolate_bspline(**kwargs)


@pytest.mark.parametrize(
    "args, exc, match",
    [
        (([0, 0, 1, 1], [(0, 0), (1, 1)], 0), ValueError, "degree must be >= 1"),
        (([0, 0, 1, 1], [(0, 0), (1, 1)], 1.5), TypeError, "degree must be an integer"),
        (([0, 0, 1, 1, 1], [(0, 0), (1, 1)], 1), ValueError, r"knots must have len\(control_points\) \+ degree \+ 1 = 4"),
        (([0, 1, 0.5, 1], [(0, 0), (1, 1)], 1), ValueError, r"knots must be non-decreasing; knots\[2\] = 0.5"),
        (([0, 0, np.nan, 1], [(0, 0), (1, 1)], 1), ValueError, r"knots must be finite; knots\[2\]"),
        (([[0, 0, 1, 1]], [(0, 0), (1, 1)], 1), ValueError, "knots must be 1-D"),
        (([0, 0, 0, 1], [(0, 0), (1, 1)], 1), ValueError, "knots must give a nonempty range"),
        (([0, 0, 1, 1], [(0, 0), (1, np.inf)], 1), ValueError, "control_points must be finite"),
        (([0, 0, 1, 1], [0, 1], 1), ValueError, "control_points must be a 2-D array"),
        (([0, 0, 1], [(0, 0)], 1), ValueError, "control_points must have at least 2 rows"),
    ],
)
def test_curve_bad_input(args, exc, match):
    with pytest.raises(exc, match=match):
        BSplineCurve(*args)


def test_curve_evaluation_bad_input():
    c = interpolate_bspline(Q91)
    with pytest.raises(ValueError, match=r"u must lie in the knot range \[U_p, U_\(m-p\)\] = \[0, 1\]; got u\[1\] = 1.5"):
        c.curve([0.5, 1.5])
    with pytest.raises(ValueError, match="u must lie in the knot range"):
        c.curve(-1e-9)
    with pytest.raises(ValueError, match="u must be finite"):
        c.curve([np.nan])
    with pytest.raises(ValueError, match="nu must be >= 0"):
        c.curve(0.5, nu=-1)
    with pytest.raises(TypeError, match="nu must be an integer"):
        c.curve(0.5, nu=1.0)
    with pytest.raises(TypeError, match="u must be an array of real numbers"):
        c.curve("a")


def test_knots_and_params_bad_input():
    with pytest.raises(ValueError, match="params must have at least degree \\+ 1 = 4"):
        averaged_knots([0, 0.5, 1], 3)
    with pytest.raises(ValueError, match=r"params must be non-decreasing; params\[2\]"):
        averaged_knots([0, 0.6, 0.5, 1], 1)
    with pytest.raises(ValueError, match="params must be 1-D"):
        averaged_knots([[0, 1]], 1)
    with pytest.raises(ValueError, match="points must have at least 2 rows"):
        parameters([(0, 0)])


# ---------------------------------------------------------------- properties
point_sets = st.integers(min_value=0, max_value=2**31 - 1).flatmap(
    lambda seed: st.tuples(st.just(seed), st.integers(2, 30), st.integers(1, 3))
)


@given(point_sets, st.integers(1, 5), st.sampled_from(["uniform", "chord", "centripetal"]))
def test_property_interpolates_every_point(case, p, parameterization):
    seed, n, d = case
    n = max(n, p + 1)
    Q = np.random.default_rng(seed).uniform(-10, 10, size=(n, d))
    c = interpolate_bspline(Q, p, parameterization)
    scale = np.abs(c.control_points).max() + 1
    np.testing.assert_allclose(c.curve(c.params), Q, atol=1e-9 * scale)
    np.testing.assert_allclose(de_boor(c.params, c.knots, c.control_points, p), Q, atol=1e-9 * scale)


@given(st.integers(0, 2**31 - 1), st.integers(1, 6), st.integers(0, 12))
def test_property_partition_of_unity_nonnegative(seed, p, n_inner):
    rng = np.random.default_rng(seed)
    inner = np.sort(rng.choice(np.linspace(0, 1, 9)[1:-1], size=n_inner))  # repeats allowed
    U = np.r_[[0.0] * (p + 1), inner, [1.0] * (p + 1)]
    x = np.r_[rng.uniform(size=200), U]
    N = collocation_matrix(x, U, p, format="dense")
    assert (N >= 0).all()
    np.testing.assert_allclose(N.sum(axis=1), 1, atol=1e-13)
    # the same for the per-span power-basis table
    breaks, spans, T = span_basis_table(U, p)
    np.testing.assert_allclose(
        T.sum(axis=1), np.eye(p + 1)[[0] * len(spans)], atol=1e-14 * np.abs(T).max()
    )


@given(st.integers(0, 2**31 - 1), st.integers(1, 5))
def test_property_continuity_at_knots(seed, p):
    Q = np.random.default_rng(seed).uniform(-1, 1, size=(p + 8, 2))
    c = interpolate_bspline(Q, p)
    inner = np.unique(c.knots[p + 1 : -p - 1])
    coef, breaks = c.coefficients, c.breaks
    scale = np.abs(coef).max() + 1
    for nu in range(p):  # C^(p-1) at simple interior knots
        dc = np.polynomial.polynomial
        for j, knot in enumerate(inner, start=1):
            h = breaks[j] - breaks[j - 1]
            left = np.array([dc.polyval(h, dc.polyder(coef[j - 1, :, k], nu)) for k in range(2)])
            right = np.array([dc.polyval(0.0, dc.polyder(coef[j, :, k], nu)) for k in range(2)])
            np.testing.assert_allclose(left, right, atol=1e-8 * scale * (1 + 1 / h) ** nu)
    # and the p-th derivative really jumps somewhere (the test can fail)
    if inner.size:
        jumps = [
            np.abs(coef[j - 1, p] - coef[j, p]).max() for j in range(1, len(breaks) - 1)
        ]
        assert max(jumps) > 1e-6


# ------------------------------------------------ fast paths equal the plain ones
def test_basis_funs_array_equals_a2_2_bit_for_bit():
    # _basis_rows runs A2.2's inner loop as array operations in the same order
    rng = np.random.default_rng(7)
    for p in (1, 2, 3, 4, 5):
        U = np.r_[[0.0] * (p + 1), np.sort(rng.uniform(size=9)), [1.0] * (p + 1)]
        n = U.size - p - 2
        # 40 values take the small path of _basis_table, 2000 the large one
        for size in (40, 2000):
            u = np.r_[0.0, rng.uniform(size=size), U[p + 1 : n + 1], 1.0]
            spans = find_span_array(n, p, u, U)
            fast = basis_funs_array(spans, u, p, U)
            slow = np.array([basis_funs(s, x, p, U) for s, x in zip(spans, u)])
            assert np.array_equal(fast, slow), (p, size)


def test_array_input_shortcut_matches_as_points():
    # interpolate_bspline accepts a finite float64 array without as_points; anything
    # else (lists, other dtypes, non-finite entries) goes through it
    Q = random_points(12, seed=3)
    ref = interpolate_bspline(Q.tolist())
    for same in (Q, np.asfortranarray(Q), np.c_[Q, Q][:, :2]):
        c = interpolate_bspline(same)
        assert np.array_equal(c.control_points, ref.control_points)
        assert np.array_equal(c.params, ref.params)
    ints = interpolate_bspline(np.arange(24).reshape(12, 2) ** 2)
    assert np.array_equal(ints.points, (np.arange(24).reshape(12, 2) ** 2).astype(float))
    assert interpolate_bspline(Q, degree=np.int64(3)).degree == 3
    for bad, where in ((np.nan, r"\(4, 1\)"), (np.inf, r"\(4, 1\)"), (-np.inf, r"\(4, 1\)")):
        B = Q.copy()
        B[4, 1] = bad
        with pytest.raises(ValueError, match=rf"points must be finite; points\[{where}\]"):
            interpolate_bspline(B)
        with pytest.raises(ValueError, match="points must be finite"):
            parameters(B)
    B = Q.copy()
    B[2, 0], B[5, 0] = np.inf, -np.inf
    with pytest.raises(ValueError, match=r"points must be finite; points\[\(2, 0\)\]"):
        interpolate_bspline(B)
    with pytest.raises(ValueError, match="points must have dimension"):
        interpolate_bspline(np.zeros((5, 0)))
    with pytest.raises(ValueError, match="points must have at least 2 rows"):
        parameters(np.zeros((1, 2)))


def test_plane_chord_lengths_equal_the_general_formula():
    # _parameters sums x^2 + y^2 directly for d = 2; a zero third coordinate takes
    # the einsum path and adds an exact 0
    Q = random_points(50, seed=4) * 10.0 ** np.random.default_rng(5).integers(-6, 6, (50, 1))
    Q3 = np.c_[Q, np.zeros(50)]
    for par in ("chord", "centripetal"):
        assert np.array_equal(parameters(Q, par), parameters(Q3, par))


# ------------------------------------------- the compiled collocation solve
def _native_or_skip():
    import os

    from lecture_splines import bspline

    if bspline._native is None:
        message = "lecture_splines._sorted_eval is not built (no C compiler at install time?)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return bspline


@pytest.mark.parametrize("p", [2, 3, 4, 5, 7])
@pytest.mark.parametrize("parameterization", ["uniform", "chord", "centripetal"])
@pytest.mark.parametrize("n", [8, 9, 40, 300])
def test_compiled_collocation_solve_equals_lapack(n, p, parameterization):
    """The one-pass C solve (no pivoting: the matrix is totally positive) gives the
    control points of LAPACK's pivoted gbsv to rounding (times the matrix's condition
    number), with a residual as small."""
    if n <= p:
        pytest.skip("needs n > p")
    bspline = _native_or_skip()
    rng = np.random.default_rng(n + 10 * p)
    t = np.sort(rng.uniform(0, 6 * np.pi, n))
    Q = np.c_[(1 + t) * np.cos(t), (1 + t) * np.sin(t), rng.normal(size=n)]
    u = bspline._parameters(Q, parameterization)
    U = bspline._averaged_knots(u, p)
    P = np.empty_like(Q)
    assert bspline._native.collocation_solve(u, U, Q, P, p) == 0
    ref = bspline._solve_collocation_lapack(u, U, p, Q)
    N = collocation_matrix(u, U, p, format="dense")
    scale = np.abs(ref).max()
    tol = 64 * np.finfo(float).eps * np.linalg.cond(N) * scale
    np.testing.assert_allclose(P, ref, rtol=0, atol=tol)
    residual = np.abs(N @ P - Q).max()
    assert residual <= max(4 * np.abs(N @ ref - Q).max(), 64 * np.finfo(float).eps * scale)
    c = interpolate_bspline(Q, p, parameterization)
    np.testing.assert_array_equal(c.control_points, P)
    at_params = de_boor(c.params, c.knots, c.control_points, p)
    np.testing.assert_allclose(at_params, Q, rtol=0, atol=1e-12 * np.abs(Q).max())


def test_collocation_without_the_compiled_solve(monkeypatch):
    """Without the build (or past its degree limit) gbsv solves: the same curve."""
    from lecture_splines import bspline

    Q = random_points(30, 2, seed=4)
    fast = interpolate_bspline(Q, 3)
    monkeypatch.setattr(bspline, "_native", None)
    slow = interpolate_bspline(Q, 3)
    np.testing.assert_allclose(fast.control_points, slow.control_points, rtol=0, atol=1e-12)
    monkeypatch.undo()
    monkeypatch.setattr(bspline, "_NATIVE_MAX_DEGREE", 2)
    np.testing.assert_array_equal(interpolate_bspline(Q, 3).control_points, slow.control_points)


def test_compiled_collocation_solve_gives_up_and_checks_sizes():
    """A row whose span leaves the band (a singular matrix) returns the failing row
    + 1 (the caller falls back to gbsv); inconsistent sizes raise, and no product of
    sizes can wrap around."""
    bspline = _native_or_skip()
    native = bspline._native
    U5 = np.array([0, 0, 0, 0.3, 0.6, 1, 1, 1])  # p = 2, five control points
    Q5 = np.arange(10.0).reshape(5, 2)
    # u_1..u_3 all in [0.6, 1): rows 1..4 only reach columns 2..4 (Schoenberg-Whitney fails)
    assert native.collocation_solve(np.array([0, 0.7, 0.8, 0.9, 1]), U5, Q5, np.empty_like(Q5), 2) == 2
    u = np.array([0.0, 0.5, 0.6, 1.0])
    U = np.array([0, 0, 0, 0.55, 1, 1, 1.0])
    Q = np.arange(8.0).reshape(4, 2)
    P = np.empty_like(Q)
    assert native.collocation_solve(u, U, Q, P, 2) == 0
    N = collocation_matrix(u, U, 2, format="dense")
    np.testing.assert_allclose(N @ P, Q, atol=1e-13)
    bad = [
        (u, U[:-1], Q, P, 2),  # knots: n + p + 2 needed
        (u, U, Q, np.empty((3, 2)), 2),  # out's size
        (u, U, Q[:3], P[:3], 2),  # points not a multiple of the rows
        (u, U, Q, P, 0),
    ]
    for args in bad[:4]:
        with pytest.raises(ValueError, match="inconsistent array sizes"):
            native.collocation_solve(*args)
    with pytest.raises(ValueError, match="inconsistent array sizes"):
        native.collocation_solve(u, U, Q, P, 2**62)
