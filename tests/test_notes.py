"""Issue 22: `make notes`, a speaker-notes PDF per deck (lecture_splines.teaching.notes).

The slides are read as jupyterlab-slideshow reads the metadata; each slide gets its
title, its notes, in order. One PDF is built from a small notebook (headless Chromium;
skipped without it, failed with REQUIRE_BROWSER=1) and read back with pdftotext.
"""
import os
import shutil
import subprocess
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from lecture_splines.teaching import handouts, notes

ROOT = Path(__file__).resolve().parents[1]
DECKS = sorted((ROOT / "notebooks").glob(handouts.TOPIC_GLOB)) + sorted((ROOT / "notebooks" / "pl").glob(handouts.TOPIC_GLOB))


def _md(text, kind=None):
    return new_markdown_cell(text, metadata={"slideshow": {"slide_type": kind}} if kind else {})


def _fixture(language="en"):
    nb = new_notebook(cells=[
        _md("# 09 · A title slide", "slide"),
        _md("Say hello first.", "notes"),
        _md("a detail for readers", "skip"),
        _md("## The method", "slide"),
        new_code_cell("print(1)", outputs=[new_output("stream", name="stdout", text="1\n")],
                      metadata={"jupyter": {"source_hidden": True}}),
        _md("a step", "fragment"),
        _md("more of the method", "subslide"),
        _md("Point at $x_2$.", "notes"),
        _md("Then the example.", "notes"),
        _md("### Example", "subslide"),
    ])
    nb.metadata["lecture_splines"] = {"language": language}
    return nb


def test_slides_follow_the_deck_metadata():
    nb = _fixture()
    found = notes.slides(nb)
    assert [s.title for s in found] == ["09 · A title slide", "The method", "The method (continued)", "Example"]
    assert [s.number for s in found] == [1, 2, 3, 4]
    assert found[0].notes == ["Say hello first."] and found[1].notes == []
    assert found[2].notes == ["Point at $x_2$.", "Then the example."]
    ids = {c.id: c.source for c in nb.cells}
    assert [ids[i] for i in found[0].cells] == ["# 09 · A title slide"]  # skip and notes left out
    assert [ids[i] for i in found[1].cells] == ["## The method", "print(1)", "a step"]


def test_polish_words():
    found = notes.slides(_fixture("pl"))
    assert found[2].title == "The method (cd.)"
    assert "notatki prowadzącego" in notes.notes_notebook(_fixture("pl"), found, [None] * 4).cells[0].source


def test_bad_input():
    with pytest.raises(ValueError, match="nb"):
        notes.slides(new_notebook())
    with pytest.raises(ValueError, match="notebooks"):
        notes.build([], Path("unused"))
    with pytest.raises(ValueError, match="not found"):
        notes.build([Path("no/such.ipynb")], Path("unused"))


@pytest.mark.parametrize("path", DECKS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_note_of_a_real_deck_is_on_a_slide(path):
    nb = nbformat.read(path, as_version=4)
    found = notes.slides(nb)
    starts = 1 + sum(1 for c in nb.cells[1:] if handouts.slide_type(c) in ("slide", "subslide"))
    assert len(found) == starts
    assert sum(len(s.notes) for s in found) == sum(1 for c in nb.cells if handouts.slide_type(c) == "notes")
    assert all(s.title and s.cells for s in found), [s for s in found if not (s.title and s.cells)]


def test_a_notes_pdf(tmp_path):
    reason = None if Path(handouts.CHROMIUM).exists() else f"{handouts.CHROMIUM} not found"
    if reason is None and not shutil.which("pdftotext"):
        reason = "pdftotext not found (apt-get install poppler-utils)"
    if reason:
        if os.environ.get("REQUIRE_BROWSER") == "1":
            pytest.fail(reason)
        pytest.skip(reason)
    path = tmp_path / "09_fixture.ipynb"
    nbformat.write(_fixture(), path)
    (pdf,) = notes.build([path], tmp_path / "out", log=lambda *_: None)
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    order = [text.index(s) for s in ("1. 09 · A title slide", "Say hello first.", "2. The method", "(no notes)",
                                     "3. The method (continued)", "Then the example.", "4. Example")]
    assert order == sorted(order), text
    images = subprocess.run(["pdfimages", "-list", str(pdf)], capture_output=True, text=True, check=True).stdout
    assert len(images.strip().splitlines()) - 2 == 4, images  # one thumbnail per slide
