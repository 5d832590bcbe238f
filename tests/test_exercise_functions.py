"""Tasks where the student writes the algorithm (assignment 01, tasks 9-11).

The worked solutions pass; typical mistakes get a message that names the kind of input
they get wrong (never the numbers); a function that calls the package, scipy or sympy
is refused in the notebook and fails in the grading sandbox, where those are missing;
the sandboxed path gives the same verdicts as the direct one.
"""
from __future__ import annotations

import os

import nbformat
import numpy as np
import pytest

from lecture_splines.exercises import check
from lecture_splines.teaching import course, sandbox
from lecture_splines.teaching.functions import FunctionAnswer

SOURCE_NB = course.SOURCE / "01_natural_cubic_spline" / "01_natural_cubic_spline_exercises.ipynb"


def _solution_cells() -> dict[str, str]:
    nb = nbformat.read(SOURCE_NB, 4)
    return {c.metadata["nbgrader"]["grade_id"]: course.solution_notebook(
                nbformat.v4.new_notebook(cells=[c])).cells[0].source
            for c in nb.cells if c.metadata.get("nbgrader", {}).get("solution")
            and c.cell_type == "code"}


@pytest.fixture(scope="module")
def solved():
    cells = _solution_cells()
    ns = {"np": np}
    for gid in ("task9_answer", "task10_answer", "task11_answer"):
        exec(cells[gid], ns)  # noqa: S102 - the lecturer's worked solutions
    return ns, cells


def test_the_worked_solutions_pass(solved):
    ns, _ = solved
    assert check.natural_thomas(ns["thomas"])
    assert check.natural_c_function(ns["natural_c"])
    assert check.natural_evaluate(ns["evaluate"])


def test_mistakes_are_named_by_the_input_they_get_wrong(solved):
    ns, _ = solved
    thomas, natural_c, evaluate = ns["thomas"], ns["natural_c"], ns["evaluate"]
    swapped = check.natural_thomas(lambda lo, d, up, r: thomas(up, d, lo, r))
    assert not swapped and "entries below and above the diagonal differ" in swapped.message
    reverse = check.natural_thomas(lambda lo, d, up, r: thomas(lo, d, up, r)[::-1])
    assert not reverse and "a system of two unknowns" in reverse.message
    one = check.natural_thomas(lambda lo, d, up, r: np.linalg.solve(
        np.diag(d) + np.diag(lo, -1) + np.diag(up, 1), r) if len(d) > 1 else [0.0])
    assert not one and "a system of one unknown" in one.message
    twice = check.natural_c_function(lambda x, y: 2 * natural_c(x, y))
    assert not twice and "off by the factor 2" in twice.message
    third = check.natural_c_function(lambda x, y: natural_c(x, y) / 3)
    assert not third and "off by the factor 3" in third.message

    def no_tangent(x, table, t):
        x, table = np.asarray(x), np.asarray(table)
        out = []
        for u in t:
            i = int(np.clip(np.searchsorted(x, u, side="right") - 1, 0, len(table) - 1))
            dx = u - x[i]
            a, b, c, d = table[i]
            out.append(a + dx * (b + dx * (c + dx * d)))
        return out

    outside = check.natural_evaluate(no_tangent)
    assert not outside and "left of a (property 4" in outside.message

    def last_piece_wrong(x, table, t):
        v = np.array(evaluate(x, table, t), dtype=float)
        v[np.isclose(np.asarray(t, dtype=float), x[-1])] += 1.0
        return v

    at_b = check.natural_evaluate(last_piece_wrong)
    assert not at_b and "t = a and t = b" in at_b.message
    for bad, words in ((lambda *a: 1 / 0, "raised ZeroDivisionError"),
                       (lambda *a: [1.0, 2.0], "numbers on"),
                       (lambda *a: {}.get(0), "not a list of numbers")):
        res = check.natural_thomas(bad)
        assert not res and words in res.message


def test_a_function_that_calls_a_solver_is_refused():
    import lecture_splines as ls
    import scipy.linalg

    res = check.natural_c_function(lambda x, y: np.append(
        ls.NaturalCubicSpline(x, y).coefficients[:, 2], 0.0))
    assert not res and "uses ls" in res.message and "write the algorithm yourself" in res.message
    res = check.natural_thomas(lambda lo, d, up, r: scipy.linalg.solve_banded(
        (1, 1), np.array([np.r_[0, up], d, np.r_[lo, 0]]), r))
    assert not res and "uses scipy" in res.message
    assert not check.natural_thomas(3) and "your function itself" in check.natural_thomas(3).message
    assert check.natural_thomas(...).status == "unanswered"
    stub = check.natural_thomas(lambda *a: None)  # the student copy's skeleton
    assert stub.status == "unanswered" and "write the body" in stub.message


def _sandboxed(name, cells, *gids):
    return FunctionAnswer(name, [cells[g] for g in gids], lane=40)


def test_in_the_grading_sandbox(solved):
    """The same verdicts on the text of the answer cells; the package is not there."""
    if sandbox.available() is not None:
        if os.environ.get("CI"):
            pytest.fail(f"no grading sandbox in CI: {sandbox.available()}")
        pytest.skip(sandbox.available())
    _, cells = solved
    prelude = "import numpy as np\n"
    assert check.natural_thomas(_sandboxed("thomas", {"a": prelude + cells["task9_answer"]}, "a"))
    both = {"a": prelude + cells["task9_answer"], "b": cells["task10_answer"]}
    assert check.natural_c_function(_sandboxed("natural_c", both, "a", "b"))  # calls thomas
    cheat = ("import numpy as np\nimport lecture_splines as ls\n"
             "def natural_c(x, y):\n"
             "    return np.append(ls.NaturalCubicSpline(x, y).coefficients[:, 2], 0.0)\n")
    res = check.natural_c_function(FunctionAnswer("natural_c", cheat, lane=40))
    assert not res and "No module named 'lecture_splines'" in res.message
    late = ("import numpy as np\n"
            "def natural_c(x, y):\n"
            "    from scipy.interpolate import CubicSpline\n"
            "    return CubicSpline(x, y, bc_type='natural').c[1].tolist() + [0.0]\n")
    res = check.natural_c_function(FunctionAnswer("natural_c", late, lane=40))
    assert not res and "No module named 'scipy" in res.message
    slow = "def thomas(*a):\n    while True:\n        pass\n"
    res = check.natural_thomas(FunctionAnswer("thomas", slow, lane=40))
    assert not res and "ran longer than 2 s" in res.message
    res = check.natural_thomas(FunctionAnswer("thomas", "def thomas(:\n", lane=40))
    assert not res and "did not define the function thomas (SyntaxError" in res.message
