"""Issue 7: every topic notebook runs in JupyterLab in a real browser and its demo responds.

Per notebook: open it in headless Chromium, wait for an idle kernel, Run All, no error
output; then press a key on every slider (the caption must name the new value and the
figure must change) and drag data point 1 (the kernel must see the point at the release
position, read from the hidden .ls-geometry widget, and the figure must change; the
caption names only control values, so it is checked to stay valid, not to change), then
drag it back slowly. After the slider steps and after each drag the canvas in the
browser must equal the kernel's figure pixel for pixel (read through a second kernel
client): captions and geometry can be right while the student sees stale curves.
A screenshot of the demo's output cell is saved to tests/browser/screenshots/<notebook>.png.
Speed is measured in benchmarks/bench_browser.py, not here.
"""
import json

import pytest

import lab
from conftest import SCREENSHOTS

pytestmark = pytest.mark.browser

DRAG_PX = 35  # how far point 1 is dragged (canvas CSS pixels), towards the canvas centre
DRAG_TOLERANCE_PX = 3  # the kernel's point vs the release position
MAX_MISMATCH = 1e-4  # fraction of canvas pixels allowed to differ from the kernel's figure


def test_lab_keeps_its_token_and_listens_on_loopback_only(lab_server):
    assert len(lab_server.token) >= 32
    assert lab_server.request("/api/status")[0] == 200
    # Without (or with a wrong) token the REST API is refused ...
    assert lab_server.request("/api/sessions", token=False)[0] == 403
    wrong = lab.LabServer(lab_server.workdir, port=lab_server.port, token="0" * 48)
    assert wrong.request("/api/sessions")[0] == 403
    # ... and the Lab page sends the browser to the login page.
    status, headers, _ = lab_server.request("/lab", token=False)
    assert status == 302 and "/login" in headers.get("Location", ""), (status, headers)
    assert lab_server.listening_addresses() == ["127.0.0.1"]
    # The server reports what it is doing: a token, loopback only.
    (info,) = [json.loads(p.read_text()) for p in lab_server.runtime_dir.glob("jpserver-*.json")]
    assert info["token"] == lab_server.token and info["hostname"] == "127.0.0.1"


def test_server_serves_a_copy_of_the_notebooks(lab_server):
    assert lab_server.notebook_dir != lab.NOTEBOOKS
    assert not lab_server.notebook_dir.is_relative_to(lab.ROOT)
    assert sorted(p.name for p in lab_server.notebook_dir.glob("*.ipynb")) == sorted(
        p.name for p in lab.NOTEBOOKS.glob("*.ipynb")
    )


def _drag_vector(geometry, index):
    """DRAG_PX towards the canvas centre along both axes (stays inside the axes)."""
    (w, h), (x, y) = geometry["canvas"], geometry["points_px"][index]
    return (DRAG_PX if x < w / 2 else -DRAG_PX), (DRAG_PX if y < h / 2 else -DRAG_PX)


def _assert_browser_shows_kernel_figure(nb, after):
    """The canvas in the browser equals the kernel's Agg buffer, pixel for pixel.

    Catches frames lost on the way (ipympl sends diff frames; a lost one leaves stale
    curves and points on the canvas while every caption and geometry is right)."""
    _within(f"the canvas to settle after {after}", nb.wait_image_quiet)
    kernel, shown = nb.kernel_image(), nb.browser_image()
    mismatch = lab.image_mismatch(kernel, shown)
    stem = f"MISMATCH-{nb.name.removesuffix('.ipynb')}"
    if mismatch > MAX_MISMATCH:
        from PIL import Image

        SCREENSHOTS.mkdir(exist_ok=True)
        Image.fromarray(kernel).save(SCREENSHOTS / f"{stem}-kernel.png")
        Image.fromarray(shown).save(SCREENSHOTS / f"{stem}-browser.png")
    assert mismatch <= MAX_MISMATCH, (
        f"after {after} the browser's canvas differs from the kernel's figure in "
        f"{mismatch:.2%} of its pixels (shapes {shown.shape} / {kernel.shape}); "
        f"see tests/browser/screenshots/{stem}-kernel.png and -browser.png"
    )


def _within(what, wait, *args):
    """Run a wait; a timeout becomes an assertion that says what did not happen."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        return wait(*args)
    except PlaywrightTimeout:
        pytest.fail(f"timed out ({lab.UPDATE_TIMEOUT} s) waiting for {what}", pytrace=False)


def _wait_point_at(nb, index, start, target):
    """Wait until the kernel's point ``index`` is at the release position.

    A topic may constrain a drag (the natural spline moves only y by default): each
    coordinate must be at the target or unchanged, and at least one at the target."""
    nb.page.wait_for_function(
        lab.JS_HELPERS
        + "([i, s, t, tol]) => { const g = lsUiCell().querySelector('.ls-geometry');"
        " const p = JSON.parse(g.textContent).points_px[i];"
        " const at = [0, 1].map(k => Math.abs(p[k] - t[k]) <= tol);"
        " const kept = [0, 1].map(k => Math.abs(p[k] - s[k]) <= tol);"
        " return (at[0] || kept[0]) && (at[1] || kept[1]) && (at[0] || at[1]); }",
        arg=[index, start, target, DRAG_TOLERANCE_PX],
        timeout=lab.UPDATE_TIMEOUT * 1000,
        polling=50,
    )


@pytest.mark.parametrize("name", lab.TOPIC_NOTEBOOKS)
def test_notebook_runs_and_its_demo_responds(lab_server, page, name):
    assert (lab_server.notebook_dir / name).exists(), f"notebooks/{name} does not exist"
    nb = lab.Notebook(page, lab_server, name).open()
    nb.run_all()
    problems = nb.problems()
    assert not problems, "errors in the notebook:\n" + "\n".join(problems)
    collapsed = set(nb.collapsed())  # no prompt number shown; run_all() waited for the kernel
    unrun = [(i, p) for i, p in enumerate(nb.prompts()) if not p.strip("[]:").isdigit() and i not in collapsed]
    assert all(p == "[ ]:" for _, p in unrun), f"cells still running after Run All: {unrun}"
    assert page.locator(f"{lab.PANEL} .ls-caption").count() >= 1, (
        "the demo shows no .ls-caption (is lecture_splines.widgets still a placeholder?)"
    )
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        nb.wait_ui()
    except PlaywrightTimeout:
        pytest.fail(
            "the demo's ipympl canvas showed no image within 60 s; "
            f"problems: {nb.problems()}; console errors: {page.lab_console[-10:]}",
            pytrace=False,
        )

    names = nb.slider_names()
    assert names, "the demo has no .ls-slider-* slider"
    for slider in names:
        caption, image = nb.caption(), nb.image_hash()
        key = nb.press_slider(slider)
        readout = nb.slider_readout(slider)
        what = f"{key} on slider {slider!r} (readout {readout!r}, caption was {caption!r})"
        _within(f"the caption to name the new value after {what}", nb.wait_caption_not, caption, f"= {readout}")
        _within(f"the figure to change after {what}", nb.wait_image_not, image)
    _assert_browser_shows_kernel_figure(nb, "the slider steps")

    geometry, image, valid = nb.geometry(), nb.image_hash(), nb.message() == ""
    point0 = lab_server.kernel_eval(name, "ui.points[0].tolist()")
    start, target = nb.drag(1, *_drag_vector(geometry, 1))
    what = f"dragging point 1 from {start} to {target} (canvas px)"
    _within(f"the kernel to see point 1 at the release position after {what}", _wait_point_at, nb, 1, start, target)
    _within(f"the figure to change after {what}", nb.wait_image_not, image)
    # (in data coordinates: a demo whose view is fitted at every edit, 03's, moves the
    # pixels of every point when the view changes)
    assert lab_server.kernel_eval(name, "ui.points[0].tolist()") == point0, "dragging point 1 moved point 0"
    # The caption names the controls (unchanged by a drag); a valid state stays valid.
    if valid:
        assert "invalid" not in nb.caption() and nb.message() == "", (nb.caption(), nb.message())
    nb.wait_image_quiet()
    nb.screenshot(SCREENSHOTS / f"{name.removesuffix('.ipynb')}.png")
    _assert_browser_shows_kernel_figure(nb, what)

    # A slower drag back (more mouse moves, as a student's hand makes).
    back = nb.geometry()["points_px"][1]
    start, target = nb.drag(1, start[0] - back[0], start[1] - back[1], steps=25)
    what = f"dragging point 1 back from {start} to {target} in 25 moves"
    _within(f"the kernel to see point 1 at the release position after {what}", _wait_point_at, nb, 1, start, target)
    _assert_browser_shows_kernel_figure(nb, what)
    assert page.lab_errors == [], f"JavaScript errors: {page.lab_errors}"
