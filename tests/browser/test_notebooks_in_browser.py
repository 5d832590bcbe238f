"""Issue 7: every notebook with demos runs in JupyterLab in a real browser and its demos respond.

Per notebook (``lab.DEMOS``: 01-04 one demo each, 06 two): open it in headless Chromium,
wait for an idle kernel, Run All, no error output; then, for each demo, press a key on
every slider (the caption must name the new value and the figure must change) and drag
data point 1 (the kernel must see the point at the release position, read from the
hidden .ls-geometry widget, and the figure must change; the caption names only control
values, so it is checked to stay valid, not to change), then drag it back slowly. After
the slider steps and after each drag the canvas in the browser must equal the kernel's
figure pixel for pixel (read through a second kernel client): captions and geometry can
be right while the student sees stale curves.
A screenshot of each demo's output cell is saved to tests/browser/screenshots/<notebook>.png
(06: <notebook>-<variable>.png).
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

    Catches frames lost or garbled on the way (a lost one leaves stale curves and points
    on the canvas while every caption and geometry is right)."""
    _within(f"the canvas to settle after {after}", nb.wait_image_quiet)
    kernel, shown = nb.kernel_image(), nb.browser_image()
    mismatch = lab.image_mismatch(kernel, shown)
    stem = f"MISMATCH-{nb.name.removesuffix('.ipynb')}{nb.demo_suffix}"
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


def _to_data(nb, points_px):
    """Canvas CSS pixels (origin top-left) -> data coordinates under the kernel's view now."""
    import ast

    pts = ", ".join(f"({x!r}, {y!r})" for x, y in points_px)
    ui = nb.ui_var
    expr = (f"(lambda r: {ui}.ax.transData.inverted().transform("
            f"[(x * r, {ui}.fig.bbox.height - y * r) for x, y in [{pts}]]).tolist())({ui}._device_ratio())")
    return ast.literal_eval(nb.server.kernel_eval(nb.name, expr))


def _drag_and_wait(nb, index, dx, dy, steps=8):
    """Drag point ``index`` by (dx, dy) canvas px; wait until the kernel has the release.

    Checked in data coordinates, mapped under the view the drag happened in (the view
    stays fixed while a point is dragged; 03 refits it at the release, which moves every
    point's pixels). A topic may constrain a drag (the natural spline moves only y by
    default): each coordinate must be at the target or unchanged, and at least one at
    the target, to within DRAG_TOLERANCE_PX. Returns (start, target) in canvas px."""
    import ast
    import time

    start = nb.geometry()["points_px"][index]
    target = [start[0] + dx, start[1] + dy]
    s, t, t_tol = _to_data(nb, [start, target, [target[0] + DRAG_TOLERANCE_PX, target[1] - DRAG_TOLERANCE_PX]])
    tol = [abs(t_tol[k] - t[k]) for k in (0, 1)]
    nb.drag(index, dx, dy, steps=steps)
    deadline = time.monotonic() + lab.UPDATE_TIMEOUT
    what = f"dragging point {index} from {start} to {target} (canvas px) in {steps} moves"
    while True:
        p, dragging = ast.literal_eval(
            nb.server.kernel_eval(nb.name, f"({nb.ui_var}.points[{index}].tolist(), {nb.ui_var}._drag_index)"))
        at = [abs(p[k] - t[k]) <= tol[k] for k in (0, 1)]
        kept = [abs(p[k] - s[k]) <= tol[k] for k in (0, 1)]
        if dragging is None and all(a or k for a, k in zip(at, kept)) and any(at):
            return start, target, what
        if time.monotonic() > deadline:
            pytest.fail(f"timed out ({lab.UPDATE_TIMEOUT} s) waiting for the kernel to see point {index} at the "
                        f"release position after {what}: it is at {p} (data), the target {t}, the start {s}",
                        pytrace=False)
        time.sleep(0.1)


@pytest.mark.parametrize("name", list(lab.DEMOS))
def test_notebook_runs_and_its_demos_respond(lab_server, page, name):
    assert (lab_server.notebook_dir / name).exists(), f"notebooks/{name} does not exist"
    nb = lab.Notebook(page, lab_server, name).open()
    nb.run_all()
    problems = nb.problems()
    assert not problems, "errors in the notebook:\n" + "\n".join(problems)
    collapsed = set(nb.collapsed())  # no prompt number shown; run_all() waited for the kernel
    unrun = [(i, p) for i, p in enumerate(nb.prompts()) if not p.strip("[]:").isdigit() and i not in collapsed]
    assert all(p == "[ ]:" for _, p in unrun), f"cells still running after Run All: {unrun}"
    demos = lab.DEMOS[name]
    shown = page.locator(f"{lab.PANEL} .ls-caption").count()
    assert shown == len(demos), (
        f"the notebook shows {shown} demo(s) with a .ls-caption, expected {len(demos)} ({', '.join(demos)}); "
        "is lecture_splines.widgets still a placeholder?"
    )
    for index, variable in enumerate(demos):
        _demo_responds(nb.select_demo(index, variable), lab_server, name)
    assert page.lab_errors == [], f"JavaScript errors: {page.lab_errors}"


def _demo_responds(nb, lab_server, name):
    """The selected demo (nb.ui_var in the kernel): sliders, a drag and a slow drag back."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    ui, page = nb.ui_var, nb.page
    try:
        nb.wait_ui()
    except PlaywrightTimeout:
        pytest.fail(
            f"the demo {ui}'s figure showed no image within 60 s; "
            f"problems: {nb.problems()}; console errors: {page.lab_console[-10:]}",
            pytrace=False,
        )

    names = nb.slider_names()
    assert names, f"the demo {ui} has no .ls-slider-* slider"
    for slider in names:
        caption, image = nb.caption(), nb.image_hash()
        key = nb.press_slider(slider)
        readout = nb.slider_readout(slider)
        what = f"{key} on slider {slider!r} of {ui} (readout {readout!r}, caption was {caption!r})"
        _within(f"the caption to name the new value after {what}", nb.wait_caption_not, caption,
                nb.caption_value(readout))
        _within(f"the figure to change after {what}", nb.wait_image_not, image)
    _assert_browser_shows_kernel_figure(nb, f"the slider steps of {ui}")

    geometry, image, valid = nb.geometry(), nb.image_hash(), nb.message() == ""
    point0 = lab_server.kernel_eval(name, f"{ui}.points[0].tolist()")
    start, target, what = _drag_and_wait(nb, 1, *_drag_vector(geometry, 1))
    _within(f"the figure to change after {what} in {ui}", nb.wait_image_not, image)
    # (in data coordinates: a demo whose view is fitted at every edit, 03's, moves the
    # pixels of every point when the view changes)
    assert lab_server.kernel_eval(name, f"{ui}.points[0].tolist()") == point0, f"dragging point 1 of {ui} moved point 0"
    # The caption names the controls (unchanged by a drag); a valid state stays valid.
    if valid:
        assert "invalid" not in nb.caption() and nb.message() == "", (ui, nb.caption(), nb.message())
    nb.wait_image_quiet()
    nb.screenshot(SCREENSHOTS / f"{name.removesuffix('.ipynb')}{nb.demo_suffix}.png")
    _assert_browser_shows_kernel_figure(nb, f"{what} in {ui}")

    # A slower drag back (more mouse moves, as a student's hand makes).
    back = nb.geometry()["points_px"][1]
    _, _, what = _drag_and_wait(nb, 1, start[0] - back[0], start[1] - back[1], steps=25)
    _assert_browser_shows_kernel_figure(nb, f"{what} in {ui}")
