"""PDF handouts of the topic notebooks, from their stored outputs (``make handouts``).

``python -m lecture_splines.teaching.handouts [--out handouts] [NOTEBOOK ...]`` writes
``handouts/NN_name.pdf`` for each notebook; by default both languages: the English
topic notebooks (``notebooks/0[1-6]_*.ipynb``) to ``handouts/``, the Polish ones
(``notebooks/pl/0[1-6]_*.ipynb``) to ``handouts/pl/``.
Nothing is executed: the handout shows what the notebook stores.

What a handout shows follows the cell metadata of CONTRIBUTING.md ("Notebook
conventions"):

- every markdown cell except speaker notes (``slideshow.slide_type == "notes"``);
- a code cell's source only when it is the lesson (the cell tag ``lesson-code``, a few
  per notebook; such a cell is never collapsed): every other code cell (collapsed with
  ``jupyter.source_hidden``, or set-up code for a reader, ``slide_type == "skip"``) shows
  its outputs only;
- a demo's static figure (the stored ``image/png`` of the figure widget) instead of
  live controls: widget views and the text reprs of widgets (``VBox(children=...``)
  are dropped.

The notebook becomes HTML with nbconvert's ``lab`` template (no require.js, no widget
or Mermaid scripts, MathJax 2.7 from the installed ``jupyter-server-mathjax``:
HTML-CSS output with its STIX-Web fonts), and headless Chromium (Playwright,
``/usr/bin/chromium``) prints it to A4 once MathJax has typeset every formula; a TeX
error is an error. The page may load only the installed files: any other request is
refused and reported, so a handout never depends on the network.
"""
from __future__ import annotations

import argparse
import asyncio
import concurrent.futures
import copy
import re
import sys
import tempfile
import time
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
PL_NOTEBOOKS = NOTEBOOKS / "pl"
TOPIC_GLOB = "0[1-6]_*.ipynb"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
MATHJAX_TIMEOUT = 120  # s for one notebook's formulas (typically a few seconds)
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
# The page and MathJax are served to Chromium from disk by request interception under
# this made-up origin (``.invalid`` never resolves): fonts load as from a web server
# (file:// pages may not load web fonts), and no request ever leaves the machine.
ORIGIN = "http://handout.invalid"

# The text repr of a widget: ``VBox(children=(...``, ``Figure(800x520)`` (the demos' figure).
_WIDGET_REPR = re.compile(
    r"^(VBox|HBox|Box|GridBox|Tab|Accordion|Stack|Output|HTML|HTMLMath|Label|Button|"
    r"\w*Slider|\w*Text|Dropdown|ToggleButtons?|Checkbox|RadioButtons|SelectMultiple|"
    r"Select|Play|Canvas|FastCanvas|Figure|Toolbar|interactive)\("
)
_NBVAL_COMMENT = re.compile(r"^\s*#\s*NBVAL_\w+\s*\n?", re.M)


# --------------------------------------------------------------------------- notebook


def slide_type(cell) -> str | None:
    return (cell.get("metadata", {}).get("slideshow") or {}).get("slide_type")


def source_hidden(cell) -> bool:
    return bool((cell.get("metadata", {}).get("jupyter") or {}).get("source_hidden"))


LESSON_CODE = "lesson-code"  # the cell tag of code that is the lesson


def is_lesson_code(cell) -> bool:
    return cell.get("cell_type") == "code" and LESSON_CODE in (cell.get("metadata", {}).get("tags") or [])


def is_widget_repr(output) -> bool:
    """A display of a widget whose only static content is its text repr."""
    data = output.get("data") or {}
    text = data.get("text/plain", "")
    text = "".join(text) if isinstance(text, list) else text
    return set(data) - {WIDGET_VIEW} <= {"text/plain"} and bool(_WIDGET_REPR.match(text))


def _handout_outputs(outputs):
    kept = []
    for out in outputs:
        out = copy.deepcopy(out)
        data = out.get("data")
        if data is not None:
            if is_widget_repr(out):
                continue
            data.pop(WIDGET_VIEW, None)
            if "image/png" in data:
                # the figure's static fallback: the PNG, not an HTML wrapper or the text repr.
                for mime in ("text/html", "text/plain"):
                    data.pop(mime, None)
            if not data:
                continue
        kept.append(out)
    return kept


def prepare(nb):
    """A copy of ``nb`` holding what the handout shows (see the module docstring)."""
    nb = copy.deepcopy(nb)
    nb.metadata.pop("widgets", None)  # no widget state, no widget manager script
    cells = []
    for cell in nb.cells:
        kind = slide_type(cell)
        if kind == "notes":
            continue
        if cell.cell_type == "code":
            if not cell.source.strip():
                continue
            cell.outputs = _handout_outputs(cell.get("outputs", []))
            cell.source = _NBVAL_COMMENT.sub("", cell.source)
            if not is_lesson_code(cell):
                cell.metadata.setdefault("transient", {})["remove_source"] = True
                if not cell.outputs:
                    continue
        cells.append(cell)
    nb.cells = cells
    return nb


def title(nb) -> str:
    """The notebook's title: the text of its first markdown heading."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            m = re.search(r"^#+\s+(.+)$", cell.source, re.M)
            if m:
                return re.sub(r"[*_`]", "", m.group(1)).strip()
    raise ValueError("the notebook has no markdown heading to take its title from")


# --------------------------------------------------------------------------- HTML


def mathjax_dir() -> Path:
    try:
        import jupyter_server_mathjax
    except ImportError as exc:  # pragma: no cover - a dependency of the package
        raise RuntimeError("jupyter-server-mathjax is not installed (pip install -e .)") from exc
    path = Path(jupyter_server_mathjax.__file__).parent / "static"
    if not (path / "MathJax.js").exists():
        raise RuntimeError(f"MathJax.js not found in {path}")
    return path


# MathJax 2 reads a ``window.MathJax`` object defined before MathJax.js as its config.
# jupyter-server-mathjax ships one combined configuration (TeX-AMS-MML_HTMLorMML-full:
# TeX input with AMS, HTML-CSS output) and the STIX-Web web fonts only.
_TEMPLATE = r"""{%- extends 'lab/index.html.j2' -%}
{%- block html_head_js -%}{%- endblock html_head_js -%}
{% block jupyter_widgets %}{% endblock jupyter_widgets %}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{%- block html_head_js_mathjax -%}
<script>
window.handoutMath = {done: false, errors: []};
window.MathJax = {
  TeX: {equationNumbers: {autoNumber: "none"}},
  tex2jax: {
    inlineMath: [["$", "$"], ["\\(", "\\)"]],
    displayMath: [["$$", "$$"], ["\\[", "\\]"]],
    processEscapes: true, processEnvironments: true
  },
  "HTML-CSS": {availableFonts: ["STIX-Web"], preferredFont: "STIX-Web", webFont: "STIX-Web",
               imageFont: null, linebreaks: {automatic: false}},
  showMathMenu: false, messageStyle: "none", menuSettings: {zoom: "None"},
  AuthorInit: function () {
    MathJax.Hub.Register.MessageHook("TeX Jax - parse error", function (m) {
      window.handoutMath.errors.push(String(m[1]) + " in " + String(m[2]));
    });
    MathJax.Hub.Register.MessageHook("Math Processing Error", function (m) {
      window.handoutMath.errors.push("Math Processing Error: " + String(m[2]));
    });
    MathJax.Hub.Register.StartupHook("End", function () {
      MathJax.Hub.Queue(function () { window.handoutMath.done = true; });
    });
  }
};
</script>
<script src="{{ resources.handout_mathjax }}"></script>
{%- endblock html_head_js_mathjax -%}
{% block extra_css %}
<style>
  @page { size: A4; margin: 14mm 14mm 16mm 14mm; }
  html, body, main { margin: 0 !important; padding: 0 !important; max-width: none !important; }
  body { font-size: 11pt; --jp-content-font-size1: 11pt; --jp-code-font-size: 9pt; }
  .jp-Notebook { padding: 0 !important; }
  .jp-Cell { break-inside: avoid-page; padding: 2px 0 !important; }
  .jp-InputPrompt, .jp-OutputPrompt, .jp-InputArea-prompt, .jp-OutputArea-prompt,
  .jp-Collapser { display: none !important; }
  .jp-OutputArea-output img { max-width: 100%; height: auto; }
  .jp-RenderedMarkdown h1, .jp-RenderedMarkdown h2, .jp-RenderedMarkdown h3 { break-after: avoid-page; }
  pre, .jp-InputArea-editor pre, .jp-OutputArea-output pre {
    white-space: pre-wrap !important; overflow-wrap: anywhere; }
  .jp-RenderedHTMLCommon table { table-layout: auto; max-width: 100%; font-size: 9pt; }
  .jp-RenderedHTMLCommon td, .jp-RenderedHTMLCommon th { overflow-wrap: anywhere; }
</style>
{% endblock extra_css %}
"""


def to_html(nb, name: str) -> str:
    """Standalone HTML of the prepared notebook (loads MathJax from the installed files)."""
    import jinja2
    from nbconvert import HTMLExporter

    exporter = HTMLExporter(
        template_name="lab",
        extra_loaders=[jinja2.DictLoader({"handout.html.j2": _TEMPLATE})],
        template_file="handout.html.j2",
        exclude_anchor_links=True,
    )
    resources = {
        "metadata": {"name": name},
        "language_code": nb.metadata.get("lecture_splines", {}).get("language", "en"),
        "handout_mathjax": f"{ORIGIN}/mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full",
    }
    html, _ = exporter.from_notebook_node(nb, resources=resources)
    return html


# --------------------------------------------------------------------------- PDF


def _launch(playwright):
    if not Path(CHROMIUM).exists():
        raise RuntimeError(f"{CHROMIUM} not found (apt-get install chromium fonts-dejavu-core)")
    return playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)


def print_pdf(browser, html_path: Path, pdf_path: Path, label: str) -> None:
    """Print ``html_path`` to ``pdf_path`` once MathJax has typeset every formula.

    ``label`` (the notebook's file name) is printed in the footer with the page number."""
    page = typeset_page(browser, html_path)
    try:
        footer = (
            '<div style="font-size:8pt;width:100%;padding:0 14mm;display:flex;'
            'justify-content:space-between;color:#555">'
            f"<span>{_escape(label)}</span>"
            '<span><span class="pageNumber"></span> / <span class="totalPages"></span></span></div>'
        )
        page.pdf(path=str(pdf_path), format="A4", print_background=True,
                 display_header_footer=True, header_template="<span></span>",
                 footer_template=footer, prefer_css_page_size=True)
    finally:
        page.close()


def typeset_page(browser, html_path: Path, viewport: dict | None = None):
    """A new page showing ``html_path`` (local files only) once MathJax has typeset every
    formula; the caller closes it. A TeX error or a non-local request is an error."""
    roots = {"/page/": html_path.parent.resolve(), "/mathjax/": mathjax_dir().resolve()}
    refused: list[str] = []

    def route(r):
        url = r.request.url.split("?", 1)[0].split("#", 1)[0]
        if url.startswith("data:"):
            return r.continue_()
        for prefix, root in roots.items():
            if url.startswith(ORIGIN + prefix):
                path = (root / url[len(ORIGIN + prefix):]).resolve()
                if path.is_relative_to(root) and path.is_file():
                    return r.fulfill(path=str(path))
        refused.append(r.request.url)
        return r.abort()

    page = browser.new_page(viewport=viewport) if viewport else browser.new_page()
    try:
        page.route("**/*", route)
        page.goto(f"{ORIGIN}/page/{html_path.name}", wait_until="load")
        try:
            page.wait_for_function("() => window.handoutMath && window.handoutMath.done",
                                   timeout=MATHJAX_TIMEOUT * 1000, polling=100)
        except Exception as exc:
            raise RuntimeError(f"{html_path.name}: MathJax did not finish within {MATHJAX_TIMEOUT} s "
                               f"(MathJax loaded: {page.evaluate('() => !!(window.MathJax && window.MathJax.Hub)')}; "
                               f"refused requests: {refused})") from exc
        errors = page.evaluate(
            "() => window.handoutMath.errors.concat("
            "[...document.querySelectorAll('.MathJax_Error, .MathJax_SVG merror, [data-mjx-error]')]"
            ".map(e => 'error shown: ' + e.textContent.slice(0, 200)))"
        )
        if errors:
            raise RuntimeError(f"{html_path.name}: MathJax could not typeset: {errors[:5]}")
        if refused:
            raise RuntimeError(f"{html_path.name}: the page asked for non-local resources: {refused[:5]}")
    except BaseException:
        page.close()
        raise
    return page


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def off_event_loop(fn, *args, **kwargs):
    """``fn(*args, **kwargs)``, in a thread of its own where an asyncio loop runs here.

    Playwright's sync API refuses to start inside a running asyncio loop: in a Jupyter
    kernel, or in a process where another ``sync_playwright()`` is open (the browser
    tests' session). A worker thread has no loop, so the handouts build there.
    """
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return fn(*args, **kwargs)
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        return pool.submit(fn, *args, **kwargs).result()


def build(notebooks, out_dir: Path, log=print) -> list[Path]:
    """Write ``out_dir/<stem>.pdf`` for each notebook; return the PDF paths.

    Works from a notebook too (see :func:`off_event_loop`).
    """
    return off_event_loop(_build, notebooks, out_dir, log)


def checked_notebooks(notebooks, what: str):
    """The notebooks as paths (ValueError if none or one is missing) and Playwright's
    ``sync_playwright`` (RuntimeError naming ``what`` if it is not installed)."""
    notebooks = [Path(p) for p in notebooks]
    if not notebooks:
        raise ValueError("notebooks: no notebook given")
    missing = [str(p) for p in notebooks if not p.is_file()]
    if missing:
        raise ValueError(f"notebooks: not found: {missing}")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as exc:
        raise RuntimeError(f"Python playwright is needed for the {what} (pip install -e '.[teach]')") from exc
    return notebooks, sync_playwright


def _build(notebooks, out_dir, log):
    notebooks, sync_playwright = checked_notebooks(notebooks, "handouts")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(prefix="handouts-") as tmp, sync_playwright() as pw:
        browser = _launch(pw)
        try:
            for path in notebooks:
                t0 = time.perf_counter()
                nb = nbformat.read(path, as_version=4)
                html_path = Path(tmp) / f"{path.stem}.html"
                html_path.write_text(to_html(prepare(nb), path.stem), encoding="utf-8")
                pdf_path = out_dir / f"{path.stem}.pdf"
                print_pdf(browser, html_path, pdf_path, path.name)
                written.append(pdf_path)
                log(f"{pdf_path}  ({time.perf_counter() - t0:.1f} s)")
        finally:
            browser.close()
    return written


def both_languages_cli(build_fn, argv, description: str, default_out: str, label: str) -> int:
    """The command line of ``make handouts`` and ``make notes``: the notebooks given, or
    by default the English topic notebooks into ``OUT`` and the Polish ones into
    ``OUT/pl``, each through ``build_fn(notebooks, out_dir)``."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("notebooks", nargs="*", type=Path,
                        help=f"notebooks (default: notebooks/{TOPIC_GLOB} and notebooks/pl/{TOPIC_GLOB})")
    parser.add_argument("--out", type=Path, default=Path(default_out), help="output folder")
    args = parser.parse_args(argv)
    if args.notebooks:
        jobs = [(args.notebooks, args.out)]
    else:
        jobs = [(sorted(NOTEBOOKS.glob(TOPIC_GLOB)), args.out),
                (sorted(PL_NOTEBOOKS.glob(TOPIC_GLOB)), args.out / "pl")]
    try:
        for notebooks, out in jobs:
            build_fn(notebooks, out)
    except (ValueError, RuntimeError) as exc:
        print(f"{label}: {exc}", file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    return both_languages_cli(build, argv, __doc__.split("\n\n")[0], "handouts", "handouts")


if __name__ == "__main__":
    sys.exit(main())
