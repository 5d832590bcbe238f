"""CubicSpline(x, y, bc): end conditions. References: scipy.interpolate.CubicSpline,
NaturalCubicSpline (bc="natural"), the exact SymPy solution of the full 4n system,
properties (interpolation, C2, the end conditions themselves) and bad input."""
import numpy as np
import pytest
import scipy.interpolate as si
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from lecture_splines import NaturalCubicSpline
from lecture_splines._piecewise_cubic import PiecewiseCubic
from lecture_splines.cubic_spline import BC, CubicSpline, _cyclic_solve
from lecture_splines.symbolic import end_conditions as ec
from lecture_splines.symbolic import natural as nat

SCIPY_BC = {"natural": "natural", "not-a-knot": "not-a-knot", "periodic": "periodic"}


def data(n, k=None, seed=0, periodic=False):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.2, 2.0, size=n + 1))
    y = rng.normal(size=(n + 1,) if k is None else (n + 1, k))
    if periodic:
        y[-1] = y[0]
    return x, y


def scipy_spline(x, y, bc, slopes=(0.0, 0.0)):
    if bc == "clamped":
        s0, sn = np.asarray(slopes, dtype=float)
        return si.CubicSpline(x, y, bc_type=((1, s0), (1, sn)))
    return si.CubicSpline(x, y, bc_type=SCIPY_BC[bc])


@st.composite
def spline_data(draw, bc, min_n=1, max_n=9):
    n = draw(st.integers(min_n, max_n))
    steps = draw(arrays(float, n, elements=st.floats(0.1, 3)))
    x = draw(st.floats(-5, 5)) + np.concatenate([[0.0], np.cumsum(steps)])
    y = draw(arrays(float, n + 1, elements=st.floats(-10, 10)))
    if bc == "periodic":
        y[-1] = y[0]
    return x, y


def close(a, b, scale=1.0, tol=1e-9):
    return np.allclose(a, b, rtol=tol, atol=tol * max(1.0, scale))


# ---------------------------------------------------------------- reference: scipy


@pytest.mark.parametrize("bc", BC)
@pytest.mark.parametrize("n", [1, 2, 3, 5, 12])
@pytest.mark.parametrize("k", [None, 3])
def test_equals_scipy_inside(bc, n, k):
    x, y = data(n, k, seed=n, periodic=bc == "periodic")
    slopes = np.array([[0.7] * (k or 1), [-1.2] * (k or 1)]).reshape((2,) + y.shape[1:])
    kw = {"slopes": slopes} if bc == "clamped" else {}
    ours = CubicSpline(x, y, bc, **kw)
    if bc == "clamped" and k:
        ref = si.CubicSpline(x, y, bc_type=((1, slopes[0]), (1, slopes[1])))
    else:
        ref = scipy_spline(x, y, bc, slopes.ravel()[[0, -1]])
    xq = np.linspace(x[0], x[-1], 97)
    for nu in range(4):
        if nu == 3 and bc == "periodic":
            # The third derivative jumps at b; scipy's periodic wrap takes x = b to a
            # (first piece), ours keeps b in the last piece, as every spline here does.
            xq = xq[:-1]
        assert close(ours(xq, nu), ref(xq, nu), np.abs(ref(xq, nu)).max(), 1e-11), nu
    # scipy's c holds d, c, b, a (descending powers); ours a, b, c, d.
    assert close(ours.coefficients, np.moveaxis(ref.c[::-1], 0, 1), np.abs(ref.c).max(), 1e-11)


@pytest.mark.parametrize("bc", ["clamped", "not-a-knot", "periodic"])
@pytest.mark.parametrize("n", [1, 2, 4, 9])
def test_outside_equals_scipy_default_extrapolation(bc, n):
    """clamped, not-a-knot: the end cubics continued (extrapolate=True); periodic:
    periodic continuation (scipy's default for bc_type='periodic')."""
    x, y = data(n, seed=10 + n, periodic=bc == "periodic")
    ours, ref = CubicSpline(x, y, bc), scipy_spline(x, y, bc)
    width = x[-1] - x[0]
    xq = np.concatenate([np.linspace(x[0] - 2.5 * width, x[0], 40), np.linspace(x[-1], x[-1] + 2.5 * width, 40)])
    for nu in range(4):
        if nu == 3 and bc == "periodic":
            xq = xq[(xq != x[0]) & (xq != x[-1])]  # the third derivative jumps at a, b
        r = ref(xq, nu)
        assert close(ours(xq, nu), r, np.abs(r).max(), 1e-10), nu


def test_natural_is_the_lecture_spline_bit_for_bit():
    """bc="natural" is NaturalCubicSpline, tangent lines outside included (not scipy's
    cubic continuation: checked to differ, so the comparison means something)."""
    x, y = data(7, 2, seed=3)
    ours, lecture = CubicSpline(x, y), NaturalCubicSpline(x, y)
    assert np.array_equal(ours.coefficients, lecture.coefficients)
    xq = np.linspace(x[0] - 3, x[-1] + 3, 301)
    for nu in range(4):
        assert np.array_equal(ours(xq, nu), lecture(xq, nu))
    assert not np.allclose(ours(xq), si.CubicSpline(x, y, bc_type="natural")(xq))
    assert np.all(ours(np.array([x[0] - 1, x[-1] + 1]), nu=2) == 0)


def test_clamped_default_slopes_are_zero_like_scipy():
    x, y = data(5, seed=4)
    ours, ref = CubicSpline(x, y, "clamped"), si.CubicSpline(x, y, bc_type="clamped")
    assert np.array_equal(ours.slopes, [0.0, 0.0])
    assert close(ours(x + 0.1, 1), ref(x + 0.1, 1), 10, 1e-12)


# ---------------------------------------------------------------- properties


def _piece(coef, s, nu):
    c = np.polynomial.polynomial.polyder(coef, nu) if nu else coef
    return np.polynomial.polynomial.polyval(s, c)


@pytest.mark.parametrize("bc", BC)
@given(st.data())
def test_interpolates_and_is_c2(bc, draw):
    x, y = draw.draw(spline_data(bc))
    s = CubicSpline(x, y, bc)
    scale = 1 + np.abs(s.coefficients).max() * (1 + (x[-1] - x[0]) ** 3)
    assert close(s(x), y, np.abs(y).max(), 1e-9)
    C, h = s.coefficients, np.diff(x)
    for j in range(1, len(h)):
        for nu in (0, 1, 2):
            assert close(_piece(C[j - 1], h[j - 1], nu), _piece(C[j], 0.0, nu), scale, 1e-9)


@given(spline_data("clamped"), arrays(float, 2, elements=st.floats(-10, 10)))
def test_clamped_slopes_hold(xy, slopes):
    x, y = xy
    s = CubicSpline(x, y, "clamped", slopes=slopes)
    assert close(s(x[[0, -1]], nu=1), slopes, 10, 1e-9)


@given(spline_data("not-a-knot", min_n=3))
def test_not_a_knot_third_derivative_continuous_at_x1_and_xn1(xy):
    x, y = xy
    d = CubicSpline(x, y, "not-a-knot").coefficients[:, 3]
    scale = np.abs(d).max()
    assert close(d[0], d[1], scale, 1e-8) and close(d[-2], d[-1], scale, 1e-8)


@given(spline_data("periodic"))
def test_periodic_values_and_derivatives_match_at_both_ends(xy):
    x, y = xy
    s = CubicSpline(x, y, "periodic")
    scale = 1 + np.abs(s.coefficients).max() * 30
    for nu in (0, 1, 2):
        assert close(s(x[0], nu), s(x[-1], nu), scale, 1e-9), nu
    width = x[-1] - x[0]
    xq = np.linspace(x[0], x[-1], 13)
    assert close(s(xq + 2 * width), s(xq), scale, 1e-9)


def test_third_derivative_generally_jumps_at_interior_knots():
    """C2 but not C3 (else the C2 test above could not fail for a wrong reason)."""
    x, y = data(6, seed=5)
    d = CubicSpline(x, y, "clamped", slopes=(1, 1)).coefficients[:, 3]
    assert not np.allclose(d[1:], d[:-1])


@pytest.mark.parametrize("bc, order", [("clamped", 4), ("not-a-knot", 4), ("periodic", 4), ("natural", 2)])
def test_convergence_order_against_f(bc, order):
    """max |S - f| on [a, b] falls like h^4, except natural (S'' = 0 at the ends, f''
    is not): h^2 near the ends."""
    f, df = (np.sin, np.cos) if bc == "periodic" else (np.exp, np.exp)
    b = 2 * np.pi if bc == "periodic" else 2.0
    errors = []
    for n in (16, 32, 64):
        x = np.linspace(0, b, n + 1)
        y = f(x)
        if bc == "periodic":
            y[-1] = y[0]
        kw = {"slopes": df(np.array([0.0, b]))} if bc == "clamped" else {}
        s = CubicSpline(x, y, bc, **kw)
        xq = np.linspace(0, b, 2001)
        errors.append(np.abs(s(xq) - f(xq)).max())
    rates = np.log2(np.array(errors[:-1]) / errors[1:])
    assert np.all(np.abs(rates - order) < 0.35), rates


# ---------------------------------------------------------------- the derivation


@pytest.mark.parametrize("bc", BC)
@pytest.mark.parametrize("xs, ys", [([0, 1, 3, 4], [1, -1, 2, 1]), ([0, 1, 2, 4, 5], [0, 2, -1, 1, 0]),
                                    ([0, 2], [1, 1]), ([0, 1, 3], [2, 0, 2])])
def test_numeric_equals_exact_full_system(bc, xs, ys):
    slopes = (sp.Rational(1, 2), -2)
    exact = ec.solve_cubic_spline(xs, ys, bc, slopes)
    kw = {"slopes": np.array(slopes, dtype=float)} if bc == "clamped" else {}
    s = CubicSpline(xs, ys, bc, **kw)
    assert np.allclose(s.coefficients, np.array(exact.coefficients, dtype=float), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("bc", BC)
@pytest.mark.parametrize("count", [3, 4])
def test_row_system_equals_full_system(bc, count):
    """The tridiagonal / cyclic system of boundary rows + interior rows solves to the
    same c as the full 4n system of conditions."""
    xs = [0, 1, 3, 4, 6][: count + 1]
    ys = [1, -1, 2, 0, 3][: count + 1]
    if bc == "periodic":
        ys[-1] = ys[0]
    A, r, unknowns = ec.cubic_spline_system(count, bc)
    numbers = {nat.symbol("h", k): xs[k + 1] - xs[k] for k in range(count)}
    numbers.update({nat.symbol("y", k): ys[k] for k in range(count + 1)})
    numbers.update({ec.s_0: 1, ec.s_n: -1})
    c = sp.Matrix(A.subs(numbers)).LUsolve(sp.Matrix(r.subs(numbers)))
    exact = ec.solve_cubic_spline(xs, ys, bc, (1, -1)).coefficients
    expected = list(exact[:, 2])  # c_0..c_{n-1}; c_n = S''(b)/2 from the last piece
    if bc != "periodic":
        expected.append(exact[count - 1, 2] + 3 * exact[count - 1, 3] * (xs[-1] - xs[-2]))
    assert list(c) == expected


def test_periodic_row_is_the_interior_row_wrapped():
    row = nat.tridiagonal_row()
    wrap = {nat.h_im1: nat.symbol("h", ec.n, -1), nat.h_i: nat.symbol("h", 0),
            nat.y_im1: nat.symbol("y", ec.n, -1), nat.y_i: nat.symbol("y", 0), nat.y_ip1: nat.symbol("y", 1)}
    p = ec.periodic_row()
    assert sp.simplify(p.rhs - row.rhs.subs(wrap, simultaneous=True)) == 0
    for k, general in zip((ec.cn1, ec.c0, ec.c1), (row.lower, row.diag, row.upper)):
        assert sp.simplify(p.coefficients[k] - general.subs(wrap, simultaneous=True)) == 0


def test_clamped_rows_keep_the_matrix_symmetric():
    first, last = ec.boundary_rows("clamped")
    h0, hl = nat.symbol("h", 0), nat.symbol("h", ec.n, -1)
    assert first.coefficients == {ec.c0: 2 * h0, ec.c1: h0}  # row 1 has h_0 on c_0
    assert last.coefficients == {ec.cn1: hl, ec.cn: 2 * hl}
    natural_first, _ = ec.boundary_rows("natural")
    assert natural_first.coefficients == {ec.c0: 1, ec.c1: 0} and natural_first.rhs == 0


def test_not_a_knot_row_is_raw_condition_plus_interior_row():
    """The two-term first row holds wherever d_0 = d_1 and interior row 1 hold."""
    raw, _ = ec.not_a_knot_raw_rows()
    first, _ = ec.boundary_rows("not-a-knot")
    assert raw.coefficients == {ec.c0: nat.symbol("h", 1), ec.c1: -nat.symbol("h", 0) - nat.symbol("h", 1),
                                ec.c2: nat.symbol("h", 0)}
    exact = ec.solve_cubic_spline([0, 1, 3, 4, 7], [1, -1, 2, 0, 3], "not-a-knot").coefficients
    values = {nat.symbol("h", 0): 1, nat.symbol("h", 1): 2, **{nat.symbol("y", k): v for k, v in enumerate([1, -1, 2])},
              ec.c0: exact[0, 2], ec.c1: exact[1, 2], ec.c2: exact[2, 2]}
    for row in (raw, first):
        e = row.equation()
        assert sp.simplify((e.lhs - e.rhs).subs(values)) == 0


def test_polynomial_continuation_is_taylor_at_b():
    a, b, c, d, h = (nat.symbol(base, ec.n, -1) for base in "abcdh")
    t = sp.Symbol("t")
    shifted = sum(e * t**k for k, e in enumerate(ec.polynomial_continuation()))
    assert sp.expand(shifted - (a + b * (t + h) + c * (t + h) ** 2 + d * (t + h) ** 3)) == 0


def test_end_conditions_named():
    assert list(ec.end_conditions("clamped")) == ["S'(a) = s_0", "S'(b) = s_n"]
    assert list(ec.end_conditions("not-a-knot", 4)) == ["S_0'''(x_1) = S_1'''(x_1)", "S_2'''(x_3) = S_3'''(x_3)"]
    with pytest.raises(ValueError, match="bc must be one of"):
        ec.end_conditions("free")
    with pytest.raises(ValueError, match="no first and last rows"):
        ec.boundary_rows("periodic")


@pytest.mark.parametrize("m", [3, 4, 9])
def test_cyclic_solver_equals_dense(m):
    rng = np.random.default_rng(m)
    off = rng.uniform(0.5, 2, size=m - 1)
    corner = rng.uniform(0.5, 2)
    diag = 2 * (np.concatenate([[corner], off]) + np.concatenate([off, [corner]]))
    A = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    A[0, -1] = A[-1, 0] = corner
    rhs = rng.normal(size=(m, 2))
    assert np.allclose(_cyclic_solve(diag, off, corner, rhs), np.linalg.solve(A, rhs), rtol=1e-12, atol=1e-12)
    assert np.allclose(_cyclic_solve(diag, off, corner, rhs[:, 0]), np.linalg.solve(A, rhs[:, 0]), rtol=1e-12)


# ---------------------------------------------------------------- attributes, bad input


def test_attributes_and_repr():
    s = CubicSpline([0, 1, 2], [[0, 1], [1, 0], [0, 1]], "clamped", slopes=[[1, 0], [0, 1]])
    assert repr(s) == "CubicSpline(n=2, k=2, bc='clamped', [a, b] = [0, 2])"
    assert s.bc == "clamped" and s.slopes.shape == (2, 2)
    # A clamped spline is not a natural one; both share the PiecewiseCubic machinery.
    assert not isinstance(s, NaturalCubicSpline)
    assert isinstance(s, PiecewiseCubic) and isinstance(NaturalCubicSpline([0, 1], [0, 1]), PiecewiseCubic)
    with pytest.raises(ValueError, match="read-only"):
        s.slopes[0, 0] = 1.0
    assert CubicSpline([0, 1], [0, 1], "periodic" if False else "natural").slopes is None
    assert s(np.zeros((2, 3))).shape == (2, 3, 2)


@pytest.mark.parametrize("bc", ["free", "Natural", None, 2, "not_a_knot"])
def test_unknown_bc(bc):
    with pytest.raises(ValueError, match="bc must be one of 'natural', 'clamped', 'not-a-knot', 'periodic'"):
        CubicSpline([0, 1, 2], [0, 1, 0], bc)


@pytest.mark.parametrize("bc", ["natural", "not-a-knot", "periodic"])
def test_slopes_only_with_clamped(bc):
    with pytest.raises(ValueError, match=f"slopes is only used with bc='clamped', got bc='{bc}'"):
        CubicSpline([0, 1, 2], [0, 1, 0], bc, slopes=(0, 0))


@pytest.mark.parametrize(
    "slopes, y, message",
    [((1, 2, 3), [0, 1, 0], r"slopes must have shape \(2,\) .* got \(3,\)"),
     ((1, 2), [[0, 0], [1, 1], [0, 0]], r"slopes must have shape \(2, 2\) .* got \(2,\)"),
     ((1, np.nan), [0, 1, 0], r"slopes must be finite; slopes\[1\] = nan")],
)
def test_bad_slopes(slopes, y, message):
    with pytest.raises(ValueError, match=message):
        CubicSpline([0, 1, 2], y, "clamped", slopes=slopes)


def test_non_numeric_slopes():
    with pytest.raises(TypeError, match="slopes must be an array of real numbers"):
        CubicSpline([0, 1, 2], [0, 1, 0], "clamped", slopes=("a", "b"))


def test_periodic_needs_equal_end_values():
    with pytest.raises(ValueError, match=r"y must satisfy y\[0\] == y\[-1\] for bc='periodic'; y\[0\] = 0\.0, y\[-1\] = 1\.0"):
        CubicSpline([0, 1, 2], [0, 2, 1], "periodic")
    with pytest.raises(ValueError, match=r"y\[0\] = \[0\.0, 1\.0\], y\[-1\] = \[0\.0, 2\.0\]"):
        CubicSpline([0, 1, 2], [[0, 1], [1, 1], [0, 2]], "periodic")


@pytest.mark.parametrize("bc", BC)
@pytest.mark.parametrize(
    "x, y, message",
    [([0, 1, 1], [0, 1, 0], r"x must be strictly increasing; x\[2\] = 1\.0 follows x\[1\] = 1\.0"),
     ([0], [0], "x must have at least 2 nodes"),
     ([0, 1, 2], [0, 1], r"y must have len\(x\) = 3 rows"),
     ([0, np.nan, 2], [0, 1, 0], r"x must be finite; x\[1\] = nan"),
     ([0, 1, 2], [0, np.inf, 0], r"y must be finite; y\[1\] = inf")],
)
def test_bad_data_same_errors_as_natural(bc, x, y, message):
    with pytest.raises(ValueError, match=message):
        CubicSpline(x, y, bc)


@pytest.mark.parametrize("bc", BC)
def test_bad_query_points(bc):
    s = CubicSpline([0, 1, 2], [0, 1, 0], bc)
    with pytest.raises(ValueError, match=r"xq must be finite; xq\[1\] = nan"):
        s([0.5, np.nan])
    with pytest.raises(TypeError, match="xq must be an array of real numbers"):
        s("a")
    with pytest.raises(ValueError, match="nu must be between 0 and 3"):
        s(0.5, nu=4)


@pytest.mark.parametrize("bc", BC)
def test_no_end_condition_is_a_natural_spline(bc):
    kw = {"slopes": (1.0, -1.0)} if bc == "clamped" else {}
    s = CubicSpline([0, 1, 3, 4], [1, -1, 2, 1], bc, **kw)
    assert not isinstance(s, NaturalCubicSpline)
    assert isinstance(s, PiecewiseCubic)
    assert type(s).__mro__[1] is PiecewiseCubic


def test_symbolic_shared_helpers_reject_bad_input():
    # end_conditions uses symbolic._common (exact, check_pieces) as natural does.
    with pytest.raises(ValueError, match="n must be >= 1"):
        ec.cubic_spline_system(0, "clamped")
    with pytest.raises(TypeError, match="n must be an integer"):
        ec.cubic_spline_system(2.0, "clamped")
    with pytest.raises(ValueError, match=r"slopes\[1\] must be a finite real number"):
        ec.solve_cubic_spline([0, 1, 2], [0, 1, 0], "clamped", (0.0, float("nan")))
    exact = ec.solve_cubic_spline([0, 0.5, 1], [0, 0.1, 0], "clamped", (0.1, 0)).coefficients
    assert all(isinstance(v, sp.Rational) for v in exact)  # 0.1 read as 1/10


# --- exact at the nodes (issue 23) ---------------------------------------------------
# An interpolating spline returns y_i at x_i exactly, b included, whatever the nodes'
# spacing (nodes 1e-15 or one ulp apart make the last piece's sum at b cancel).

def spline_of(bc, x, y, **kwargs):
    return NaturalCubicSpline(x, y) if bc == "lecture" else CubicSpline(x, y, bc=bc, **kwargs)


ALL_BC = ["lecture", *BC]


@pytest.mark.parametrize("bc", ALL_BC)
@pytest.mark.parametrize("x", [
    [0.0, 1.0, 1.0 + 1e-15, 2.0],  # natural: S(b) was 2.875 (scipy 3.0625)
    [0.0, 1.0, np.nextafter(1.0, 2.0), 2.0],  # clamped: S(b) was 2.5 (scipy 3)
    [0.0, 1.0, 1.0 + 1e-15, 2.0, 3.0],  # natural: S(b) was 4.03125 (scipy too)
    [0.0, 1.0, 2.0, np.nextafter(2.0, 3.0)],
], ids=["1e-15", "1-ulp", "1e-15-inside", "1-ulp-at-b"])
def test_exact_at_nodes_apart_by_almost_nothing(bc, x):
    x = np.array(x)
    y = np.arange(x.size, dtype=float)
    if bc == "periodic":
        y[-1] = y[0]
    s = spline_of(bc, x, y)
    assert np.array_equal(s(x), y)
    assert np.array_equal(s(x[::-1]), y[::-1])  # (unsorted points: the other search)


@pytest.mark.parametrize("bc", ALL_BC)
def test_value_at_b_is_y_n_and_derivatives_come_from_the_last_piece(bc):
    """S(b) = y_n exactly (it was y_n - 2.2e-16 for 140 of 200 random data); the
    derivatives at b are the last piece's (left-sided, as scipy), and just beyond b
    the continuation starts at y_n."""
    rng = np.random.default_rng(23)
    for _ in range(50):
        x = np.sort(rng.uniform(0, 10, 20))
        y = rng.normal(size=20)
        if bc == "periodic":
            y[-1] = y[0]
        s = spline_of(bc, x, y)
        assert s(x[-1]) == y[-1]
        ref = si.CubicSpline(x, y, bc_type=SCIPY_BC.get(bc, "natural") if bc != "clamped"
                             else ((1, 0.0), (1, 0.0)))
        # (scipy's periodic spline takes the third derivative at b from the first piece)
        for nu in (1, 2) if bc == "periodic" else (1, 2, 3):
            np.testing.assert_allclose(s(x[-1], nu), ref(x[-1], nu), rtol=1e-9, atol=1e-9)
        if bc != "periodic":
            beyond = np.nextafter(x[-1], np.inf)
            assert abs(s(beyond) - y[-1]) <= 4 * abs(s(x[-1], 1)) * (beyond - x[-1]) + 1e-300


@pytest.mark.parametrize("bc", ALL_BC)
@given(data=st.data())
def test_property_exact_at_every_node_in_any_units(bc, data):
    """S(x_i) = y_i bit for bit, for data at any scale and position (the fast path
    for moderate data and the normalized one for extreme data alike)."""
    x, y = data.draw(spline_data("periodic" if bc == "periodic" else "natural", min_n=1))
    kx, ky = data.draw(st.integers(-300, 300)), data.draw(st.integers(-300, 300))
    shift = data.draw(st.sampled_from([0.0, 1.0, -1e3]))
    x = (x + shift) * 10.0**kx
    # (no values 1e300 times smaller than others: those may be impossible to keep, and
    # are refused; see test_values_too_small_to_keep_are_refused)
    y = np.where(np.abs(y) < 1e-6, 0.0, y) * 10.0**ky
    if bc == "periodic":
        y[-1] = y[0]
    assume_ok = np.all(np.diff(x) > 0)
    if not assume_ok:
        return
    with np.errstate(over="ignore"):
        kwargs = {"slopes": np.array([0.5, -1.0]) * 10.0**ky / 10.0**kx} if bc == "clamped" else {}
    if bc == "clamped" and not np.isfinite(kwargs["slopes"]).all():
        return
    s = spline_of(bc, x, y, **kwargs)
    assert np.array_equal(s(x), y)


@pytest.mark.parametrize("bc", ["natural", "clamped", "not-a-knot"])
def test_exact_at_nodes_with_values_of_every_size(bc):
    """y spanning 1e300 to 1e-310: the values are normalized by 2^997 for the solve,
    where 1e-300 underflows to 0; S(x_1) was 0."""
    x = np.arange(4.0)
    y = np.array([1e300, 1e-300, -3e-310, 2.0])
    assert np.array_equal(CubicSpline(x, y, bc=bc)(x), y)


@pytest.mark.parametrize("slope", [1e100, 1e200, 1e300, 1e305])
def test_huge_clamped_slopes_exact_at_nodes(slope):
    """Clamped slopes +-1e100 gave S(b) = 7.5e291 instead of y_n = -0.28."""
    x = np.linspace(0, 3, 4)
    y = np.array([0.1, 0.5, -1.0, -0.28])
    s = CubicSpline(x, y, bc="clamped", slopes=(slope, -slope))
    assert np.array_equal(s(x), y)
    np.testing.assert_allclose(s(x[[0, -1]], 1), [slope, -slope], rtol=1e-12)


def test_clamped_slopes_too_large_to_keep_the_values_are_refused():
    """Slopes 1e308 on [0, 3] would put y below the smallest normal number in the
    spline's units: a clear error naming slopes, not a curve that misses y."""
    x = np.linspace(0, 3, 4)
    y = np.array([0.1, 0.5, -1.0, -0.28])
    with pytest.raises(ValueError, match=r"^slopes: \[1e\+308, -1e\+308\] are too large"):
        CubicSpline(x, y, bc="clamped", slopes=(1e308, -1e308))


def test_values_too_small_to_keep_are_refused():
    """Nodes 1e-96 apart with values 1e20 keep the spline in normalized units, where
    a value 1e323 times smaller than max |y| cannot be held: a clear error naming the
    value and the closest nodes, not a spline that misses it."""
    x = np.array([0.0, 1e-96, 2e-96, 3e-96])
    y = np.array([4.94e-304, 1e20, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^y: the value y\[0\] = 4\.94e-304 is too small .* x\[0\] = 0\.0 and x\[1\] = 1e-96"):
        CubicSpline(x, y)
