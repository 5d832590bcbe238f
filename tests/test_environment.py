"""environment.yml (conda, Binder) and pyproject.toml list the same packages."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# PyPI name -> conda-forge name where they differ.
CONDA_NAMES = {}


def _name(requirement: str) -> str:
    return re.split(r"[\s<>=!~;\[]", requirement.strip(), maxsplit=1)[0].lower().replace("_", "-")


def pyproject_packages() -> set[str]:
    try:
        import tomllib
    except ImportError:  # Python 3.10
        tomllib = pytest.importorskip("tomli")
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    reqs = list(data["project"]["dependencies"])
    for extra in data["project"].get("optional-dependencies", {}).values():
        reqs += extra
    return {CONDA_NAMES.get(_name(r), _name(r)) for r in reqs} - {"lecture-splines"}  # extras of extras


def environment_packages() -> set[str]:
    names = set()
    in_pip = in_deps = False
    for line in (ROOT / "environment.yml").read_text().splitlines():
        stripped = line.split("#", 1)[0].rstrip()
        if re.match(r"^\S", stripped):  # a top-level key: name, channels, dependencies
            in_deps = stripped.startswith("dependencies:")
            continue
        if not in_deps:
            continue
        if re.match(r"^\s*-\s*pip:\s*$", stripped):
            in_pip = True
            continue
        m = re.match(r"^(\s*)-\s*(\S.*)$", stripped)
        if not m:
            continue
        if in_pip and len(m.group(1)) > 2:
            continue  # the "-e ." line installs the package itself
        names.add(_name(m.group(2)))
    return names - {"python", "pip"}


def test_environment_lists_the_same_packages_as_pyproject():
    py, env = pyproject_packages(), environment_packages()
    assert py, "no dependencies read from pyproject.toml"
    assert env, "no dependencies read from environment.yml"
    assert py - env == set(), f"in pyproject.toml but not environment.yml: {sorted(py - env)}"
    assert env - py == set(), f"in environment.yml but not pyproject.toml: {sorted(env - py)}"


def test_environment_installs_the_package_itself():
    assert re.search(r"^\s*-\s*-e\s+\.\s*$", (ROOT / "environment.yml").read_text(), re.M)
