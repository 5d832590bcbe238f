"""Issue 25: `make site` builds the course website, and it works with no network.

The site is built once (both languages; stand-in PDFs for the handouts, which
test_handouts.py builds for real) into a tmp dir and served to Chromium from disk under
a made-up origin (``.invalid`` never resolves). Every request outside ``site/`` is
refused and recorded, as is any request for a missing file.

On every page of both languages: no request refused or missing, no JavaScript error;
MathJax (local) has typeset every formula (no raw ``$...$``, ``\\(``, ``$$`` left in the
text, no MathJax error); every image has loaded; every link inside the site leads to a
file that exists (and, with an anchor, to an element that exists); the language switch
leads to the same page in the other language. The search finds a word of the lessons
offline, in each language.
"""
from __future__ import annotations

import mimetypes
import re
import time
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from lecture_splines.teaching import site

pytestmark = pytest.mark.browser

ORIGIN = "http://site.invalid"
RAW_MATH = re.compile(r"\\\(|\\\[|\$\$|(?<![\w$])\$[^$\s][^$\n]{0,200}?\$(?![\w$])")
TEXT_JS = """() => {
  const main = document.querySelector('main') || document.body;
  const copy = main.cloneNode(true);
  copy.querySelectorAll('pre, code, .highlight, mjx-container, script, style, .cell_input')
      .forEach(e => e.remove());
  return copy.textContent;
}"""
PAGE_JS = """() => ({
  math: document.querySelectorAll('mjx-container').length,
  errors: [...document.querySelectorAll('mjx-merror')].map(e => e.textContent).slice(0, 5),
  mathjax: !!document.querySelector('script[src*="mathjax"]'),
  images: [...document.images].filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src),
  links: [...document.querySelectorAll('a[href]')].map(a => a.href),
  lang: document.documentElement.lang,
})"""


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("site")
    handouts = tmp / "handouts"
    for language in site.LANGUAGES:
        folder = handouts if language == "en" else handouts / language
        folder.mkdir(parents=True, exist_ok=True)
        for nb in sorted(site.source_dir(language).glob("0[1-6]_*.ipynb")):
            (folder / f"{nb.stem}.pdf").write_bytes(b"%PDF-1.4\n%%EOF\n")
    t0 = time.perf_counter()
    out = site.build(tmp / "site", handouts, log=lambda *a: None)
    return out, time.perf_counter() - t0


class Served:
    """The site's files under ORIGIN; everything else refused and recorded."""

    def __init__(self, root: Path):
        self.root, self.refused, self.missing = root, [], []

    def path(self, url: str) -> Path:
        return self.root / unquote(urlsplit(url).path).lstrip("/")

    def handle(self, route):
        url = route.request.url
        if not url.startswith(ORIGIN + "/"):
            self.refused.append(url)
            return route.abort()
        path = self.path(url)
        if path.is_dir():
            path = path / "index.html"
        if not path.is_file():
            self.missing.append(url)
            return route.fulfill(status=404, body="")
        kind = mimetypes.guess_type(path.name)[0] or "application/octet-stream"
        return route.fulfill(status=200, body=path.read_bytes(), content_type=kind)


@pytest.fixture(scope="module")
def served(browser, built):
    root, _ = built
    files = Served(root)
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    context.route("**/*", files.handle)
    page = context.new_page()
    page.js_errors = []
    page.on("pageerror", lambda e: page.js_errors.append(str(e)))
    yield page, files
    context.close()


REDIRECT = re.compile(r'<meta http-equiv="refresh" content="0; url=([^"]+)"', re.I)


def _pages(root: Path) -> list[str]:
    """Every page of both languages (not the redirects, checked on their own)."""
    return sorted(p.relative_to(root).as_posix() for language in site.LANGUAGES
                  for p in (root / language).glob("*.html")
                  if not REDIRECT.search(p.read_text(encoding="utf-8")))


def test_the_redirects_lead_to_the_course_maps(built):
    root, _ = built
    redirects = [p for p in [root / "index.html", *(root / lang / "index.html" for lang in site.LANGUAGES)]]
    for path in redirects:
        target = REDIRECT.search(path.read_text(encoding="utf-8"))
        assert target, path
        assert (path.parent / target.group(1)).resolve().name == "00_index.html", (path, target.group(1))
        assert (path.parent / target.group(1)).is_file()


def _visit(page, rel: str) -> dict:
    page.goto(f"{ORIGIN}/{rel}", wait_until="load")
    info = page.evaluate(PAGE_JS)
    if info["mathjax"]:
        page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                               timeout=30_000)
        page.evaluate("() => MathJax.startup.promise")
        info = page.evaluate(PAGE_JS)
    info["text"] = page.evaluate(TEXT_JS)
    return info


def test_the_site_has_both_languages_and_an_entry_page(built):
    root, seconds = built
    assert (root / "index.html").exists() and (root / "_mathjax" / "es5" / site.MATHJAX_ENTRY).exists()
    for language in site.LANGUAGES:
        names = {p.name for p in (root / language).glob("*.html")}
        assert {f"{p.stem}.html" for p in site.source_dir(language).glob("0[0-6]_*.ipynb")} <= names
        assert {"exercises.html", "search.html"} <= names
        assert len(list((root / language / "handouts").glob("*.pdf"))) == 6
        assert not list((root / language).rglob("*solutions*"))
    print(f"site built in {seconds:.0f} s")


def test_every_page_works_offline(built, served):
    root, _ = built
    page, files = served
    problems, pages = [], _pages(root)
    typeset = 0
    for rel in pages:
        info = _visit(page, rel)
        typeset += info["math"]
        where = f"{rel}:"
        if info["errors"]:
            problems.append(f"{where} MathJax errors {info['errors']}")
        raw = RAW_MATH.findall(info["text"])
        if raw:
            problems.append(f"{where} formulas left raw: {raw[:3]}")
        if info["images"]:
            problems.append(f"{where} images not loaded: {info['images'][:3]}")
        language = rel.split("/")[0]
        if info["lang"] != language:
            problems.append(f"{where} <html lang={info['lang']!r}>")
        for href in info["links"]:
            if not href.startswith(ORIGIN + "/"):
                continue  # a link to the web is the reader's choice, not a request of the page
            target = files.path(href)
            if target.is_dir():
                target = target / "index.html"
            if not target.is_file():
                problems.append(f"{where} broken link {href}")
        if rel.endswith("0_index.html") or rel.split("/")[1][:2].isdigit():
            other = "en" if language == "pl" else "pl"
            if f"{ORIGIN}/{other}/00_index.html" not in info["links"]:
                problems.append(f"{where} no link to the {other} edition")
    assert typeset > 500, f"only {typeset} formulas typeset in {len(pages)} pages"
    problems += [f"refused (outside the site): {u}" for u in files.refused]
    problems += [f"missing file: {u}" for u in files.missing]
    problems += [f"JavaScript error: {e}" for e in page.js_errors]
    assert not problems, "\n".join(problems[:40])


def test_anchors_inside_the_site_exist(built, served):
    root, _ = built
    page, _ = served
    page.goto(f"{ORIGIN}/pl/00_index.html")
    hrefs = page.evaluate("() => [...document.querySelectorAll('a[href*=\"#\"]')].map(a => a.href)")
    checked = 0
    for href in hrefs:
        if not href.startswith(ORIGIN + "/") or "#" not in href:
            continue
        url, anchor = href.split("#", 1)
        if not anchor:
            continue
        page.goto(url)
        assert page.evaluate("(a) => !!document.getElementById(decodeURIComponent(a))", anchor), href
        checked += 1
    assert checked >= 1


@pytest.mark.parametrize("language, word", [("pl", "węzły"), ("en", "knots")])
def test_search_works_offline(served, language, word):
    page, files = served
    page.goto(f"{ORIGIN}/{language}/search.html?q={word}")
    page.wait_for_function("() => document.querySelectorAll('#search-results li').length > 0",
                           timeout=30_000)
    found = page.evaluate("() => [...document.querySelectorAll('#search-results li a')].map(a => a.href)")
    assert any("01_natural_cubic_spline" in f or "03_bspline" in f for f in found), found
    assert not files.refused, files.refused
