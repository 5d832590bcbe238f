"""Issue 21: time bound from any thread, numbers as people write them, stated precision,
feedback in the course's words, per-student data (tests that fail on the old code)."""
from __future__ import annotations

import re
import signal
import threading
import time

import pytest

from lecture_splines.exercises import _core


def _slow_checkers():
    @_core.checker("slow")
    def slow(answer):
        while True:
            time.sleep(0.01)

    @_core.checker("busy")
    def busy(answer):  # pure Python work that swallows every Exception
        x = 0
        while True:
            try:
                x += 1
            except Exception:
                pass

    return slow, busy


def test_time_bound_holds_in_a_worker_thread():
    out = []

    def work():
        for fn in _slow_checkers():
            t0 = time.perf_counter()
            res = fn(1)
            out.append((time.perf_counter() - t0, res.status, res.message))

    worker = threading.Thread(target=work, daemon=True)
    worker.start()
    worker.join(10)
    assert not worker.is_alive()
    assert len(out) == 2
    for seconds, status, message in out:
        assert seconds < 2.0 and status == "unreadable" and "longer than" in message


def test_time_bound_holds_beside_another_timer():
    old = signal.signal(signal.SIGALRM, lambda *a: None)
    signal.setitimer(signal.ITIMER_REAL, 100)
    try:
        for fn in _slow_checkers():
            t0 = time.perf_counter()
            res = fn(1)
            assert time.perf_counter() - t0 < 2.0 and "longer than" in res.message
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 90  # the other timer is untouched
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def test_time_bound_leaves_no_watchdog_and_no_pending_exception():
    slow, _ = _slow_checkers()
    slow(1)
    time.sleep(0.3)  # a stray exception would be raised here
    assert not [t for t in threading.enumerate() if "watchdog" in t.name]
    from lecture_splines.exercises import check
    assert check.natural_condition_count([20, 18], n=5).ok


# --- numbers as people write them ------------------------------------------------

from lecture_splines import set_language  # noqa: E402
from lecture_splines.exercises import check  # noqa: E402
from lecture_splines.exercises._parse import NotAnAnswer, parse_answer  # noqa: E402


@pytest.fixture
def polish():
    set_language("pl")
    yield
    set_language("en")


@pytest.mark.parametrize("text, hint", [("2 3", "2*3"), ("1 000", "1000"), ("2 265", "2265"),
                                        ("2.5 3", "2.5*3")])
def test_numbers_side_by_side_are_refused(text, hint):
    with pytest.raises(NotAnAnswer, match="two numbers next to each other") as info:
        parse_answer(text, {})
    assert f"did you mean {hint}?" in str(info.value) and text in str(info.value)
    res = check.natural_condition_count([text, 18], n=5)
    assert not res.ok and res.status == "unreadable" and "next to each other" in res.message


def test_products_with_names_still_read():
    import sympy as sp
    tau = sp.Symbol("tau")
    assert parse_answer("2 tau", {"tau": tau}) == 2 * tau
    assert parse_answer("2(1 + 3)", {}) == 8


def test_polish_numbers(polish):
    from lecture_splines.i18n import grouped
    assert parse_answer("0,5", {}) == sp_rational(1, 2)
    assert parse_answer(grouped(2265), {}) == 2265  # how the package prints it in Polish
    assert parse_answer("2 265", {}) == 2265
    assert parse_answer("2\u202f265,25", {}) == sp_rational(9061, 4)
    assert parse_answer("[0,5; -1,25]", {}) == [sp_rational(1, 2), sp_rational(-5, 4)]
    assert parse_answer("[1, 2]", {}) == [1, 2]
    assert check.natural_condition_count("[20,18]", n=5).ok  # two numbers, not 20.18
    assert check.natural_condition_count("20; 18", n=5).ok
    with pytest.raises(NotAnAnswer, match="dwie liczby obok siebie"):
        parse_answer("2 3", {})


def test_polish_decimal_comma_in_a_checker(polish):
    from lecture_splines.exercises import _natural
    d = check.natural_extrapolation
    value = _natural_tangent()
    text = f"{value:.6f}".replace(".", ",")
    assert d(text).ok, d(text)


def test_english_decimal_comma_gets_a_hint():
    res = check.natural_extrapolation("0,5")
    assert not res.ok and "did you mean 0.5?" in res.message


def sp_rational(p, q):
    import sympy as sp
    return sp.Rational(p, q)


def _natural_tangent():
    from lecture_splines.symbolic import natural as nat
    import sympy as sp
    from lecture_splines.exercises._natural import NATURAL_X, NATURAL_Y
    last = nat.solve_natural_spline(list(NATURAL_X), list(NATURAL_Y)).pieces[-1]
    b = NATURAL_X[-1]
    return float(last.subs(nat.x, b) + sp.diff(last, nat.x).subs(nat.x, b) * (5 - b))


@pytest.mark.parametrize("answer", [2 ** 1728, "1e308*10", "1e300 * 1e12"],
                         ids=["2**1728", "1e308*10", "1e300*1e12"])
def test_huge_exact_numbers_are_not_infinite(answer):
    res = check.natural_extrapolation(answer)
    assert not res.ok and "far too large" in res.message
    assert "infinite" not in res.message and "NaN" not in res.message
    if isinstance(answer, str):
        assert answer in res.message  # says what the student wrote


def test_a_complex_value_is_not_real():
    res = check.natural_extrapolation("log(log(log(log(0.5))))")
    assert not res.ok and "not a real number" in res.message
    assert "ImaginaryUnit" not in res.message


def test_a_flat_sum_is_not_deep():
    assert parse_answer("+".join(["1"] * 300), {}) == 300
    res = check.natural_extrapolation("+".join(["1/10"] * 60))
    assert "nested" not in res.message and res.status == "wrong"
    with pytest.raises(NotAnAnswer, match="nested"):
        parse_answer("abs(" * 70 + "1" + ")" * 70, {})
    with pytest.raises(NotAnAnswer, match="powers are limited"):
        parse_answer("9**9**9", {})


# --- feedback in the course's words ----------------------------------------------

_PACKAGE_NAMES = re.compile(
    r"\b(bspline|pia_fit|pia_spectrum|symbolic|solve_natural_spline|catmull_rom_\w+|CatmullRom|"
    r"interpolate_bspline|numpy|lecture_splines|averaged_knots|collocation_matrix|"
    r"condition_count|tridiagonal_row|tangent_continuation|history|omega_opt)\b|\w\.\w+\(")


def _messages():
    """Every string literal the checkers translate for a student."""
    import ast
    from pathlib import Path
    from lecture_splines import exercises
    for path in sorted(Path(exercises.__file__).parent.glob("_*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id in ("_", "N_", "ngettext")):
                for arg in node.args:
                    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                        yield path.name, arg.value


def test_feedback_names_no_module_or_function_of_the_package():
    bad = [(f, m) for f, m in _messages() if _PACKAGE_NAMES.search(m)]
    assert not bad, bad


def test_correct_answers_are_confirmed_in_the_course_words():
    import numpy as np
    from lecture_splines import bspline as bs, pia
    from lecture_splines.exercises import _bspline, _pia
    from lecture_splines.symbolic import natural as nat
    sol = nat.solve_natural_spline([0, 1, 3, 4], [0, 1, 0, 1])
    Q = np.asarray(_bspline.BSPLINE_POINTS, dtype=float)
    P = np.asarray(_pia.PIA_POINTS, dtype=float)
    results = [
        check.natural_condition_count([20, 18], n=5),
        check.natural_coefficients(sol.coefficients),
        check.natural_extrapolation(_natural_tangent()),
        check.chord_parameters(bs.parameters(Q, "chord")),
        check.pia_step(pia.pia_fit(P, 3, max_iter=1, tol=1e-300).history[1]),
        check.pia_rate(pia.pia_spectrum(P).rho),
        check.pia_optimal_weight(pia.pia_spectrum(P).omega_opt),
    ]
    for res in results:
        assert res.ok, res
        assert not _PACKAGE_NAMES.search(res.message), res.message


# --- stated precision ---------------------------------------------------------------

def _c_values():
    from lecture_splines.symbolic import natural as nat
    sol = nat.solve_natural_spline([0, 1, 3, 4], [0, 1, 0, 1])
    return [float(v) for v in sol.coefficients[:, 2]] + [0.0]


def test_enough_digits_pass_and_fewer_get_close_not_a_method_hint():
    from lecture_splines.exercises import _core as core
    c = _c_values()
    assert check.natural_c_values([round(v, 5) for v in c]).ok
    assert check.natural_c_values([float(f"{v:.{core.DIGITS}g}") for v in c]).ok
    res = check.natural_c_values([round(v, 2) for v in c])
    assert not res.ok and res.message.startswith("close: give at least 4 significant digits")
    assert "solve" not in res.message and "row" not in res.message
    assert not check.natural_c_values([v + 0.2 for v in c[1:-1]]).ok
    assert "close" not in check.natural_c_values([1, 2]).message


def test_precision_in_other_tasks():
    import numpy as np
    from lecture_splines import bspline as bs, pia
    from lecture_splines.exercises import _bspline, _pia
    Q = np.asarray(_bspline.BSPLINE_POINTS, dtype=float)
    u = bs.parameters(Q, "chord")
    assert check.chord_parameters(np.round(u, 4)).ok
    assert "close: give at least" in check.chord_parameters(np.round(u, 2)).message
    P = np.asarray(_pia.PIA_POINTS, dtype=float)
    rho = pia.pia_spectrum(P).rho
    assert check.pia_rate(round(rho, 3)).ok
    assert "close: give at least 3" in check.pia_rate(round(rho, 2) + 0.001).message


def test_a_wrong_averaging_window_is_named_not_a_wrong_length():
    import numpy as np
    u = np.array([0, 0.1, 0.3, 0.5, 0.6, 0.8, 1])
    two = [u[j:j + 2].mean() for j in range(1, 5)]
    for answer in (two, [0] * 4 + two + [1] * 4):
        res = check.averaged_knots(answer)
        assert not res.ok and "you averaged 2 consecutive parameters" in res.message, res


# --- per-student data: at least 10^4 data sets per task ---------------------------

def _tasks():
    from lecture_splines.exercises import data
    return {
        "01 task 1": (data.natural, lambda d: d.n),
        "01 task 2": (data.natural, lambda d: (d.xi[1] - d.xi[0], d.xi[2] - d.xi[1], d.yi)),
        "01 tasks 3-5": (data.natural, lambda d: (d.x, d.y, d.at)),
        "02 tasks 1-3": (data.catmull_rom, lambda d: d.tau),
        "02 task 4": (data.catmull_rom, lambda d: (d.u, d.tau_b)),
        "02 task 5": (data.catmull_rom, lambda d: (d.points, d.tau, d.t)),
        "03 tasks 1, 3, 4": (data.bspline, lambda d: (d.points, d.k)),
        "03 task 2": (data.bspline, lambda d: d.params),
        "04 tasks 1-4": (data.pia, lambda d: (d.points, d.factor)),
    }


@pytest.mark.parametrize("task", list(_tasks()))
def test_every_data_task_has_at_least_ten_thousand_data_sets(task):
    """The number of distinct data sets estimated from coincidences among 3000 ids
    (k ids drawn from N equally likely sets share about k(k-1)/2/N pairs)."""
    from collections import Counter
    fn, project = _tasks()[task]
    k = 3000
    counts = Counter(project(fn(f"s{100000 + j}")) for j in range(k))
    pairs = sum(c * (c - 1) // 2 for c in counts.values())
    estimate = float("inf") if pairs == 0 else k * (k - 1) / 2 / pairs
    assert estimate >= 1e4, (task, estimate, counts.most_common(3))


def test_the_row_and_the_coefficients_with_the_students_numbers():
    from lecture_splines.exercises import data
    d = data.natural("s1")
    (h0, h1), y = (d.xi[1] - d.xi[0], d.xi[2] - d.xi[1]), d.yi
    r = 3 * ((y[2] - y[1]) / h1 - (y[1] - y[0]) / h0)
    assert check.natural_tridiagonal_row([h0, 2 * (h0 + h1), h1, r], xi=d.xi, yi=d.yi).ok
    assert check.natural_tridiagonal_row([-h0, -2 * (h0 + h1), -h1, -r], xi=d.xi, yi=d.yi).ok
    res = check.natural_tridiagonal_row([h1, 2 * (h0 + h1), h0, r], xi=d.xi, yi=d.yi)
    assert not res.ok and "swapped" in res.message
    general = "h_im1*c_im1 + 2*(h_im1 + h_i)*c_i + h_i*c_ip1 = 3*((y_ip1 - y_i)/h_i - (y_i - y_im1)/h_im1)"
    assert not check.natural_tridiagonal_row(general, xi=d.xi, yi=d.yi).ok
    assert check.natural_tridiagonal_row(general).ok  # without data: the derivation itself
    c = data.catmull_rom("s1")
    t = c.tau
    c2 = f"3*(p_i - p_im1) - {t}*(p_ip1 - p_im1) - 2*{t}*(p_i - p_im2)"
    assert check.catmull_rom_c2(c2, tau=t).ok
    assert check.catmull_rom_c3("p_i - c0 - c1 - c2", tau=t).ok
    assert not check.catmull_rom_c2(c2.replace(str(t), "tau"), tau=t).ok
    assert "tau = 1/2" in check.catmull_rom_c2(c2.replace(str(t), "0.5"), tau=t).message


def test_the_count_for_many_pieces_is_quick_and_from_the_derivation():
    from lecture_splines.exercises import _natural
    from lecture_splines.symbolic import natural as nat
    for n in (13, 17):
        assert _natural._condition_count(n) == nat.condition_count(n)
    t0 = time.perf_counter()
    assert check.natural_condition_count((4 * 20009, 4 * 20009 - 2), n=20009).ok
    assert time.perf_counter() - t0 < 2.0


# --- the same verdict for a value and for its plain-data form ------------------------

def _plain(value):
    import json
    from lecture_splines.teaching import _runner
    from lecture_splines.teaching.answers import decode
    return decode(json.loads(json.dumps(_runner.encode(value))))


def _cases():
    import numpy as np
    import sympy as sp
    from fractions import Fraction
    from lecture_splines.exercises import data
    from lecture_splines.symbolic import catmull_rom as cr
    d = data.natural("s1")
    (h0, h1), y = (d.xi[1] - d.xi[0], d.xi[2] - d.xi[1]), d.yi
    r = Fraction(3 * (y[2] - y[1]), h1) - Fraction(3 * (y[1] - y[0]), h0)
    row = dict(xi=d.xi, yi=d.yi)
    c = data.catmull_rom("s1")
    t = sp.Float(c.tau)
    c2 = (3 * (cr.p_i - cr.p_im1) - t * (cr.p_ip1 - cr.p_im1) - 2 * t * (cr.p_i - cr.p_im2))
    eq = sp.Eq(h0 * sp.Symbol("c_im1") + 2 * (h0 + h1) * sp.Symbol("c_i")
               + h1 * sp.Symbol("c_ip1"), sp.Rational(r.numerator, r.denominator))
    return [
        (check.natural_tridiagonal_row, [h0, 2 * (h0 + h1), h1, r], row),
        (check.natural_tridiagonal_row, (h0, 2 * (h0 + h1), h1, r), row),
        (check.natural_tridiagonal_row, np.array([h1, 2 * (h0 + h1), h0, float(r)]), row),
        (check.natural_tridiagonal_row, eq, row),
        (check.catmull_rom_c2, c2, dict(tau=c.tau)),
        (check.catmull_rom_c2, c2.subs(t, sp.Float(0.5)), dict(tau=c.tau)),
        (check.catmull_rom_c3, c2, dict(tau=c.tau)),
        (check.natural_extrapolation, 2 ** 1728, {}),
        (check.natural_extrapolation, sp.log(sp.log(sp.log(sp.log(sp.Rational(1, 2))))), {}),
        (check.natural_extrapolation, sp.Integer(10) ** 309, {}),
        (check.natural_condition_count, (4 * 20009, 4 * 20009 - 2), dict(n=20009)),
        (check.natural_c_values, np.round(_c_values(), 2), {}),
    ]


def test_a_value_and_its_plain_data_get_the_same_verdict():
    for fn, value, kwargs in _cases():
        direct, plain = fn(value, **kwargs), fn(_plain(value), **kwargs)
        assert (direct.ok, direct.status) == (plain.ok, plain.status), (fn.__name__, direct, plain)
