"""jupyterlab/overrides.json: the lecture room's JupyterLab defaults (make venv installs it).

No news toast or update check on the projector; presentation text sizes while a deck
is presented (jupyterlab-fonts global styles); the kernel's busy indicator on the status
bar, not in the notebook toolbar (there every busy/idle change, two per demo frame, made
the toolbar re-scan its buttons for focus: ~3 ms each in the page). Each block is validated against the
plugin's own settings schema as installed, so a renamed setting fails here. That the
sizes reach the page is checked in tests/browser/test_decks.py.
"""
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = ROOT / "jupyterlab" / "overrides.json"
SCHEMAS = Path(sys.prefix) / "share" / "jupyter" / "lab" / "schemas"
SCHEMA_FILES = {
    "@jupyterlab/apputils-extension:notification": SCHEMAS / "@jupyterlab" / "apputils-extension" / "notification.json",
    "@jupyterlab/notebook-extension:tracker": SCHEMAS / "@jupyterlab" / "notebook-extension" / "tracker.json",
    "@deathbeds/jupyterlab-fonts:fonts": Path(sys.prefix) / "share" / "jupyter" / "labextensions" / "@deathbeds"
    / "jupyterlab-fonts" / "schemas" / "@deathbeds" / "jupyterlab-fonts" / "fonts.json",
}


def overrides() -> dict:
    return json.loads(OVERRIDES.read_text())


def test_no_news_toast_and_no_update_check():
    note = overrides()["@jupyterlab/apputils-extension:notification"]
    assert note == {"fetchNews": "false", "checkForUpdates": False}


def test_presentation_sizes():
    styles = overrides()["@deathbeds/jupyterlab-fonts:fonts"]["styles"]
    presenting = styles["body[data-jp-deck-mode='presenting']"]
    px = {k: float(v.removesuffix("px")) for k, v in presenting.items() if k.startswith("--")}
    assert px["--jp-content-font-size1"] >= 20
    assert min(px["--jp-code-font-size"], px["--jp-widgets-font-size"]) >= 17


def test_busy_indicator_on_the_status_bar():
    status = overrides()["@jupyterlab/notebook-extension:tracker"]["kernelStatus"]
    assert status["showOnStatusBar"] is True and status["showProgress"] is True


def test_cells_off_screen_are_skipped_by_layout_and_paint():
    """The lecture room keeps JupyterLab's content-visibility windowing: with every cell
    laid out and painted ("none", as the browser tests run), each frame of a demo costs
    ~10 ms more and its slider misses 50 ms (benchmarks/bench_browser.py)."""
    tracker = overrides()["@jupyterlab/notebook-extension:tracker"]
    assert tracker["windowingMode"] == "contentVisibility"
    sys.path.insert(0, str(ROOT / "tests" / "browser"))
    import lab

    room = lab.LECTURE_ROOM_SETTINGS["@jupyterlab/notebook-extension/tracker"]
    assert "windowingMode" not in room  # the bench's page takes the lecture room's value


@pytest.mark.parametrize("plugin", sorted(SCHEMA_FILES))
def test_overrides_follow_the_installed_schemas(plugin):
    jsonschema = pytest.importorskip("jsonschema")
    schema_file = SCHEMA_FILES[plugin]
    assert schema_file.exists(), f"{plugin}: no schema at {schema_file} (is the extension installed?)"
    schema = json.loads(schema_file.read_text())
    values = overrides()[plugin]
    unknown = set(values) - set(schema["properties"])
    assert not unknown, f"{plugin}: settings the plugin does not have: {unknown}"
    jsonschema.validate(values, schema)


def test_make_venv_installed_the_overrides():
    installed = Path(sys.prefix) / "share" / "jupyter" / "lab" / "settings" / "overrides.json"
    if Path(sys.prefix).resolve() != (ROOT / ".venv").resolve():
        pytest.skip(f"not the project's .venv ({sys.prefix}): make venv installs the overrides there")
    assert installed.exists(), f"{installed} is missing: run make venv"
    assert json.loads(installed.read_text()) == overrides(), f"{installed} is stale: run make venv"
