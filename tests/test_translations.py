"""The Polish notebooks cannot drift from the English ones (issue 15).

``test_polish_edition_in_step`` is the drift guard for the notebooks: it fails when an
English cell changed and its translation did not (fingerprints), when a cell has no
translation or is still marked TODO, when a Polish code cell is not the English code,
and when a committed Polish notebook is not what its English source and translation
make. The other tests show that each of those checks can fail.
"""
import re
import shutil
from pathlib import Path

import nbformat
import pytest

from lecture_splines.teaching import notebook_i18n as ni
from lecture_splines.teaching import course

ROOT = Path(__file__).resolve().parents[1]
POLISH = set("ąćęłńóśźżĄĆĘŁŃÓŚŹŻ")


def test_polish_edition_in_step():
    problems = ni.problems()
    assert not problems, "\n".join(problems[:40]) + (
        f"\n... and {len(problems) - 40} more" if len(problems) > 40 else "")


def test_every_notebook_has_a_polish_twin():
    english = sorted(p.relative_to(ROOT / "notebooks") for p in (ROOT / "notebooks").rglob("*.ipynb")
                     if p.relative_to(ROOT / "notebooks").parts[0] != "pl"
                     and ".ipynb_checkpoints" not in p.parts)
    polish = sorted(p.relative_to(ROOT / "notebooks" / "pl")
                    for p in (ROOT / "notebooks" / "pl").rglob("*.ipynb")
                    if ".ipynb_checkpoints" not in p.parts)
    assert len(english) >= 15
    assert polish == english


def test_polish_exercises_and_solutions_are_what_their_source_makes():
    problems = course.differences(*course.EDITIONS["pl"])
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("en, tr, pl", ni.pairs(), ids=lambda p: p.name)
def test_the_translation_is_polish(en, tr, pl):
    """Each longer prose block reads as Polish (diacritics), not a copy of the English."""
    _, blocks = ni.parse(tr)
    english = {c.get("id"): c.source for c in nbformat.read(en, as_version=4).cells}
    copies, without = [], []
    for b in blocks:
        if b.kind != "markdown":
            continue
        prose = re.sub(r"\$\$.*?\$\$|\$[^$]*\$|`[^`]*`|\(.*?\.ipynb\)", " ", b.text, flags=re.S)
        if len(prose.split()) < 12:
            continue
        if b.text.strip() == english.get(b.id, "").strip():
            copies.append(b.id)
        elif not POLISH & set(prose):
            without.append(b.id)
    assert not copies, f"{tr.name}: blocks copied from the English: {copies}"
    assert not without, f"{tr.name}: blocks without a Polish letter: {without}"


def test_polish_notebooks_choose_polish():
    for en, _, pl in ni.pairs():
        code = [c.source for c in nbformat.read(pl, as_version=4).cells if c.cell_type == "code"]
        assert any(ni.PL_LINE in s for s in code), pl
        assert not any(ni.EN_LINE in s for s in code), pl
        assert nbformat.read(pl, as_version=4).metadata["lecture_splines"]["language"] == "pl"


# --- each check can fail: a copy of one notebook's English and translation -------------

@pytest.fixture
def tiny(tmp_path):
    """A project holding notebook 01 in English, its translation and its Polish twin."""
    name = "01_natural_cubic_spline"
    for rel in (f"notebooks/{name}.ipynb", f"translations/pl/notebooks/{name}.md",
                f"notebooks/pl/{name}.ipynb"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / rel, tmp_path / rel)
    assert ni.problems(tmp_path) == []
    return tmp_path, name


def _edit_english(root, name, change):
    path = root / "notebooks" / f"{name}.ipynb"
    nb = nbformat.read(path, as_version=4)
    change(nb)
    nbformat.write(nb, path)


def test_a_changed_english_cell_is_found(tiny):
    root, name = tiny

    def change(nb):
        cell = next(c for c in nb.cells if c.cell_type == "markdown")
        cell.source += "\n\nA new English sentence."
    _edit_english(root, name, change)
    found = ni.problems(root)
    assert any("the English cell changed since it was translated" in p for p in found), found


def test_a_new_english_cell_is_found(tiny):
    root, name = tiny
    _edit_english(root, name, lambda nb: nb.cells.append(
        nbformat.v4.new_markdown_cell("A new paragraph.", id="brand-new")))
    found = ni.problems(root)
    assert any("cell brand-new (markdown) has no translation" in p for p in found), found


def test_a_todo_and_a_changed_polish_code_are_found(tiny):
    root, name = tiny
    path = root / "translations" / "pl" / "notebooks" / f"{name}.md"
    header, blocks = ni.parse(path)
    blocks[0].todo = True
    code = next(b for b in blocks if b.kind == "code")
    code.text = code.text.replace("=", "= 1 +", 1)
    ni._write(path, header, blocks)
    found = ni.problems(root)
    assert any("not translated yet (TODO)" in p for p in found), found
    assert any("the Polish code differs from the English code" in p for p in found), found


def test_a_stale_polish_notebook_is_found(tiny):
    root, name = tiny
    path = root / "notebooks" / "pl" / f"{name}.ipynb"
    nb = nbformat.read(path, as_version=4)
    nb.cells[0].source = "# Zmieniony ręcznie"
    nbformat.write(nb, path)
    found = ni.problems(root)
    assert any("not what its English source and translation make" in p for p in found), found


def test_stamp_records_a_revised_translation(tiny):
    root, name = tiny
    _edit_english(root, name, lambda nb: setattr(
        next(c for c in nb.cells if c.cell_type == "markdown"), "source", "# Changed title"))
    tr = root / "translations" / "pl" / "notebooks" / f"{name}.md"
    first = next(c for c in nbformat.read(root / "notebooks" / f"{name}.ipynb", as_version=4).cells
                 if c.cell_type == "markdown")
    ni.stamp(tr, [first.id], root)
    ni.build(root)
    assert ni.problems(root) == []


def test_comments_may_change_but_not_code():
    en = "x = 1  # one\ny = f(x)  # apply\n"
    assert ni._code_problem(en, "x = 1  # jeden\ny = f(x)  # zastosuj\n") is None
    assert "differs" in ni._code_problem(en, "x = 2  # jeden\ny = f(x)\n")
    assert "other lines" in ni._code_problem(en, "x = 1\ny = f(x)  # jeden, zastosuj\n")
    marker = "### BEGIN SOLUTION\nx = 1\n### END SOLUTION\n"
    assert "marker" in ni._code_problem(marker, "### POCZĄTEK\nx = 1\n### END SOLUTION\n")
