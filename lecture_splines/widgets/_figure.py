"""The demos' interactive figure: matplotlib's Agg in the kernel, raw frames to the browser.

:class:`FrameCanvas` is an Agg canvas whose ``draw`` and ``blit`` send the new image
to :class:`FigureView`, a small anywidget (front end: ``_figure.js``). Compared with
ipympl, which the demos used before, a frame costs neither a PNG encoding in the
kernel nor, in the browser, a PNG decoding and a PNG encoding of the previous frame
(ipympl keeps a data URL of it): the pixels go over the kernel's websocket as runs of
equal pixels (:func:`run_lengths`, under 1 ms) and are put on the canvas at once. That is most of the time from a slider
key or a mouse release to the new image (``make bench``, browser rows).

A frame after the first says only what changed since the frame before it (*delta
frames*): the pixels equal to the previous frame's become "skip" runs, so a drag in
06 (a few curves moving) sends 25-40 KB instead of ~170 KB at 150 % zoom, and the
browser rewrites only those pixels. Each frame is numbered (``seq``); a delta names
the frame it applies to (``base``). A view that does not hold that frame (one that
joined late, or missed a frame) applies nothing and asks for the whole image
(``resync``), which every view then gets.

The browser sends mouse events in CSS pixels from the top-left; they become
matplotlib's ``button_press_event`` / ``motion_notify_event`` /
``button_release_event`` in display pixels, so the editors connect to them with
``mpl_connect`` as to any canvas. Each mouse message is answered once: by one frame,
the canvas as the message left it, flagged ``ack`` (frames drawn on the way are not
encoded nor sent), or by a bare ``ack`` when it drew nothing. The browser keeps at most two
messages unanswered and holds a move (the latest position only) until an answer comes
(flow control: the kernel handles the next move while a frame travels, and no backlog
of moves builds up behind a slow frame).

Displayed without a front end (nbclient, nbconvert) the widget's bundle carries the
figure as ``image/png``, the static figure of the stored notebook, the handouts and
the website.
"""
from __future__ import annotations

import base64
import functools
import io
from pathlib import Path

import numpy as np
from matplotlib.backend_bases import MouseEvent
from matplotlib.backends.backend_agg import FigureCanvasAgg

__all__ = ["FrameCanvas", "FigureView", "interactive_available", "png_bytes", "run_lengths"]

_ESM = Path(__file__).with_name("_figure.js")
_MOUSE_EVENTS = {"press": "button_press_event", "move": "motion_notify_event", "release": "button_release_event"}


def interactive_available() -> bool:
    """True when the interactive figure can be shown (anywidget imports)."""
    try:
        import anywidget  # noqa: F401
    except Exception:  # not installed, or broken without IPython
        return False
    return True


@functools.lru_cache(maxsize=None)
def _view_class():
    import anywidget
    import traitlets

    class FigureView(anywidget.AnyWidget):
        """The browser's view of a :class:`FrameCanvas` (CSS size ``_size``)."""

        _esm = _ESM.read_text(encoding="utf-8")
        _size = traitlets.List([0, 0]).tag(sync=True)

        def __init__(self, canvas, **kwargs):
            super().__init__(**kwargs)
            self._canvas = canvas
            self.on_msg(self._handle_message)

        def _handle_message(self, _widget, content, _buffers):
            if not isinstance(content, dict):
                return
            kind = content.get("type")
            if kind == "ready":
                self._canvas._front_end_ready(content.get("ratio"))
            elif kind == "resync":  # a view without the frame a delta applies to
                self._canvas._resync()
            elif kind == "mouse":
                canvas = self._canvas
                canvas._held = False  # frames this message draws are held: only the last is sent
                try:
                    canvas._mouse(content)
                finally:
                    drew, canvas._held = canvas._held, None
                    if drew:  # the ack rides on the frame: one message less per move
                        canvas._send_frame(ack=True)
                    else:
                        self.send({"type": "ack"})

        def _repr_mimebundle_(self, **kwargs):
            bundle = super()._repr_mimebundle_(**kwargs)
            data, metadata = bundle if isinstance(bundle, tuple) else (bundle, None)
            data = dict(data)
            width, height = self._size
            data["text/plain"] = f"Figure({width}x{height})"
            data["image/png"] = base64.b64encode(png_bytes(self._canvas)).decode("ascii")
            return data if metadata is None else (data, metadata)

    return FigureView


_SKIP = np.uint32(1 << 31)  # a run length with this bit set: keep that many pixels as they are


def run_lengths(pixels, previous=None) -> tuple[bytes, bytes]:
    """An RGBA image (h, w, 4) as runs of equal pixels: (the RGBA bytes of each run, the
    lengths as little-endian uint32), in row-major order; _figure.js decodes it.

    With ``previous`` (the image the browser shows, the same shape) the pixels equal to
    its pixels are not sent: they form *skip* runs, whose length has the bit 2**31 set
    and which take no value (a delta frame). Without it every pixel is sent.

    New bytes, not views: the kernel sends messages from another thread, and the next
    frame is drawn into the same buffer.

    >>> px = np.zeros((2, 3, 4), np.uint8); px[1, 2] = 255
    >>> values, lengths = run_lengths(px)
    >>> np.frombuffer(lengths, "<u4").tolist(), len(values)
    ([5, 1], 8)
    >>> new = px.copy(); new[0, 1] = 7  # one pixel changed: skip 1, one run of 1, skip 4
    >>> values, lengths = run_lengths(new, previous=px)
    >>> [(n & 0x7FFFFFFF, "skip" if n >> 31 else "set") for n in np.frombuffer(lengths, "<u4").tolist()]
    [(1, 'skip'), (1, 'set'), (4, 'skip')]
    >>> np.frombuffer(values, np.uint8).tolist()
    [7, 7, 7, 7]
    """
    flat = np.ascontiguousarray(pixels).view(np.uint32).reshape(-1)
    if previous is None:
        starts = np.flatnonzero(flat[1:] != flat[:-1]) + 1
        starts = np.concatenate(([0], starts))
        lengths = np.diff(np.append(starts, flat.size)).astype("<u4")
        return flat[starts].tobytes(), lengths.tobytes()
    old = np.ascontiguousarray(previous).view(np.uint32).reshape(-1)
    if old.shape != flat.shape:
        raise ValueError(f"previous: shape {np.shape(previous)}, not the image's {np.shape(pixels)}")
    changed = flat != old
    # a run starts where "changed" flips, or inside a changed stretch where the value changes
    boundary = changed[1:] != changed[:-1]
    boundary |= changed[1:] & (flat[1:] != flat[:-1])
    starts = np.concatenate(([0], np.flatnonzero(boundary) + 1))
    lengths = np.diff(np.append(starts, flat.size)).astype("<u4")
    sets = changed[starts]
    lengths[~sets] |= _SKIP
    return flat[starts[sets]].tobytes(), lengths.tobytes()


def png_bytes(canvas) -> bytes:
    """An Agg canvas's pixels as they are now (animated artists included), as PNG bytes."""
    from PIL import Image as PILImage

    buf = np.asarray(canvas.get_renderer().buffer_rgba())
    with io.BytesIO() as out:
        PILImage.fromarray(buf[..., :3]).save(out, format="png")
        return out.getvalue()


class FrameCanvas(FigureCanvasAgg):
    """An Agg canvas that sends every drawn or blitted frame to its :class:`FigureView`.

    ``on_ratio`` (set by the owner) is called after the browser's device pixel ratio
    changed the figure's dpi: the owner draws again (limits, geometry). Frames are
    sent only once a browser view has said it is ready, so a notebook run without a
    front end sends none.
    """

    def __init__(self, figure):
        super().__init__(figure)
        self.view = _view_class()(self)
        self.view._size = [round(figure.bbox.width), round(figure.bbox.height)]
        self.on_ratio = None
        self._live = False
        self._held = None  # while a mouse message is handled: False, True once it drew
        self._seq = 0  # the number of the last frame sent
        self._shown = None  # its pixels (RGBA), what the views hold; None: the next frame is whole

    # -- frames
    def draw(self):
        super().draw()
        self._send_frame()

    def blit(self, bbox=None):
        self._send_frame()

    def _send_frame(self, ack=False):
        if not self._live:
            return
        if self._held is not None:  # a mouse message is being handled: sent at its end
            self._held = True
            return
        pixels = np.asarray(self.buffer_rgba())
        height, width = pixels.shape[:2]
        previous = self._shown if self._shown is not None and self._shown.shape == pixels.shape else None
        buffers = list(run_lengths(pixels, previous))
        message = {"type": "frame", "width": width, "height": height, "seq": self._seq + 1,
                   "base": None if previous is None else self._seq, **({"ack": True} if ack else {})}
        self._seq += 1
        self._shown = pixels.copy()
        self.view.send(message, buffers)

    def _resync(self):
        """A view asked for the whole image: the next frame (sent now) is not a delta."""
        self._shown = None
        self._send_frame()

    # -- messages from the browser
    def _front_end_ready(self, ratio):
        self._live = True
        self._shown = None  # a new view holds no image yet: the next frame is whole
        try:
            ratio = float(ratio)
        except (TypeError, ValueError):
            ratio = 1.0
        if not np.isfinite(ratio) or not 0.25 <= ratio <= 8:
            ratio = 1.0
        if self._set_device_pixel_ratio(ratio) and self.on_ratio is not None:
            self.on_ratio()
        else:
            self._send_frame()

    def _mouse(self, content):
        name = _MOUSE_EVENTS.get(content.get("name"))
        try:
            x, y = float(content["x"]), float(content["y"])
            button = int(content.get("button", 1))
        except (KeyError, TypeError, ValueError):
            return
        if name is None or not (np.isfinite(x) and np.isfinite(y)):
            return
        ratio = self.device_pixel_ratio
        css_height = self.figure.bbox.height / ratio
        kw = {} if name == "motion_notify_event" else dict(button=button, dblclick=bool(content.get("dblclick")))
        MouseEvent(name, self, x * ratio, (css_height - y) * ratio, **kw)._process()


def __getattr__(name):
    if name == "FigureView":
        return _view_class()
    raise AttributeError(name)
