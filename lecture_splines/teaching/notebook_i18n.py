"""The Polish notebooks: made from the English ones and a translation file each.

The English notebooks are the source. For each of them a translation file holds the
Polish text of its cells, each block with the *fingerprint* of the English cell it
translates::

    notebooks/01_natural_cubic_spline.ipynb                 English (the source)
    translations/pl/notebooks/01_natural_cubic_spline.md    Polish text, per cell
    notebooks/pl/01_natural_cubic_spline.ipynb              made from the two (+ outputs)

    assignments/source/<a>/<a>_exercises.ipynb              English assignment source
    translations/pl/assignments/<a>/<a>_exercises.md
    assignments/pl/source/<a>/<a>_exercises.ipynb           Polish assignment source
    (nbgrader makes notebooks/pl/exercises and notebooks/pl/solutions from it)

A translation file is plain text: a free header, then one block per cell::

    %% markdown 4d3c2b1a en:0123456789ab
    ## Naturalne funkcje sklejane
    ...
    %% code 9f8e7d6c en:ba9876543210
    answer = ...  # twoja odpowiedź

``en:`` is the first 12 hex digits of the SHA-256 of the English cell's source
(stripped). Every markdown cell has a block; a code cell has one when it has comments
(their translation: the code itself must stay the same, comment for comment position,
and nbgrader's ``### BEGIN/END`` marker comments verbatim); other code cells are copied.
In every code cell ``set_language("en")`` becomes ``set_language("pl")``: the one line
in which the two languages' code differs. Cell ids, metadata (slides, nbgrader) and
attachments are the English cell's.

``python -m lecture_splines.teaching.notebook_i18n``:

- ``sync``: add a block marked ``TODO`` (with the English text) for every cell
  that has none, and list the blocks whose English changed;
- ``build [notebooks|assignments]``: write the Polish notebooks (keeping stored outputs
  of unchanged cells);
- ``stamp FILE ID [ID ...]``: after revising a translation, record that it matches the
  English cell as it is now;
- ``--check``: :func:`problems`, what ``tests/test_translations.py`` fails on.
"""
from __future__ import annotations

import hashlib
import io
import re
import sys
import tokenize
from dataclasses import dataclass
from pathlib import Path

import nbformat

__all__ = ["Block", "build", "fingerprint", "pairs", "parse", "problems", "sync"]

ROOT = Path(__file__).resolve().parents[2]
LANGUAGE = "pl"
TRANSLATIONS = ROOT / "translations" / LANGUAGE
EN_LINE = 'set_language("en")'
PL_LINE = f'set_language("{LANGUAGE}")'
_HEAD = re.compile(r"^%% (markdown|code) (\S+) en:([0-9a-f]{12}|-+)( TODO)?\s*$")
_MARKER = re.compile(r"^#+\s*(BEGIN|END) (SOLUTION|HIDDEN TESTS)\b")
_TECHNICAL = re.compile(r"^#\s*(noqa|type:|pragma|fmt:)")


@dataclass
class Block:
    kind: str
    id: str
    en: str  # fingerprint of the English cell it translates
    todo: bool
    text: str


def fingerprint(source: str) -> str:
    return hashlib.sha256(source.strip().encode("utf-8")).hexdigest()[:12]


def pairs(root: Path = ROOT) -> list[tuple[Path, Path, Path]]:
    """[(English notebook, translation file, Polish notebook)] for the whole course."""
    root = Path(root)
    out = []
    for en in sorted(root.glob("notebooks/*.ipynb")):
        out.append((en, root / "translations" / LANGUAGE / "notebooks" / f"{en.stem}.md",
                    root / "notebooks" / LANGUAGE / en.name))
    for en in sorted(root.glob("assignments/source/*/*.ipynb")):
        a = en.parent.name
        out.append((en, root / "translations" / LANGUAGE / "assignments" / a / f"{en.stem}.md",
                    root / "assignments" / LANGUAGE / "source" / a / en.name))
    return out


def parse(path: Path) -> tuple[str, list[Block]]:
    """(header, blocks) of a translation file."""
    header, blocks, current = [], [], None
    for line in Path(path).read_text(encoding="utf-8").split("\n"):
        m = _HEAD.match(line)
        if m:
            current = Block(m[1], m[2], m[3], bool(m[4]), "")
            blocks.append(current)
            current._lines = []  # type: ignore[attr-defined]
        elif current is None:
            header.append(line)
        else:
            current._lines.append(line)  # type: ignore[attr-defined]
    for b in blocks:
        b.text = "\n".join(b.__dict__.pop("_lines")).strip("\n")
    return "\n".join(header).strip("\n"), blocks


def _write(path: Path, header: str, blocks: list[Block]) -> None:
    path = Path(path)
    parts = [header.strip("\n"), ""]
    for b in blocks:
        parts.append(f"%% {b.kind} {b.id} en:{b.en}{' TODO' if b.todo else ''}")
        parts.append(b.text.strip("\n"))
        parts.append("")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(parts).rstrip("\n") + "\n", encoding="utf-8")


def _comments(code: str) -> list[tuple[tuple[int, int], str]] | None:
    """[(position, comment)] of the code, or None if it does not tokenize."""
    try:
        return [(t.start, t.string) for t in tokenize.generate_tokens(io.StringIO(code).readline)
                if t.type == tokenize.COMMENT]
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return None


def _without_comments(code: str) -> list[tuple[int, str]] | None:
    try:
        return [(t.type, t.string) for t in tokenize.generate_tokens(io.StringIO(code).readline)
                if t.type not in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE,
                                  tokenize.INDENT, tokenize.DEDENT, tokenize.ENDMARKER)]
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return None


def _code_for_tokens(code: str) -> str:
    # An IPython magic or shell line is not Python: tokenize it as a string literal, so
    # it is compared like code (not like a comment) and the line numbers stay.
    return "\n".join(ln[: len(ln) - len(ln.lstrip())] + repr(ln.lstrip())
                     if ln.lstrip().startswith(("%", "!")) else ln
                     for ln in code.split("\n"))


def needs_block(cell) -> bool:
    """A code cell needs a translation block when it has prose comments."""
    found = _comments(_code_for_tokens(cell.source)) or []
    return any(not _MARKER.match(c) and not _TECHNICAL.match(c) for _, c in found)


def _code_problem(en: str, pl: str) -> str | None:
    """Why the Polish code cell is not the English one with other comments (or None)."""
    if _code_for_tokens(en).count("\n") != _code_for_tokens(pl).count("\n"):
        return "has another number of lines than the English code"
    a, b = _without_comments(_code_for_tokens(en)), _without_comments(_code_for_tokens(pl))
    if a is None or b is None:
        return "does not tokenize" if b is None else None
    if a != b:
        return "differs from the English code (only comments may be translated)"
    ca, cb = _comments(_code_for_tokens(en)) or [], _comments(_code_for_tokens(pl)) or []
    if [c for _, c in ca if _MARKER.match(c)] != [c for _, c in cb if _MARKER.match(c)]:
        return "changes nbgrader's BEGIN/END marker comments"
    if [p[0] for p, _ in ca] != [p[0] for p, _ in cb]:
        return "has its comments on other lines than the English code"
    return None


def _polish_code(source: str) -> str:
    return source.replace(EN_LINE, PL_LINE)


def translated_notebook(en_path: Path, tr_path: Path, old=None):
    """The Polish notebook (a NotebookNode) from the English one and its translations.
    ``old``: the Polish notebook as stored, whose outputs are kept where a cell is
    unchanged."""
    en = nbformat.read(en_path, as_version=4)
    _, blocks = parse(tr_path) if Path(tr_path).exists() else ("", [])
    by_id = {b.id: b for b in blocks}
    kept = {}
    if old is not None:
        kept = {c.get("id"): c for c in old.cells if c.cell_type == "code"}
    nb = nbformat.from_dict(en)
    for cell in nb.cells:
        block = by_id.get(cell.get("id"))
        if cell.cell_type == "markdown" and block is not None:
            cell.source = block.text
        elif cell.cell_type == "code":
            if block is not None and block.kind == "code":
                cell.source = block.text
            cell.source = _polish_code(cell.source)
            prev = kept.get(cell.get("id"))
            if prev is not None and prev.source == cell.source:
                cell.outputs, cell.execution_count = prev.outputs, prev.execution_count
            else:
                cell.outputs, cell.execution_count = [], None
    nb.metadata["lecture_splines"] = {"language": LANGUAGE,
                                      "translated_from": en_path.relative_to(ROOT).as_posix()
                                      if en_path.is_relative_to(ROOT) else en_path.name}
    return nb


def build(root: Path = ROOT, only: str | None = None) -> list[Path]:
    """Write every Polish notebook and Polish assignment source (``only``:
    ``"notebooks"`` or ``"assignments"``, just those)."""
    written = []
    for en, tr, pl in pairs(root):
        if only is not None and en.relative_to(root).parts[0] != only:
            continue
        old = nbformat.read(pl, as_version=4) if pl.exists() else None
        nb = translated_notebook(en, tr, old)
        pl.parent.mkdir(parents=True, exist_ok=True)
        text = nbformat.writes(nb) + "\n"
        if not pl.exists() or pl.read_text(encoding="utf-8") != text:
            pl.write_text(text, encoding="utf-8")
            written.append(pl)
    return written


def sync(root: Path = ROOT) -> list[str]:
    """Add TODO blocks (the English text) for cells without a translation; report drift."""
    report = []
    for en_path, tr_path, _ in pairs(root):
        en = nbformat.read(en_path, as_version=4)
        header, blocks = parse(tr_path) if tr_path.exists() else (
            f"Polish translation of {en_path.relative_to(root).as_posix()}\n"
            "(format: lecture_splines/teaching/notebook_i18n.py)", [])
        by_id = {b.id: b for b in blocks}
        out = []
        for cell in en.cells:
            cid = cell.get("id")
            wanted = cell.cell_type == "markdown" or (cell.cell_type == "code" and needs_block(cell))
            b = by_id.get(cid)
            if b is None and wanted:
                b = Block(cell.cell_type, cid, fingerprint(cell.source), True, cell.source)
                report.append(f"{tr_path.relative_to(root)}: {cid}: added (TODO)")
            elif b is not None and b.en != fingerprint(cell.source):
                report.append(f"{tr_path.relative_to(root)}: {cid}: the English changed")
            if b is not None:
                out.append(b)
        _write(tr_path, header, out)
    return report


def stamp(tr_path: Path, ids: list[str], root: Path = ROOT) -> None:
    """Record that the named blocks translate their English cells as they are now."""
    tr_path = Path(tr_path).resolve()
    en_path = next((en for en, tr, _ in pairs(root) if tr.resolve() == tr_path), None)
    if en_path is None:
        raise ValueError(f"tr_path: {tr_path} is not the translation file of a notebook")
    cells = {c.get("id"): c for c in nbformat.read(en_path, as_version=4).cells}
    header, blocks = parse(tr_path)
    for b in blocks:
        if b.id in ids:
            if b.id not in cells:
                raise ValueError(f"ids: {b.id} is not a cell of {en_path.name}")
            b.en, b.todo = fingerprint(cells[b.id].source), False
    _write(tr_path, header, blocks)


def _comparable(nb) -> list:
    return [(c.cell_type, c.get("id"), c.source, dict(c.metadata)) for c in nb.cells]


def problems(root: Path = ROOT) -> list[str]:
    """Where the Polish edition is missing, out of date, or not the English code."""
    out = []
    root = Path(root)
    for en_path, tr_path, pl_path in pairs(root):
        rel = tr_path.relative_to(root).as_posix()
        en = nbformat.read(en_path, as_version=4)
        if not any(EN_LINE in c.source for c in en.cells if c.cell_type == "code"):
            out.append(f"{en_path.relative_to(root)}: no code cell calls {EN_LINE} "
                       "(the line that chooses the language)")
        if not tr_path.exists():
            out.append(f"{rel}: missing (python -m lecture_splines.teaching.notebook_i18n sync)")
            continue
        _, blocks = parse(tr_path)
        cells = {c.get("id"): c for c in en.cells}
        seen = set()
        for b in blocks:
            where = f"{rel}: cell {b.id}"
            if b.id in seen:
                out.append(f"{where}: translated twice")
            seen.add(b.id)
            cell = cells.get(b.id)
            if cell is None:
                out.append(f"{where}: no such cell in {en_path.name} (remove the block)")
                continue
            if b.kind != cell.cell_type:
                out.append(f"{where}: is a {cell.cell_type} cell, not {b.kind}")
                continue
            if b.todo:
                out.append(f"{where}: not translated yet (TODO)")
            elif b.en != fingerprint(cell.source):
                out.append(f"{where}: the English cell changed since it was translated "
                           f"(fingerprint {b.en}, now {fingerprint(cell.source)}); update "
                           "the Polish, then `python -m lecture_splines.teaching.notebook_i18n "
                           f"stamp {rel} {b.id}`")
            if not b.text.strip():
                out.append(f"{where}: empty")
            if b.kind == "code":
                why = _code_problem(cell.source, b.text)
                if why:
                    out.append(f"{where}: the Polish code {why}")
        for cid, cell in cells.items():
            if cid in seen:
                continue
            if cell.cell_type == "markdown":
                out.append(f"{rel}: cell {cid} (markdown) has no translation "
                           "(python -m lecture_splines.teaching.notebook_i18n sync)")
            elif cell.cell_type == "code" and needs_block(cell):
                out.append(f"{rel}: cell {cid} (code) has comments and no translation")
        if not pl_path.exists():
            out.append(f"{pl_path.relative_to(root)}: missing (make notebooks)")
        else:
            have = nbformat.read(pl_path, as_version=4)
            if _comparable(have) != _comparable(translated_notebook(en_path, tr_path)):
                out.append(f"{pl_path.relative_to(root)}: not what its English source and "
                           "translation make (make notebooks)")
    return out


def main(argv: list[str]) -> int:
    if not argv or argv[0] == "--check":
        found = problems()
        for line in found:
            print(line)
        return 1 if found else 0
    if argv[0] == "sync":
        for line in sync():
            print(line)
        return 0
    if argv[0] == "build":
        for path in build(only=argv[1] if len(argv) > 1 else None):
            print(f"wrote {path.relative_to(ROOT)}")
        return 0
    if argv[0] == "stamp" and len(argv) >= 3:
        stamp(Path(argv[1]), argv[2:])
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
