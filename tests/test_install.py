"""Issue 25: the students' install (`make lab`: ``.[lab]``) is light and enough.

Read from pyproject.toml and the installed packages' metadata (nothing is installed
here): every module the notebooks and the demos import comes with the package's
dependencies and its ``lab`` extra, and none of the test tools or the lecturer's tools
does. The README gives the sizes measured.
"""
from __future__ import annotations

import ast
import importlib.metadata as md
import re
import sys
import tomllib
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
# (Babel is not here: JupyterLab's server needs it, as the catalogues do)
TEST_AND_LECTURER_TOOLS = {"pytest", "nbval", "hypothesis", "geomdl", "playwright", "nbgrader",
                           "jupyter-book", "sphinx"}


def _name(requirement: str) -> str:
    return re.split(r"[\s<>=!~;\[]", requirement.strip(), maxsplit=1)[0].lower().replace("_", "-")


def _extra_of(requirement: str) -> set[str]:
    m = re.search(r"\[([^\]]*)\]", requirement)
    return {e.strip() for e in m.group(1).split(",")} if m else set()


def direct(extras: set[str]) -> set[str]:
    """The distributions pyproject.toml asks for with these extras (extras of extras too)."""
    names = {_name(r) for r in PYPROJECT["project"]["dependencies"]}
    todo, seen = list(extras), set()
    while todo:
        extra = todo.pop()
        if extra in seen:
            continue
        seen.add(extra)
        for req in PYPROJECT["project"]["optional-dependencies"][extra]:
            if _name(req) == "lecture-splines":
                todo += _extra_of(req)
            else:
                names.add(_name(req))
    return names


def closure(names: set[str]) -> set[str]:
    """These distributions and everything they require (as installed here, no extras)."""
    todo, seen = list(names), set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        try:
            requires = md.requires(name) or []
        except md.PackageNotFoundError:
            continue
        for req in requires:
            if "extra ==" in req:
                continue
            marker = req.split(";", 1)[1] if ";" in req else ""
            if "python_version" in marker and "<" in marker and "3.1" in marker and sys.version_info >= (3, 11):
                continue
            todo.append(_name(req))
    return seen


def notebook_imports() -> set[str]:
    """Top-level modules imported by every notebook a student opens."""
    modules = set()
    for path in sorted((ROOT / "notebooks").rglob("*.ipynb")):
        if ".ipynb_checkpoints" in path.parts:
            continue
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type != "code":
                continue
            source = "\n".join(ln for ln in cell.source.splitlines() if not ln.lstrip().startswith(("%", "!")))
            try:
                tree = ast.parse(source)
            except SyntaxError:  # an answer cell with `...` and prose
                continue
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    modules |= {a.name.split(".")[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    modules.add(node.module.split(".")[0])
    return modules


def package_imports(*subpackages: str) -> set[str]:
    """Top-level modules imported anywhere in these parts of the package."""
    modules = set()
    for sub in subpackages:
        for path in (ROOT / "lecture_splines" / sub).rglob("*.py") if sub else \
                (ROOT / "lecture_splines").glob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.Import):
                    modules |= {a.name.split(".")[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    modules.add(node.module.split(".")[0])
    return modules


def test_the_students_install_has_what_the_notebooks_import():
    provided = closure(direct({"lab"}))
    distributions = md.packages_distributions()
    needed = (notebook_imports() | package_imports("", "symbolic", "widgets", "exercises")) - \
        set(sys.stdlib_module_names) - {"lecture_splines", "_sorted_eval"}
    assert {"numpy", "sympy", "ipywidgets", "matplotlib"} <= needed
    missing = {}
    for module in sorted(needed):
        dists = {_name(d) for d in distributions.get(module, [])}
        if not dists & provided:
            missing[module] = sorted(dists) or "not installed"
    assert not missing, f"imported by the notebooks or the demos, not in .[lab]: {missing}"


def test_the_students_install_has_no_test_or_lecturer_tools():
    provided = closure(direct({"lab"}))
    assert "jupyterlab" in provided and "jupyterlab-slideshow" in provided  # the decks
    assert not TEST_AND_LECTURER_TOOLS & provided, sorted(TEST_AND_LECTURER_TOOLS & provided)
    # and the test install has them all
    assert TEST_AND_LECTURER_TOOLS - {"sphinx"} <= direct({"dev"})


@pytest.mark.parametrize("target, extra", [("lab", "lab"), ("lab-pl", "lab"), ("exercises", "lab"),
                                           ("lab-lecturer", "teach"), ("grade", "teach"),
                                           ("handouts", "teach"), ("site", "teach"), ("test", "dev")])
def test_each_make_target_installs_what_it_needs(target, extra):
    makefile = (ROOT / "Makefile").read_text()
    stamp = {"lab": "$(LAB_STAMP)", "teach": "$(TEACH_STAMP)", "dev": "$(STAMP)"}[extra]
    assert re.search(rf"^{re.escape(target)}: {re.escape(stamp)}", makefile, re.M), target
    rule = re.search(rf"^{re.escape(stamp)}:.*?\n((?:\t.*\n)+)", makefile, re.M)
    assert rule and f"install,{extra})" in rule.group(1)


def test_every_make_target_is_in_make_help():
    makefile = (ROOT / "Makefile").read_text()
    targets = re.findall(r"^([a-z][a-z-]*):", makefile, re.M)
    undocumented = [t for t in targets if not re.search(rf"^{t}:[^\n]*## \S", makefile, re.M)]
    assert len(targets) >= 15 and not undocumented, undocumented


def test_the_readme_lists_what_make_help_prints():
    import shutil
    import subprocess

    if shutil.which("make") is None:
        pytest.skip("no make")
    shown = subprocess.run(["make", "-s", "-C", str(ROOT), "help"], capture_output=True, text=True,
                           check=True).stdout.rstrip()
    assert shown.count("\n") >= 15
    assert shown in (ROOT / "README.md").read_text(), "README's target list differs from make help"
