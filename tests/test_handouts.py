"""Issue 13: `make handouts` writes a PDF of each topic notebook from its stored outputs.

What the handout keeps of a notebook is tested on a small notebook made here (the
CONTRIBUTING.md metadata table, row by row). The six real PDFs are built once per
session into a tmp dir (about 40 s) and read with poppler-utils: they have pages, the
notebook's title, no raw TeX, every stored figure (as many raster images as the
notebook stores PNGs), and a page rendered to PNG shows a figure.
"""
import os
import re
import shutil
import subprocess
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from lecture_splines.teaching import handouts as _handouts

NOTEBOOKS = sorted(_handouts.NOTEBOOKS.glob(_handouts.TOPIC_GLOB))
PL_NOTEBOOKS = sorted(_handouts.PL_NOTEBOOKS.glob(_handouts.TOPIC_GLOB))
RAW_TEX = re.compile(r"\\frac|\$\$|\\left[(\[]|\\begin\{|\\displaystyle|\\tau\b|\\mathbf")


def test_six_topic_notebooks_are_found():
    assert [p.name[:2] for p in NOTEBOOKS] == ["01", "02", "03", "04", "05", "06"], NOTEBOOKS
    assert [p.name for p in PL_NOTEBOOKS] == [p.name for p in NOTEBOOKS]


# --------------------------------------------------------------------------- prepare()


def _png():
    return "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="


def _fixture_notebook():
    canvas = new_output("display_data", data={
        "image/png": _png(),
        "text/html": "<div class='jupyter-widgets widget-label'>Figure</div><img src='data:'>",
        "text/plain": "FastCanvas(footer_visible=False, toolbar=Toolbar(...))",
        _handouts.WIDGET_VIEW: {"model_id": "abc", "version_major": 2, "version_minor": 0},
    })
    controls = new_output("display_data", data={"text/plain": "VBox(children=(FloatSlider(value=0.5),))"})
    return new_notebook(cells=[
        new_markdown_cell("# 02 · Title slide", metadata={"slideshow": {"slide_type": "slide"}}),
        new_markdown_cell("what the lecturer says", metadata={"slideshow": {"slide_type": "notes"}}),
        new_markdown_cell("a detail for readers", metadata={"slideshow": {"slide_type": "skip"}}),
        new_code_cell("import numpy as np  # set-up", metadata={"slideshow": {"slide_type": "skip"}},
                      outputs=[new_output("stream", name="stdout", text="set-up done\n")]),
        new_code_cell("draw_figure()", metadata={"jupyter": {"source_hidden": True}},
                      outputs=[new_output("display_data", data={"image/png": _png(), "text/plain": "<Figure>"})]),
        new_code_cell("# NBVAL_IGNORE_OUTPUT\nsolution = sp.solve(conditions)",
                      metadata={"slideshow": {"slide_type": "fragment"}, "tags": ["lesson-code"]}),
        new_code_cell("show(solution)", metadata={},
                      outputs=[new_output("stream", name="stdout", text="c0 = p1\n")]),
        new_code_cell("ui = catmull_rom_ui()\nui", metadata={"slideshow": {"slide_type": "slide"}},
                      outputs=[controls, canvas, controls]),
        new_code_cell("   ", metadata={}),
        new_code_cell("helper()", metadata={"jupyter": {"source_hidden": True}}),
    ])


def _hidden(cell):
    return cell.metadata.get("transient", {}).get("remove_source", False)


def test_prepare_follows_the_metadata_table():
    nb = _fixture_notebook()
    before = nbformat.writes(nb)
    out = _handouts.prepare(nb)
    assert nbformat.writes(nb) == before, "prepare() changed the notebook it was given"
    sources = [c.source for c in out.cells]
    # notes left out; a reader's detail shown; empty code and hidden code without output dropped
    assert "what the lecturer says" not in sources
    assert "a detail for readers" in sources
    assert "   " not in sources and "helper()" not in sources
    by_source = {c.source.split("\n")[0]: c for c in out.cells if c.cell_type == "code"}
    assert _hidden(by_source["import numpy as np  # set-up"])  # skip: code hidden ...
    assert by_source["import numpy as np  # set-up"].outputs[0]["text"] == "set-up done\n"  # ... output shown
    assert _hidden(by_source["draw_figure()"])  # collapsed: code hidden, figure shown
    assert "image/png" in by_source["draw_figure()"].outputs[0]["data"]
    lesson = by_source["solution = sp.solve(conditions)"]  # the lesson: shown, without nbval's comment
    assert not _hidden(lesson)
    assert _hidden(by_source["show(solution)"])  # not lesson-code: code hidden, output shown
    assert by_source["show(solution)"].outputs[0]["text"] == "c0 = p1\n"
    demo = by_source["ui = catmull_rom_ui()"]
    assert _hidden(demo)  # a demo's code is not the lesson
    # the demo: its static figure only, no live controls, no widget view, no HTML wrapper
    assert [sorted(o["data"]) for o in demo.outputs] == [["image/png"]]


def test_prepare_keeps_every_stored_figure_of_the_real_notebooks():
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        stored = _count_pngs(nb)
        assert stored > 0, f"{path.name} stores no figure"
        assert _count_pngs(_handouts.prepare(nb)) == stored, path.name


def _count_pngs(nb):
    return sum("image/png" in o.get("data", {}) for c in nb.cells for o in c.get("outputs", []))


def test_html_loads_nothing_from_the_network():
    nb = nbformat.read(NOTEBOOKS[1], as_version=4)
    html = _handouts.to_html(_handouts.prepare(nb), NOTEBOOKS[1].stem)
    urls = re.findall(r"""(?:src|href)\s*=\s*["']([^"']+)""", html)
    external = [u for u in urls if not (u.startswith(_handouts.ORIGIN) or u.startswith("data:") or u.startswith("#"))]
    assert external == [], f"the handout HTML refers to non-local resources: {external[:5]}"
    assert f"{_handouts.ORIGIN}/mathjax/MathJax.js" in html
    assert "require.js" not in html and "jupyter-widgets" not in html.split("<body", 1)[0]


def test_build_refuses_bad_input(tmp_path):
    with pytest.raises(ValueError, match="notebooks: no notebook given"):
        _handouts.build([], tmp_path)
    with pytest.raises(ValueError, match="notebooks: not found"):
        _handouts.build([tmp_path / "missing.ipynb"], tmp_path)


# --------------------------------------------------------------------------- the PDFs


def _unavailable() -> str | None:
    if not Path(_handouts.CHROMIUM).exists():
        return f"{_handouts.CHROMIUM} not found (apt-get install chromium)"
    for tool in ("pdftotext", "pdfinfo", "pdfimages", "pdftoppm"):
        if shutil.which(tool) is None:
            return f"{tool} not found (apt-get install poppler-utils)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError as exc:
        return f"Python playwright is not importable ({exc})"
    return None


@pytest.fixture(scope="session")
def handouts(tmp_path_factory):
    reason = _unavailable()
    if reason is not None:
        if os.environ.get("REQUIRE_BROWSER") == "1":
            pytest.fail(f"REQUIRE_BROWSER=1 but the handouts cannot be built: {reason}", pytrace=False)
        pytest.skip(reason)
    out = tmp_path_factory.mktemp("handouts")
    written = _handouts.build(NOTEBOOKS, out, log=lambda *a: None)
    polish = _handouts.build(PL_NOTEBOOKS, out / "pl", log=lambda *a: None)
    return {p.stem: p for p in written} | {f"pl/{p.stem}": p for p in polish}


def _run(*cmd) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120).stdout


def _pages(pdf) -> int:
    return int(re.search(r"^Pages:\s+(\d+)", _run("pdfinfo", str(pdf)), re.M).group(1))


def _images_by_page(pdf, area=False) -> dict[int, int]:
    """page -> number (or total area shown, in square inches) of the raster images of at
    least 100x100 px on it (pdfimages -list)."""
    found = {}
    for line in _run("pdfimages", "-list", str(pdf)).splitlines()[2:]:
        f = line.split()
        if len(f) > 4 and f[2] == "image" and int(f[3]) >= 100 and int(f[4]) >= 100:
            found[int(f[0])] = found.get(int(f[0]), 0) + (
                int(f[3]) / int(f[12]) * int(f[4]) / int(f[13]) if area else 1)
    return found


def _text(pdf, first=None, last=None) -> str:
    cmd = ["pdftotext", "-enc", "UTF-8"]
    if first:
        cmd += ["-f", str(first), "-l", str(last or first)]
    return _run(*cmd, str(pdf), "-")


def _shown_code(nb):
    """Visible code sources and text outputs of a prepared notebook."""
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if not cell.metadata.get("transient", {}).get("remove_source"):
            yield cell.source
        for out in cell.outputs:
            if out.get("output_type") == "stream":
                yield out["text"]
            elif "text/plain" in out.get("data", {}) and "text/latex" not in out["data"]:
                yield out["data"]["text/plain"]


def _squash(text: str) -> str:
    return re.sub(r"\s+", " ", text).strip()


@pytest.mark.browser
@pytest.mark.parametrize("path", NOTEBOOKS + PL_NOTEBOOKS,
                         ids=lambda p: p.stem if p.parent.name != "pl" else f"pl/{p.stem}")
def test_handout_pdf(handouts, path):
    pdf = handouts.get(path.stem if path.parent.name != "pl" else f"pl/{path.stem}")
    assert pdf is not None and pdf.name == f"{path.stem}.pdf" and pdf.stat().st_size > 10_000, pdf
    pages = _pages(pdf)
    assert pages >= 2, f"{pdf.name} has {pages} page(s)"
    nb = nbformat.read(path, as_version=4)
    title = _handouts.title(nb)
    # (pdftotext joins a title wrapped at a hyphen, "B-|spline", without the hyphen)
    flat = lambda text: _squash(text).replace("-", "")  # noqa: E731
    assert flat(title) in flat(_text(pdf, 1)), f"page 1 of {pdf.name} does not show the title {title!r}"
    text = _text(pdf)
    # TeX inside code the handout shows (a matplotlib label r"$\\tau$") is code, not math.
    shown = _squash(" ".join(_shown_code(_handouts.prepare(nb))))
    raw = sorted({(m, line) for line in text.splitlines() for m in RAW_TEX.findall(line)
                  if _squash(line) not in shown})
    assert not raw, f"{pdf.name} shows raw TeX outside code: {raw[:5]}: MathJax did not render it"
    # speaker notes stay out of the handout
    for cell in nb.cells:
        if _handouts.slide_type(cell) == "notes" and len(cell.source) > 40:
            assert _squash(cell.source[:40]) not in _squash(text), f"speaker notes in {pdf.name}"
    # every figure the notebook stores (a matplotlib figure is one raster image)
    images = _images_by_page(pdf)
    assert sum(images.values()) >= _count_pngs(nb), (
        f"{pdf.name} holds {sum(images.values())} figures, the notebook stores {_count_pngs(nb)}"
    )


@pytest.mark.browser
def test_a_handout_page_shows_a_figure(handouts, tmp_path):
    """Rendered to pixels, the page with the largest figure shows a figure: a black axes
    spine (a horizontal dark line of 2.5 in or more, which text never makes) with
    coloured curves above it (between the spines of a framed axes)."""
    pdf = handouts["02_catmull_rom"]
    areas = _images_by_page(pdf, area=True)
    page = max(areas.items(), key=lambda kv: kv[1])[0]
    assert areas
    figure = _figure_evidence(pdf, page, tmp_path)
    # framed axes: the band between the top and bottom spines; open axes (left and bottom
    # spines, as the demos draw them): the bottom spine is there, drawn as a figure is
    assert figure["spine_rows"] >= 1 and figure["colour"] > 0.005, f"page {page} shows no figure: {figure}"


def _figure_evidence(pdf, page, tmp_path, dpi=80) -> dict:
    """The band between the first and last row holding a dark run of >= 2.5 in (the
    axes' spines): its height (px at 80 dpi) and the share of colour pixels in it."""
    from PIL import Image

    stem = tmp_path / f"page{page}"
    _run("pdftoppm", "-r", str(dpi), "-f", str(page), "-l", str(page), "-png", "-singlefile", str(pdf), str(stem))
    rgb = np.asarray(Image.open(f"{stem}.png").convert("RGB")).astype(int)
    dark = rgb.max(axis=-1) < 90
    rows = np.flatnonzero([_longest_run(row[None, :]) >= 2.5 * dpi for row in dark])
    if len(rows) == 0:
        return {"axes_height": 0, "spine_rows": 0, "colour": 0.0}
    top = rows[0] if rows[-1] - rows[0] >= 10 else max(0, rows[-1] - 2 * dpi)  # framed or open
    band = rgb[top:rows[-1] + 1]
    return {
        "spine_rows": int(len(rows)),
        "axes_height": int(rows[-1] - top),
        "colour": float(((band.max(axis=-1) - band.min(axis=-1)) > 80).mean()),
    }


def _longest_run(mask) -> int:
    best = 0
    for row in mask:
        padded = np.concatenate([[0], row.astype(np.int8), [0]])
        edges = np.flatnonzero(np.diff(padded))
        if len(edges):
            best = max(best, int((edges[1::2] - edges[::2]).max()))
    return best


@pytest.mark.browser
def test_handout_refuses_network_resources(handouts, tmp_path):
    """A page that asks for anything but its own files and MathJax is refused."""
    from playwright.sync_api import sync_playwright

    html = tmp_path / "x.html"
    html.write_text(
        "<html><head><script>window.handoutMath = {done: true, errors: []};</script></head>"
        "<body><img src='https://example.org/logo.png'></body></html>"
    )

    def refused():
        with sync_playwright() as pw:
            browser = _handouts._launch(pw)
            try:
                with pytest.raises(RuntimeError, match="non-local resources.*example.org"):
                    _handouts.print_pdf(browser, html, tmp_path / "x.pdf", "x")
            finally:
                browser.close()

    _handouts.off_event_loop(refused)
