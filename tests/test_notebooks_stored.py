"""The committed notebooks: python3 kernelspec, executed, no stored errors.

nbval compares stored outputs, so an error output stored by mistake (for example one
raised while a figure is drawn, after the cell itself returned) could be compared
equal to itself and pass; this test refuses it.
"""
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(ROOT.rglob("*.ipynb"))
NOTEBOOKS = [p for p in NOTEBOOKS if ".ipynb_checkpoints" not in p.parts]


def test_there_are_notebooks():
    names = {p.name for p in NOTEBOOKS}
    assert {"00_index.ipynb", "01_natural_cubic_spline.ipynb", "02_catmull_rom.ipynb",
            "03_bspline_global_interpolation.ipynb", "04_bspline_iterative_pia.ipynb",
            "05_lecture_formula_checks.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_notebook_is_stored_executed_without_errors(path):
    nb = nbformat.read(path, as_version=4)
    assert nb.metadata["kernelspec"]["name"] == "python3"
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code, "no code cells"
    unexecuted = [i for i, c in enumerate(code) if c.get("execution_count") is None]
    assert not unexecuted, f"code cells stored without running (nbval would not compare them): {unexecuted}"
    for i, cell in enumerate(code):
        if "raises-exception" in cell.metadata.get("tags", []):
            continue
        errors = [o for o in cell.outputs if o.output_type == "error"]
        assert not errors, f"code cell {i} stored an error: {errors[0].ename}: {errors[0].evalue}"
        stderr = "".join(o.text for o in cell.outputs if o.output_type == "stream" and o.name == "stderr")
        assert "Traceback" not in stderr, f"code cell {i} printed a traceback"
        # lecture_splines.style.figure_png: a figure whose contents reach its edge is cut off
        assert "figure_png:" not in stderr, f"code cell {i}: {stderr.strip().splitlines()[0]}"
    exempt = [c for c in code if "nbval-ignore-output" in c.metadata.get("tags", [])]
    assert 3 * len(exempt) <= len(code), f"{len(exempt)} of {len(code)} code cells exempt from nbval"
