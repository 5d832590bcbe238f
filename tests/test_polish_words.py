"""The Polish edition speaks Polish (issue 24): no English words in what a student reads.

Scanned, in the Polish edition: every markdown cell (prose, speaker notes included) and
every stored output of notebooks/pl/ (the topic notebooks, the exercises and the
solutions), the labels, options, captions and figure texts of every demo built in
Polish, and the string literals of the code a Polish handout shows. Code is not
prose: inline code, formulas (``$...$``) and identifiers (``h_im1``, ``S(x)``) are left
out before the words are read.

Two rules fail the test:

- an English word from :data:`ENGLISH` (the English edition's own vocabulary, minus the
  words that are Polish too, the names and the symbols) or an option value of a demo
  (``lecture``, ``chord``, ...: the API keeps them, a student sees their labels);
- a Python boolean (``True``, ``False``, ``None``) in a Polish sentence.

Where an English word is right in Polish text, it is in :data:`ALLOWED` with the reason.
"""
from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
POLISH = ROOT / "notebooks" / "pl"

#: English words a Polish text must not contain: the most frequent words of the English
#: edition's strings, read once by a Polish speaker; those that are Polish too ("plus",
#: "system", "panel", "idea", "test", "student", "limit", "demo", "segment", "no", "on",
#: "by", "one", "zero", "symbol") are left out; Python's True and False have a rule of their own.
ENGLISH = frozenset("""
the of is and with at your not are row task points from it for this answer off number be right
 as has numbers that natural knots tangent parameters printed or conditions must an you
every weight nodes so control four only each ends length but basis check per weights derivation
functions up slide these all data entries cell piece property step condition coefficient should
read rows write formula hand factor interpolation run solve agrees than unknowns residual degree
first last left line exactly list value too pieces derived steps table tangents change vector
them span its two sum before text both rate derivative polygon averaged wrong column could lecture
again got large coefficients eigenvalues spaced uses end there next parameter values does
function have add then error more exact whole was allowed after checked global equally used adds
inside mean matrix through sign term any entry moving order they none give written graded count
cubic own missing here largest vs previous notebook jump distances between centripetal square
itself consecutive average holds interval still take some whose form range most transposed
belongs linear contain tension columns compute correct longer fix above which names equation
contains infinite far did node move fit slope stopped random exponents residuals smallest outside
splines free lines image rule numeric segments instead clamped times half misses find negative
their nonzero solved misprint depends combination without when moves agree short raised needed
expression real digits where logarithm shape algorithm counted properties needs tridiagonal scale
can says constant second powers ran returned near other brackets direction gives spectral radius
logarithms larger diverges makes continuous jumps continuation would extraction moved extracted
interpolate submission periodic edit drag lower upper spaces like roots themselves total along
averaging averages windows collocation zeros open recursion never pass solving product power put
signs lists hold depend yourself note affine middle yet replace plain assign see empty string
truth nested dot close least package those code swapped over recheck start multiplied fits common
inner differ unknown below out characters make cannot parts takes name limited eigenvalue weighted
asks converges round ratio optimal since checks disagrees joins across symbolic readme renders
equals ending joint turn equal loss follow likely restored seven converged folder chordal degrees
vectors show solutions about grey observed sums curves self level arrow measured our ours
reference speed spacing normalised divide increase squared full copies front yours repeats section
evaluated nonempty returns partition unity interpolating comes keep opposite eliminate bring
lost derive because evaluate polynomial midpoint bends another around answered fill checking took
accepted forms parsed finite root deeply different lengths decimal separated comma space single
array significant fraction define solves math assignment packages body counts cubics supply
products containing nothing hint small derivatives flipped matters please transpose reversed
highest ascending continues follows expected inputs symmetric diagonal come reverse three
unequally look evaluating multiply character quoted bits levels deep call divides may called
attributes methods argument attribute access kind fractions long answers parse operators towards
new shrinks predicted integer rounded shows how prediction dividing flips inequality down many
enough fewer mixed bases drops best balances extreme better smaller choose disagree interpolates
sample subinterval index need looks copied equations remain family unique matching carried usual
piecewise standard determinacy classical passes built applied parametrically hence wherever
vanishes corner general scales linearly pulls further phantom chords limits exponent onto clean
miss ones consequence fixing meant correctly even gap stood available slip definition replaced
writes unless means also invariant demonstration iterations relative history iterate iterates file
handed scored save once ask lecturer syntax recorded score automatically comment late penalty
notes were hidden tests shown chosen parameterization remove reset unexpected invalid placement
iteration worked notebooks group diag operations dense elimination bands orders slopes rest
directions distance otherwise lies dotted rank singular nonsingular closed reflected uniform chord
curve spline-based yes
""".split())

#: English words that are right in the Polish edition, with the reason.
ALLOWED = {
    "clamped": "the English name beside the Polish term, as a gloss (review item 7)",
    "tension": "TCB's English names beside the Polish ones: napięcie (tension), ...",
    "continuity": "TCB's English names beside the Polish ones",
    "bias": "TCB's English names beside the Polish ones (review item 5)",
    "sin": "the sine, written as in mathematics",
}

#: Python's constants, wrong in a Polish sentence (the catalogue says "tak" / "nie")
BOOLEANS = re.compile(r"(?<![\w.`'\"=(\[,])\b(True|False|None)\b(?![\w(`'\"])")
WORD = re.compile(r"[^\W\d_]{2,}")


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value)


#: English that is right in Polish text: names of works and of the end condition
NAMES = re.compile(r"The\s+NURBS\s+Book|not-a-knot|Runge|Wolfram|"
                   r"Computers\s+&(?:amp;)?\s+Mathematics\s+with\s+Applications|"
                   r"Use Iterative Non-Uniform B-Spline Curve \(Surface\) to Fitting Given Point Set")


def _drop_english_table_columns(text: str) -> str:
    """The glossary's English column (headed "angielski") is English by design."""
    out, column = [], None
    for line in text.splitlines():
        cells = line.strip().strip("|").split("|") if line.lstrip().startswith("|") else None
        if cells is None:
            column = None
        elif column is None:
            names = [c.strip().lower() for c in cells]
            column = names.index("angielski") if "angielski" in names else -1
        elif column >= 0 and column < len(cells):
            cells[column] = " "
            line = "|".join(cells)
        out.append(line)
    return "\n".join(out)


def prose(markdown: str) -> str:
    """Markdown without code, formulas, links' targets, URLs and HTML tags, and without
    the English a Polish text marks as English: citations (block quotes), glosses
    ``(ang. ...)``, the glossary's English column and the link to the English edition."""
    t = re.sub(r"```.*?```", " ", markdown, flags=re.S)
    t = re.sub(r"\$\$.*?\$\$", " ", t, flags=re.S)
    t = re.sub(r"\$[^$\n]*\$", " ", t)
    t = re.sub(r"`[^`]*`", " ", t)
    t = re.sub(r"\]\([^)]*\)", "]", t)
    t = re.sub(r"https?://\S+|\b[\w.-]+\.ipynb\b", " ", t)  # addresses, notebooks' names
    t = re.sub(r"<[^>]+>", " ", t)
    t = re.sub(r"^\s*>.*$", " ", t, flags=re.M)
    t = re.sub(r"\(ang\.[^)]*\)", " ", t)
    t = re.sub(r"(?<![*\w])\*(?!\s)[^*\n]*?(?:\s[^*\n]*?){2,}\*(?![*\w])", " ", t)  # titles: *three or more words*
    t = re.sub(r"^\s*\*\*In English:\*\*.*$", " ", t, flags=re.M)
    return NAMES.sub(" ", _drop_english_table_columns(t))


def printed(text: str) -> str:
    """An output's text without identifiers (``h_im1``, ``ui.fig``), calls (``S(x)``),
    `code`, HTML tags and what MathJax typesets (``$...$``, ``\\(...\\)``)."""
    t = re.sub(r"<(script|style)\b.*?</\1>", " ", text, flags=re.S)
    t = re.sub(r"<[^>]+>", " ", t)
    t = re.sub(r"\$\$.*?\$\$|\\\(.*?\\\)|\$[^$\n]*\$", " ", t, flags=re.S)
    t = re.sub(r"`[^`]*`", " ", t)
    t = re.sub(r"(?:\b\w+|\))(?:[_.]\w+)+(\([^)]*\))?", " ", t)
    t = re.sub(r"\b\w+=(['\"])[^'\"\n]*\1", " ", t)  # a keyword argument's value is code: ends='lecture'
    t = re.sub(r"\b\w+\s*=(?!=)", " ", t)  # name = value
    t = re.sub(r"\b[\w.-]+/", " ", t)  # folders
    return NAMES.sub(" ", re.sub(r"\b\w+\(", " ", t))


def _is_widget_repr(out) -> bool:
    from lecture_splines.teaching.handouts import is_widget_repr

    return is_widget_repr(out)


def notebook_texts(path: Path):
    """(where, kind, text) of every markdown cell and stored output of a notebook."""
    nb = nbformat.read(path, as_version=4)
    name = path.relative_to(POLISH).as_posix()
    for i, cell in enumerate(nb.cells):
        where = f"{name} cell {i}"
        if cell.cell_type == "markdown":
            yield where, "prose", prose(cell.source)
        elif cell.cell_type == "code":
            for out in cell.get("outputs", []):
                if out.get("output_type") == "stream":
                    yield where, "output", printed(_text(out.get("text", "")))
                elif out.get("output_type") == "error":
                    yield where, "output", printed(_text(out.get("evalue", "")))
                data = out.get("data") or {}
                if _is_widget_repr(out) or "application/vnd.jupyter.widget-view+json" in data:
                    continue
                for mime in ("text/markdown", "text/html", "text/latex", "text/plain"):
                    if mime in data:  # the richest one is what the student sees
                        text = _text(data[mime])
                        yield where, "output", prose(text) if mime == "text/markdown" else printed(text)
                        break


def polish_notebooks() -> list[Path]:
    return sorted(POLISH.glob("*.ipynb")) + sorted(POLISH.glob("exercises/*.ipynb")) + \
        sorted(POLISH.glob("solutions/*.ipynb"))


@functools.cache
def option_values() -> frozenset[str]:
    """The option values of every demo's dropdowns (API names, English by design)."""
    words = set()
    for ui in _polish_demos():
        for control in ui.controls.values():
            for option in getattr(control, "options", ()) or ():
                value = option[1] if isinstance(option, tuple) else option
                if isinstance(value, str):
                    words.update(w.lower() for w in WORD.findall(value))
    return frozenset(words)


@functools.cache
def _polish_demos():
    import matplotlib

    matplotlib.use("Agg")
    from lecture_splines import get_language, set_language
    from lecture_splines import widgets

    before = get_language()
    set_language("pl")
    try:
        return tuple(make() for make in (widgets.natural_spline_ui, widgets.catmull_rom_ui,
                                         widgets.bspline_interpolation_ui, widgets.pia_ui,
                                         widgets.beyond_curves_ui, widgets.end_conditions_ui))
    finally:
        set_language(before)


def demo_texts():
    """(where, kind, text) of what each Polish demo shows: control labels, the labels of
    every option, the caption and every text on its figure."""
    import ipywidgets as w

    for ui in _polish_demos():
        name = type(ui).__name__
        seen, stack = set(), [ui._top, ui._bottom]
        while stack:
            widget = stack.pop()
            if id(widget) in seen:
                continue
            seen.add(id(widget))
            stack.extend(getattr(widget, "children", ()) or ())
            if getattr(widget, "description", ""):
                yield name, "label", widget.description
            if isinstance(widget, (w.HTML, w.Label, w.HTMLMath)):
                yield name, "caption", printed(widget.value)
            for label in getattr(widget, "_options_labels", ()) or ():
                yield name, "option", printed(label)
        for text in ui.fig.findobj(lambda a: hasattr(a, "get_text")):
            yield name, "figure", printed(text.get_text())


#: calls whose string arguments are text for the reader, not values for the code
_TEXT_CALLS = {"print", "tr", "_", "ngettext", "pgettext", "display", "Markdown", "HTML"}


def _call_name(node) -> str:
    f = node.func
    return f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""


def handout_code_strings():
    """(where, kind, text): the text a Polish handout's shown code would print (the string
    arguments of ``print``, ``tr`` and the like; values such as ``"chord"`` are code)."""
    from lecture_splines.teaching.handouts import prepare

    for path in sorted(POLISH.glob("0[1-6]_*.ipynb")):
        nb = prepare(nbformat.read(path, as_version=4))
        for i, cell in enumerate(nb.cells):
            if cell.cell_type != "code" or cell.metadata.get("transient", {}).get("remove_source"):
                continue
            try:
                tree = ast.parse(cell.source)
            except SyntaxError:
                continue
            for call in ast.walk(tree):
                if not (isinstance(call, ast.Call) and _call_name(call) in _TEXT_CALLS):
                    continue
                for arg in call.args:
                    for node in ast.walk(arg):
                        if isinstance(node, ast.Constant) and isinstance(node.value, str):
                            yield f"handout {path.name} cell {i}", "code string", printed(node.value)


def english_words(text: str) -> list[str]:
    bad = ENGLISH | option_values()
    return [w for w in WORD.findall(text) if w.lower() in bad and w.lower() not in ALLOWED]


def _problems(items) -> list[str]:
    found = []
    for where, kind, text in items:
        words = english_words(text)
        if words:
            found.append(f"{where} ({kind}): English {sorted(set(words))}")
        if kind in ("prose", "output", "caption", "label", "option") and BOOLEANS.search(text):
            found.append(f"{where} ({kind}): a Python boolean in a sentence: "
                         f"{BOOLEANS.search(text).group(0)!r}")
    return found


def test_the_scan_finds_english_and_booleans():
    """The rules can fail: the mistakes of the native speaker's review are found."""
    assert english_words("końce: lecture") == ["lecture"]
    assert english_words("przekątna dolna, główna, górna; lower, diag, upper") == ["lower", "diag", "upper"]
    assert english_words(printed("zgodne z NaturalCubicSpline(x, y).coefficients: True")) == []
    assert BOOLEANS.search(printed("zgodne z NaturalCubicSpline(x, y).coefficients: True"))
    assert not BOOLEANS.search(printed("`show_previous=True`")) and not BOOLEANS.search("ma=True")
    assert english_words(prose("użyj `closed` w kodzie; $\\tau = 0.5$")) == []
    assert english_words(printed("h_im1 * c_im1 + S(x)")) == []
    assert english_words(printed("CatmullRom(5 punktów, ends='lecture')")) == []
    assert english_words(printed("końce = lecture · węzły = równomierne")) == ["lecture"]
    assert {"lecture", "closed", "reflected", "chord"} <= option_values()
    assert not {"tak", "nie", "jest", "dla", "punkty", "krzywa"} & ENGLISH


@pytest.mark.parametrize("path", polish_notebooks(), ids=lambda p: p.relative_to(POLISH).as_posix())
def test_polish_notebook_has_no_english(path):
    problems = _problems(notebook_texts(path))
    assert not problems, "\n".join(problems)


def test_polish_demos_have_no_english():
    problems = _problems(demo_texts())
    assert not problems, "\n".join(problems)


def test_polish_handouts_show_no_english_code_strings():
    problems = _problems(handout_code_strings())
    assert not problems, "\n".join(problems)
