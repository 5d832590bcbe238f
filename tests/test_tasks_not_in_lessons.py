"""No task is answered in a lesson: neither an expected answer nor a written answer's text
appears in the source or the stored outputs of the topic notebooks (01-06, both editions).

- Numbers: the worked solution of every numeric task is run on the data of a few
  student ids (the example id among them); each of its numbers with at least four
  significant digits, written as a lesson would print it (4 or 6 decimals, 8 significant
  digits, Python's repr; a decimal comma in Polish), must not occur in the lessons.
- Written answers: no run of eight consecutive words of a written task's worked answer
  occurs in the lessons' text (its own edition).
"""
from __future__ import annotations

import re
from pathlib import Path

import nbformat
import numpy as np
import pytest

from lecture_splines.exercises import data
from lecture_splines.teaching import course, trusted

ROOT = Path(__file__).resolve().parents[1]
IDS = (data.EXAMPLE_ID, "s100001", "s271828", "s314159")
WORDS = 8


def _lesson_text(edition: str) -> str:
    folder = ROOT / "notebooks" / ("pl" if edition == "pl" else "")
    parts = []
    for path in sorted(folder.glob("0[1-6]*.ipynb")):
        nb = nbformat.read(path, 4)
        for cell in nb.cells:
            parts.append(cell.source)
            for out in cell.get("outputs", []):
                if "text" in out:
                    parts.append(out["text"])
                for kind, value in out.get("data", {}).items():
                    if kind.startswith("text/") and isinstance(value, str):
                        parts.append(value)
    return "\n".join(parts)


@pytest.fixture(scope="module")
def lessons():
    return {e: _lesson_text(e) for e in ("en", "pl")}


_TOKEN = re.compile(r"(?<![\d.,])\d+(?:[.,]\d+)?(?:e[-+]?\d+)?(?![\d])")


@pytest.fixture(scope="module")
def printed(lessons):
    """Every number the lessons write (a point or a comma as the decimal sign)."""
    return {e: set(_TOKEN.findall(text)) for e, text in lessons.items()}


def _simple(x: float) -> bool:
    """A fraction with a small denominator (1/3, 9/16): printed everywhere, no answer's own."""
    from fractions import Fraction

    return abs(float(Fraction(x).limit_denominator(64)) - x) < 1e-12


def _sources(edition: str) -> list[Path]:
    base = course.SOURCE if edition == "en" else ROOT / "assignments" / "pl" / "source"
    return sorted(base.glob("*/*_exercises.ipynb"))


def _numbers(value) -> list[float]:
    if isinstance(value, (str, bytes, dict)) or callable(value) or value is None:
        return []
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        if isinstance(value, (list, tuple)):
            return [x for v in value for x in _numbers(v)]
        return []
    return [float(x) for x in arr if np.isfinite(x)]


def _forms(x: float) -> set[str]:
    forms = {f"{x:.4f}", f"{x:.6f}", f"{x:.8g}", repr(x)} if x != round(x) else \
        {str(int(x))}
    return {f for f in forms if len(re.sub(r"^[-0.]+|[.]|0+$", "", f.split("e")[0])) >= 4}


def _answers(path: Path, student_id: str) -> dict[str, list[float]]:
    """The numbers of each numeric task's worked answer for one student."""
    nb = nbformat.read(path, 4)  # the markers of the solutions are comments
    ns = {"STUDENT_ID": student_id}
    out = {}
    for cell in nb.cells:
        meta = cell.metadata.get("nbgrader", {})
        if cell.cell_type != "code" or trusted.is_demo(cell) or meta.get("grade"):
            continue
        if "STUDENT_ID = ..." in cell.source:
            continue
        if re.search(r"^def \w+\(", cell.source, re.M):
            continue  # a function task: its inputs are drawn at check time
        exec(compile(cell.source, str(path), "exec"), ns)  # noqa: S102 - the worked solutions
        if meta.get("solution"):
            out[meta["grade_id"]] = _numbers(ns.get("answer"))
    return out


@pytest.mark.parametrize("path", _sources("en"), ids=lambda p: p.parent.name)
def test_no_expected_number_is_printed_in_a_lesson(path, printed):
    found = []
    for sid in IDS:
        answers = _answers(path, sid)
        assert sum(len(v) for v in answers.values()) >= 10, answers  # the solutions did run
        for gid, numbers in answers.items():
            for x in numbers:
                if _simple(x):
                    continue
                for form in _forms(abs(x)):
                    for edition, tokens in printed.items():
                        shown = form.replace(".", ",") if edition == "pl" else form
                        if shown in tokens:
                            found.append(f"{sid} {gid}: {shown} ({edition} lessons)")
    assert not found, "\n".join(found)


def _words(text: str) -> list[str]:
    text = re.sub(r"###.*", " ", text)
    return re.findall(r"[\w'’\u0080-\uffff]+", text.lower())


@pytest.mark.parametrize("edition", ["en", "pl"])
def test_no_written_answer_is_in_a_lesson(edition, lessons):
    lesson = " ".join(_words(lessons[edition]))
    found = []
    for path in _sources(edition):
        for cell in nbformat.read(path, 4).cells:
            meta = cell.metadata.get("nbgrader", {})
            if cell.cell_type == "markdown" and meta.get("solution") and meta.get("grade"):
                words = _words(cell.source)
                for k in range(len(words) - WORDS + 1):
                    run = " ".join(words[k:k + WORDS])
                    if f" {run} " in f" {lesson} ":
                        found.append(f"{path.parent.name} {meta['grade_id']}: {run!r}")
                        break
    assert not found, "\n".join(found)


def test_the_check_sees_a_copied_answer(lessons, printed):
    """The guard itself: a lesson's own sentence and a lesson's own printed number are found."""
    words = _words(lessons["en"])
    run = " ".join(words[200:200 + WORDS])
    assert f" {run} " in f" {' '.join(words)} "
    shown = re.search(r"(?<![\d.,])0\.[1-9]\d{5}(?![\d])", lessons["en"]).group(0)
    x = float(shown)
    assert _forms(x) & printed["en"]


# The three "predict, then check in the demo" tasks the lessons used to answer (02 T8 the
# tension, 03 T7 the parameterization, 04 T7 the weight): asked backwards or in a setting no
# lesson shows. Their worked answers are formulas and, for each student, numbers; neither
# may be in a lesson (the formulas in any spacing, with or without braces or TeX).
BACKWARD = {
    "02 task8": ["p1+p2-p0-p3", "p0+p3=p1+p2", "(p2-p0)-(p3-p1)", "1/2,1/8,1/2,-1/8"],
    "03 task7": ["(0,0),(1,0),(1,1),(1,5)", "[0,0],[1,0],[1,1],[1,5]", "2/(2+√s)", "2/(2+\\sqrts)",
                 "(0,1/4,1/2,1)", "(0,1/6,1/3,1)"],
    "04 task7": ["(1+ρ)/2", "(1+\\rho)/2", "i-0.5n", "1-λmin/2", "1-\\lambda_min/2", "1-0.5λ"],
}


def _squeezed(text: str) -> str:
    """Lower case, no spaces, braces, TeX fractions or subscripts; − as -."""
    text = text.lower().replace("−", "-").replace("\\tfrac12", "1/2").replace("\\frac12", "1/2")
    text = re.sub(r"\\[td]?frac\{?(\w+)\}?\{?(\w+)\}?", r"\1/\2", text)
    text = re.sub(r"\\(left|right|,|;|!)", "", text)
    text = re.sub(r"[\s{}$]", "", text)
    return text.replace("_", "").replace("\\min", "min")


def _backward_numbers(student_id: str) -> dict[str, list[float]]:
    from lecture_splines.pia import pia_spectrum

    p = np.asarray(data.catmull_rom(student_id).points, dtype=float)
    w = (p[1] + p[2] - p[0] - p[3]) / 8  # the midpoint moves by tau w
    rho = pia_spectrum(np.asarray(data.pia(student_id).points, dtype=float)).rho
    half = (1 + rho) / 2  # the rate with omega = 0.5
    return {"02 task8": [np.linalg.norm(w) / 2, *(p[1] + p[2]) / 2 + w / 2, *(p[1] + p[2]) / 2 + w],
            "04 task7": [half, 10 * np.log(rho) / np.log(half)]}


@pytest.mark.parametrize("edition", ["en", "pl"])
def test_the_backward_demo_tasks_are_not_in_a_lesson(edition, lessons, printed):
    lesson = _squeezed(lessons[edition])
    found = [f"{task}: {f!r}" for task, forms in BACKWARD.items() for f in forms if _squeezed(f) in lesson]
    for sid in IDS:
        for task, numbers in _backward_numbers(sid).items():
            for x in numbers:
                if _simple(x):
                    continue
                for form in _forms(abs(x)):
                    shown = form.replace(".", ",") if edition == "pl" else form
                    if shown in printed[edition]:
                        found.append(f"{sid} {task}: {shown}")
    assert not found, "\n".join(found)


def test_the_backward_tasks_ask_what_their_guard_checks():
    """The guard's formulas are those of the tasks' worked answers (so it guards these tasks)."""
    gids = {"02 task8": "task8_written", "03 task7": "task7_written", "04 task7": "task7_written"}
    for edition in ("en", "pl"):
        sources = {p.parent.name[:2]: p for p in _sources(edition)}
        for task, gid in gids.items():
            cells = nbformat.read(sources[task[:2]], 4).cells
            text = _squeezed("\n".join(c.source for c in cells
                                       if c.metadata.get("nbgrader", {}).get("grade_id") in (gid, gid.replace("written", "text"))))
            assert any(_squeezed(f) in text for f in BACKWARD[task]), (edition, task)


def test_the_backward_guard_sees_a_copied_formula():
    assert _squeezed("$w = \\tfrac18 (p_1 + p_2 - p_0 - p_3)$").find(_squeezed("p1+p2-p0-p3")) >= 0
    assert _squeezed("\\rho(I - 0.5 N) = (1 + \\rho)/2") .find(_squeezed("(1+\\rho)/2")) >= 0
