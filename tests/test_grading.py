"""Grading a made-up class with nbgrader (lecture_splines.teaching.grade).

One grading run (module fixture, two parallel shards, 10 s per cell) of six
submissions of assignment 01: all correct, untouched, partly right, one that raises,
one with hostile or endless answers, and one whose task-2 cell raises (0 for task 2
only, with a true message, not a hint about task 1's answer). Scores are compared with the points of the
source notebook; the hostile one must finish, score 0 on those tasks and leave no
trace outside its folder.
"""
from __future__ import annotations

import csv
import hashlib
import html
import re
from pathlib import Path

import nbformat
import pytest

from lecture_splines.teaching import course
from lecture_splines.teaching.grade import CSV_COLUMNS, find_submissions, grade_class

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
    before = _digest(subs)
    summary = grade_class(subs, jobs=2, timeout=10, log=lambda *a: None)
    return subs, summary, before, sentinel


def _rows(subs):
    with open(subs / "grades.csv", newline="") as fh:
        return {r["student_id"]: r for r in csv.DictReader(fh)}


def test_grades_csv_has_nbgraders_columns_one_row_per_student(graded):
    subs, summary, _, _ = graded
    with open(subs / "grades.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames) == CSV_COLUMNS
        rows = list(reader)
    assert sorted(r["student_id"] for r in rows) == ["alice", "bob", "carol", "dave", "eve",
                                                     "frank"]
    assert {r["assignment"] for r in rows} == {ASSIGNMENT}
    assert summary["notebooks"] == 6 and summary["jobs"] == 2


def test_scores(graded):
    subs, _, _, _ = graded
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


def _feedback(subs, student) -> str:
    page = subs / "feedback" / student / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")
    return html.unescape(re.sub(r"<[^>]+>", "", page.read_text()))


def test_a_raising_answer_cell_gets_a_true_message(graded):
    """Not the previous task's answer checked against this task with a misleading hint."""
    subs, _, _, _ = graded
    text = _feedback(subs, "frank")
    assert ("no answer given for this task (`answer` still holds your answer to natural "
            "spline, task 1: unknowns and conditions): the cell run before this check raised "
            "RuntimeError: task 2 breaks") in text
    assert "task 2 breaks" in text.split("natural spline, task 2")[0]  # the cell's own traceback
    assert text.count("no answer given for this task") == 1  # only task 2: task 3 is answered
    dave = _feedback(subs, "dave")  # task 1 raises before any answer; task 5: `answer = 1 / 0`
    assert ("no answer given for this task: the cell run before this check raised "
            "RuntimeError: my cell breaks") in dave
    assert "raised ZeroDivisionError: division by zero" in dave
    assert "natural spline, task 5" in dave and "still holds your answer to natural spline, task 4" in dave


def test_feedback_per_student(graded):
    subs, _, _, _ = graded
    for student in ("alice", "bob", "carol", "dave", "eve", "frank"):
        page = subs / "feedback" / student / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")
        assert page.is_file(), page
    text = (subs / "feedback" / "eve" / ASSIGNMENT / NOTEBOOK.replace(".ipynb", ".html")).read_text()
    assert "not an answer" in text


def test_hostile_answers_touch_nothing(graded):
    subs, summary, before, sentinel = graded
    assert not sentinel.exists()
    after = _digest(subs)
    produced = {k for k in after if k == "grades.csv" or k.startswith("feedback/")}
    assert {k: v for k, v in after.items() if k not in produced} == before
    assert not [n for n in summary["notes"] if "eve" in n and "not graded" in n]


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
    released = nbformat.read(tmp_path / "release" / ASSIGNMENT / NOTEBOOK, 4)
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
    assert "Ćwiczenia 01" in _feedback(subs, "ola")  # (a passed check shows nothing)
    assert [n for n in summary["notes"] if n.startswith("tom/")] == [
        f"tom/{ASSIGNMENT}: handed in the en edition; graded as the pl one (--language)"]
    with pytest.raises(ValueError, match="language must be one of en, pl, got 'de'"):
        grade_class(subs, language="de")
