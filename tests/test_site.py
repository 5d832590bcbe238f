"""Issue 25: what `make site` makes of a notebook (no build, no browser).

The real build and the pages in a browser with every outside request blocked are in
tests/browser/test_site_in_browser.py.
"""
import re

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from lecture_splines.teaching import site

WIDGETS = "VBox(children=(FloatSlider(value=0.5, description='τ'),))"


def _notebook():
    return new_notebook(cells=[
        new_markdown_cell("# 02 · Title"),
        new_markdown_cell("Say this.", metadata={"slideshow": {"slide_type": "notes"}}),
        new_code_cell("setup()", metadata={"slideshow": {"slide_type": "skip"}},
                      outputs=[new_output("stream", name="stdout", text="ready\n")]),
        new_code_cell("sp.solve(eqs)", metadata={"tags": ["lesson-code"]},
                      outputs=[new_output("execute_result", data={"text/plain": "[1]"})]),
        new_code_cell("plot(curve)", outputs=[new_output("stream", name="stdout", text="drawn\n")]),
        new_code_cell("ui = catmull_rom_ui()\nui", outputs=[
            new_output("display_data", data={"text/plain": WIDGETS}),
            new_output("display_data", data={"image/png": "iVBORw0KGgo=", "text/html": "<div>Figure</div>",
                                             "text/plain": "Canvas(toolbar=Toolbar())"})]),
        new_markdown_cell("See [03](03_bspline_global_interpolation.ipynb), [the exercises](exercises/), "
                          "[`solutions/`](solutions/), [English](../00_index.ipynb), "
                          "[the README](../README.md) and [scipy](https://scipy.org)."),
    ])


def test_a_page_shows_what_the_handout_shows_with_set_up_code_folded():
    page = site.page(_notebook(), "02_catmull_rom.ipynb", "pl", handout="handouts/02_catmull_rom.pdf")
    sources = [c.source for c in page.cells]
    assert "Say this." not in sources  # speaker notes left out
    setup = next(c for c in page.cells if c.source == "setup()")
    assert setup.metadata["tags"] == ["hide-input"] and setup.outputs  # folded, output kept
    lesson = next(c for c in page.cells if c.source == "sp.solve(eqs)")
    assert "hide-input" not in lesson.metadata.get("tags", [])  # the lesson's code stays
    plot = next(c for c in page.cells if c.source == "plot(curve)")
    assert plot.metadata["tags"] == ["hide-input"]  # other code: folded, as in the deck
    demo = next(i for i, c in enumerate(page.cells) if c.source.startswith("ui ="))
    kept = page.cells[demo].outputs
    assert [list(o["data"]) for o in kept] == [["image/png"]]  # the static figure only
    assert "make lab-pl" in page.cells[demo + 1].source and "02_catmull_rom.ipynb" in page.cells[demo + 1].source
    assert 'href="handouts/02_catmull_rom.pdf"' in page.cells[1].source  # below the title
    english = site.page(_notebook(), "02_catmull_rom.ipynb", "en")
    assert "make lab`" in english.cells[[c.source for c in english.cells].index("ui = catmull_rom_ui()\nui") + 1].source


def test_links_that_leave_the_pages_are_mended():
    text = site.page(_notebook(), "x.ipynb", "pl").cells[-1].source
    assert "[03](03_bspline_global_interpolation.ipynb)" in text  # another page: kept
    assert "[the exercises](exercises.md)" in text  # the exercises page
    assert "(solutions/)" not in text and "`solutions/` (w repozytorium" in text  # no solutions
    assert '<a href="../en/00_index.html">English</a>' in text  # the other language
    assert "the README" in text and "README.md" not in text  # a repository file: text only
    assert "[scipy](https://scipy.org)" in text
    assert '<a href="../pl/00_index.html">' in site.rewrite_links("[pl](pl/00_index.ipynb)", "en")


@pytest.mark.parametrize("language", site.LANGUAGES)
def test_the_book_of_each_language(language, tmp_path):
    src = site.stage(language, tmp_path / language, handouts=None)
    import yaml

    toc = yaml.safe_load((src / "_toc.yml").read_text())
    assert toc["root"] == "00_index"  # the course map is the home page
    assert [c["file"] for c in toc["chapters"]] == [p.stem for p in sorted(
        site.source_dir(language).glob("0[1-6]_*.ipynb"))] + ["exercises"]
    config = yaml.safe_load((src / "_config.yml").read_text())
    assert config["execute"]["execute_notebooks"] == "off"
    sphinx = config["sphinx"]["config"]
    assert sphinx["language"] == language and sphinx["mathjax_path"].startswith("../../_mathjax/")
    other = "en" if language == "pl" else "pl"
    assert f'href="../{other}/00_index.html"' in sphinx["html_theme_options"]["announcement"]
    # the exercises to download, never the solutions
    exercises = sorted(p.name for p in (site.source_dir(language) / "exercises").glob("*.ipynb"))
    assert sorted(p.name for p in (src / "exercises").iterdir()) == exercises and len(exercises) == 4
    assert not list(src.rglob("*solutions*"))
    page = (src / "exercises.md").read_text()
    assert all(f"{{download}}`{name} <exercises/{name}>`" in page for name in exercises)
    # no speaker notes on any page; every stored figure kept
    for path in sorted(site.source_dir(language).glob("0[0-6]_*.ipynb")):
        original = nbformat.read(path, as_version=4)
        staged = nbformat.read(src / path.name, as_version=4)
        assert not any(c.metadata.get("slideshow", {}).get("slide_type") == "notes" for c in staged.cells)
        pngs = lambda nb: sum("image/png" in (o.get("data") or {})  # noqa: E731
                              for c in nb.cells if c.cell_type == "code" for o in c.outputs)
        assert pngs(staged) == pngs(original), path.name


def test_mathjax_is_checked_and_trimmed():
    assert re.fullmatch(r"[A-Za-z0-9+/]{86}==", site.MATHJAX_SHA512)
    assert site._mathjax_unused("/x/es5", ["tex-chtml-full.js", "tex-svg.js", "output", "sre"]) == \
        ["tex-svg.js", "sre"]
    assert site._mathjax_unused("/x/es5/output", ["chtml", "svg"]) == ["svg"]
