"""The assignments as an nbgrader course: one source, generated student and solution copies.

Layout (nbgrader's)::

    assignments/source/<assignment>/<notebook>.ipynb     the single source (edit these)
    notebooks/exercises/<notebook>.ipynb                  generated: what students get
    notebooks/solutions/<notebook with _solutions>.ipynb  generated: worked solutions

The Polish edition is a second course of the same shape: its source
``assignments/pl/source`` is made from the English one and its translation
(:mod:`lecture_splines.teaching.notebook_i18n`); its copies go to ``notebooks/pl/exercises``
and ``notebooks/pl/solutions``, with Polish answer stubs. A source notebook's
language is its metadata ``lecture_splines.language`` (English without it).

A source notebook marks its solutions (``### BEGIN SOLUTION`` / ``### END
SOLUTION``), hidden tests (``### BEGIN HIDDEN TESTS`` / ``### END HIDDEN TESTS``) and
points in the standard nbgrader cell metadata (what nbgrader's "Create Assignment"
toolbar writes). The student copy is made by nbgrader's own ``generate_assignment``
(so it carries the checksums autograde expects); an answer cell becomes ``answer =
...``. The solution copy is the source with the marker lines and the hidden tests
removed. Both are then executed from a fresh kernel so their stored outputs are
what the code prints now.

``python -m lecture_splines.teaching.course`` (``make assignments``) regenerates both
folders; :func:`differences` (used by a test) lists where committed copies differ
from what the source generates.
"""
from __future__ import annotations

import re
import shutil
import sys
import tempfile
from pathlib import Path

import nbformat

__all__ = ["EDITIONS", "ROOT", "SOURCE", "assignments", "language_of", "differences", "function_stubs",
           "generate", "make_course",
           "nbgrader_api", "solution_notebook", "student_copy", "student_notebooks"]

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "assignments" / "source"
EXERCISES = ROOT / "notebooks" / "exercises"
SOLUTIONS = ROOT / "notebooks" / "solutions"

PL_SOURCE = ROOT / "assignments" / "pl" / "source"
#: {language: (source, exercises, solutions)}
EDITIONS = {"en": (SOURCE, EXERCISES, SOLUTIONS),
            "pl": (PL_SOURCE, ROOT / "notebooks" / "pl" / "exercises",
                   ROOT / "notebooks" / "pl" / "solutions")}

#: What an answer cell becomes in the student copy.
CODE_STUB = "answer = ...  # your answer"
TEXT_STUB = "*Your answer here (in words; formulas in $...$).*"
#: {language: (code stub, text stub)}
STUBS = {"en": (CODE_STUB, TEXT_STUB),
         "pl": ("answer = ...  # twoja odpowiedź",
                "*Tu wpisz odpowiedź (słowami; wzory w $...$).*")}
#: What an indented answer region (a function body the student writes) becomes.
BODY_STUBS = {"en": "...  # your code", "pl": "...  # twój kod"}
#: {language: (title of an exercises notebook, of its solutions)}
TITLES = {"en": ("# Exercises ", "# Worked solutions "),
          "pl": ("# Ćwiczenia ", "# Rozwiązania ")}


def language_of(nb) -> str:
    """The language of a notebook (its ``lecture_splines.language`` metadata; "en")."""
    language = nb.metadata.get("lecture_splines", {}).get("language", "en")
    if language not in STUBS:
        raise ValueError(f"nb: metadata lecture_splines.language is {language!r}, "
                         f"not one of {', '.join(STUBS)}")
    return language


def source_language(source: Path = SOURCE) -> str:
    """The language of the source notebooks in ``source`` (all must agree)."""
    found = {language_of(nbformat.read(p, as_version=4))
             for nbs in assignments(source).values() for p in nbs}
    if len(found) > 1:
        raise ValueError(f"source: {source} mixes languages {sorted(found)}")
    return found.pop() if found else "en"

_SOLUTION = re.compile(r"^\s*### (BEGIN|END) SOLUTION\s*$")
_HIDDEN = re.compile(r"^\s*### BEGIN HIDDEN TESTS\s*$.*?^\s*### END HIDDEN TESTS\s*$\n?",
                     re.M | re.S)


def assignments(source: Path = SOURCE) -> dict[str, list[Path]]:
    """{assignment: [its source notebooks]} (sorted)."""
    source = Path(source)
    if not source.is_dir():
        raise ValueError(f"source must be a folder of assignments; {source} is not a folder")
    out = {d.name: sorted(d.glob("*.ipynb")) for d in sorted(source.iterdir()) if d.is_dir()}
    return {a: nbs for a, nbs in out.items() if nbs}


def nbgrader_config(root: Path, timeout: int = 30, language: str = "en"):
    """The course configuration (a traitlets Config): paths, stubs, cell time limit."""
    from traitlets.config import Config

    c = Config()
    c.CourseDirectory.root = str(Path(root).resolve())
    c.CourseDirectory.course_id = "lecture-splines"
    c.Exchange.root = str(Path(root).resolve() / "exchange")  # unused; keeps nbgrader quiet
    code_stub, text_stub = STUBS[language]
    c.ClearSolutions.code_stub = {"python": code_stub}
    c.ClearSolutions.text_stub = text_stub
    c.Execute.timeout = int(timeout)
    c.Execute.interrupt_on_timeout = True
    c.Execute.execute_retries = 0
    return c


def nbgrader_api(root: Path, timeout: int = 30, language: str = "en", extra=None):
    """An in-process :class:`nbgrader.apps.NbGraderAPI` for the course at ``root``
    (``extra``: a traitlets Config merged into the course's)."""
    import logging
    import os

    from nbgrader.apps import NbGraderAPI

    # nbgrader runs the `alembic` command of its environment (the gradebook's schema)
    bindir = str(Path(sys.executable).parent)
    if bindir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")
    from nbgrader.coursedir import CourseDirectory

    cfg = nbgrader_config(root, timeout, language)
    if extra is not None:
        cfg.merge(extra)
    (Path(root) / "exchange").mkdir(parents=True, exist_ok=True)
    api = NbGraderAPI(coursedir=CourseDirectory(config=cfg), config=cfg)
    api.log.setLevel(logging.ERROR)
    return api


def _ok(result: dict, what: str) -> None:
    if not result.get("success"):
        raise RuntimeError(f"nbgrader {what} failed:\n{result.get('error') or result.get('log')}")


def make_course(root: Path, source: Path = SOURCE, names=None, timeout: int = 30):
    """An nbgrader course at ``root`` with the assignments of ``source`` generated
    (student copies in ``root/release``, the gradebook ``root/gradebook.db``)."""
    root = Path(root)
    found = assignments(source)
    names = sorted(found) if names is None else list(names)
    missing = [n for n in names if n not in found]
    if missing:
        raise ValueError(f"names: no assignment {', '.join(missing)} in {source}")
    for name in names:
        shutil.copytree(Path(source) / name, root / "source" / name, dirs_exist_ok=True)
    api = nbgrader_api(root, timeout, source_language(source))
    for name in names:
        _ok(api.generate_assignment(name), f"generate_assignment {name}")
    return api


def solution_notebook(nb):
    """The worked-solution copy of a source notebook (a new NotebookNode)."""
    nb = nbformat.from_dict(nb)
    exercises, solutions = TITLES[language_of(nb)]
    for cell in nb.cells:
        text = _HIDDEN.sub("", cell.source)
        lines = [ln for ln in text.split("\n") if not _SOLUTION.match(ln)]
        cell.source = "\n".join(lines).rstrip("\n")
        cell.metadata.pop("nbgrader", None)
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    first = nb.cells[0]
    first.source = re.sub("^" + re.escape(exercises), solutions, first.source, count=1)
    return nb


def _solution_name(name: str) -> str:
    return name.replace("_exercises.ipynb", "_solutions.ipynb")


def student_notebooks(source: Path = SOURCE) -> dict[str, nbformat.NotebookNode]:
    """{file name: student copy} as nbgrader generate_assignment makes them."""
    with tempfile.TemporaryDirectory(prefix="ls-course-") as tmp:
        make_course(Path(tmp), source)
        return {p.name: nbformat.read(p, as_version=4)
                for p in sorted((Path(tmp) / "release").glob("*/*.ipynb"))}


def student_copy(nb):
    """The student copy of one source notebook by nbgrader's own generate_assignment
    preprocessors, in-process and without a gradebook (all but SaveCells): the same
    notebook ``nbgrader generate_assignment`` releases, in a fraction of the time."""
    from nbconvert.preprocessors import ClearOutputPreprocessor  # noqa: F401 (nbconvert present)
    from nbgrader.preprocessors import (CheckCellMetadata, ClearHiddenTests, ClearMarkScheme,
                                        ClearOutput, ClearSolutions, ComputeChecksums,
                                        IncludeHeaderFooter, LockCells)

    nb = nbformat.from_dict(nb)
    cfg = nbgrader_config(Path(tempfile.gettempdir()), language=language_of(nb))
    resources = {"unique_key": "student-copy", "metadata": {"path": "."}}
    chain = (IncludeHeaderFooter, LockCells, ClearSolutions, ClearOutput, CheckCellMetadata,
             ComputeChecksums, ClearHiddenTests, ClearMarkScheme, ComputeChecksums,
             CheckCellMetadata)
    for cls in chain:
        nb, resources = cls(config=cfg).preprocess(nb, resources)
    return nb


def function_stubs(nb):
    """A function-writing task's student copy: the body nbgrader cleared (its code stub,
    indented) becomes ``...  # your code``, so the skeleton reads as a function to fill in."""
    language = language_of(nb)
    stub = re.escape(STUBS[language][0])
    pattern = re.compile(rf"^([ \t]+){stub}[ \t]*$", re.M)
    for cell in nb.cells:
        if cell.cell_type == "code" and cell.metadata.get("nbgrader", {}).get("solution"):
            cell.source = pattern.sub(lambda m: m.group(1) + BODY_STUBS[language], cell.source)
    return nb


def _generated(source: Path = SOURCE, fast: bool = False):
    if fast:
        out = {("exercises", p.name): student_copy(nbformat.read(p, as_version=4))
               for nbs in assignments(source).values() for p in nbs}
    else:
        out = {("exercises", k): v for k, v in student_notebooks(source).items()}
    out = {k: function_stubs(v) for k, v in out.items()}
    for nbs in assignments(source).values():
        for path in nbs:
            out[("solutions", _solution_name(path.name))] = solution_notebook(
                nbformat.read(path, as_version=4))
    return out


def generate(source: Path = SOURCE, exercises: Path = EXERCISES, solutions: Path = SOLUTIONS,
             execute: bool = True) -> list[Path]:
    """Write the student and solution copies of every source notebook (and execute them)."""
    written = []
    for (kind, name), nb in _generated(source).items():
        dest = (Path(exercises) if kind == "exercises" else Path(solutions)) / name
        dest.parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, dest)
        written.append(dest)
    if execute:
        from .execute_notebooks import execute as run

        for path in written:
            run(path)
    return written


def _comparable(nb) -> list:
    """What must agree: cell types, sources and metadata (not outputs or run counts)."""
    cells = []
    for c in nb.cells:
        meta = {k: v for k, v in c.metadata.items() if k not in ("execution",)}
        cells.append((c.cell_type, c.source, meta))
    return cells


def differences(source: Path = SOURCE, exercises: Path = EXERCISES,
                solutions: Path = SOLUTIONS, fast: bool = True) -> list[str]:
    """Where the committed copies differ from what ``source`` generates (empty: in step).

    ``fast``: student copies by :func:`student_copy` (seconds); else by a real nbgrader
    course (``generate_assignment``, slower)."""
    problems = []
    expected = _generated(source, fast=fast)
    for (kind, name), nb in expected.items():
        path = (Path(exercises) if kind == "exercises" else Path(solutions)) / name
        if not path.exists():
            problems.append(f"{kind}/{name}: missing (run `make assignments`)")
            continue
        have = _comparable(nbformat.read(path, as_version=4))
        want = _comparable(nb)
        if have != want:
            i = next((i for i, (a, b) in enumerate(zip(have, want)) if a != b), min(len(have), len(want)))
            problems.append(f"{kind}/{name}: differs from its source from cell {i} on "
                            "(run `make assignments`)")
    for kind, folder in (("exercises", exercises), ("solutions", solutions)):
        for path in sorted(Path(folder).glob("*.ipynb")):
            if (kind, path.name) not in expected:
                problems.append(f"{kind}/{path.name}: has no source in {source}")
    return problems


def main(argv: list[str]) -> int:
    """Both editions (English, then Polish when its source exists)."""
    editions = [e for lang, e in EDITIONS.items() if lang == "en" or e[0].is_dir()]
    if argv and argv[0] == "--check":
        problems = [p for src, ex, so in editions
                    for p in differences(src, ex, so, fast="--nbgrader" not in argv)]
        for p in problems:
            print(p)
        return 1 if problems else 0
    for src, ex, so in editions:
        for path in generate(src, ex, so):
            print(f"wrote {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
