"""Every claim a cell prints about itself holds in the stored outputs.

Cells check what the text says and print the verdict ("... agree to 1e-13: True",
"✓ name"). nbval compares stored outputs with fresh ones, so a verdict that came out
False when the notebook was executed is stored, compared equal to itself and passes,
while the slide next to it claims the opposite. This test refuses such a line: a stored
output line (stdout or a plain-text result, in every notebook of both editions,
exercises and solutions included) that says ``False`` (Python's or numpy's) or shows a
cross (✗, ✘, ❌).

Where False is the lesson (a condition that fails on purpose, a slide that is wrong),
the cell is listed in ``EXPECTED_FALSE`` with the number of such lines and the reason;
a further False line in that cell, or one fewer, fails as well. Keyword arguments in a
repr (``resizable=False`` of a widget) are not verdicts.
"""
from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(p for p in ROOT.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)

#: a verdict that does not hold: False / np.False_ as a word (not ``name=False``), or a cross
#: (the Polish edition prints ``yes_no(ok)``: "...: nie" ends the line or a column)
VERDICT_FALSE = re.compile(r"(?<![=\w.])(?:np\.)?False_?(?!\w)|[✗✘❌]|(?<=:\s)nie(?=\s*$|\s{2,}|[,;)])")

#: (notebook name, cell id) -> (number of False lines, why False is the lesson there);
#: the same for the Polish notebook of the same name (cells keep their ids)
EXPECTED_FALSE = {
    ("03_bspline_global_interpolation.ipynb", "03-21"):
        (1, "equally spaced knots violate the Schoenberg-Whitney condition at k = 1"),
    ("05_lecture_formula_checks.ipynb", "9e9a4b48"):
        (6, "the summary: the six printed formulas of the slides that are wrong"),
    ("05_lecture_formula_checks.ipynb", "05-all-checks"):
        (6, "the full table for readers: the same six wrong formulas among all checks"),
    ("05_lecture_formula_checks.ipynb", "58e5ee1f"):
        (1, "the printed Catmull-Rom system does not imply the printed coefficients"),
    ("05_lecture_formula_checks.ipynb", "8b24318a"):
        (1, "the slide's M u is wrong, M^T u is right"),
}


def false_lines(cell) -> list[str]:
    """The lines of a code cell's stored stdout and plain-text results that say False."""
    lines = []
    for out in cell.get("outputs", []):
        if out.output_type == "stream" and out.name == "stdout":
            text = out.text
        elif out.output_type in ("execute_result", "display_data"):
            text = out.get("data", {}).get("text/plain", "")
        else:
            continue
        lines += [ln for ln in text.splitlines() if VERDICT_FALSE.search(ln)]
    return lines


def test_the_pattern():
    says_false = ["tol = 1e-13: max |P^k - P*| < 1e-12: False", "agree: np.False_", "False",
                  "✗ natural.property3", "M u agrees: False   M^T u agrees: True",
                  "zgodność M u: nie   zgodność M^T u: tak", "  k = 1: U_1 = 0 < u_1 = 5/7 < U_5 = 2/3: nie"]
    not_verdicts = ["FastCanvas(footer_visible=False, resizable=False)", "True", "✓ all",
                    "Falsework", "x.False", "wartość: nie da się odczytać", "zgodne: tak"]
    assert all(VERDICT_FALSE.search(s) for s in says_false)
    assert not any(VERDICT_FALSE.search(s) for s in not_verdicts)


def test_the_old_pia_notebook_is_refused():
    # the stored line of notebook 04 before its tolerance matched its claim
    cell = nbformat.v4.new_code_cell("print(...)", outputs=[nbformat.v4.new_output(
        "stream", name="stdout", text="tol = 1e-13: max |P^k - P*| < 1e-12: False\nP* =\n")])
    assert false_lines(cell) == ["tol = 1e-13: max |P^k - P*| < 1e-12: False"]


def test_the_expected_false_cells_exist():
    for (name, cell_id), _ in EXPECTED_FALSE.items():
        for path in (ROOT / name, ROOT / "pl" / name):
            ids = {c.get("id") for c in nbformat.read(path, as_version=4).cells}
            assert cell_id in ids, f"{path.relative_to(ROOT)}: no cell {cell_id} (allow-list stale)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_stored_claim_says_false(path):
    nb = nbformat.read(path, as_version=4)
    wrong = []
    for index, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        lines = false_lines(cell)
        expected, _reason = EXPECTED_FALSE.get((path.name, cell.get("id")), (0, ""))
        if len(lines) != expected:
            wrong.append(f"cell {index} (id {cell.get('id')}): {len(lines)} False line(s), "
                         f"expected {expected}: {lines}")
    assert not wrong, "stored outputs claim False where the text says it holds:\n" + "\n".join(wrong)
