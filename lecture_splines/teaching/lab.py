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
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

__all__ = ["SLIDESHOW_SETTINGS", "start_clean"]

#: the slideshow plugin's user-settings file, relative to JUPYTERLAB_SETTINGS_DIR
SLIDESHOW_SETTINGS = Path("jupyterlab-slideshow") / "plugin.jupyterlab-settings"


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
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: python -m lecture_splines.teaching.lab SETTINGS_DIR WORKSPACES_DIR", file=sys.stderr)
        return 2
    start_clean(Path(args[0]), Path(args[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
