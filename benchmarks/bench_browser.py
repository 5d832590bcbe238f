"""Issues 7 and 23, "instant on the projector": latency of every demo in a real browser.

``python -m benchmarks browser``. JupyterLab + headless Chromium (helpers shared with
tests/browser/lab.py). For each demo (``lab.DEMOS``: one in each topic notebook 01-04,
two in 06), at two screens - a 1280x720 page and a 1920x1080 projector at 150 % zoom
(the same CSS page at device pixel ratio 1.5, so a figure has 2.25x the pixels) - Run
All, then medians over N actions of
- slider key press -> the canvas shows its final new image (target <= 50 ms),
- drag release (mouseup) -> the canvas shows its final new image (target <= 80 ms),
and one paced drag (a move every 16 ms, as a hand at 60 Hz, for about a second, on the
clock: see _HAND_JS): the distinct images drawn while the button is down, per second
(target >= 20 fps).
Both ends are timed in the page with performance.now(): the keydown / mouseup event and
the figure's drawImage onto its image canvas (a wrapped drawImage records every frame and
its pixel hash; the latency ends at the first frame equal to the settled image). The
browser paints that canvas on its next frame (<= 16 ms later), not included.
After each action the settled canvas is compared with the kernel's figure (as in the
tests); actions that end with a different canvas (lost frames) are counted (target: none).
Each demo is measured twice on the same page after one Run All: in the notebook view (a
student's), then presented (the lecturer's): the deck started at its first slide and
stepped on to the demo's slide ("deck" rows). Both with the lecture room's settings
(``lab.LECTURE_ROOM_SETTINGS``: JupyterLab's default windowing, which skips the layout
and paint of cells off screen; the browser tests lay out every cell, which costs each
frame of this page ~10 ms more in layout, paint and layerizing).
"""
from __future__ import annotations

import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "browser"))
import lab  # noqa: E402  (tests/browser/lab.py)

N_ACTIONS = 11
KEY_TARGET_MS = 50
DRAG_TARGET_MS = 80
FPS_TARGET = 20
DRAG_PX = 30  # each drag moves point 1 by this much and the next one back
PACED_MOVES, PACED_MS = 60, 16  # the paced drag: 60 moves, one every 16 ms
#: (label, CSS viewport, device pixel ratio)
SCREENS = [
    ("1280x720", {"width": 1280, "height": 720}, 1.0),
    ("1920x1080@150%", {"width": 1280, "height": 720}, 1.5),
]


MAX_MISMATCH = 1e-4  # as in tests/browser: the settled canvas must equal the kernel's figure


class Stats:
    def __init__(self):
        self.samples, self.failures, self.stale = [], 0, 0

    def line(self, case: str, target: float) -> str:
        s = self.samples
        notes = [f"n={len(s)}"]
        if self.failures:
            notes.append(f"{self.failures} failed")
        if self.stale:
            notes.append(f"{self.stale} ended with a stale canvas (unlike the kernel's figure)")
        if not s:
            return f"{case:<62s} no sample ({', '.join(notes)})"
        med = statistics.median(s)
        notes.append(f"min {min(s):.0f}, max {max(s):.0f}")
        status = "MISSED" if med > target else "STALE" if self.stale else "ok"
        return f"{case:<62s} median {med:7.1f} ms  ({', '.join(notes)})  target <= {target:g} ms  {status}"


def _measure(nb: lab.Notebook, kind: str, act, wait_done, stats: Stats, keep: bool) -> None:
    """One action: latency from the in-page probe, then the settled canvas vs the kernel."""
    nb.page.evaluate(lab.PROBE_INSTALL_JS, kind)
    try:
        act()
        wait_done()
        lab.settle(nb)
    except Exception as exc:  # one bad sample is reported, not fatal
        nb.page.evaluate(lab.PROBE_RESULT_JS)
        stats.failures += 1
        print(f"  {kind}: {type(exc).__name__}: {str(exc).splitlines()[0]}", flush=True)
        return
    result = nb.page.evaluate(lab.PROBE_RESULT_JS)
    try:
        ms = lab.latency_ms(result)
    except RuntimeError as exc:
        stats.failures += 1
        print(f"  {kind}: {exc}", flush=True)
        return
    if not keep:
        return
    stats.samples.append(ms)
    if lab.image_mismatch(nb.kernel_image(), nb.browser_image()) > MAX_MISMATCH:
        stats.stale += 1


def key_latencies(nb: lab.Notebook, slider: str, n: int) -> Stats:
    stats = Stats()
    handle = nb.slider(slider).locator(".noUi-handle").first
    at_max = handle.get_attribute("aria-valuenow") == handle.get_attribute("aria-valuemax")
    keys = ["ArrowLeft", "ArrowRight"] if at_max else ["ArrowRight", "ArrowLeft"]
    for i in range(n + 1):  # the first action warms up
        caption, key = nb.caption(), keys[i % 2]

        def wait_caption():
            nb.wait_caption_not(caption, f"= {nb.slider_readout(slider)}")

        _measure(nb, "key", lambda: nb.press_slider(slider, key), wait_caption, stats, keep=i > 0)
    return stats


def drag_latencies(nb: lab.Notebook, n: int) -> Stats:
    stats = Stats()
    geo = nb.geometry()
    (w, h), (x, y) = geo["canvas"], geo["points_px"][1]
    d = (DRAG_PX if x < w / 2 else -DRAG_PX, DRAG_PX if y < h / 2 else -DRAG_PX)
    for i in range(n + 1):
        sign = 1 if i % 2 == 0 else -1
        before = nb.geometry()["points_px"][1]

        def wait_moved():
            nb.page.wait_for_function(
                lab.JS_HELPERS
                + "([x, y]) => { const p = JSON.parse(lsUiCell().querySelector('.ls-geometry')"
                ".textContent).points_px[1]; return p[0] !== x || p[1] !== y; }",
                arg=before, timeout=lab.UPDATE_TIMEOUT * 1000, polling=50,
            )

        _measure(nb, "drag", lambda: nb.drag(1, sign * d[0], sign * d[1]), wait_moved, stats, keep=i > 0)
    return stats


# The paced hand: after a real press, pointer moves at the figure's mouse canvas on the
# clock - a tick every PACED_MS, the position a function of the time since the press (a
# hand moving at its own speed) - whatever the page is doing. A real mouse does not wait
# for the page either: a busy page sees fewer, later moves, not a slower hand. (Playwright's
# mouse.move waits until the page has handled each move, ~25 ms a move here even on an
# idle page, so a drag of 60 such moves took 4-5 s and the images/s measured the
# harness.) Returns the time of the last move.
_HAND_JS = r"""async ([x0, y0, sx, sy, px, moves, ms]) => {
  const target = document.elementFromPoint(x0, y0);
  const t0 = performance.now(), duration = moves * ms;
  let sent = 0;
  await new Promise((done) => {
    const tick = () => {
      const f = Math.min(1, (performance.now() - t0) / duration), phase = 2 * Math.PI * f;
      const x = x0 + sx * px * Math.sin(phase / 2), y = y0 + sy * px * (1 - Math.cos(phase)) / 2;
      target.dispatchEvent(new PointerEvent('pointermove', {clientX: x, clientY: y, pointerId: 1,
        pointerType: 'mouse', isPrimary: true, buttons: 1, bubbles: true, composed: true}));
      sent++;
      if (f < 1) setTimeout(tick, ms); else done();
    };
    setTimeout(tick, ms);
  });
  return [performance.now(), sent, target.className];
}"""


def paced_drag_fps(nb: lab.Notebook) -> str:
    """Distinct images per second drawn while point 1 is dragged by a paced hand."""
    geo = nb.geometry()
    (w, h), (x, y) = geo["canvas"], geo["points_px"][1]
    sx, sy = (1 if x < w / 2 else -1), (1 if y < h / 2 else -1)
    x0, y0 = nb.to_page(geo, (x, y))
    nb.page.evaluate(lab.PROBE_INSTALL_JS, "drag")
    mouse = nb.page.mouse
    mouse.move(x0, y0)
    mouse.down()
    t_down = nb.page.evaluate("() => performance.now()")
    # out and back along a small loop, ending where it started (where the real mouse is)
    t_up, moves, target = nb.page.evaluate(_HAND_JS, [x0, y0, sx, sy, DRAG_PX, PACED_MOVES, PACED_MS])
    mouse.up()
    try:
        lab.settle(nb)
    except Exception:  # noqa: BLE001 - no frame at all: 0 fps
        pass
    result = nb.page.evaluate(lab.PROBE_RESULT_JS)
    hashes, last = 0, None
    for t, digest in result["frames"]:
        if t_down <= t <= t_up and digest != last:
            hashes += 1
        last = digest
    fps = hashes / max((t_up - t_down) / 1000, 1e-9)
    stale = lab.image_mismatch(nb.kernel_image(), nb.browser_image()) > MAX_MISMATCH
    if target != "ls-figure-mouse":
        stale = True  # the moves missed the figure
    status = "MISSED" if fps < FPS_TARGET else "STALE" if stale else "ok"
    return (f"{fps:7.1f} fps  ({hashes} images in {t_up - t_down:.0f} ms, {moves} moves"
            f"{', ended stale' if stale else ''})  target >= {FPS_TARGET} fps  {status}")


def bench_notebook(browser, server: lab.LabServer, name: str, n: int = N_ACTIONS, screen=SCREENS[0]):
    label, viewport, ratio = screen
    stem = f"{name.removesuffix('.ipynb')} @{label}"
    page = lab.new_page(browser, viewport=viewport, device_scale_factor=ratio)
    try:
        nb = lab.Notebook(page, server, name).open()
        nb.run_all()
        problems = nb.problems()
        if problems:
            yield f"{stem}: errors after Run All, not measured:\n" + "\n".join(problems)
            return
        if page.locator(f"{lab.PANEL} .ls-caption").count() == 0:
            yield f"{stem}: no .ls-caption in the demo (lecture_splines.widgets placeholder?), not measured"
            return
        demos = lab.DEMOS[name]
        for index, variable in enumerate(demos):
            nb.select_demo(index, variable)
            nb.wait_ui()
            yield from demo_rows(nb, stem if len(demos) == 1 else f"{stem} {variable}", n)
        # The same demos presented: the deck started at its first slide and stepped on
        # to each demo's slide, as in the lecture.
        deck = lab.Deck(nb).start()
        try:
            for index, variable in enumerate(demos):
                nb.select_demo(index, variable, scroll=False)
                deck.step_to_demo()
                nb.wait_ui()
                yield from demo_rows(nb, f"{stem} deck" + ("" if len(demos) == 1 else f" {variable}"), n)
        finally:
            deck.stop()
    finally:
        page.context.close()
        server.shutdown_kernels()


def demo_rows(nb: lab.Notebook, where: str, n: int):
    """The three rows of the selected demo: slider key, drag release, paced drag."""
    sliders = nb.slider_names()
    if sliders:
        stats = key_latencies(nb, sliders[0], n)
        yield stats.line(f"{where}: slider {sliders[0]} key -> new image", KEY_TARGET_MS)
    else:
        yield f"{where}: no .ls-slider-* slider"
    yield drag_latencies(nb, n).line(f"{where}: drag release -> new image", DRAG_TARGET_MS)
    yield f"{where + ': images while dragging':<62s} {paced_drag_fps(nb)}"


def run(notebooks=None):
    reason = lab.browser_unavailable_reason()
    if reason:
        yield f"skipped: {reason}"
        return
    from playwright.sync_api import sync_playwright

    names = [n for n in lab.DEMOS if not notebooks or any(a in n for a in notebooks)]
    yield (
        f"medians of {N_ACTIONS} actions (after one warm-up) in headless Chromium; "
        "time from keydown / mouseup to the canvas showing its final image"
    )
    with tempfile.TemporaryDirectory(prefix="bench-browser-") as tmp:
        server = lab.LabServer.start(Path(tmp), settings=lab.LECTURE_ROOM_SETTINGS)
        try:
            with sync_playwright() as pw:
                browser = lab.launch_browser(pw)
                try:
                    for screen in SCREENS:
                        for name in names:
                            if not (server.notebook_dir / name).exists():
                                yield f"{name}: missing, not measured"
                                continue
                            yield from bench_notebook(browser, server, name, screen=screen)
                finally:
                    browser.close()
        finally:
            server.stop()


if __name__ == "__main__":
    for line in run(sys.argv[1:] or None):
        print(line, flush=True)
