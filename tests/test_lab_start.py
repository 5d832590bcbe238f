"""`make lab` / `make lab-pl` start clean: the course map, no deck, this clone's state only.

The Makefile's command lines are read with ``make -n`` (nothing is started), and the
clean-start step (``lecture_splines.teaching.lab``) is run on temporary folders.
"""
from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from lecture_splines.teaching.lab import SLIDESHOW_SETTINGS, main, start_clean, student_config

ROOT = Path(__file__).resolve().parents[1]


def make_n(target: str) -> str:
    if shutil.which("make") is None:
        pytest.skip("no make")
    out = subprocess.run(["make", "-n", "-s", "-C", str(ROOT), target], capture_output=True, text=True,
                         check=True).stdout
    return out.replace("\\\n", " ")


def lab_lines(target: str) -> tuple[list[str], list[str]]:
    """The clean-start command and the JupyterLab command of a target, as words."""
    lines = [ln for ln in make_n(target).splitlines() if ln.strip()]
    start = [shlex.split(ln) for ln in lines if "lecture_splines.teaching.lab" in ln]
    lab = [shlex.split(ln) for ln in lines if re.search(r"jupyter lab\b", ln)]
    assert len(start) == 1 and len(lab) == 1, lines
    return start[0], lab[0]


def env_of(words: list[str]) -> dict[str, str]:
    return dict(w.split("=", 1) for w in words if re.fullmatch(r"[A-Z_]+=.*", w))


@pytest.mark.parametrize("target, notebook", [("lab", "00_index.ipynb"), ("lab-pl", "pl/00_index.ipynb")])
def test_lab_opens_the_course_map_with_its_own_state(target, notebook):
    start, lab = lab_lines(target)
    assert f"--LabApp.default_url=/lab/tree/{notebook}" in lab
    env = env_of(lab)
    settings, workspaces = Path(env["JUPYTERLAB_SETTINGS_DIR"]), Path(env["JUPYTERLAB_WORKSPACES_DIR"])
    for folder in (settings, workspaces):
        assert folder.is_absolute() and folder.is_relative_to(ROOT), folder
        rel = folder.relative_to(ROOT).as_posix()
        ignored = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "-q", rel + "/x"])
        assert ignored.returncode == 0, f"{rel} is not ignored by git"
    # the clean start works on the very folders JupyterLab is given, before it starts
    folders = start[start.index("lecture_splines.teaching.lab") + 1:][:2]
    assert [(ROOT / p).resolve() for p in folders] == [settings.resolve(), workspaces.resolve()]


def _config_dir(target: str) -> tuple[list[str], Path]:
    start, lab = lab_lines(target)
    folder = Path(env_of(lab)["JUPYTER_CONFIG_DIR"])
    assert folder.is_absolute() and folder.is_relative_to(ROOT / ".venv"), folder
    return start, folder


@pytest.mark.parametrize("target", ["lab", "lab-pl"])
def test_the_students_lab_has_no_instructor_tools(target, tmp_path):
    start, folder = _config_dir(target)
    # the very folder JupyterLab reads its config from is written, before it starts
    assert (ROOT / start[start.index("--student") + 1]).resolve() == folder.resolve()
    # what that writes: nbgrader's Lab extension (menu, Create Assignment, Formgrader,
    # Validate) and its server extensions disabled, and the busy favicon
    files = student_config(tmp_path / "cfg")
    page = json.loads((tmp_path / "cfg" / "labconfig" / "page_config.json").read_text())
    assert page == {"disabledExtensions": {"@jupyter/nbgrader": True,
                                           "@jupyterlab/application-extension:faviconbusy": True}}
    server = json.loads((tmp_path / "cfg" / "jupyter_server_config.json").read_text())
    installed = json.loads(
        (Path(sys.prefix) / "etc/jupyter/jupyter_server_config.d/nbgrader.json").read_text())
    enabled = {k for k, v in installed["ServerApp"]["jpserver_extensions"].items() if v}
    assert enabled and set(server["ServerApp"]["jpserver_extensions"]) == enabled
    assert not any(server["ServerApp"]["jpserver_extensions"].values())
    assert len(files) == 2 and main([str(tmp_path / "s"), str(tmp_path / "w"), "--student"]) == 2
    assert main(["--student", str(tmp_path / "hub")]) == 0  # a JupyterHub image's set-up
    assert (tmp_path / "hub" / "labconfig" / "page_config.json").is_file()


def test_the_lecturers_lab_keeps_the_nbgrader_tools(tmp_path):
    start, folder = _config_dir("lab-lecturer")
    assert "--student" not in start
    assert folder != _config_dir("lab")[1]
    # its own config folder, written before JupyterLab starts: only the busy favicon off
    assert (ROOT / start[start.index("--lecturer") + 1]).resolve() == folder.resolve()
    assert main([str(tmp_path / "s"), str(tmp_path / "w"), "--lecturer", str(tmp_path / "cfg")]) == 0
    page = json.loads((tmp_path / "cfg" / "labconfig" / "page_config.json").read_text())
    assert page == {"disabledExtensions": {"@jupyterlab/application-extension:faviconbusy": True}}
    assert not (tmp_path / "cfg" / "jupyter_server_config.json").exists()
    assert main([str(tmp_path / "s"), str(tmp_path / "w"), "--lecturer", "a", "--student", "b"]) == 2
    assert env_of(lab_lines("lab-lecturer")[1])["JUPYTERLAB_WORKSPACES_DIR"] != \
        env_of(lab_lines("lab")[1])["JUPYTERLAB_WORKSPACES_DIR"]


def test_english_and_polish_labs_keep_apart():
    en, pl = (env_of(lab_lines(t)[1]) for t in ("lab", "lab-pl"))
    assert en["JUPYTERLAB_SETTINGS_DIR"] != pl["JUPYTERLAB_SETTINGS_DIR"]
    assert en["JUPYTERLAB_WORKSPACES_DIR"] != pl["JUPYTERLAB_WORKSPACES_DIR"]
    assert pl["JUPYTERLAB_SETTINGS_DIR"].endswith(".venv/share/jupyter/lab/user-settings-pl")
    assert pl.get("LECTURE_SPLINES_LANG") == "pl" and "LECTURE_SPLINES_LANG" not in en


def test_start_clean_drops_the_workspace_and_stops_the_deck(tmp_path):
    settings, workspaces = tmp_path / "settings", tmp_path / "workspaces"
    workspaces.mkdir()
    saved = workspaces / "default-37a8.jupyterlab-workspace"
    saved.write_text('{"data": {"notebook:04_bspline_iterative_pia.ipynb": {}}}')
    (workspaces / "notes.txt").write_text("not a workspace")
    deck = settings / SLIDESHOW_SETTINGS
    deck.parent.mkdir(parents=True)
    deck.write_text(json.dumps({"active": True, "showCodeCellPrompt": True}))
    assert start_clean(settings, workspaces) == [saved]
    assert not saved.exists() and (workspaces / "notes.txt").exists()
    assert json.loads(deck.read_text()) == {"active": False, "showCodeCellPrompt": True}


def test_start_clean_on_a_new_clone_and_on_a_hand_edited_file(tmp_path):
    assert main([str(tmp_path / "s"), str(tmp_path / "w")]) == 0
    deck = tmp_path / "s" / SLIDESHOW_SETTINGS
    assert json.loads(deck.read_text()) == {"active": False}
    assert (tmp_path / "w").is_dir()
    deck.write_text('{\n  // presenting\n  "active": true\n}')
    start_clean(tmp_path / "s", tmp_path / "w")
    assert json.loads(deck.read_text()) == {"active": False}
    assert main([]) == 2


def test_the_lecture_rooms_disabled_plugins_exist():
    """A renamed plugin would be disabled in name only: each id is in the installed lab."""
    from lecture_splines.teaching.lab import LECTURE_ROOM_DISABLED

    static = Path(sys.prefix) / "share" / "jupyter" / "lab" / "static"
    if not static.is_dir():
        pytest.skip(f"no JupyterLab installed in {sys.prefix}")
    bundles = "".join(p.read_text(encoding="utf-8", errors="replace") for p in static.glob("*.js"))
    for plugin in LECTURE_ROOM_DISABLED:
        assert f'id:"{plugin}"' in bundles, f"{plugin}: no such plugin in this JupyterLab"
