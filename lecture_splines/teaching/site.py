"""The course as a static website, offline (``make site``).

``python -m lecture_splines.teaching.site [--out site] [--handouts handouts]`` writes

- ``site/en/`` and ``site/pl/``: one jupyter-book 1.x (Sphinx) build per language, each
  with its interface in its language, its course map (``00_index``) as the home page and
  a link to the other language on every page;
- ``site/index.html``: the entry page (both languages, the Polish one first);
- ``site/_mathjax/``: MathJax 3, used by every page (no CDN);
- the handout PDFs (``make handouts``) beside the pages, and the exercises as
  downloadable notebooks (never the solutions).

Nothing is executed: each page shows what its notebook stores. What a page shows is
what the handout shows (:func:`lecture_splines.teaching.handouts.prepare`: no speaker
notes, no widget views, a demo as its static figure), except that code the handout
leaves out is folded on the page ("Show code") instead of removed, and each demo gets a
line saying how to run it live.

MathJax 3 is not a Python package: the first ``make site`` downloads the npm tarball
``mathjax@3.2.2`` from the npm registry once, checks its SHA-512 and keeps its ``es5``
folder in ``.venv/share/lecture-splines/mathjax3``; every later build is offline.
"""
from __future__ import annotations

import argparse
import base64
import copy
import hashlib
import html
import io
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
import urllib.request
from pathlib import Path

import nbformat

from . import handouts as _handouts

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
LANGUAGES = ("pl", "en")  # the Polish edition first: the class is Polish
MATHJAX_VERSION = "3.2.2"
MATHJAX_URL = f"https://registry.npmjs.org/mathjax/-/mathjax-{MATHJAX_VERSION}.tgz"
MATHJAX_SHA512 = "Bt+SSVU8eBG27zChVewOicYs7Xsdt40qm4+UpHyX7k0/O9NliPc+x77k1/FEsPsjKPZGJvtRZM1vO+geW0OhGw=="
MATHJAX_DIR = Path(sys.prefix) / "share" / "lecture-splines" / f"mathjax{MATHJAX_VERSION.split('.')[0]}"
MATHJAX_ENTRY = "tex-chtml-full.js"  # every TeX package in one file: no request per extension
WIDGET_VIEW = _handouts.WIDGET_VIEW

#: what the site says, per language (the site is built by the lecturer's tools, not read
#: in a kernel: its few words live here rather than in the package's catalogue)
WORDS = {
    "en": {
        "title": "Cubic splines: the course",
        "other": "pl", "other_name": "Polski", "switch": "Ta strona po polsku",
        "live": "**Live in JupyterLab:** this demo is its static figure here. To move its "
                "controls, run the notebook: `make lab`, open `{name}`, *Run → Run All Cells*.",
        "exercises_title": "Exercises",
        "exercises_intro": "The exercises of each topic, as notebooks to download and run in "
                           "JupyterLab (`make lab`; or `make exercises` in the repository gives "
                           "your own copy in `student/`). Put your student number in the first "
                           "cell, then work from the top. The solutions are not on this site.",
        "handouts_title": "Handouts (PDF)",
        "handout": "Handout of this lesson (PDF)",
        "show_code": "Show code", "hide_code": "Hide code",
        "solutions": "in the repository, not on this site",
    },
    "pl": {
        "title": "Funkcje sklejane trzeciego stopnia: kurs",
        "other": "en", "other_name": "English", "switch": "This page in English",
        "live": "**Na żywo w JupyterLab:** tutaj to demo jest statycznym rysunkiem. Aby poruszać "
                "suwakami, uruchom notatnik: `make lab-pl`, otwórz `{name}`, *Uruchom → Uruchom "
                "wszystkie komórki*.",
        "exercises_title": "Ćwiczenia",
        "exercises_intro": "Ćwiczenia do każdego tematu: notatniki do pobrania i uruchomienia w "
                           "JupyterLab (`make lab-pl`; w repozytorium `make exercises EDITION=pl` "
                           "tworzy własną kopię w `student/`). Wpisz numer indeksu w pierwszej "
                           "komórce i rozwiązuj od początku. Rozwiązań nie ma na tej stronie.",
        "handouts_title": "Materiały PDF",
        "handout": "Materiały do tej lekcji (PDF)",
        "show_code": "Pokaż kod", "hide_code": "Ukryj kod",
        "solutions": "w repozytorium, nie na tej stronie",
    },
}


def source_dir(language: str) -> Path:
    return NOTEBOOKS if language == "en" else NOTEBOOKS / language


# ---------------------------------------------------------------------- MathJax


def mathjax(log=print) -> Path:
    """The local MathJax 3 ``es5`` folder; downloaded (and checked) the first time."""
    entry = MATHJAX_DIR / "es5" / MATHJAX_ENTRY
    if entry.exists():
        return MATHJAX_DIR / "es5"
    log(f"site: downloading MathJax {MATHJAX_VERSION} once from the npm registry ...")
    try:
        with urllib.request.urlopen(MATHJAX_URL, timeout=120) as resp:
            data = resp.read()
    except OSError as exc:
        raise RuntimeError(f"MathJax {MATHJAX_VERSION} is not installed in {MATHJAX_DIR} and "
                           f"could not be downloaded from {MATHJAX_URL}: {exc}") from exc
    digest = base64.b64encode(hashlib.sha512(data).digest()).decode()
    if digest != MATHJAX_SHA512:
        raise RuntimeError(f"the MathJax tarball from {MATHJAX_URL} has SHA-512 {digest}, "
                           f"expected {MATHJAX_SHA512}")
    tmp = MATHJAX_DIR.with_name(MATHJAX_DIR.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        members = [m for m in tar.getmembers()
                   if m.name.startswith("package/es5/") and (m.isfile() or m.isdir())
                   and not m.name.startswith("package/es5/sre/")]  # speech rules: unused
        for m in members:
            m.name = m.name[len("package/"):]
        tar.extractall(tmp, members=members, filter="data")
    shutil.rmtree(MATHJAX_DIR, ignore_errors=True)
    tmp.rename(MATHJAX_DIR)
    return MATHJAX_DIR / "es5"


# ---------------------------------------------------------------------- pages


_LINK = re.compile(r"(!?)\[([^\]]*)\]\(([^)\s]*)\)")


def rewrite_links(markdown: str, language: str) -> str:
    """Links that point outside the site's pages: the other edition's course map becomes
    its page on the site; exercises go to the exercises page; solutions and other files
    of the repository lose their link (their text stays)."""
    w = WORDS[language]

    def sub(m):
        bang, text, target = m.groups()
        if bang or re.match(r"[a-z]+:", target) or target.startswith("#"):
            return m.group(0)  # images, web addresses, anchors
        path = target.split("#", 1)[0]
        if path in ("pl/00_index.ipynb", "../00_index.ipynb"):
            return f'<a href="../{w["other"]}/00_index.html">{_inline(text)}</a>'
        if path.startswith("exercises"):
            return f"[{text}](exercises.md)"
        if path.startswith("solutions"):
            return f"{text} ({w['solutions']})"
        if "/" not in path and path.endswith(".ipynb") and (source_dir(language) / path).exists():
            return m.group(0)
        return text
    return _LINK.sub(sub, markdown)


def _inline(text: str) -> str:
    """A link's Markdown text as HTML (code spans kept)."""
    parts = re.split(r"(`[^`]*`)", text)
    return "".join(f"<code>{html.escape(p[1:-1])}</code>" if p.startswith("`") else html.escape(p)
                   for p in parts)


def is_demo(cell) -> bool:
    """A cell that shows live controls (a widget view, or the text repr of widgets that a
    notebook executed without a frontend stores)."""
    return cell.cell_type == "code" and any(
        WIDGET_VIEW in (o.get("data") or {}) or _handouts.is_widget_repr(o)
        for o in cell.get("outputs", []))


def page(nb, name: str, language: str, handout: str | None = None):
    """The notebook as the site shows it (see the module docstring)."""
    w = WORDS[language]
    demos = {i for i, c in enumerate(nb.cells) if is_demo(c)}
    marked = copy.deepcopy(nb)
    for i, cell in enumerate(marked.cells):
        cell.metadata["_site_demo"] = i in demos
    shown = _handouts.prepare(marked)
    cells = []
    for cell in shown.cells:
        demo = cell.metadata.pop("_site_demo", False)
        if cell.cell_type == "markdown":
            cell.source = rewrite_links(cell.source, language)
        elif cell.metadata.get("transient", {}).pop("remove_source", False):
            tags = cell.metadata.setdefault("tags", [])
            if "hide-input" not in tags:
                tags.append("hide-input")
        cell.metadata.pop("transient", None)
        cells.append(cell)
        if demo:
            cells.append(nbformat.v4.new_markdown_cell(w["live"].format(name=name)))
        if handout and len(cells) == 1 and cell.cell_type == "markdown":
            cells.append(nbformat.v4.new_markdown_cell(
                f'<p class="ls-handout"><a href="{handout}">{html.escape(w["handout"])}</a></p>'))
    shown.cells = cells
    shown.metadata.pop("widgets", None)
    return shown


def _exercises_page(language: str, exercises: list[Path]) -> str:
    w = WORDS[language]
    lines = [f"# {w['exercises_title']}", "", w["exercises_intro"], ""]
    for path in exercises:
        lines.append(f"- {{download}}`{path.name} <exercises/{path.name}>`")
    return "\n".join(lines) + "\n"


def _config(language: str, mathjax_url: str) -> dict:
    w = WORDS[language]
    switch = f'<a href="../{w["other"]}/00_index.html">{html.escape(w["switch"])} →</a>'
    return {
        "title": w["title"],
        "author": "lecture-splines",
        "only_build_toc_files": True,
        "execute": {"execute_notebooks": "off"},
        "html": {"use_repository_button": False, "use_edit_page_button": False,
                 "use_issues_button": False},
        "launch_buttons": {"notebook_interface": "jupyterlab", "binderhub_url": "",
                           "thebe": False, "colab_url": "", "jupyterhub_url": ""},
        "sphinx": {"config": {
            "language": language,
            "mathjax_path": mathjax_url,
            "html_show_copyright": False,
            "html_last_updated_fmt": None,
            "nb_ipywidgets_js": {},  # no widget manager from a CDN: the demos are figures
            "nb_code_prompt_show": w["show_code"], "nb_code_prompt_hide": w["hide_code"],
            "nb_render_markdown_format": "myst",  # $...$ in printed Markdown (tables of conditions)
            "html_theme_options": {"use_download_button": True, "use_fullscreen_button": False,
                                   "show_navbar_depth": 1, "announcement": switch,
                                   "extra_footer": switch, "home_page_in_toc": True},
            "suppress_warnings": ["myst.header", "mystnb.unknown_mime_type"],
        }},
    }


def _toc(notebooks: list[Path], with_exercises: bool, with_handouts: bool) -> dict:
    chapters = [{"file": p.stem} for p in notebooks[1:]]
    if with_exercises:
        chapters.append({"file": "exercises"})
    return {"format": "jb-book", "root": notebooks[0].stem, "chapters": chapters}


def stage(language: str, out: Path, handouts: Path | None) -> Path:
    """Write the book's sources for one language into ``out``; return it."""
    import yaml

    src = source_dir(language)
    notebooks = sorted(src.glob("0[0-6]_*.ipynb"))
    if not notebooks or notebooks[0].name != "00_index.ipynb":
        raise ValueError(f"no course map 00_index.ipynb in {src}")
    out.mkdir(parents=True, exist_ok=True)
    handout_dir = None
    if handouts is not None:
        handout_dir = handouts if language == "en" else handouts / language
    for path in notebooks:
        nb = nbformat.read(path, as_version=4)
        pdf = None
        if handout_dir is not None and (handout_dir / f"{path.stem}.pdf").exists():
            pdf = f"handouts/{path.stem}.pdf"
        nbformat.write(page(nb, path.name, language, handout=pdf), out / path.name)
    exercises = sorted((src / "exercises").glob("*.ipynb"))
    if exercises:
        (out / "exercises").mkdir(exist_ok=True)
        for path in exercises:
            shutil.copy2(path, out / "exercises" / path.name)
        (out / "exercises.md").write_text(_exercises_page(language, exercises), encoding="utf-8")
    # MathJax sits beside the two books, outside _static (jupyter-book would add every .js
    # there to every page); Sphinx reads a relative mathjax_path from _static.
    config = _config(language, f"../../_mathjax/es5/{MATHJAX_ENTRY}")
    (out / "_config.yml").write_text(yaml.safe_dump(config, allow_unicode=True, sort_keys=False),
                                     encoding="utf-8")
    (out / "_toc.yml").write_text(yaml.safe_dump(_toc(notebooks, bool(exercises), False),
                                                 sort_keys=False), encoding="utf-8")
    return out


def _jupyter_book() -> list[str]:
    exe = Path(sys.executable).with_name("jupyter-book")
    if not exe.exists():
        raise RuntimeError("jupyter-book is not installed: make site installs it "
                           "(pip install -e '.[teach]')")
    return [str(exe)]


_ENTRY = """<!DOCTYPE html>
<html lang="pl"><head><meta charset="utf-8">
<meta http-equiv="refresh" content="0; url=pl/00_index.html">
<title>{title}</title></head>
<body><h1>{title}</h1>
<p><a href="pl/00_index.html">Po polsku</a> · <a href="en/00_index.html">In English</a></p>
</body></html>
"""


def build(out: Path = ROOT / "site", handouts: Path | None = ROOT / "handouts", log=print) -> Path:
    """Build the whole site into ``out`` (replaced); return ``out``."""
    t0 = time.perf_counter()
    es5 = mathjax(log)
    out = Path(out)
    if handouts is not None and not Path(handouts).is_dir():
        log(f"site: no handouts in {handouts} (make handouts): the pages will not link them")
        handouts = None
    with tempfile.TemporaryDirectory(prefix="site-") as tmp:
        tmp = Path(tmp)
        books = {}
        for language in LANGUAGES:
            src = stage(language, tmp / "src" / language, handouts)
            log(f"site: building {language} ...")
            run = subprocess.run(_jupyter_book() + ["build", str(src), "--path-output",
                                                    str(tmp / "build" / language), "--keep-going"],
                                 capture_output=True, text=True)
            html_dir = tmp / "build" / language / "_build" / "html"
            if run.returncode != 0 or not (html_dir / "00_index.html").exists():
                raise RuntimeError(f"jupyter-book build of the {language} site failed:\n"
                                   f"{(run.stdout + run.stderr)[-3000:]}")
            books[language] = html_dir
        for html_dir in books.values():
            _without_thebe(html_dir)
        staging = tmp / "site"
        staging.mkdir()
        for language, html_dir in books.items():
            shutil.copytree(html_dir, staging / language)
            if handouts is not None:
                pdfs = Path(handouts) if language == "en" else Path(handouts) / language
                if pdfs.is_dir():
                    (staging / language / "handouts").mkdir(exist_ok=True)
                    for pdf in sorted(pdfs.glob("*.pdf")):
                        shutil.copy2(pdf, staging / language / "handouts" / pdf.name)
        shutil.copytree(es5, staging / "_mathjax" / "es5", ignore=_mathjax_unused)
        (staging / "index.html").write_text(_ENTRY.format(title=html.escape(WORDS["pl"]["title"])),
                                            encoding="utf-8")
        shutil.rmtree(out, ignore_errors=True)
        shutil.copytree(staging, out)
    log(f"site: {out} ({_size_mb(out):.0f} MB) in {time.perf_counter() - t0:.0f} s; "
        f"open {out / 'index.html'}")
    return out


_THEBE = re.compile(r'\s*<script>const THEBE_JS_URL = [^<]*</script>|\s*<script[^>]*sphinx-thebe\.js[^>]*></script>')


def _without_thebe(html_dir: Path) -> None:
    """Drop sphinx-thebe's scripts (jupyter-book always adds the extension, twice on
    each page, with a CDN address): the site has no live code."""
    for page_path in html_dir.rglob("*.html"):
        text = page_path.read_text(encoding="utf-8")
        new = _THEBE.sub("", text)
        if new != text:
            page_path.write_text(new, encoding="utf-8")


#: what the pages load of MathJax: the combined TeX/CHTML file, its fonts, and what its
#: menu loads on demand (the accessibility tools)
MATHJAX_USED = (MATHJAX_ENTRY, "output", "ui", "a11y")


def _mathjax_unused(folder: str, names: list[str]) -> list[str]:
    if Path(folder).name == "es5":
        return [n for n in names if n not in MATHJAX_USED]
    if Path(folder).name == "output":
        return [n for n in names if n != "chtml"]
    return []


def _size_mb(path: Path) -> float:
    return sum(f.stat().st_size for f in Path(path).rglob("*") if f.is_file()) / 2**20


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "site", help="output folder (replaced)")
    parser.add_argument("--handouts", type=Path, default=ROOT / "handouts",
                        help="the PDF handouts to link (make handouts)")
    parser.add_argument("--fetch-mathjax", action="store_true",
                        help=f"only make sure MathJax {MATHJAX_VERSION} is installed (the install step)")
    args = parser.parse_args(argv)
    try:
        if args.fetch_mathjax:
            mathjax()
            return 0
        build(args.out, args.handouts)
    except (ValueError, RuntimeError) as exc:
        print(f"site: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
