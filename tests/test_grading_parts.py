"""The parts of sandboxed grading, one at a time (lecture_splines.teaching).

The answers' wire format (encode in the kernel, decode on the trusted side), the
notebook the sandbox runs, the trusted checks on outcomes, the intake, the refusal
without a sandbox, and one real sandbox run that looks at what it can see and do.
"""
from __future__ import annotations

import json
import os
from fractions import Fraction
from pathlib import Path

import nbformat
import numpy as np
import pytest
import sympy as sp

from lecture_splines.teaching import _runner, answers, course, grade, sandbox, trusted

ASSIGNMENT = "01_natural_cubic_spline"
NOTEBOOK = f"{ASSIGNMENT}_exercises.ipynb"


def _round_trip(value):
    return answers.decode(json.loads(json.dumps(_runner.encode(value), allow_nan=False)))


def test_answers_round_trip_as_plain_data():
    assert _round_trip((36, 34)) == (36, 34)
    assert _round_trip([1, 2.5, "3/4"]) == [1, 2.5, "3/4"]
    assert _round_trip(Fraction(9, 8)) == Fraction(9, 8)
    assert _round_trip(sp.Rational(9, 8)) == Fraction(9, 8)
    assert _round_trip(0.1 + 0.2) == 0.1 + 0.2  # every bit of a float
    a = np.array([[0.1, 1 / 3], [2.0, -7.25]])
    back = _round_trip(a)
    assert isinstance(back, np.ndarray) and np.array_equal(back, a)
    assert _round_trip(np.float64(1 / 3)) == 1 / 3 and _round_trip(np.int64(7)) == 7
    assert np.isnan(_round_trip(float("nan"))) and _round_trip(float("-inf")) == -np.inf
    assert _round_trip(...) is ...
    tau, p = sp.symbols("tau p_im1")
    assert _round_trip(3 * tau * p) == "3*p_im1*tau"
    assert _round_trip(sp.Eq(tau, 2 * p)) == "tau = 2*p_im1"
    assert _round_trip(sp.Matrix([[1, sp.Rational(1, 2)]])) == [["1", "1/2"]] or \
        _round_trip(sp.Matrix([[1, sp.Rational(1, 2)]])) == [[1, Fraction(1, 2)]]
    assert _round_trip(sp.Float(1) / 3) == 1 / 3
    # what the wire has no form for: an opaque object of that type's name, nothing else
    back = _round_trip(object())
    assert type(back).__name__ == "object" and not callable(back)
    assert _round_trip(2 ** 10000).__class__.__name__ == "int"  # too large: opaque


@pytest.mark.parametrize("forged", [
    {"$": "fraction", "v": "__import__('os')"}, {"$": "float", "v": "1e999"},
    {"$": "nope"}, {"v": 1}, {"$": "fraction", "v": "1/0"}, {"$": "sympy", "v": 3},
    {"$": "object", "type": "os.system('x')"},
])
def test_a_forged_answer_is_not_an_answer(forged, tmp_path):
    path = tmp_path / "answers.json"
    path.write_text(json.dumps({"answers": {"task1_answer": forged}}))
    got, _ = answers.read_answers(path, ["task1_answer"])
    value = got["task1_answer"]
    assert isinstance(value, answers.Outcome) and value.kind == "missing" or \
        type(value).__name__ in ("object", "system") and isinstance(value, answers._Opaque)


def test_an_unreadable_answers_file_means_no_answers(tmp_path):
    path = tmp_path / "answers.json"
    for text in ("{", "[]", json.dumps({"answers": []}), "x" * (answers.MAX_BYTES + 10)):
        path.write_text(text)
        got, _ = answers.read_answers(path, ["a", "b"])
        assert all(isinstance(v, answers.Outcome) and v.kind == "missing" for v in got.values())
    got, _ = answers.read_answers(tmp_path / "none.json", ["a"])
    assert got["a"].kind == "missing"


def test_the_sandbox_runs_the_students_cells_without_tests_or_demos():
    nb = nbformat.read(course.EXERCISES / NOTEBOOK, 4)
    prepared, keys = trusted.prepared_notebook(nb)
    assert keys == [f"task{i}_answer" for i in (1, 2, 3, 4, 5, 9, 10, 11)]
    sources = [c.source for c in prepared.cells]
    assert not any("check." in s and "answer" in s and "natural_" in s for s in sources)
    assert not any("natural_spline_ui" in s for s in sources)  # the demo
    captures = [c.metadata["lecture_splines_grading"]["capture"] for c in prepared.cells]
    assert captures.count("STUDENT_ID") == 1 and [k for k in captures if k and k != "STUDENT_ID"] == keys


def test_outcomes_are_named_in_words():
    source = trusted.SourceNotebook.read(course.SOURCE / ASSIGNMENT / NOTEBOOK)
    got = trusted.check_answers(source, {
        "task1_answer": answers.Outcome("error", "SyntaxError", "invalid syntax (line 2)"),
        "task2_answer": answers.Outcome("timeout"),
        "task3_answer": answers.Outcome("error", "ZeroDivisionError", "division by zero"),
        "task4_answer": answers.Outcome("unset"),
    }, "s1", timeout=30)
    assert "syntax error (SyntaxError: invalid syntax (line 2))" in got["task1_check"].message
    assert "ran longer than 30 s and was stopped" in got["task2_check"].message
    assert "raised ZeroDivisionError: division by zero" in got["task3_check"].message
    assert "assign `answer = ...`" in got["task4_check"].message
    assert "no answer was recorded" in got["task5_check"].message
    assert not any(r.ok for r in got.values())


def test_checks_use_the_folders_id_and_the_sources_cells():
    """The same answer is right for one student's data and wrong for another's."""
    from lecture_splines.exercises import data

    source = trusted.SourceNotebook.read(course.SOURCE / ASSIGNMENT / NOTEBOOK)
    d = data.natural("s1")
    right = {"task1_answer": (4 * d.n, 4 * d.n - 2)}
    assert trusted.check_answers(source, right, "s1")["task1_check"].ok
    other = next(s for s in ("s2", "s3", "s4", "s5", "s6") if data.natural(s).n != d.n)
    assert not trusted.check_answers(source, right, other)["task1_check"].ok


def test_intake_takes_the_one_notebook_whatever_its_name(tmp_path):
    (tmp_path / "jdoe-01_natural_cubic_spline_exercises.ipynb").write_text("{}")
    path, note = grade._pick_notebook(tmp_path, NOTEBOOK)
    assert path.name.startswith("jdoe-") and "took" in note
    (tmp_path / NOTEBOOK).write_text("{}")
    path, note = grade._pick_notebook(tmp_path, NOTEBOOK)
    assert path.name == NOTEBOOK and note == ""
    bad = tmp_path / "bad.ipynb"
    for content, reason in ((b"{", "broken JSON"), (b"\xff\xfe", "not UTF-8"),
                            (b'{"cells": 3}', "not")):
        bad.write_bytes(content)
        nb, why = grade._read_notebook(bad)
        assert nb is None and reason in why and "\n" not in why


def test_atomic_write_leaves_the_old_file_on_failure(tmp_path, monkeypatch):
    target = tmp_path / "grades.csv"
    target.write_text("old")

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        grade._atomic_write(target, b"new")
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["grades.csv"]


def test_without_a_sandbox_grading_refuses_unless_opted_out(tmp_path, monkeypatch):
    sandbox.available.cache_clear()
    monkeypatch.setattr(sandbox, "_bwrap", lambda: None)
    monkeypatch.delenv("UNSANDBOXED", raising=False)
    try:
        with pytest.raises(sandbox.SandboxUnavailable, match="needs bubblewrap.*UNSANDBOXED=1"):
            grade.grade_class(tmp_path, jobs=1, log=lambda *a: None)
        monkeypatch.setenv("UNSANDBOXED", "1")
        summary = grade.grade_class(tmp_path, jobs=1, log=lambda *a: None)
        assert summary["sandboxed"] is False
        assert any("WITHOUT isolation" in n for n in summary["notes"])
    finally:
        sandbox.available.cache_clear()


PROBE = r'''
import json, os, socket, pathlib, lecture_splines
seen = {}
seen["pids"] = sorted(int(p) for p in os.listdir("/proc") if p.isdigit())
seen["uid"] = os.getuid()
root = pathlib.Path(lecture_splines.__file__).resolve().parents[1]
seen["assignments"] = (root / "assignments").exists() or (root / "notebooks").exists()
seen["teaching"] = sorted(os.listdir(pathlib.Path(lecture_splines.__file__).parent / "teaching"))
try:
    socket.create_connection(("1.1.1.1", 80), timeout=2); seen["net"] = True
except OSError:
    seen["net"] = False
try:
    open(pathlib.Path(lecture_splines.__file__).parent / "x", "w"); seen["write_pkg"] = True
except OSError:
    seen["write_pkg"] = False
import resource
seen["as"] = resource.getrlimit(resource.RLIMIT_AS)
answer = json.dumps(seen)
'''


def test_what_a_notebook_sees_in_the_sandbox(tmp_path):
    if sandbox.available() is not None:
        if os.environ.get("CI"):
            pytest.fail(f"no grading sandbox in CI: {sandbox.available()}")
        pytest.skip(sandbox.available())
    cell = nbformat.v4.new_code_cell(PROBE)
    cell.metadata["lecture_splines_grading"] = {"index": 0, "capture": "probe"}
    job = tmp_path / "job"
    job.mkdir()
    nbformat.write(nbformat.v4.new_notebook(cells=[cell], metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}}),
        job / "prepared.ipynb")
    run = sandbox.run(job, "autograded/s1/a", sandbox.Limits(timeout=20, wall_s=120))
    got, _ = answers.read_answers(job / "answers.json", ["probe"])
    seen = json.loads(got["probe"])
    assert not run["stopped"]
    assert len(seen["pids"]) <= 6 and min(seen["pids"]) == 1   # its own PID namespace
    assert seen["uid"] != 0
    assert seen["assignments"] is False and seen["teaching"] == []
    assert seen["net"] is False and seen["write_pkg"] is False
    assert seen["as"][1] == sandbox.Limits().memory_mb << 20


def test_the_iri_parser_is_imported_only_when_an_iri_is_checked():
    """Every grading process reads notebooks; nbformat's import pulls in jsonschema's
    format checkers and with them rfc3987_syntax, which builds its parsers as it is
    imported (1-2 s a process). The lecturer's package and the sandbox's runner put it
    off; an IRI check, if one is made, still gives the real answers."""
    import importlib.util
    import subprocess
    import sys

    if importlib.util.find_spec("rfc3987_syntax") is None:
        pytest.skip("rfc3987_syntax is not installed: nothing to put off")
    code = (
        "import sys, lecture_splines.teaching, nbformat, nbclient, jsonschema\n"
        "from nbformat import validator\n"
        "nbformat.validate(nbformat.v4.new_notebook())\n"
        "print(getattr(sys.modules['rfc3987_syntax'], '__file__', None) is None)\n"
        "checker = jsonschema.FormatChecker()\n"
        "print(checker.conforms('https://example.com/zażółć', 'iri'), checker.conforms('not an iri', 'iri'))\n"
        "print(getattr(sys.modules['rfc3987_syntax'], '__file__', None) is not None)\n"
        "from rfc3987_syntax import make_syntax_validator\n"
        "print(make_syntax_validator('iri')('https://example.com/'))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True", "True", "False", "True", "True"]
    runner = subprocess.run(
        [sys.executable, "-c", "import sys; sys.path.insert(0, sys.argv[1]); import _runner;"
         " _runner.defer_iri_syntax(); import nbformat;"
         " print(getattr(sys.modules['rfc3987_syntax'], '__file__', None) is None)",
         str(Path(_runner.__file__).parent)], capture_output=True, text=True, timeout=120)
    assert runner.stdout.split() == ["True"], runner.stderr
