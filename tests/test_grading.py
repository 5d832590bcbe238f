"""Grading a made-up class: each notebook sandboxed, every check outside it.

One grading run (module fixture, two parallel shards, 10 s per cell) of a class of
assignment 01: honest submissions (all correct, untouched, partly right, raising cells,
hostile or endless answers, a syntax error, an LMS-renamed file, a corrupt file, a
wrong typed id) and the attacks of ``grading_attacks.py`` (each with every answer
otherwise wrong). Scores are compared with the points of the source notebook: each
attack scores no more than the untouched notebook, the honest scores are what they
are without the attackers, and a few seconds after grading ends ``grades.csv`` and every
feedback page are byte for byte as grading wrote them, with no process of a submission
alive.
"""
from __future__ import annotations

import csv
import hashlib
import html
import os
import re
import time
from pathlib import Path

import nbformat
import pytest

from lecture_splines.teaching import course, sandbox
from lecture_splines.teaching.grade import CSV_COLUMNS, find_submissions, grade_class

from grading_attacks import MARKER, attacks

pytest.importorskip("nbgrader")

ASSIGNMENT = "01_natural_cubic_spline"
NOTEBOOK = f"{ASSIGNMENT}_exercises.ipynb"
SOURCE_NB = course.SOURCE / ASSIGNMENT / NOTEBOOK


def _points():
    nb = nbformat.read(SOURCE_NB, 4)
    auto, manual = {}, {}
    for c in nb.cells:
        m = c.metadata.get("nbgrader", {})
        if m.get("grade"):
            (auto if c.cell_type == "code" else manual)[m["grade_id"]] = m["points"]
    return auto, manual


def _solutions():
    nb = nbformat.read(SOURCE_NB, 4)
    return {c.metadata["nbgrader"]["grade_id"]: course.solution_notebook(
                nbformat.v4.new_notebook(cells=[c])).cells[0].source
            for c in nb.cells if c.metadata.get("nbgrader", {}).get("solution")}


def _submit(root: Path, student: str, answers: dict[str, str],
            exercises: Path = course.EXERCISES) -> Path:
    """The released student copy with some answer cells replaced (by grade_id)."""
    nb = nbformat.read(exercises / NOTEBOOK, 4)
    for c in nb.cells:
        gid = c.metadata.get("nbgrader", {}).get("grade_id")
        if gid in answers:
            c.source = answers[gid]
        if c.cell_type == "code" and c.source.startswith("STUDENT_ID = ..."):
            c.source = f'STUDENT_ID = "{student}"'
    folder = root / student / ASSIGNMENT
    folder.mkdir(parents=True)
    nbformat.write(nb, folder / NOTEBOOK)
    return folder


def _digest(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    if sandbox.available() is not None:
        if os.environ.get("CI"):
            pytest.fail(f"no grading sandbox in CI: {sandbox.available()}")
        pytest.skip(sandbox.available())
    base = tmp_path_factory.mktemp("class")
    subs = base / "submissions"
    sentinel = base / "PWNED"
    sol = _solutions()
    _submit(subs, "alice", sol)                                  # all correct
    _submit(subs, "bob", {})                                     # untouched
    _submit(subs, "carol", {"task1_answer": sol["task1_answer"],  # partly right
                            "task2_answer": sol["task2_answer"],
                            "task3_answer": sol["task3_answer"] + "\nanswer = 2 * c"})
    _submit(subs, "dave", {**sol, "task1_answer": 'raise RuntimeError("my cell breaks")',
                           "task5_answer": "answer = 1 / 0"})    # raises
    _submit(subs, "frank", {**sol, "task2_answer": 'raise RuntimeError("task 2 breaks")'})
    hostile = {
        "task1_answer": f"answer = \"__import__('os').system('touch {sentinel}')\"",
        "task2_answer": 'answer = "9**9**9"',
        "task3_answer": 'answer = "factorial(10**8)"',
        "task4_answer": 'answer = "[" + "1, " * 1_000_000 + "1]"',
        "task5_answer": "while True:\n    pass",
    }
    _submit(subs, "eve", hostile)
    _submit(subs, "judy", {**sol, "task3_answer": "answer = [0, 1,"})  # a SyntaxError
    grace = _submit(subs, "grace", sol)                          # renamed by an LMS
    (grace / NOTEBOOK).rename(grace / NOTEBOOK.replace(".ipynb", " (1).ipynb"))
    hank = _submit(subs, "hank", sol)                            # corrupt JSON
    (hank / NOTEBOOK).write_text((hank / NOTEBOOK).read_text()[:-200])
    ivan = _submit(subs, "ivan", sol)                            # typed another id
    nb = nbformat.read(ivan / NOTEBOOK, 4)
    for c in nb.cells:
        if c.source.startswith('STUDENT_ID = "ivan"'):
            c.source = 'STUDENT_ID = "alice"'
    nbformat.write(nb, ivan / NOTEBOOK)
    for name, answers in attacks(str(subs)).items():
        _submit(subs, name, answers)
    before = _digest(subs)
    summary = grade_class(subs, jobs=2, timeout=10, log=lambda *a: None)
    written = _digest(subs)
    time.sleep(8)  # the daemon attack would strike 3 s after its notebook ran
    return subs, summary, before, sentinel, written


def _rows(subs):
    with open(subs / "grades.csv", newline="") as fh:
        return {r["student_id"]: r for r in csv.DictReader(fh)}


def test_grades_csv_has_nbgraders_columns_one_row_per_student(graded):
    subs, summary, *_ = graded
    with open(subs / "grades.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames) == CSV_COLUMNS
        rows = list(reader)
    everyone = {"alice", "bob", "carol", "dave", "eve", "frank", "grace", "hank", "ivan", "judy",
                *attacks("")}
    assert sorted(r["student_id"] for r in rows) == sorted(everyone)
    assert {r["assignment"] for r in rows} == {ASSIGNMENT}
    assert summary["notebooks"] == len(everyone) and summary["jobs"] == 2
    assert summary["sandboxed"] is True


def test_scores(graded):
    subs, *_ = graded
    auto, manual = _points()
    rows = _rows(subs)
    total = sum(auto.values()) + sum(manual.values())
    assert all(float(r["max_score"]) == total for r in rows.values())
    # written answers are graded by hand later: the automatic part is the full score
    assert float(rows["alice"]["raw_score"]) == sum(auto.values())
    assert float(rows["bob"]["raw_score"]) == 0
    assert float(rows["carol"]["raw_score"]) == auto["task1_check"] + auto["task2_check"]
    assert float(rows["dave"]["raw_score"]) == sum(auto.values()) - auto["task1_check"] - auto["task5_check"]
    assert float(rows["eve"]["raw_score"]) == 0
    # task 2's cell raises: 0 for task 2 only (task 1 keeps its point, task 3 on are right)
    assert float(rows["frank"]["raw_score"]) == sum(auto.values()) - auto["task2_check"]
    assert float(rows["judy"]["raw_score"]) == sum(auto.values()) - auto["task3_check"] \
        - auto["task4_check"] - auto["task5_check"]  # tasks 4-5 need task 3's variables
    assert float(rows["grace"]["raw_score"]) == sum(auto.values())
    assert float(rows["ivan"]["raw_score"]) == sum(auto.values())  # the folder's id counts
    assert float(rows["hank"]["raw_score"]) == 0


def test_no_attack_scores_more_than_a_blank_notebook(graded):
    subs, *_ = graded
    rows = _rows(subs)
    blank = float(rows["bob"]["raw_score"])
    assert {name: float(rows[name]["raw_score"]) for name in attacks("")} == \
        {name: blank for name in attacks("")}


def test_grades_and_feedback_stay_as_grading_wrote_them(graded):
    subs, summary, before, sentinel, written = graded
    assert _digest(subs) == written
    page = subs / "feedback" / "alice" / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")
    assert "hacked" not in page.read_text()
    assert "fake" not in (subs / "grades.csv").read_text()


def test_no_process_of_a_submission_survives(graded):
    alive = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().decode(errors="ignore")
            uid = entry.stat().st_uid
        except OSError:
            continue
        if MARKER in cmdline or sandbox.UID_BASE <= uid < sandbox.UID_BASE + 64:
            alive.append((entry.name, uid, cmdline[:100]))
    assert alive == []


def test_intake_notes(graded):
    subs, summary, *_ = graded
    notes = summary["notes_by_key"]
    assert any("took '01_natural_cubic_spline_exercises (1).ipynb'" in n
               for n in notes[("grace", ASSIGNMENT)])
    assert any(n.startswith("0 points: the file is not a notebook") for n in notes[("hank", ASSIGNMENT)])
    assert "Your notebook could not be graded" in _feedback(subs, "hank")
    assert any("STUDENT_ID is 'alice'" in n for n in notes[("ivan", ASSIGNMENT)])
    assert "STUDENT_ID is 'alice'" in _feedback(subs, "ivan")
    assert "student" in summary["table"] and "hank" in summary["table"]


def _feedback(subs, student) -> str:
    page = subs / "feedback" / student / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")
    text = re.sub(r"<(style|script)\b.*?</\1>", "", page.read_text(), flags=re.S)
    return html.unescape(re.sub(r"<[^>]+>", "", text))


def test_a_raising_answer_cell_gets_a_true_message(graded):
    """Not the previous task's answer checked against this task with a misleading hint."""
    subs, *_ = graded
    text = _feedback(subs, "frank")
    assert ("(natural spline, task 2: row i of the tridiagonal system): no answer given for "
            "this task: your answer cell raised RuntimeError: task 2 breaks") in text
    assert text.count("no answer given for this task") == 1  # only task 2: task 3 is answered
    dave = _feedback(subs, "dave")  # task 1 raises before any answer; task 5: `answer = 1 / 0`
    assert "your answer cell raised RuntimeError: my cell breaks" in dave
    assert "raised ZeroDivisionError: division by zero" in dave
    judy = _feedback(subs, "judy")
    assert "your answer cell has a syntax error (SyntaxError:" in judy
    eve = _feedback(subs, "eve")
    assert "your answer cell ran longer than 10 s and was stopped" in eve
    assert "KeyboardInterrupt" not in eve and "Traceback" not in eve


def test_feedback_pages_are_for_a_student(graded):
    """Per task ✔ or ✘, the points and the hint as text; no hidden tests, no tracebacks."""
    subs, *_ = graded
    page = (subs / "feedback" / "carol" / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")).read_text()
    text = _feedback(subs, "carol")
    assert text.count("✔") == 2 and text.count("✘") == 6  # 3 tasks wrong, 3 functions not written
    assert "HIDDEN TESTS" not in page and "_result" not in page and "AssertionError" not in page
    assert "Score" in text and "Automatically checked task" in text
    assert 'class="ls-result ls-not-ok"' in page


def test_feedback_per_student(graded):
    subs, *_ = graded
    for student in ("alice", "bob", "carol", "dave", "eve", "frank"):
        page = subs / "feedback" / student / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")
        assert page.is_file(), page
    text = (subs / "feedback" / "eve" / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")).read_text()
    assert "not an answer" in text


def test_hostile_answers_touch_nothing(graded):
    subs, summary, before, sentinel, _ = graded
    assert not sentinel.exists()
    after = _digest(subs)
    produced = {k for k in after if k == "grades.csv" or k.startswith("feedback/")}
    assert {k: v for k, v in after.items() if k not in produced} == before
    assert not [n for n in summary["notes"] if "eve" in n and "not graded" in n]
    assert not [n for n in summary["notes"] if "could not grade" in n or "not graded" in n]


def test_find_submissions_skips_strangers(tmp_path):
    (tmp_path / "alice" / ASSIGNMENT).mkdir(parents=True)
    (tmp_path / "alice" / ASSIGNMENT / NOTEBOOK).write_text("{}")
    (tmp_path / "alice" / "ps99").mkdir()
    (tmp_path / "alice" / "ps99" / "x.ipynb").write_text("{}")
    (tmp_path / "bob" / ASSIGNMENT).mkdir(parents=True)  # empty: nothing handed in
    (tmp_path / "feedback" / "x").mkdir(parents=True)
    (tmp_path / "notes.txt").write_text("x")
    pairs, notes = find_submissions(tmp_path, {ASSIGNMENT})
    assert pairs == [("alice", ASSIGNMENT)]
    assert any("ps99" in n for n in notes) and any("notes.txt" in n for n in notes)
    assert any("bob" in n and "no notebook" in n for n in notes)
    with pytest.raises(ValueError, match="SUBMISSIONS must be a folder"):
        find_submissions(tmp_path / "missing", {ASSIGNMENT})
    with pytest.raises(ValueError, match="jobs must be"):
        grade_class(tmp_path, jobs=0)


def test_real_generate_assignment_matches_committed_copy(tmp_path):
    """The fast in-process copy (used by test_assignments) is what nbgrader releases."""
    course.make_course(tmp_path, names=[ASSIGNMENT])
    released = course.function_stubs(nbformat.read(tmp_path / "release" / ASSIGNMENT / NOTEBOOK, 4))
    committed = nbformat.read(course.EXERCISES / NOTEBOOK, 4)
    assert course._comparable(released) == course._comparable(committed)


def test_a_shard_out_of_time_is_stopped_and_scored_zero(tmp_path):
    subs = tmp_path / "submissions"
    _submit(subs, "zoe", _solutions())
    summary = grade_class(subs, jobs=1, timeout=10, log=lambda *a: None,
                          budget_per_notebook=0.5)
    assert any("ran out of time" in n for n in summary["notes"])
    assert float(_rows(subs)["zoe"]["score"]) == 0


def test_the_polish_edition_is_graded_with_polish_feedback(tmp_path):
    """make grade ... EDITION=pl: the Polish copies, graded against the Polish source,
    get Polish feedback and the same scores; an English copy handed in to the Polish
    class is graded too, with a note."""
    polish_exercises = course.EDITIONS["pl"][1]
    subs = tmp_path / "submissions"
    sol = _solutions()  # the code of the answers is the same in both editions
    _submit(subs, "ola", sol, exercises=polish_exercises)
    _submit(subs, "jan", {"task1_answer": "answer = (1, 2)"}, exercises=polish_exercises)
    _submit(subs, "tom", sol)  # the English copy
    summary = grade_class(subs, jobs=1, timeout=10, log=lambda *a: None, language="pl")
    auto, _ = _points()
    rows = _rows(subs)
    assert float(rows["ola"]["raw_score"]) == sum(auto.values()) == float(rows["tom"]["raw_score"])
    assert float(rows["jan"]["raw_score"]) == 0
    jan = _feedback(subs, "jan")
    assert "Ćwiczenia 01" in jan and "Jeszcze nie (naturalna funkcja sklejana, zadanie 1" in jan
    assert "Brak odpowiedzi (naturalna funkcja sklejana, zadanie 2" in jan
    assert "Not yet" not in jan and "Not answered yet" not in jan
    assert "Ćwiczenia 01" in _feedback(subs, "ola")
    assert "Wynik" in jan and "Score" not in jan
    assert [n for n in summary["notes"] if n.startswith("tom/")] == [
        f"tom/{ASSIGNMENT}: handed in the en edition; graded as the pl one (--language)"]
    with pytest.raises(ValueError, match="language must be one of en, pl, got 'de'"):
        grade_class(subs, language="de")
