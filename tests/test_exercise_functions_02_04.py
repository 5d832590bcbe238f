"""Tasks where the student writes the algorithm in assignments 02-04 (as 01's tasks 9-11).

02: c0..c3 of one Catmull-Rom segment for any tau, its tangent p'(u), the whole curve;
03: the knot span (A2.1), N_{i,p}(u) by Cox-de Boor, averaged knots for any degree;
04: the PIA residuals, one weighted step, the number of steps to a tolerance.
The worked solutions pass; typical mistakes (the slide's p(1) = p_{i+1}, tau fixed,
p(u) for p'(u), the ends' phantom points, the first copy of a repeated knot, u = 1 in no
span, the averaging window, omega left out, one step more) fail with a message naming the
input and the mistake; a stub is "not written"; the package is refused in the notebook and
missing in the grading sandbox, where an endless loop is stopped.
"""
from __future__ import annotations

import os

import nbformat
import numpy as np
import pytest

from lecture_splines.exercises import check
from lecture_splines.teaching import course, sandbox
from lecture_splines.teaching.functions import FunctionAnswer

NOTEBOOKS = {
    "02": ("02_catmull_rom", [("task9_answer", "segment_coefficients",
                               "catmull_rom_coefficients_function"),
                              ("task10_answer", "segment_tangent", "catmull_rom_tangent_function"),
                              ("task11_answer", "curve", "catmull_rom_curve_function")]),
    "03": ("03_bspline_global_interpolation", [("task8_answer", "find_span", "find_span_function"),
                                               ("task9_answer", "basis", "bspline_basis_function"),
                                               ("task10_answer", "averaged_knots",
                                                "averaged_knots_function")]),
    "04": ("04_bspline_iterative_pia", [("task8_answer", "residuals", "pia_residuals_function"),
                                        ("task9_answer", "pia_step", "pia_step_function"),
                                        ("task10_answer", "pia_steps", "pia_steps_function")]),
}


def _solution_cells(name: str) -> dict[str, str]:
    nb = nbformat.read(course.SOURCE / name / f"{name}_exercises.ipynb", 4)
    return {c.metadata["nbgrader"]["grade_id"]: course.solution_notebook(
                nbformat.v4.new_notebook(cells=[c])).cells[0].source
            for c in nb.cells if c.metadata.get("nbgrader", {}).get("solution")
            and c.cell_type == "code"}


@pytest.fixture(scope="module")
def solved():
    out = {}
    for key, (name, tasks) in NOTEBOOKS.items():
        cells = _solution_cells(name)
        ns = {"np": np}
        for gid, _fn, _check in tasks:
            exec(cells[gid], ns)  # noqa: S102 - the lecturer's worked solutions
        out[key] = ns, cells
    return out


@pytest.mark.parametrize("key", sorted(NOTEBOOKS))
def test_the_worked_solutions_pass_every_time(solved, key):
    ns, _ = solved[key]
    for _round in range(5):  # fresh inputs every time
        for _gid, fn, name in NOTEBOOKS[key][1]:
            res = getattr(check, name)(ns[fn])
            assert res, (name, res.message)


def _fails(result, *words):
    assert not result, result.message
    for w in words:
        assert w in result.message, (w, result.message)


def test_catmull_rom_mistakes(solved):
    ns, _ = solved["02"]
    coeffs, tangent, curve = ns["segment_coefficients"], ns["segment_tangent"], ns["curve"]

    def slide(a, b, c, d, tau):  # the printed slide's p(1) = p_{i+1}
        t0, t1 = tau * (c - a), tau * (d - b)
        return np.array([b, t0, 3 * (d - b) - 2 * t0 - t1, 2 * (b - d) + t0 + t1])

    _fails(check.catmull_rom_coefficients_function(slide), "misprint")
    _fails(check.catmull_rom_coefficients_function(lambda a, b, c, d, tau: coeffs(a, b, c, d, 0.5)),
           "τ = 0 (zero tangents)", "do not change with τ")
    _fails(check.catmull_rom_coefficients_function(lambda *a: coeffs(*a)[::-1]), "reverse order")
    _fails(check.catmull_rom_coefficients_function(lambda *a: coeffs(*a)[:3]),
           "returned", "numbers on the classic tension")

    def point(a, b, c, d, tau, u):
        c0, c1, c2, c3 = coeffs(a, b, c, d, tau)
        return c0 + c1 * u + c2 * u**2 + c3 * u**3

    _fails(check.catmull_rom_tangent_function(point), "u = 0", "the point p(u)")

    def no_powers(a, b, c, d, tau, u):
        c0, c1, c2, c3 = coeffs(a, b, c, d, tau)
        return c1 + c2 * u + c3 * u**2

    _fails(check.catmull_rom_tangent_function(no_powers), "u = 1", "(u^k)' = k u^(k-1)")

    def reflected(points, tau, t):
        P = np.asarray(points, dtype=float)
        ext = np.concatenate([2 * P[:1] - P[1:2], P, 2 * P[-1:] - P[-2:-1]])
        n = len(P) - 1
        out = []
        for s in t:
            j = min(int(np.floor(s)), n - 1)
            c = coeffs(ext[j], ext[j + 1], ext[j + 2], ext[j + 3], tau)
            u = s - j
            out.append(c[0] + u * (c[1] + u * (c[2] + u * c[3])))
        return np.array(out)

    _fails(check.catmull_rom_curve_function(reflected), "the first and the last segment",
           "p_{-1} = p_0")

    def last_joint_wrong(points, tau, t):
        v = np.array(curve(points, tau, t), dtype=float)
        v[np.isclose(t, len(points) - 1)] += 0.5
        return v

    _fails(check.catmull_rom_curve_function(last_joint_wrong), "t = 0 and t = n")


def test_bspline_mistakes(solved):
    ns, _ = solved["03"]
    find_span, basis, averaged = ns["find_span"], ns["basis"], ns["averaged_knots"]

    def first_copy(knots, p, u):  # U_s <= u <= U_{s+1}: the first span that touches u
        U = np.asarray(knots)
        n = len(U) - p - 2
        s = p
        while s < n and not (U[s] <= u <= U[s + 1] and U[s] < U[s + 1]):
            s += 1
        return s

    _fails(check.find_span_function(first_copy), "u at an interior knot",
           "the span that starts there")

    def no_end(knots, p, u):  # the half-open rule at u = 1 as well
        U = np.asarray(knots)
        return int(np.searchsorted(U, u, side="right")) - 1

    _fails(check.find_span_function(no_end), "u = 1, the last knot", "last nonempty span")

    def open_end(knots, p, u):  # N_{i,0} = 1 on [U_i, U_{i+1}) even at u = 1
        U = np.asarray(knots, dtype=float)
        N = ((U[:-1] <= u) & (u < U[1:])).astype(float)
        for q in range(1, p + 1):
            N = np.array([((u - U[i]) / (U[i + q] - U[i]) * N[i] if U[i + q] > U[i] else 0.0)
                          + ((U[i + q + 1] - u) / (U[i + q + 1] - U[i + 1]) * N[i + 1]
                             if U[i + q + 1] > U[i + 1] else 0.0) for i in range(len(N) - 1)])
        return N

    _fails(check.bspline_basis_function(open_end), "u = 1, the last knot", "N_{n,p}(1) = 1")

    def nan_at_double(knots, p, u):  # 0/0 not taken as 0
        U = np.asarray(knots, dtype=float)
        if len(np.unique(U[p + 1:len(U) - p - 1])) < len(U[p + 1:len(U) - p - 1]):
            return np.full(len(U) - p - 1, np.nan)
        return basis(knots, p, u)

    _fails(check.bspline_basis_function(nan_at_double), "NaN",
           "a repeated (double) interior knot")
    _fails(check.bspline_basis_function(lambda *a: basis(*a)[::-1]), "reverse order")
    _fails(check.bspline_basis_function(lambda *a: basis(*a) * 0.9), "partition of unity")

    def wide(params, p):
        u = np.asarray(params)
        n = len(u) - 1
        inner = [np.mean(u[j:j + p + 1]) for j in range(1, n - p + 1)]
        return np.r_[np.zeros(p + 1), inner, np.ones(p + 1)]

    _fails(check.averaged_knots_function(wide), "degree 3", "not p + 1")
    _fails(check.averaged_knots_function(lambda u, p: averaged(u, p)[p + 1:len(u) - 1 + 1]),
           "the whole knot vector")
    _fails(check.averaged_knots_function(lambda u, p: averaged(u, p)[1:-1]), "p + 1 times, not p")


def test_pia_mistakes(solved):
    ns, _ = solved["04"]
    residuals, step, steps = ns["residuals"], ns["pia_step"], ns["pia_steps"]
    _fails(check.pia_residuals_function(lambda N, Q, P: residuals(N, Q, P) ** 2),
           "the start P = Q", "square root")
    _fails(check.pia_residuals_function(lambda N, Q, P: np.sqrt(np.sum((Q - P) ** 2, axis=1))),
           "row j of N P")
    _fails(check.pia_step_function(lambda N, Q, P, w: P + (Q - N @ P)),
           "a weight ω other than 1", "multiplied by the weight ω")
    _fails(check.pia_step_function(lambda N, Q, P, w: P - w * (Q - N @ P)), "ω = 1 from the start",
           "adds ω times")
    _fails(check.pia_step_function(lambda N, Q, P, w: P + w * (Q - P)), "not Q - P")
    _fails(check.pia_steps_function(lambda *a: steps(*a) + 1), "one step too many")

    def after_first(N, Q, w, tol):  # counts from P^1 on
        P = step(N, Q, np.array(Q, dtype=float), w)
        k = 1
        while np.max(residuals(N, Q, P)) > tol:
            P, k = step(N, Q, P, w), k + 1
        return k

    _fails(check.pia_steps_function(after_first), "a tolerance that P^0 = Q already meets",
           "one step too many")


@pytest.mark.parametrize("key", sorted(NOTEBOOKS))
def test_stubs_and_the_package_are_refused(key):
    from lecture_splines import bspline as bs

    for _gid, _fn, name in NOTEBOOKS[key][1]:
        stub = getattr(check, name)(lambda *a: None)
        assert stub.status == "unanswered" and "write the body" in stub.message
    res = check.averaged_knots_function(lambda u, p: bs.averaged_knots(u, p))
    _fails(res, "uses bs", "write the algorithm yourself")


def test_in_the_grading_sandbox(solved):
    """The worked solutions pass on the text of their cells; the package is not there; an
    endless loop is stopped."""
    if sandbox.available() is not None:
        if os.environ.get("CI"):
            pytest.fail(f"no grading sandbox in CI: {sandbox.available()}")
        pytest.skip(sandbox.available())
    prelude = "import numpy as np\n"
    for key, (_name, tasks) in NOTEBOOKS.items():
        _, cells = solved[key]
        earlier = [prelude]
        for gid, fn, name in tasks:
            earlier.append(cells[gid])
            res = getattr(check, name)(FunctionAnswer(fn, list(earlier), lane=41))
            assert res, (name, res.message)
    cheat = ("def averaged_knots(u, p):\n"
             "    from lecture_splines import bspline\n"
             "    return bspline.averaged_knots(u, p)\n")
    res = check.averaged_knots_function(FunctionAnswer("averaged_knots", cheat, lane=41))
    _fails(res, "No module named 'lecture_splines'")
    late = ("def find_span(knots, p, u):\n"
            "    import scipy.interpolate\n"
            "    return 0\n")
    _fails(check.find_span_function(FunctionAnswer("find_span", late, lane=41)),
           "No module named 'scipy")
    slow = "def pia_steps(*a):\n    while True:\n        pass\n"
    _fails(check.pia_steps_function(FunctionAnswer("pia_steps", slow, lane=41)),
           "ran longer than 2 s")


def test_polish_feedback_writes_numbers_by_the_one_decimal_rule():
    """CONTRIBUTING's rule: a decimal point in both languages (the lecture's τ = 0.5);
    the message is Polish, its numbers are written as the lecture writes them."""
    from lecture_splines import CatmullRom, set_language

    pts = [[0, 0], [1, 2], [3, 3], [4, 1], [6, 2]]
    right = CatmullRom(np.array(pts, float), 0.35)(np.array([1.25]))[0].tolist()
    try:
        set_language("pl")
        ok = check.catmull_rom_point(right, points=pts, tau=0.35, t=1.25)
        wrong = check.catmull_rom_point([0, 0], points=pts, tau=0.35, t=1.25)
    finally:
        set_language("en")
    assert ok and "p(1.25)" in ok.message and "0.35" in ok.message and "0,35" not in ok.message
    assert not wrong and "u = 0.25" in wrong.message
    assert ok.message != check.catmull_rom_point(right, points=pts, tau=0.35, t=1.25).message  # Polish
    en = check.catmull_rom_point(right, points=pts, tau=0.35, t=1.25)
    assert "p(1.25)" in en.message and "0.35" in en.message


def test_an_endless_loop_in_the_notebook_is_stopped():
    import threading

    def residuals(N, Q, P):
        while True:
            pass

    out = {}
    worker = threading.Thread(target=lambda: out.setdefault("r", check.pia_residuals_function(
        residuals)))  # from a worker thread too: the bound is a watchdog, not a signal
    worker.start()
    worker.join(60)
    assert not worker.is_alive()
    _fails(out["r"], "ran longer than 2 s", "the start P = Q")
