"""The demos' frames (lecture_splines/widgets/_figure.py -> _figure.js): whole frames and
delta frames (issue 23: "drawing only what changed").

- :func:`run_lengths` with and without the previous image, against a decoder written
  here from the format's description, on random images and random changes (hypothesis);
- the widget: a delta after the first frame, much smaller than a whole frame while a
  point is dragged, and a view that joined late (or lost a frame) asks for the whole
  image and gets it;
- the browser's decoder itself: ``_figure.js`` run in Node with a stand-in for the
  page's canvases, fed the kernel's frames, must show the kernel's image after each.
"""
import base64
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lecture_splines.widgets import catmull_rom_ui, interactive_available, natural_spline_ui
from lecture_splines.widgets._figure import run_lengths
from test_widgets import HEIGHT_PX, FrameDecoder, browser_says, pixel, sent_messages

SKIP = 1 << 31
FIGURE_JS = Path(__file__).resolve().parents[1] / "lecture_splines" / "widgets" / "_figure.js"


def apply_runs(shown, values, lengths):
    """The format, decoded independently: ``lengths`` (uint32) are runs in row-major
    order; a run with bit 31 set keeps that many pixels, any other sets that many to the
    next value."""
    out = np.ascontiguousarray(shown).copy().view(np.uint32).reshape(-1)
    values = np.frombuffer(values, np.uint32).tolist()
    at = 0
    for n in np.frombuffer(lengths, "<u4").tolist():
        if n & SKIP:
            at += n ^ SKIP
        else:
            out[at:at + n] = values.pop(0)
            at += n
    assert at == out.size and values == []
    return out.view(np.uint8).reshape(shown.shape)


def pixel_images(draw):
    """Two small RGBA images, the second a random edit of the first (few colours, so
    runs of equal pixels happen)."""
    h, w = draw(st.integers(1, 6)), draw(st.integers(1, 7))
    palette = np.array([[255, 255, 255, 255], [0, 114, 178, 255], [0, 0, 0, 255], [0, 0, 0, 0]], np.uint8)
    first = palette[np.array(draw(st.lists(st.integers(0, 3), min_size=h * w, max_size=h * w)))].reshape(h, w, 4)
    second = first.copy().reshape(-1, 4)
    for at, colour in draw(st.lists(st.tuples(st.integers(0, h * w - 1), st.integers(0, 3)), max_size=h * w)):
        second[at] = palette[colour]
    return first, second.reshape(h, w, 4)


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_run_lengths_whole_and_delta_decode_to_the_image(data):
    first, second = pixel_images(data.draw)
    values, lengths = run_lengths(second)
    assert not np.any(np.frombuffer(lengths, "<u4") & SKIP)  # a whole frame skips nothing
    np.testing.assert_array_equal(apply_runs(np.zeros_like(second), values, lengths), second)
    values, lengths = run_lengths(second, previous=first)
    np.testing.assert_array_equal(apply_runs(first, values, lengths), second)
    runs = np.frombuffer(lengths, "<u4")
    counts, skips = runs & (SKIP - 1), (runs & SKIP) > 0
    assert np.all(counts > 0)
    assert not np.any(skips[1:] & skips[:-1])  # skips are maximal
    flat, old = second.view(np.uint32).reshape(-1), first.view(np.uint32).reshape(-1)
    starts = np.cumsum(counts) - counts
    assert np.all(flat[starts[skips]] == old[starts[skips]])  # only unchanged pixels are skipped
    sets = np.flatnonzero(~skips)
    for a, b in zip(sets[:-1], sets[1:]):  # two set runs in a row differ (or the runs would be one)
        if b == a + 1:
            assert flat[starts[a]] != flat[starts[b]]
    if np.array_equal(first, second):
        assert runs.tolist() == [SKIP | flat.size] and values == b""


def test_run_lengths_needs_the_previous_image_of_the_same_shape():
    with pytest.raises(ValueError, match=r"previous: shape \(2, 2, 4\), not the image's \(2, 3, 4\)"):
        run_lengths(np.zeros((2, 3, 4), np.uint8), previous=np.zeros((2, 2, 4), np.uint8))


def _size(buffers):
    return sum(len(b) for b in buffers)


def _drag_messages(ui, x, y, height):
    for name, dx in (("press", 0), ("move", 6), ("move", 12), ("release", 18)):
        browser_says(ui, {"type": "mouse", "name": name, "x": x + dx, "y": height - y, "button": 1})


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_a_drag_sends_small_deltas_and_a_late_view_gets_the_whole_image(monkeypatch):
    ui = catmull_rom_ui()
    sent = sent_messages(ui, monkeypatch)
    browser_says(ui, {"type": "ready", "ratio": 1})
    view = FrameDecoder()
    (whole, buffers), = sent
    assert whole["base"] is None
    view(whole, buffers)
    sent.clear()
    x, y = pixel(ui, ui.points[1])
    _drag_messages(ui, x, y, HEIGHT_PX)
    frames = [(c, b) for c, b in sent if c["type"] == "frame"]
    assert len(frames) == 3  # the moves and the release
    for content, buffers in frames:
        assert content["base"] == view.seq  # each a delta on the frame before it
        view(content, buffers)
        assert _size(buffers) < _size(run_lengths(np.asarray(ui.canvas.buffer_rgba()))) / 3
    np.testing.assert_array_equal(view.image(frames[-1][0]), np.asarray(ui.canvas.buffer_rgba()))
    assert view.asked == []

    late = FrameDecoder()  # a second view of the same widget, opened now
    sent.clear()
    ui.controls["tau"].value = 0.9
    (content, buffers), = sent
    assert late(content, buffers) is None and late.asked == [{"type": "resync"}]  # nothing to apply it to
    view(content, buffers)
    sent.clear()
    browser_says(ui, late.asked[0])
    (content, buffers), = sent
    assert content["base"] is None  # the whole image, which every view gets
    for v in (late, view):
        np.testing.assert_array_equal(v(content, buffers), np.asarray(ui.canvas.buffer_rgba()))
    sent.clear()
    browser_says(ui, {"type": "ready", "ratio": 1})  # a new view: a whole frame again
    (content, _), = sent
    assert content["base"] is None


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_a_new_device_pixel_ratio_sends_a_whole_frame(monkeypatch):
    ui = natural_spline_ui()
    sent = sent_messages(ui, monkeypatch)
    browser_says(ui, {"type": "ready", "ratio": 1})
    browser_says(ui, {"type": "ready", "ratio": 1.5})  # the page zoomed: a bigger image
    (_, _), (content, buffers) = [(c, b) for c, b in sent if c["type"] == "frame"][-2:]
    assert content["base"] is None and content["width"] == round(1.5 * ui.canvas.view._size[0])


# ----------------------------------------------------------------------------- _figure.js in Node
#
# The module's render() with stand-ins for what it uses of the page: a model (the
# kernel's messages in, its own messages out), canvases that hold their pixels
# (putImageData and drawImage copy the rectangles they are given, as a browser's do)
# and ImageData. The harness reads frames as JSON lines (buffers in base64, some put at
# an odd byte offset, as a websocket message's buffers can be; or "lose": the canvases
# dropped and restored, as a browser may) and prints, after each,
# the image canvas's pixels (base64) and the messages the view sent.

_HARNESS = r"""
import { readFileSync } from "node:fs";
const [moduleUrl, framesPath] = process.argv.slice(2);
globalThis.ImageData = class { constructor(data, width, height) { Object.assign(this, { data, width, height }); } };
const canvases = [];
const element = (tag) => {
  const e = { tag, style: {}, className: "", children: [], listeners: {}, append(...c) { this.children.push(...c); },
    addEventListener(type, f) { (this.listeners[type] ||= []).push(f); }, setPointerCapture() {},
    getBoundingClientRect() { return { left: 0, top: 0, width: 1, height: 1 }; } };
  if (tag === "canvas") {
    let w = 0, h = 0;
    const resize = () => { e.pixels = new Uint32Array(w * h); };
    Object.defineProperty(e, "width", { get: () => w, set: (v) => { w = v; resize(); } });
    Object.defineProperty(e, "height", { get: () => h, set: (v) => { h = v; resize(); } });
    const copy = (from, fw, to, tw, sx, sy, dx, dy, cw, ch) => {
      for (let r = 0; r < ch; r++) for (let c = 0; c < cw; c++) to[(dy + r) * tw + dx + c] = from[(sy + r) * fw + sx + c];
    };
    e.getContext = () => ({
      putImageData(img, dx, dy, x = 0, y = 0, cw = img.width, ch = img.height) {
        copy(new Uint32Array(img.data.buffer), img.width, e.pixels, w, x, y, dx + x, dy + y, cw, ch);
      },
      drawImage(src, sx, sy, sw, sh, dx, dy, dw, dh) {
        if (sw === undefined) [dx, dy, sw, sh, dw, dh, sx, sy] = [sx, sy, src.width, src.height, src.width, src.height, 0, 0];
        if (sw !== dw || sh !== dh) throw new Error("drawImage scales");
        copy(src.pixels, src.width, e.pixels, w, sx, sy, dx, dy, sw, sh);
      },
    });
    canvases.push(e);
  }
  return e;
};
globalThis.document = { createElement: element };
globalThis.window = { devicePixelRatio: 1 };
const lines = readFileSync(framesPath, "utf8").trim().split("\n").map((l) => JSON.parse(l));
const { default: widget } = await import(moduleUrl);
let handler = null;
const said = [];
const model = { get: (key) => (key === "_size" ? lines[0].size : undefined), on: (_, f) => { handler = f; },
  off() {}, send: (m) => said.push(m) };
widget.render({ model, el: element("div") });
const image = canvases[0];
for (const { msg, buffers, offset, lose } of lines.slice(1)) {
  if (lose) {  // the browser drops both canvases' pixels, then gives the contexts back
    for (const c of canvases) { c.pixels.fill(0); for (const f of c.listeners.contextrestored || []) f(); }
    console.log(JSON.stringify({ pixels: Buffer.from(image.pixels.buffer).toString("base64"),
      width: image.width, height: image.height, said: [] }));
    continue;
  }
  const views = buffers.map((b64) => {
    const bytes = Buffer.from(b64, "base64");
    const raw = new Uint8Array(bytes.length + offset);
    raw.set(bytes, offset);
    return new DataView(raw.buffer, offset, bytes.length);
  });
  said.length = 0;
  handler(msg, views);
  const px = Buffer.from(image.pixels.buffer).toString("base64");
  console.log(JSON.stringify({ pixels: px, width: image.width, height: image.height, said }));
}
"""


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_figure_js_shows_the_kernels_image_after_every_frame(monkeypatch, tmp_path):
    if shutil.which("node") is None:  # .ci/run installs it; elsewhere the test is optional
        if os.environ.get("CI"):
            pytest.fail("CI: Node.js (node) is missing, so _figure.js is not tested", pytrace=False)
        pytest.skip("needs Node.js (node) to run _figure.js")

    ui = catmull_rom_ui()
    sent = []  # each message with the kernel's image when it was sent
    monkeypatch.setattr(ui.canvas.view, "send", lambda content, buffers=None: sent.append(
        (content, buffers, np.asarray(ui.canvas.buffer_rgba()).copy())))
    expected = []

    def keep(offset=0):
        for content, buffers, image in sent:
            if content["type"] == "frame":
                lines.append({"msg": content, "offset": offset,
                              "buffers": [base64.b64encode(b).decode() for b in buffers]})
                expected.append(image)
        sent.clear()

    lines = [{"size": ui.canvas.view._size}]
    browser_says(ui, {"type": "ready", "ratio": 1})
    keep()
    ui.controls["tau"].value = 0.2  # a slider step: a delta over most of the axes
    keep(offset=1)  # buffers at an odd byte offset: the decoder copies them
    x, y = pixel(ui, ui.points[1])
    _drag_messages(ui, x, y, HEIGHT_PX)
    keep()
    lines.append({"lose": True})  # the canvases lost (a background tab): the image shown is drawn again
    expected.append(expected[-1])
    ui.controls["tau"].value = 0.2  # the same value: no frame
    ui.update()  # a frame equal to the one before: nothing to draw, nothing wrong
    keep()
    # a delta for a frame this view never had: it asks for the whole image, then gets it
    ui.controls["tau"].value = 0.6
    skipped = sent.pop()
    ui.controls["tau"].value = 0.7
    keep()
    expected.pop()
    browser_says(ui, {"type": "resync"})
    keep()
    assert skipped[0]["base"] is not None

    frames = tmp_path / "frames.jsonl"
    frames.write_text("\n".join(json.dumps(line) for line in lines) + "\n")
    harness = tmp_path / "harness.mjs"
    harness.write_text(_HARNESS)
    run = subprocess.run(["node", str(harness), FIGURE_JS.as_uri(), str(frames)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    shown = [json.loads(line) for line in run.stdout.splitlines()]
    assert len(shown) == len(lines) - 1 == len(expected) + 1
    expected.insert(len(expected) - 1, expected[-2])  # the ignored delta leaves the image as it was
    resync_at = len(shown) - 2
    for k, (out, want) in enumerate(zip(shown, expected)):
        got = np.frombuffer(base64.b64decode(out["pixels"]), np.uint8).reshape(out["height"], out["width"], 4)
        np.testing.assert_array_equal(got, want, err_msg=f"frame {k}")
        assert out["said"] == ([{"type": "resync"}] if k == resync_at else []), k
