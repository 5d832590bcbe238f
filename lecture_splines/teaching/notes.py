"""Speaker notes of the decks as PDFs (``make notes``).

``python -m lecture_splines.teaching.notes [--out notes] [NOTEBOOK ...]`` writes
``notes/NN_name.pdf`` for each topic notebook; by default both languages: the English
decks (``notebooks/0[1-6]_*.ipynb``) to ``notes/``, the Polish ones to ``notes/pl/``.
Nothing is executed: the thumbnails show the stored outputs.

The deck's slides are read from the cell metadata as jupyterlab-slideshow reads it
(CONTRIBUTING.md, "Notebook conventions"): the first cell and every ``slide`` or
``subslide`` cell start a slide; ``skip`` cells are not shown; ``notes`` cells are the
speaker notes of the slide they are on. For each slide, in order, the PDF gives its
number and title (its first heading; a slide without one continues the title of the
slide before), a thumbnail of the slide and its notes.

Thumbnails come from the handout renderer (:mod:`lecture_splines.teaching.handouts`:
nbconvert's HTML of the notebook as the handout shows it, code only where it is the
lesson, MathJax from the installed files, headless Chromium): the notebook is typeset
once and each slide's cells are cut out of the page as one screenshot.
"""
from __future__ import annotations

import base64
import re
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from . import handouts

THUMB_WIDTH = 1000  # CSS px of the page the thumbnails are cut from
THUMB_MAX_HEIGHT = 900  # CSS px; a taller slide is cut off at this height (and marked)
WORDS = {
    "en": {"notes": "speaker notes", "none": "(no notes)", "cont": "(continued)", "slide": "slide"},
    "pl": {"notes": "notatki prowadzącego", "none": "(brak notatek)", "cont": "(cd.)", "slide": "slajd"},
}


@dataclass
class Slide:
    number: int
    title: str = ""
    cells: list[str] = field(default_factory=list)  # ids of the cells shown on the slide
    notes: list[str] = field(default_factory=list)  # markdown of its notes cells


def language(nb) -> str:
    return nb.metadata.get("lecture_splines", {}).get("language", "en")


def _heading(source: str) -> str:
    m = re.search(r"^#+\s+(.+)$", source, re.M)
    return m.group(1).strip() if m else ""


def slides(nb) -> list[Slide]:
    """The deck's slides in order (see the module docstring)."""
    if not nb.cells:
        raise ValueError("nb: the notebook has no cells")
    words = WORDS.get(language(nb), WORDS["en"])
    out: list[Slide] = []
    for i, cell in enumerate(nb.cells):
        kind = handouts.slide_type(cell)
        if i == 0 or kind in ("slide", "subslide"):
            out.append(Slide(len(out) + 1))
        slide = out[-1]
        if kind == "notes":
            slide.notes.append(cell.source.strip())
            continue
        if kind == "skip" or (cell.cell_type == "code" and not cell.source.strip()):
            continue
        if not cell.get("id"):
            raise ValueError(f"nb: cell {i} has no id (nbformat 4.5 cell ids are needed)")
        slide.cells.append(cell.id)
        if not slide.title and cell.cell_type == "markdown":
            slide.title = _heading(cell.source)
    base = ""
    for slide in out:
        if slide.title:
            base = slide.title
        else:
            slide.title = f"{base} {words['cont']}" if base else f"{words['slide']} {slide.number}"
    return out


# In-page: the box around a slide's cells (union of their rectangles), in page pixels.
_BOX_JS = r"""(ids) => {
  const boxes = ids.map(id => document.getElementById('cell-id=' + id)).filter(e => e)
    .map(e => e.getBoundingClientRect()).filter(r => r.height > 0);
  if (!boxes.length) return null;
  const top = Math.min(...boxes.map(r => r.top)), bottom = Math.max(...boxes.map(r => r.bottom));
  const left = Math.min(...boxes.map(r => r.left)), right = Math.max(...boxes.map(r => r.right));
  return {x: left + scrollX, y: top + scrollY, width: right - left, height: bottom - top};
}"""

# The thumbnails' page: the deck's proportions, not the handout's A4 print styles.
_THUMB_CSS = """
body { font-size: 16px !important; --jp-content-font-size1: 16px; --jp-code-font-size: 14px;
       padding: 12px !important; background: white; }
.jp-Cell { break-inside: auto; }
"""


def thumbnails(browser, nb, slide_list: list[Slide], tmp: Path, name: str) -> list[bytes | None]:
    """A PNG of each slide as the handout renderer draws its cells (None: nothing shown)."""
    html_path = tmp / f"{name}-slides.html"
    html_path.write_text(handouts.to_html(handouts.prepare(nb), name), encoding="utf-8")
    page = handouts.typeset_page(browser, html_path, viewport={"width": THUMB_WIDTH, "height": 800})
    try:
        page.add_style_tag(content=_THUMB_CSS)
        page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        shots = []
        for slide in slide_list:
            box = page.evaluate(_BOX_JS, slide.cells)
            if box is None:
                shots.append(None)
                continue
            box["height"] = min(box["height"], THUMB_MAX_HEIGHT)
            shots.append(page.screenshot(clip=box, full_page=True, type="png"))
        return shots
    finally:
        page.close()


def notes_notebook(nb, slide_list: list[Slide], shots: list[bytes | None]):
    """A notebook to print: per slide its number and title, the thumbnail, the notes."""
    words = WORDS.get(language(nb), WORDS["en"])
    cells = [nbformat.v4.new_markdown_cell(f"# {handouts.title(nb)}: {words['notes']}")]
    for slide, png in zip(slide_list, shots):
        body = [f"## {slide.number}. {slide.title}"]
        if png is not None:
            data = base64.b64encode(png).decode()
            body.append(f'<img class="ls-thumb" alt="{words["slide"]} {slide.number}" '
                        f'src="data:image/png;base64,{data}">')
        body.append("\n\n".join(slide.notes) if slide.notes else f"*{words['none']}*")
        cells.append(nbformat.v4.new_markdown_cell("\n\n".join(body)))
    out = nbformat.v4.new_notebook(cells=cells)
    out.metadata["lecture_splines"] = {"language": language(nb)}
    return out


_NOTES_CSS = """
<style>
  .ls-thumb { display: block; max-width: 62%; max-height: 95mm; border: 1px solid #999; margin: 4px 0 8px; }
  .jp-RenderedMarkdown h2 { font-size: 13pt; margin-top: 6mm; }
</style>
"""


def build(notebooks, out_dir: Path, log=print) -> list[Path]:
    """Write ``out_dir/<stem>.pdf`` (the speaker notes) for each notebook; return the paths."""
    return handouts.off_event_loop(_build, notebooks, out_dir, log)


def _build(notebooks, out_dir, log):
    notebooks, sync_playwright = handouts.checked_notebooks(notebooks, "notes")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(prefix="notes-") as tmp, sync_playwright() as pw:
        browser = handouts._launch(pw)
        try:
            for path in notebooks:
                t0 = time.perf_counter()
                nb = nbformat.read(path, as_version=4)
                slide_list = slides(nb)
                shots = thumbnails(browser, nb, slide_list, Path(tmp), path.stem)
                html = handouts.to_html(notes_notebook(nb, slide_list, shots), path.stem)
                html = html.replace("</head>", _NOTES_CSS + "</head>", 1)
                html_path = Path(tmp) / f"{path.stem}-notes.html"
                html_path.write_text(html, encoding="utf-8")
                pdf_path = out_dir / f"{path.stem}.pdf"
                handouts.print_pdf(browser, html_path, pdf_path, path.name)
                written.append(pdf_path)
                log(f"{pdf_path}  ({len(slide_list)} slides, {time.perf_counter() - t0:.1f} s)")
        finally:
            browser.close()
    return written


def main(argv=None) -> int:
    return handouts.both_languages_cli(build, argv, __doc__.split("\n\n")[0], "notes", "notes")


if __name__ == "__main__":
    sys.exit(main())
