"""CatmullRom(alpha=...): centripetal / chordal knots. References: the SymPy
derivation, `splines.CatmullRom(alpha=...)`, Barry-Goldman's pyramid (written out
here), the uniform curve for alpha = 0, and Yuksel et al.'s no-loop result."""
import numpy as np
import pytest
import splines
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from lecture_splines import CatmullRom
from lecture_splines.symbolic import catmull_rom as sym

P5 = np.array([[0, 0], [1, 2], [3, 3], [4, 1], [6, 2]], dtype=float)
ENDS = ["lecture", "closed", "reflected"]
#: Two close points between far ones: the uniform curve loops, centripetal does not.
LOOP = np.array([[0, 0], [0, 4], [0.3, 4.3], [4, 4.6], [4, 0]], dtype=float)

coords = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
taus = st.floats(-2, 3, allow_nan=False, allow_infinity=False)
alphas = st.sampled_from([0.5, 1.0]) | st.floats(0.05, 2.0)


@st.composite
def point_sets(draw, min_count=2, max_count=8, closed=False):
    """Points whose consecutive distances (cyclic if closed) are not tiny."""
    count = draw(st.integers(min_count, max_count))
    dim = draw(st.integers(1, 3))
    P = draw(arrays(float, (count, dim), elements=coords))
    ends = np.concatenate([P, P[:1]]) if closed else P
    assume(np.linalg.norm(np.diff(ends, axis=0), axis=1).min() > 1e-2)
    return P


def close(a, b, scale=1.0, tol=1e-9):
    return np.allclose(a, b, rtol=tol, atol=tol * max(1.0, scale))


def expected_knots(P, alpha, closed):
    ends = np.concatenate([P, P[:1]]) if closed else P
    steps = [np.sqrt(sum((q - p) ** 2 for p, q in zip(a, b))) ** alpha for a, b in zip(ends, ends[1:])]
    return np.concatenate([[0.0], np.cumsum(steps)])


def expected_tangents(P, tau, ends, alpha):
    """2 tau (D_i v_{i-1} + D_{i-1} v_i) / (D_{i-1} + D_i), typed from Yuksel et al."""
    n = len(P) - 1
    knots = expected_knots(P, alpha, ends == "closed")
    D = np.diff(knots)
    T = np.empty_like(P)
    for i in range(n + 1):
        if ends == "closed":
            prev, nxt = P[(i - 1) % (n + 1)], P[(i + 1) % (n + 1)]
            d0, d1 = D[(i - 1) % (n + 1)], D[i]
        elif 0 < i < n:
            prev, nxt, d0, d1 = P[i - 1], P[i + 1], D[i - 1], D[i]
        else:
            chord = (P[1] - P[0]) / D[0] if i == 0 else (P[n] - P[n - 1]) / D[n - 1]
            T[i] = (2 * tau if ends == "reflected" else tau) * chord
            continue
        v0, v1 = (P[i] - prev) / d0, (nxt - P[i]) / d1
        T[i] = 2 * tau * (d1 * v0 + d0 * v1) / (d0 + d1)
    return T


def barry_goldman(P4, t4, t):
    """Barry & Goldman's pyramid: two linear Lagrange levels, then a linear blend."""
    p0, p1, p2, p3 = P4
    t0, t1, t2, t3 = t4
    lerp = lambda a, b, ta, tb: ((tb - t)[:, None] * a + (t - ta)[:, None] * b) / (tb - ta)  # noqa: E731
    A1, A2, A3 = lerp(p0, p1, t0, t1), lerp(p1, p2, t1, t2), lerp(p2, p3, t2, t3)
    B1, B2 = lerp(A1, A2, t0, t2), lerp(A2, A3, t1, t3)
    return lerp(B1, B2, t1, t2)


def crossings(xy):
    """Proper crossings between non-adjacent edges of a 2-D polyline."""
    a, d = xy[:-1], np.diff(xy, axis=0)
    cross = lambda u, v: u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]  # noqa: E731
    r = a[None] - a[:, None]
    den = cross(d[:, None], d[None])
    with np.errstate(divide="ignore", invalid="ignore"):
        s, w = cross(r, d[None]) / den, cross(r, d[:, None]) / den
    i, j = np.triu_indices(len(a), k=2)
    return int(((den[i, j] != 0) & (s[i, j] > 0) & (s[i, j] < 1) & (w[i, j] > 0) & (w[i, j] < 1)).sum())


def _splines_eval(s, t, nu=0):
    return np.array([s.evaluate(float(x), nu) for x in t])


# ---------------------------------------------------------------- alpha = 0 is today's curve


@pytest.mark.parametrize("alpha", [None, 0, 0.0])
@pytest.mark.parametrize("ends", ENDS)
def test_alpha_zero_is_the_uniform_curve_bit_for_bit(alpha, ends):
    rng = np.random.default_rng(3)
    P = rng.normal(size=(6, 3))
    ref, cr = CatmullRom(P, 0.3, ends), CatmullRom(P, 0.3, ends, alpha=alpha)
    for name in ("coefficients", "tangents", "basis_matrix", "grid"):
        assert np.array_equal(getattr(cr, name), getattr(ref, name))
    t = rng.uniform(*ref.domain, size=50)
    for nu in range(4):
        assert np.array_equal(cr(t, nu), ref(t, nu))
    assert np.array_equal(cr.evaluate_by_basis(t), ref.evaluate_by_basis(t))
    assert cr.alpha == 0.0 and repr(cr) == repr(ref)
    assert np.array_equal(cr.grid, np.arange(cr.n_segments + 1.0))


def test_alpha_zero_allows_repeated_points():
    cr = CatmullRom([[0, 0], [0, 0], [1, 1]], alpha=0)
    assert np.allclose(cr([0, 1, 2]), [[0, 0], [0, 0], [1, 1]])


# ---------------------------------------------------------------- properties


@given(point_sets(), taus, st.sampled_from(["lecture", "reflected"]), alphas)
def test_passes_through_every_point_at_its_knot(P, tau, ends, alpha):
    cr = CatmullRom(P, tau, ends, alpha=alpha)
    assert close(cr.grid, expected_knots(P, alpha, False), cr.grid[-1])
    assert cr.domain == (0.0, cr.grid[-1])
    assert close(cr(cr.grid), P, np.abs(P).max())


@given(point_sets(min_count=3, closed=True), taus, alphas)
def test_closed_curve_passes_through_points_and_closes(P, tau, alpha):
    cr = CatmullRom(P, tau, "closed", alpha=alpha)
    assert len(cr.grid) == len(P) + 1  # n + 1 segments
    assert close(cr.grid, expected_knots(P, alpha, True), cr.grid[-1])
    assert close(cr(cr.grid), np.concatenate([P, P[:1]]), np.abs(P).max())
    scale = np.abs(P).max() * (1 + abs(tau)) / np.diff(cr.grid).min()
    assert close(cr(0.0, 1), cr(cr.grid[-1], 1), scale)


@given(point_sets(), taus, st.sampled_from(ENDS), alphas)
def test_tangent_rule(P, tau, ends, alpha):
    if ends == "closed":
        assume(np.linalg.norm(P[0] - P[-1]) > 1e-2)
    cr = CatmullRom(P, tau, ends, alpha=alpha)
    T = expected_tangents(P, tau, ends, alpha)
    scale = np.abs(T).max() + 1
    assert close(cr.tangents, T, scale)
    assert close(cr(cr.grid[: len(P)], nu=1), T, scale)


@given(point_sets(min_count=3), taus, st.sampled_from(["lecture", "reflected"]), alphas)
def test_c1_in_t_at_joints(P, tau, ends, alpha):
    """Left (segment j-1 at u=1, d/dt = d/du / Delta_{j-1}) and right limits agree."""
    cr = CatmullRom(P, tau, ends, alpha=alpha)
    C, D = cr.coefficients, np.diff(cr.grid)
    scale = (np.abs(cr.tangents).max() + 1) * (1 + abs(tau))
    for j in range(1, cr.n_segments):
        for nu in (0, 1):
            left = np.polynomial.polynomial.polyval(1.0, np.polynomial.polynomial.polyder(C[j - 1], nu)) / D[j - 1] ** nu
            assert close(left, cr(cr.grid[j], nu), scale)


def test_second_derivative_jumps():
    cr = CatmullRom(P5, alpha=0.5)
    h = 1e-7
    assert not np.allclose(cr(cr.grid[2] - h, 2), cr(cr.grid[2], 2), atol=1e-3)


@given(point_sets(min_count=2, max_count=6), taus, st.sampled_from(ENDS), alphas, st.data())
def test_numeric_equals_symbolic(P, tau, ends, alpha, data):
    """The SymPy non-uniform segment with its intervals, at random u, equals the class."""
    if ends == "closed":
        assume(np.linalg.norm(P[0] - P[-1]) > 1e-2)
    cr = CatmullRom(P, tau, ends, alpha=alpha)
    j = data.draw(st.integers(0, cr.n_segments - 1), label="segment")
    u = data.draw(st.floats(0, 1), label="u")
    n = len(P) - 1
    D = np.diff(expected_knots(P, alpha, ends == "closed"))
    if ends == "closed":
        window = [P[(j + k) % (n + 1)] for k in (-1, 0, 1, 2)]
        d = [D[(j + k) % (n + 1)] for k in (-1, 0, 1)]
    else:
        first = P[0] if ends == "lecture" else 2 * P[0] - P[1]
        last = P[n] if ends == "lecture" else 2 * P[n] - P[n - 1]
        window = [first, *P, last][j : j + 4]
        d = [D[0], *D, D[-1]][j : j + 3]
    curve = sym.segment().subs(sym.nonuniform_coefficients())
    curve = curve.subs({sym.u: u, sym.tau: tau, **dict(zip(sym.deltas, d))})
    expected = [float(curve.subs(dict(zip(sym.points, (w[k] for w in window))))) for k in range(P.shape[1])]
    t = cr.grid[j] + u * D[j]
    assert close(cr(min(t, cr.grid[-1])), expected, np.abs(P).max() * (1 + abs(tau)) * 10)


@given(point_sets(min_count=4, max_count=7), alphas, st.data())
def test_tau_half_is_barry_goldman(P, alpha, data):
    """Independent reference: the pyramid on the interior segments (tau = 1/2)."""
    cr = CatmullRom(P, 0.5, alpha=alpha)
    j = data.draw(st.integers(1, cr.n_segments - 2), label="segment")
    t = cr.grid[j] + np.linspace(0, 1, 9) * (cr.grid[j + 1] - cr.grid[j])
    expected = barry_goldman(P[j - 1 : j + 3], cr.grid[j - 1 : j + 3], t)
    assert close(cr(np.clip(t, 0, cr.grid[-1])), expected, np.abs(P).max() * 100)


@given(point_sets(), taus, st.sampled_from(ENDS), alphas, st.lists(st.floats(0, 1), min_size=1, max_size=20))
def test_basis_form_equals_fast_path(P, tau, ends, alpha, fractions):
    if ends == "closed":
        assume(np.linalg.norm(P[0] - P[-1]) > 1e-2)
    cr = CatmullRom(P, tau, ends, alpha=alpha)
    t = np.array(fractions) * cr.grid[-1]
    assert close(cr.evaluate_by_basis(t), cr(t), np.abs(P).max() * (1 + abs(tau)) * 10)


@given(st.integers(2, 7), st.integers(1, 3), st.data())
def test_chordal_reflected_reproduces_lines_at_unit_speed(count, dim, data):
    """Collinear points at uneven spacing: chordal knots are arc length, so with
    reflected ends the curve is the line itself, traced at unit speed."""
    a = data.draw(arrays(float, dim, elements=coords))
    direction = data.draw(arrays(float, dim, elements=coords))
    assume(np.linalg.norm(direction) > 1e-2)
    direction = direction / np.linalg.norm(direction)
    steps = data.draw(arrays(float, count - 1, elements=st.floats(0.1, 5)))
    s = np.concatenate([[0.0], np.cumsum(steps)])
    cr = CatmullRom(a + s[:, None] * direction, 0.5, "reflected", alpha=1)
    t = np.linspace(0, cr.grid[-1], 31)
    assert close(cr(t), a + t[:, None] * direction, 100)
    assert close(cr(t, 1), np.broadcast_to(direction, (t.size, dim)), 100)


def test_derivatives_are_with_respect_to_t():
    cr, h = CatmullRom(P5, 0.7, alpha=0.5), 1e-6
    t = cr.grid[:-1] + 0.37 * np.diff(cr.grid)
    assert np.allclose(cr(t, 1), (cr(t + h) - cr(t - h)) / (2 * h), atol=1e-7)
    assert np.allclose(cr(t, 2), (cr(t + h, 1) - cr(t - h, 1)) / (2 * h), atol=1e-6)
    assert np.allclose(cr(t, 3), (cr(t + h, 2) - cr(t - h, 2)) / (2 * h), atol=1e-5)


# ---------------------------------------------------------------- the derivation


def test_nonuniform_matrix_reduces_to_lecture_matrix():
    M = sym.nonuniform_matrix().subs({d: 1 for d in sym.deltas})
    assert sp.simplify(M - sym.catmull_rom_matrix()) == sp.zeros(4, 4)
    assert sym.nonuniform_matrix().free_symbols == {sym.tau, *sym.deltas}


def test_derived_tangent_is_the_published_formula():
    """splines' `_calculate_tangent` (and Yuksel et al.): (D+ v- + D- v+) / (D- + D+)."""
    (qm, q0, qp), (dm, dp) = sym.tangent_points, sym.tangent_deltas
    published = (dp * (q0 - qm) / dm + dm * (qp - q0) / dp) / (dm + dp)
    assert sp.simplify(sym.nonuniform_tangent() - 2 * sym.tau * published) == 0
    uniform = sym.nonuniform_tangent().subs({dm: 1, dp: 1})
    assert sp.expand(uniform - sym.tau * (qp - qm)) == 0


def test_derivation_conditions_hold():
    coeffs = sym.nonuniform_coefficients()
    for name, eq in sym.nonuniform_conditions().items():
        assert sp.simplify(eq.lhs.subs(coeffs) - eq.rhs) == 0, name
    assert len(sym.nonuniform_tangent_conditions()) == 3


@pytest.mark.parametrize("tau", [0.2, 0.5, 1.3])
def test_basis_matrix_is_the_derived_matrix_per_segment(tau):
    cr = CatmullRom(P5, tau, alpha=0.5)
    D = np.diff(cr.grid)
    d = [D[0], *D, D[-1]]
    assert cr.basis_matrix.shape == (4, 4, 4)
    for j in range(4):
        derived = sym.nonuniform_matrix().subs({sym.tau: tau, **dict(zip(sym.deltas, d[j : j + 3]))})
        assert np.allclose(cr.basis_matrix[j], np.array(derived, dtype=float), rtol=1e-13, atol=1e-14)


# ---------------------------------------------------------------- reference: splines


@pytest.mark.parametrize("alpha", [0.5, 1.0, 0.25])
@pytest.mark.parametrize("nu", [0, 1, 2])
def test_interior_segments_equal_splines(alpha, nu):
    """splines' default ends are "natural"; the interior segments must agree."""
    rng = np.random.default_rng(20240502)
    P = rng.normal(size=(8, 2))
    ours, ref = CatmullRom(P, 0.5, alpha=alpha), splines.CatmullRom(P, alpha=alpha)
    assert np.allclose(ours.grid, ref.grid, rtol=1e-14)
    t = rng.uniform(ref.grid[1], ref.grid[-2], size=60)
    assert np.allclose(ours(t, nu), _splines_eval(ref, t, nu), rtol=1e-11, atol=1e-11)
    t_end = np.array([0.5 * ref.grid[1], 0.5 * (ref.grid[-2] + ref.grid[-1])])
    assert not np.allclose(ours(t_end, nu), _splines_eval(ref, t_end, nu))


@pytest.mark.parametrize("alpha", [0.5, 1.0])
@pytest.mark.parametrize("ends", ["lecture", "reflected"])
def test_whole_curve_equals_splines_with_our_end_tangents(alpha, ends):
    rng = np.random.default_rng(8)
    P = rng.normal(size=(6, 3))
    ours = CatmullRom(P, 0.5, ends, alpha=alpha)
    ref = splines.CatmullRom(P, alpha=alpha, endconditions=(tuple(ours.tangents[0]), tuple(ours.tangents[-1])))
    t = np.concatenate([rng.uniform(0, ref.grid[-1], size=60), [0.0, ref.grid[-1]]])
    for nu in (0, 1, 2):
        assert np.allclose(ours(t, nu), _splines_eval(ref, t, nu), rtol=1e-11, atol=1e-11)


@pytest.mark.parametrize("count", [2, 3, 6])
@pytest.mark.parametrize("alpha", [0.5, 1.0])
def test_closed_curve_equals_splines_closed(count, alpha):
    rng = np.random.default_rng(count)
    P = rng.normal(size=(count, 2))
    ours = CatmullRom(P, 0.5, "closed", alpha=alpha)
    ref = splines.CatmullRom(P, alpha=alpha, endconditions="closed")
    assert np.allclose(ours.grid, ref.grid, rtol=1e-14)
    t = np.concatenate([rng.uniform(0, ref.grid[-1], size=40), [0.0, ref.grid[-1]]])
    for nu in (0, 1):
        assert np.allclose(ours(t, nu), _splines_eval(ref, t, nu), rtol=1e-11, atol=1e-11)


# ---------------------------------------------------------------- cusps and loops (Yuksel et al.)


def test_uniform_loops_centripetal_and_chordal_do_not():
    counts = {}
    for alpha in (None, 0.5, 1.0):
        cr = CatmullRom(LOOP, alpha=alpha)
        counts[alpha] = crossings(cr(np.linspace(*cr.domain, 2001)))
    assert counts == {None: 1, 0.5: 0, 1.0: 0}


def test_centripetal_segments_never_self_intersect():
    """Yuksel, Schaefer & Keyser (2011): no loop inside a centripetal segment, on 400
    random four-point windows where the uniform segment loops in 34 of them."""
    rng = np.random.default_rng(2011)
    loops = {0: 0, 0.5: 0}
    for _ in range(400):
        P = rng.uniform(-1, 1, size=(4, 2))
        P[2] = P[1] + rng.uniform(0.02, 0.3) * rng.normal(size=2)  # a short middle chord
        for alpha in loops:
            cr = CatmullRom(P, alpha=alpha)
            t = np.linspace(cr.grid[1], cr.grid[2], 400)
            loops[alpha] += crossings(cr(t)) > 0
    assert loops[0.5] == 0
    assert loops[0] > 20  # the test would be vacuous if uniform never looped here


@given(st.integers(2, 6), taus, alphas, st.integers(0, 2**32 - 1))
def test_a_segment_depends_only_on_its_four_points(windows, tau, alpha, seed):
    """Locality, which 06's loop census uses: strung into one curve, four-point windows
    give each window's middle segment as the curve's segment 4k + 1 (same points, same
    knot intervals, a shifted parameter)."""
    rng = np.random.default_rng(seed)
    W = rng.uniform(-1, 1, size=(windows, 4, 2))
    W[:, 2] = W[:, 1] + rng.uniform(0.02, 0.3, size=(windows, 1)) * rng.normal(size=(windows, 2))
    chain = CatmullRom(W.reshape(-1, 2), tau, alpha=alpha)
    s = np.linspace(0, 1, 17)
    for k, Q in enumerate(W):
        alone = CatmullRom(Q, tau, alpha=alpha)
        a, b = chain.grid[4 * k + 1: 4 * k + 3]
        assert np.isclose(b - a, alone.grid[2] - alone.grid[1], rtol=1e-12)
        t = alone.grid[1] + (alone.grid[2] - alone.grid[1]) * s
        for nu in (0, 1):
            assert np.allclose(chain(a + (b - a) * s, nu), alone(t, nu), rtol=1e-9, atol=1e-9)


# ---------------------------------------------------------------- attributes, repr, bad input


def test_attributes_and_repr():
    cr = CatmullRom([[0, 0], [3, 4], [3, 5]], alpha=1)
    assert cr.alpha == 1.0 and isinstance(cr.alpha, float)
    assert np.array_equal(cr.grid, [0, 5, 6])
    assert cr.domain == (0.0, 6.0)
    assert repr(cr) == (
        "CatmullRom(3 points in 2-D, tau=0.5, ends='lecture', alpha=1, 2 segments, t in [0, 6])"
    )
    for name in ("grid", "tangents", "coefficients", "basis_matrix"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(cr, name)[0] = 1.0
    assert cr(np.zeros((2, 3))).shape == (2, 3, 2)


@pytest.mark.parametrize("alpha", [-0.5, -1e-9])
def test_negative_alpha(alpha):
    with pytest.raises(ValueError, match=r"alpha must be >= 0 \(0 uniform, 0.5 centripetal, 1 chordal\)"):
        CatmullRom(P5, alpha=alpha)


@pytest.mark.parametrize("alpha", [np.nan, np.inf, -np.inf])
def test_non_finite_alpha(alpha):
    with pytest.raises(ValueError, match="alpha must be finite"):
        CatmullRom(P5, alpha=alpha)


@pytest.mark.parametrize("alpha", ["0.5", [0.5], True, 1j])
def test_non_numeric_alpha(alpha):
    with pytest.raises(TypeError, match="alpha must be a real number"):
        CatmullRom(P5, alpha=alpha)


def test_repeated_points_name_the_index():
    P = [[0, 0], [1, 2], [1, 2], [3, 3]]
    with pytest.raises(ValueError, match=r"must not repeat consecutively when alpha > 0.*points\[2\] = points\[1\] = \[1\.0, 2\.0\]"):
        CatmullRom(P, alpha=0.5)


def test_closed_curve_repeating_its_first_point():
    P = [[0, 0], [1, 2], [3, 3], [0, 0]]
    CatmullRom(P, alpha=0.5)  # open: fine
    with pytest.raises(ValueError, match=r"points\[0\] = points\[3\]"):
        CatmullRom(P, ends="closed", alpha=0.5)


def test_t_outside_non_uniform_range():
    cr = CatmullRom([[0, 0], [3, 4], [3, 5]], alpha=1)
    assert np.allclose(cr(6.0), [3, 5])
    with pytest.raises(ValueError, match=r"t must be within the parameter range \[0, 6\]; t = 6\.5"):
        cr(6.5)
    with pytest.raises(ValueError, match=r"t\[1\] = nan"):
        cr([1.0, np.nan])


def test_a_curve_does_not_derive_the_basis_functions():
    """Building and evaluating a curve with alpha > 0 needs M and the tangent rule only;
    the basis functions (most of the SymPy work) are derived for evaluate_by_basis."""
    from lecture_splines import catmull_rom as module

    module._nonuniform_basis_function.cache_clear()
    P = np.random.default_rng(3).normal(size=(6, 2))
    cr = module.CatmullRom(P, 0.5, alpha=0.5)
    t = np.linspace(0, cr.grid[-1], 57)
    values = cr(t)
    assert module._nonuniform_basis_function.cache_info().currsize == 0
    np.testing.assert_allclose(cr.evaluate_by_basis(t), values, rtol=0, atol=1e-12)
    assert module._nonuniform_basis_function.cache_info().currsize == 1
