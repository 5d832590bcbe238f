"""The lessons are for students (issue 12) and decks (issue 13), per CONTRIBUTING.md.

- No developer material in a lesson's text: no file paths of the package or the tests,
  no test names, no benchmark files (they belong in the README / CONTRIBUTING).
- Slide metadata: ``metadata.slideshow.slide_type`` is one of slide, subslide,
  fragment, notes, skip (never ``-``, which jupyterlab-slideshow hides); the first cell
  starts a slide; ``notes`` cells are markdown.
"""
import re
from pathlib import Path

import nbformat
import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
TOPICS = ["01_natural_cubic_spline.ipynb", "02_catmull_rom.ipynb",
          "03_bspline_global_interpolation.ipynb", "04_bspline_iterative_pia.ipynb",
          "05_lecture_formula_checks.ipynb", "06_beyond_the_lecture.ipynb"]
SLIDE_TYPES = {"slide", "subslide", "fragment", "notes", "skip"}
DEVELOPER = re.compile(r"tests/|test_\w+\.py|\btest_\w+\b|lecture_splines/[\w/]*\.py|lecture_splines/\w+/|benchmarks/")


def developer_lines(nb) -> list[str]:
    return [f"cell {i}: {line.strip()[:100]}"
            for i, cell in enumerate(nb.cells) if cell.cell_type == "markdown"
            for line in cell.source.splitlines() if DEVELOPER.search(line)]


def slide_problems(nb) -> list[str]:
    out = []
    for i, cell in enumerate(nb.cells):
        kind = cell.metadata.get("slideshow", {}).get("slide_type")
        if "slideshow" in cell.metadata and kind not in SLIDE_TYPES:
            out.append(f"cell {i}: slide_type {kind!r}")
        if kind == "notes" and cell.cell_type != "markdown":
            out.append(f"cell {i}: a notes cell must be markdown")
    if nb.cells[0].metadata.get("slideshow", {}).get("slide_type") != "slide":
        out.append("cell 0 (the title) does not start a slide")
    return out


EDITIONS = ["", "pl/"]  # English, Polish (notebooks/pl)


@pytest.mark.parametrize("name", [e + n for e in EDITIONS for n in ["00_index.ipynb"] + TOPICS])
def test_no_developer_material_in_the_lesson(name):
    found = developer_lines(nbformat.read(NOTEBOOKS / name, as_version=4))
    assert not found, "developer material (move it to README / CONTRIBUTING):\n" + "\n".join(found)


@pytest.mark.parametrize("name", [e + n for e in EDITIONS for n in TOPICS])
def test_slide_metadata(name):
    problems = slide_problems(nbformat.read(NOTEBOOKS / name, as_version=4))
    assert not problems, "\n".join(problems)


def test_the_checks_can_fail():
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("See `tests/test_natural.py` and `lecture_splines/natural.py`."),
                nbformat.v4.new_code_cell("1")]
    nb.cells[1].metadata["slideshow"] = {"slide_type": "-"}
    nb.cells.append(nbformat.v4.new_code_cell("2", metadata={"slideshow": {"slide_type": "notes"}}))
    assert len(developer_lines(nb)) == 1
    assert len(slide_problems(nb)) == 3  # "-", a code notes cell, no title slide


# Issue 22: code off the slides unless the code is the lesson.
LESSON_CODE = "lesson-code"  # the cell tag (CONTRIBUTING.md, "Notebook conventions")
MAX_LESSON_CODE = 3  # cells per deck


def code_marking_problems(nb) -> list[str]:
    """Every code cell is lesson-code (source shown), or collapsed / skip (source hidden
    in the deck and the handout); lesson-code cells are few and never collapsed."""
    out, lesson = [], 0
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code" or not cell.source.strip():
            continue
        tagged = LESSON_CODE in cell.metadata.get("tags", [])
        hidden = cell.metadata.get("jupyter", {}).get("source_hidden", False)
        skip = cell.metadata.get("slideshow", {}).get("slide_type") == "skip"
        if tagged:
            lesson += 1
            if hidden or skip:
                out.append(f"cell {i}: lesson-code must show its source (not source_hidden, not skip)")
        elif not (hidden or skip):
            out.append(f"cell {i}: code on a slide; tag it lesson-code or set jupyter.source_hidden")
    if lesson > MAX_LESSON_CODE:
        out.append(f"{lesson} lesson-code cells; at most {MAX_LESSON_CODE} per deck")
    return out


@pytest.mark.parametrize("name", [e + n for e in EDITIONS for n in TOPICS])
def test_code_is_on_a_slide_only_where_it_is_the_lesson(name):
    problems = code_marking_problems(nbformat.read(NOTEBOOKS / name, as_version=4))
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("name", TOPICS)
def test_the_handout_shows_only_lesson_code(name):
    """The handout's HTML holds a code block (nbconvert's input area) exactly for each
    lesson-code cell."""
    from lecture_splines.teaching import handouts

    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    lesson = sum(1 for c in nb.cells if c.cell_type == "code" and LESSON_CODE in c.metadata.get("tags", []))
    html = handouts.to_html(handouts.prepare(nb), name)
    shown = len(re.findall(r'<div class="[^"]*\bjp-InputArea-editor\b', html))
    assert shown == lesson, f"{shown} code inputs in the handout, {lesson} lesson-code cells"


def test_the_marking_check_can_fail():
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("plot()"),
                nbformat.v4.new_code_cell("solve()", metadata={"tags": [LESSON_CODE], "jupyter": {"source_hidden": True}}),
                nbformat.v4.new_code_cell("hidden()", metadata={"jupyter": {"source_hidden": True}})]
    nb.cells += [nbformat.v4.new_code_cell(f"x{k}", metadata={"tags": [LESSON_CODE]}) for k in range(4)]
    assert len(code_marking_problems(nb)) == 3  # code on a slide, collapsed lesson-code, too many
