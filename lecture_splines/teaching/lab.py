"""A lecture machine that starts clean: what ``make lab`` and ``make lab-pl`` do first.

JupyterLab keeps two kinds of state between sessions: the *workspace* (the open tabs
and the layout, ``JUPYTERLAB_WORKSPACES_DIR``) and the *user settings*
(``JUPYTERLAB_SETTINGS_DIR``). jupyterlab-slideshow stores whether a deck is being
presented in its user settings (``jupyterlab-slideshow:plugin``, ``active``), so a deck
left presenting when the browser was closed comes back presenting at the next start,
and a restored workspace reopens whatever was open last, in any clone that shares the
default folders under ``~/.jupyter``.

``make lab`` therefore keeps both folders inside the clone (under ``.venv/``, ignored
by git) and runs ``python -m lecture_splines.teaching.lab SETTINGS_DIR WORKSPACES_DIR`` before
JupyterLab starts: the saved workspaces are removed (JupyterLab then opens only the
course map given by ``--LabApp.default_url``) and the slideshow's ``active`` is set to
false, keeping any other slideshow setting the lecturer chose.

The students' lab (``make lab``, ``make lab-pl``) also has no instructor tools:
``--student CONFIG_DIR`` writes a Jupyter config folder (used as ``JUPYTER_CONFIG_DIR``)
that disables nbgrader's JupyterLab extension (the *Nbgrader* menu, Create Assignment,
Formgrader, the Validate button: English words in the Polish lab, and tools a student
has no use for) and nbgrader's server extensions. ``make lab-lecturer`` starts without
it, with every nbgrader tool (``--lecturer CONFIG_DIR``).

Both labs also go without JupyterLab's busy favicon (:data:`LECTURE_ROOM_DISABLED`): it
swaps the page's ``<link rel=icon>`` at every busy/idle change of the kernel, two per
frame of a demo, and each swap costs the page a resource fetch, an icon decode and a
style recalculation of the whole document (about 10 % of the page's time while a point
is dragged; the demos' frame rate in ``make bench`` rose from about 17 to 22 images/s at
150 % zoom without it). The kernel's state still shows on the status bar.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

__all__ = ["LECTURE_ROOM_DISABLED", "NBGRADER_LAB_EXTENSION", "NBGRADER_SERVER_EXTENSIONS",
           "SLIDESHOW_SETTINGS", "lecturer_config", "start_clean", "student_config"]

#: the slideshow plugin's user-settings file, relative to JUPYTERLAB_SETTINGS_DIR
SLIDESHOW_SETTINGS = Path("jupyterlab-slideshow") / "plugin.jupyterlab-settings"


#: nbgrader's JupyterLab extension (all its plugins: menu, create assignment, formgrader,
#: validate, assignment and course lists)
NBGRADER_LAB_EXTENSION = "@jupyter/nbgrader"
#: JupyterLab plugins off in the lecture room's labs, the students' and the lecturer's
#: (the busy favicon: see the module's docstring)
LECTURE_ROOM_DISABLED = ("@jupyterlab/application-extension:faviconbusy",)
#: nbgrader's server extensions (jupyter_server_config.d/nbgrader.json enables them)
NBGRADER_SERVER_EXTENSIONS = (
    "nbgrader.server_extensions.formgrader",
    "nbgrader.server_extensions.assignment_list",
    "nbgrader.server_extensions.course_list",
    "nbgrader.server_extensions.validate_assignment",
)


def student_config(config_dir: Path) -> list[Path]:
    """Write a Jupyter config folder without nbgrader's instructor tools; return its files.

    ``labconfig/page_config.json`` disables the JupyterLab extension, and
    ``jupyter_server_config.json`` the server extensions. The folder is this clone's
    own (under ``.venv/``): it is rewritten at every start.
    """
    config_dir = Path(config_dir)
    page = _page_config(config_dir, (NBGRADER_LAB_EXTENSION, *LECTURE_ROOM_DISABLED))
    server = config_dir / "jupyter_server_config.json"
    server.write_text(json.dumps({"ServerApp": {"jpserver_extensions": {
        name: False for name in NBGRADER_SERVER_EXTENSIONS}}}, indent=2) + "\n", encoding="utf-8")
    return [page, server]


def lecturer_config(config_dir: Path) -> list[Path]:
    """Write the lecturer's Jupyter config folder (every nbgrader tool; the lecture
    room's plugins off, :data:`LECTURE_ROOM_DISABLED`); return its files."""
    return [_page_config(Path(config_dir), LECTURE_ROOM_DISABLED)]


def _page_config(config_dir: Path, disabled) -> Path:
    page = config_dir / "labconfig" / "page_config.json"
    page.parent.mkdir(parents=True, exist_ok=True)
    page.write_text(json.dumps({"disabledExtensions": {name: True for name in disabled}}, indent=2) + "\n",
                    encoding="utf-8")
    return page


def start_clean(settings_dir: Path, workspaces_dir: Path) -> list[Path]:
    """Remove the saved workspaces and switch the deck off; return the files removed."""
    settings_dir, workspaces_dir = Path(settings_dir), Path(workspaces_dir)
    workspaces_dir.mkdir(parents=True, exist_ok=True)
    removed = sorted(workspaces_dir.glob("*.jupyterlab-workspace"))
    for path in removed:
        path.unlink()
    settings = settings_dir / SLIDESHOW_SETTINGS
    values = {}
    if settings.exists():
        try:
            values = json.loads(settings.read_text(encoding="utf-8"))
        except ValueError:  # comments or hand edits: JupyterLab rewrites the file anyway
            values = {}
        if not isinstance(values, dict):
            values = {}
    values["active"] = False
    settings.parent.mkdir(parents=True, exist_ok=True)
    settings.write_text(json.dumps(values, indent=4) + "\n", encoding="utf-8")
    return removed


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    configs = []  # (how to write it, CONFIG_DIR)
    for flag, write in (("--student", student_config), ("--lecturer", lecturer_config)):
        if flag in args:
            i = args.index(flag)
            if i + 1 >= len(args):
                print(f"{flag} needs a CONFIG_DIR", file=sys.stderr)
                return 2
            configs.append((write, Path(args[i + 1])))
            del args[i:i + 2]
    if len(configs) > 1:
        print("--student and --lecturer are two labs: give one", file=sys.stderr)
        return 2
    if args and len(args) != 2 or not args and not configs:
        print("usage: python -m lecture_splines.teaching.lab SETTINGS_DIR WORKSPACES_DIR "
              "[--student CONFIG_DIR | --lecturer CONFIG_DIR]\n"
              "   or: python -m lecture_splines.teaching.lab --student CONFIG_DIR",
              file=sys.stderr)
        return 2
    if args:  # (without them: a JupyterHub image, the config only)
        start_clean(Path(args[0]), Path(args[1]))
    for write, folder in configs:
        write(folder)
    return 0

if __name__ == "__main__":
    sys.exit(main())
