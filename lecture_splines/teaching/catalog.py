"""The message catalogues: collect the strings in use, merge them into the ``.po``
files, compile the ``.mo`` files (Babel).

``python -m lecture_splines.teaching.catalog`` (``make catalog``) does all three:

1. **extract** every string passed to ``_``, ``N_``, ``gettext``, ``ngettext``,
   ``pgettext``, ``NP_`` or ``tr`` in the package's modules and in the code cells of the English notebooks
   (``notebooks/*.ipynb`` and ``assignments/source``), with ``# TRANSLATORS:`` comments;
2. **merge** them into ``locale/<lang>/LC_MESSAGES/lecture_splines.po``: a new string
   gets an empty translation, a changed one a *fuzzy* guess (Babel's), a string no
   longer used becomes obsolete (``#~``);
3. **compile** the ``.po`` files to ``.mo`` (fuzzy and empty entries left out).

Translate by filling in the empty and fuzzy ``msgstr`` of the ``.po`` file (and
removing ``#, fuzzy``), then run it again. :func:`problems` (``tests/test_i18n.py``)
lists a used string without translation, a fuzzy entry, a translation whose
``{placeholders}`` differ from the English, and a ``.mo`` out of step with its ``.po``.
"""
from __future__ import annotations

import ast
import datetime
import io
import sys
from pathlib import Path

import nbformat

from ..i18n import DOMAIN, LANGUAGES, LOCALE_DIR

__all__ = ["KEYWORDS", "compile_catalogues", "extract", "problems", "update"]

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = Path(__file__).resolve().parents[1]
#: gettext keywords: function name -> argument indices of the messages
#: the header dates of a new catalogue (fixed: no diff on every run)
_EPOCH = datetime.datetime(2026, 12, 15, tzinfo=datetime.timezone.utc)
KEYWORDS = {"_": None, "N_": None, "gettext": None, "tr": None, "ngettext": (1, 2),
            "pgettext": ((1, "c"), 2), "NP_": ((1, "c"), 2)}
COMMENT_TAGS = ("TRANSLATORS:",)


def english_notebooks(root: Path = ROOT) -> list[Path]:
    """The English notebooks whose code cells may use ``tr``: topics and assignment sources."""
    root = Path(root)
    return sorted(root.glob("notebooks/*.ipynb")) + sorted(root.glob("assignments/source/*/*.ipynb"))


def _python_sources(package: Path = PACKAGE):
    for path in sorted(Path(package).rglob("*.py")):
        if "locale" not in path.parts:
            yield path, path.read_text(encoding="utf-8")


def _cell_code(source: str) -> str:
    # IPython magics and shell lines are not Python: blank them (line numbers kept)
    return "\n".join("" if ln.lstrip().startswith(("%", "!")) else ln for ln in source.split("\n"))


def _notebook_sources(root: Path = ROOT):
    for path in english_notebooks(root):
        nb = nbformat.read(path, as_version=4)
        for k, cell in enumerate(nb.cells):
            if cell.cell_type == "code":
                yield Path(f"{path}#cell{k}"), _cell_code(cell.source)


def extract(root: Path = ROOT, package: Path = PACKAGE):
    """The template catalogue (a Babel ``Catalog``) of every string the code uses."""
    from babel.messages.catalog import Catalog
    from babel.messages.extract import extract as babel_extract

    template = Catalog(project="lecture-splines", domain=DOMAIN)
    sources = list(_python_sources(package)) + list(_notebook_sources(root))
    for path, text in sources:
        try:
            ast.parse(text)
        except SyntaxError:
            continue  # not Python (a notebook cell of another kind of text)
        found = babel_extract("python", io.BytesIO(text.encode("utf-8")), keywords=KEYWORDS,
                              comment_tags=COMMENT_TAGS, strip_comment_tags=True)
        try:
            where = str(path.relative_to(root))
        except ValueError:
            where = str(path)
        for lineno, message, comments, context in found:
            template.add(message, None, [(where, lineno)], auto_comments=comments,
                         context=context)
    return template


def _po_path(language: str, locale_dir: Path = LOCALE_DIR) -> Path:
    return Path(locale_dir) / language / "LC_MESSAGES" / f"{DOMAIN}.po"


def _read(path: Path, language: str):
    from babel.messages.pofile import read_po

    with open(path, "rb") as fh:
        return read_po(fh, locale=language, domain=DOMAIN)


def update(languages=LANGUAGES[1:]) -> list[Path]:
    """Merge the extracted strings into each language's ``.po`` file (made if missing)."""
    from babel.messages.catalog import Catalog
    from babel.messages.pofile import write_po

    template = extract()
    written = []
    for language in languages:
        path = _po_path(language)
        if path.exists():
            catalog = _read(path, language)
        else:
            catalog = Catalog(locale=language, domain=DOMAIN, project="lecture-splines",
                              version=None, fuzzy=False, creation_date=_EPOCH,
                              revision_date=_EPOCH, last_translator="lecture-splines",
                              language_team=f"{language} (lecture-splines)",
                              header_comment=f"# {language} messages of lecture-splines "
                                             "(python -m lecture_splines.teaching.catalog).")
        catalog.update(template, update_header_comment=False, update_creation_date=False)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "wb") as fh:
            write_po(fh, catalog, width=88, omit_header=False, sort_output=False,
                     include_previous=True)
        written.append(path)
    return written


def compile_catalogues(languages=LANGUAGES[1:]) -> list[Path]:
    """Compile each ``.po`` file to its ``.mo`` (empty and fuzzy entries left out)."""
    from babel.messages.mofile import write_mo

    written = []
    for language in languages:
        catalog = _read(_po_path(language), language)
        path = _po_path(language).with_suffix(".mo")
        buf = io.BytesIO()
        write_mo(buf, catalog, use_fuzzy=False)
        if not path.exists() or path.read_bytes() != buf.getvalue():
            path.write_bytes(buf.getvalue())
        written.append(path)
    return written


def _fields(text) -> set[str]:
    """The str.format fields of a message (all forms of a plural one)."""
    import string

    texts = text if isinstance(text, (list, tuple)) else [text]
    out = set()
    for t in texts:
        try:
            out |= {f"{name}!{conv}:{spec}" for _, name, spec, conv in string.Formatter().parse(t)
                    if name is not None}
        except ValueError:
            out.add("<not a valid format string>")
    return out


def _translated(message) -> bool:
    strings = message.string if isinstance(message.string, (list, tuple)) else [message.string]
    return all(s.strip() for s in strings)


def _shown(path: Path) -> str:
    try:
        return str(Path(path).relative_to(ROOT))
    except ValueError:
        return str(path)


def problems(languages=LANGUAGES[1:], root: Path = ROOT, package: Path = PACKAGE,
             locale_dir: Path = LOCALE_DIR) -> list[str]:
    """What is wrong with the catalogues (empty: all strings in use are translated)."""
    import gettext as stdlib_gettext

    from babel.messages.mofile import write_mo

    template = extract(root, package)
    out = []
    for language in languages:
        po_path = _po_path(language, locale_dir)
        if not po_path.exists():
            out.append(f"{language}: no catalogue {_shown(po_path)} (run `make catalog`)")
            continue
        catalog = _read(po_path, language)
        for message in template:
            if not message.id:
                continue
            where = ", ".join(f"{f}:{n}" for f, n in message.locations[:2])
            have = catalog.get(message.id, message.context)
            if have is None:
                out.append(f"{language}: {message.id!r} ({where}) is not in the catalogue "
                           "(run `make catalog`, then translate it)")
            elif not _translated(have):
                out.append(f"{language}: {message.id!r} ({where}) has no translation")
            elif have.fuzzy:
                out.append(f"{language}: {message.id!r} ({where}) is fuzzy (the English "
                           "changed): check the translation, remove the fuzzy flag")
        used = {(m.id, m.context) for m in template if m.id}
        for message in catalog:
            if message.id and (message.id, message.context) not in used:
                out.append(f"{language}: {message.id!r} is in the catalogue but no code uses "
                           "it (run `make catalog`)")
        for message in catalog:
            if message.id and _translated(message) and _fields(message.id) != _fields(message.string):
                out.append(f"{language}: {message.id!r}: the translation's {{placeholders}} "
                           f"{sorted(_fields(message.string))} differ from the English "
                           f"{sorted(_fields(message.id))}")
        for message, errors in catalog.check():
            for error in errors:
                out.append(f"{language}: {message.id!r}: {error}")
        buf = io.BytesIO()
        write_mo(buf, catalog, use_fuzzy=False)
        buf.seek(0)
        want = stdlib_gettext.GNUTranslations(buf)._catalog
        mo_path = po_path.with_suffix(".mo")
        if not mo_path.exists():
            out.append(f"{language}: {_shown(mo_path)} is missing (run `make catalog`)")
        else:
            with open(mo_path, "rb") as fh:
                have_mo = stdlib_gettext.GNUTranslations(fh)._catalog
            if have_mo != want:
                out.append(f"{language}: {_shown(mo_path)} is out of step with its "
                           ".po file (run `make catalog`)")
    return out


def main(argv: list[str]) -> int:
    if argv and argv[0] == "--check":
        found = problems()
        for line in found:
            print(line)
        return 1 if found else 0
    for path in update() + compile_catalogues():
        print(f"wrote {path.relative_to(ROOT)}")
    untranslated = [p for p in problems() if "no translation" in p or "fuzzy" in p]
    if untranslated:
        print(f"{len(untranslated)} strings to translate; `python -m lecture_splines.teaching.catalog "
              "--check` lists them")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
