"""Headless sweep of the interactive demos (issue 7: the four topic demos; notebook 06:
beyond_curves_ui and end_conditions_ui); no browser.

Every control at its minimum, maximum, a middle value and each option, plus
degenerate point edits: the demo never raises, shows a clear message for a bad
state, and never leaves a stale plot -- the curve artists hold exactly what the
numeric API gives for the current state (recomputed here independently), or are
hidden while a message is shown. Changes update the same figure and artists in
place, the caption names the new value, the blitted image equals a full redraw, and
the mouse path (the browser's messages to the figure widget, _figure.py) handles
late moves and answers each message. Both canvases are tested: the interactive
widget's (no front end) and the static Agg fallback.

The real-browser tests (JupyterLab + Chromium) live in tests/browser/.
"""
import json

import ipywidgets as w
import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent
from matplotlib.backends.backend_agg import FigureCanvasAgg

from lecture_splines import NaturalCubicSpline, interpolate_bspline, pia_fit
from lecture_splines.bspline import collocation_matrix
from lecture_splines.catmull_rom import CatmullRom
from lecture_splines.cubic_spline import BC, CubicSpline
from lecture_splines.kochanek_bartels import KochanekBartels
from lecture_splines.widgets import (
    beyond_curves_ui,
    bspline_interpolation_ui,
    clamped_slopes,
    end_conditions_ui,
    catmull_rom_ui,
    interactive_available,
    natural_spline_ui,
    pia_ui,
)
from lecture_splines.widgets._core import DPI, FIGSIZE
from lecture_splines.widgets._natural import FUNCTIONS, sample_nodes

CANVAS_PX = [round(FIGSIZE[0] * DPI), round(FIGSIZE[1] * DPI)]  # CSS pixels of the canvas
HEIGHT_PX = CANVAS_PX[1]

MODES = [False] + ([True] if interactive_available() else [])
FACTORIES = {
    "catmull_rom": catmull_rom_ui,
    "natural": natural_spline_ui,
    "bspline": bspline_interpolation_ui,
    "pia": pia_ui,
    "beyond_curves": beyond_curves_ui,
    "end_conditions": end_conditions_ui,
}


# --------------------------------------------------------------- references
def reference(ui, points=None):
    """name -> (x, y) data of every curve artist, from the public numeric API, for the
    demo's controls and ``points`` (default: its current points). The key
    ``"_previous"`` is what the previous-curve artist shows for such points.

    Raises ValueError when the API rejects the state.
    """
    ref = _reference(ui, ui.points if points is None else np.asarray(points, dtype=float))
    ref["_previous"] = ref.pop("_xg_S") if "_xg_S" in ref else ref["curve"]
    return ref


def _reference(ui, P):
    c = {k: v.value for k, v in ui.controls.items() if not isinstance(v, w.Button)}
    if "alpha" in c:  # beyond_curves_ui: CatmullRom(alpha=) and KochanekBartels
        cr = CatmullRom(P, tau=c["tau"], ends=c["ends"], alpha=c["alpha"])
        kb = KochanekBartels(P, (c["T"], c["C"], c["B"]), ends=c["ends"])
        t = np.linspace(*cr.domain, 40 * cr.n_segments + 1)
        tk = np.linspace(0, kb.n_segments, 40 * kb.n_segments + 1)
        tangents = np.full((len(P), 3, 2), np.nan)
        tangents[:, 0], tangents[:, 1] = P, P + cr.tangents
        return {"curve": cr(t).T, "tangents": tangents.reshape(-1, 2).T, "kb": kb(tk).T}
    if "tau" in c:
        cr = CatmullRom(P, tau=c["tau"], ends=c["ends"])
        t = np.linspace(0, cr.n_segments, 40 * cr.n_segments + 1)
        xy = cr(t)
        tangents = np.full((len(P), 3, 2), np.nan)
        tangents[:, 0], tangents[:, 1] = P, P + cr.tangents
        return {"curve": xy.T, "tangents": tangents.reshape(-1, 2).T}
    if "degree" in c:
        curve = interpolate_bspline(P, degree=c["degree"], parameterization=c["parameterization"])
        u = np.linspace(0, 1, 301)
        return {
            "curve": curve(u).T,
            "polygon": curve.control_points.T,
            "knots": curve(np.unique(curve.knots)).T,
            "param_ticks": (curve.params, np.zeros_like(curve.params)),
            "basis": collocation_matrix(u, curve.knots, curve.degree, format="dense"),
        }
    if "omega" in c:
        if c["omega"] < 2:
            fit = pia_fit(P, degree=ui._degree, parameterization=ui._param, omega=c["omega"],
                          tol=1e-10, max_iter=ui._K)
            k = min(c["k"], fit.iterations)
            Ck = fit.curve_at(k)  # evaluated by Horner on the power-basis table
            params, residual = fit.params, fit.residuals[k]
        else:  # pia_fit refuses omega >= 2; the demo shows the divergence
            Ck, params, residual = diverging_pia(P, ui._degree, ui._param, c["omega"], c["k"])
        u = np.linspace(0, 1, 301)
        res = np.full((len(P), 3, 2), np.nan)
        res[:, 0], res[:, 1] = Ck(params), P
        out = {"curve": Ck(u).T, "polygon": Ck.control_points.T, "residuals": res.reshape(-1, 2).T,
               "residual": residual}
        if c["omega"] >= 2:  # rounding grows with the iterates (1.19^k at omega = 2.2)
            out["rtol"] = 1e-9
        return out
    # natural spline (end_conditions_ui: CubicSpline with the chosen bc)
    x, y = P[:, 0], P[:, 1]

    def spline(x, y):
        if "bc" in c:
            # clamped: f' by a central difference, step 2e-6 (typed here independently)
            fx, h = FUNCTIONS[c["f"]][1], 2e-6
            slopes = (fx(x[[0, -1]] + h) - fx(x[[0, -1]] - h)) / (2 * h)
            return CubicSpline(x, y, c["bc"], **({"slopes": slopes} if c["bc"] == "clamped" else {}))
        return NaturalCubicSpline(x, y)

    s = spline(x, y)
    x_in = np.linspace(x[0], x[-1], 301)
    f = FUNCTIONS[c["f"]][1]
    lo, hi = ui.ax.get_xlim()
    left, right = np.linspace(min(lo, x[0]), x[0], 41), np.linspace(x[-1], max(hi, x[-1]), 41)
    xg = np.concatenate([left[:-1], x_in, right[1:]]) if c["beyond"] else x_in
    extra = {}
    if c.get("change"):  # max |S - S_before| on each piece, 33 points a piece, ends included
        before = ui._previous_points
        try:
            s0 = spline(before[:, 0], before[:, 1])
        except ValueError:
            s0 = None
        per_piece = [np.max(np.abs(s(t) - s0(t))) if s0 is not None else np.nan
                     for t in (np.linspace(x[i], x[i + 1], 33) for i in range(len(x) - 1))]
        per_piece = [v if v > 0 else np.nan for v in per_piece]
        extra["change"] = (x, per_piece + per_piece[-1:])
    return extra | {
        "S": (x_in, s(x_in)),
        "S_beyond": (np.r_[left, np.nan, right], np.r_[s(left), np.nan, s(right)]),
        "error": (x_in, f(x_in) - s(x_in)),  # on [a, b] only
        "d1": (xg, s(xg, nu=1)),
        "d2": (xg, s(xg, nu=2)),
        "max_error": np.max(np.abs(f(x_in) - s(x_in))),
        "_xg_S": (xg, s(xg)),  # the previous curve: S with its continuation, as shown
    }


def diverging_pia(P, degree, parameterization, omega, k):
    """Up to k steps of P^{j+1} = P^j + omega (Q - C^j(u_i)), point by point, on the
    interpolant's parameters and knots (pia_fit refuses omega >= 2); stops, as the
    demo does, at the first iterate whose residual is below 1e-10."""
    curve = interpolate_bspline(P, degree=degree, parameterization=parameterization)
    u = curve.params
    Ck = curve.with_control_points(P)
    for _ in range(k + 1):
        residual = np.sqrt(((P - Ck(u)) ** 2).sum(axis=1)).max()
        if residual < 1e-10 or _ == k:
            break
        Ck = Ck.with_control_points(Ck.control_points + omega * (P - Ck(u)))
    return Ck, u, residual


def curve_names(ui):
    return [n for n in ui.artists if n != "points"]


def check_state(ui):
    """The figure shows the current state: the API's numbers, or a message and nothing.

    While a mouse drag is in progress the caption and the geometry wait for the release
    (test_mouse_drag_handles_release_and_late_moves): only the figure and the message
    are checked then."""
    dragging = ui._drag_index is not None
    geometry = json.loads(ui.geometry.value)
    assert geometry["canvas"] == CANVAS_PX
    if not dragging:
        np.testing.assert_allclose(geometry["points_px"], ui.points_px(), atol=0.01)
    np.testing.assert_array_equal(np.column_stack(ui.artists["points"].get_data()), ui.points)
    try:
        ref = reference(ui)
    except ValueError as exc:
        assert ui.message, f"API rejects the state ({exc}) but the UI shows no message"
        assert not ui.message.startswith("unexpected"), ui.message
        assert not ui.valid
        for name in curve_names(ui):
            assert not ui.artists[name].get_visible(), f"stale artist {name!r} still visible"
        assert dragging or "invalid" in ui.caption.value
        assert ui._message_widget.value and "&#9888;" in ui._message_widget.value
        return None
    assert ui.message == "", ui.message
    assert ui.valid and ui._message_widget.value == ""
    for name, data in ref.items():
        if name not in ui.artists or name.startswith("_"):
            continue
        artist = ui.artists[name]
        want = np.asarray(data, dtype=float)
        # Two evaluation paths (e.g. Horner table vs collocation product) agree to
        # rounding relative to the coordinates' size.
        rtol = ref.get("rtol", 1e-12)
        atol = rtol * max(1.0, float(np.nanmax(np.abs(want))))
        if name == "basis":
            got = np.array([seg[:, 1] for seg in artist.get_segments()]).T
        else:
            got = np.asarray(artist.get_data(), dtype=float)
        np.testing.assert_allclose(got, want, rtol=rtol, atol=atol, equal_nan=True)
    for name in curve_names(ui):  # visible exactly when its toggle says so
        shown = ui._curves[name][1]()
        assert ui.artists[name].get_visible() == shown, name
    if dragging:
        return ref
    if "residual" in ref:
        assert f"residual = {ref['residual']:.3e}" in ui.caption.value
    if "max_error" in ref:
        assert f"max|f − S| = {ref['max_error']:.3e}" in ui.caption.value
    return ref


def caption_names(ui, name, value):
    """The text the caption must contain after control ``name`` took ``value``."""
    text = ui.caption.value
    formats = {"tau": "τ = {:.2f}", "omega": "ω = {:.2f}", "k": "k = {}",
               "degree": "degree p = {}", "n": "n = {}", "alpha": "α = {:g}"}
    if name in ("T", "C", "B"):
        triple = text.split("TCB = (")[1].split(")")[0].split(", ")
        return triple["TCB".index(name)] == f"{value:.2f}"
    if name in formats:
        return formats[name].format(value) in text
    if isinstance(value, bool):
        if name.startswith("show_"):
            label = {"show_f": "f", "show_error": "f − S", "show_d1": "S'", "show_d2": "S''"}[name]
            shown = text.split("show = ")[1].split(" · ")[0].split(", ")
            return (label in shown) == value
        return f"{name} {'on' if value else 'off'}" in text
    return f"{name} = {value}" in text


def control_values(widget):
    if isinstance(widget, (w.FloatSlider, w.IntSlider)):
        mid = (widget.min + widget.max) / 2
        if isinstance(widget, w.IntSlider):
            mid = int(round(mid))
        else:
            mid = round(mid / widget.step) * widget.step
        return [widget.min, widget.max, mid, widget.value]
    if isinstance(widget, w.Dropdown):
        return [v for _, v in widget.options] if isinstance(widget.options[0], tuple) else list(widget.options)
    if isinstance(widget, w.Checkbox):
        return [not widget.value, widget.value]
    raise AssertionError(type(widget))


def snapshot(ui):
    return ui.fig, ui.canvas, dict(ui.artists), list(ui.ax.lines)


def same_objects(before, ui):
    fig, canvas, artists, lines = before
    assert ui.fig is fig and ui.canvas is canvas
    assert all(ui.artists[k] is v for k, v in artists.items())
    assert all(a is b for a, b in zip(ui.ax.lines, lines)) and len(ui.ax.lines) == len(lines)


# ------------------------------------------------------------ defaults, API
@pytest.mark.parametrize("interactive", MODES)
@pytest.mark.parametrize("name", FACTORIES)
def test_defaults_are_valid_and_match_the_api(name, interactive):
    ui = FACTORIES[name](interactive=interactive)
    assert ui.message == ""
    check_state(ui)
    assert ui.fig.get_size_inches().tolist() == list(FIGSIZE) and ui.fig.dpi == DPI
    assert FIGSIZE[0] <= 9.0  # the course's widest figure (lecture_splines.style.MAX_WIDTH)
    for key in ("caption", "controls", "points", "set_points", "drag", "add_point",
                "remove_point", "fig", "update", "_ipython_display_"):
        assert hasattr(ui, key)


def test_default_captions():
    assert catmull_rom_ui(interactive=False).caption.value == (
        "τ = 0.50 · ends = lecture · tangents off · previous off · 7 points")
    cap = pia_ui(interactive=False).caption.value
    assert cap.startswith("k = 5 · residual = ")
    assert cap.endswith(" · ω = 1.00 · polygon on · residuals on · previous off · 7 points")
    r = pia_fit([(0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5), (7, 2), (10, 3)], max_iter=30)
    assert f"residual = {r.residuals[5]:.3e}" in cap
    assert bspline_interpolation_ui(interactive=False).caption.value.startswith(
        "degree p = 3 · parameterization = chord · 11 knots")
    assert natural_spline_ui(interactive=False).caption.value.startswith(
        "f = sin · n = 8 · nodes = uniform · show = f, f − S · beyond on · drag = y · change on · max|f − S| = ")


@pytest.mark.parametrize("interactive", MODES)
def test_dom_contract_classes(interactive):
    ui = catmull_rom_ui(interactive=interactive)
    assert "ls-caption" in ui.caption._dom_classes
    assert "ls-message" in ui._message_widget._dom_classes
    assert "ls-geometry" in ui.geometry._dom_classes and ui.geometry.layout.display == "none"
    assert "ls-slider-tau" in ui.controls["tau"]._dom_classes
    assert "ls-dropdown-ends" in ui.controls["ends"]._dom_classes
    assert "ls-toggle-tangents" in ui.controls["tangents"]._dom_classes
    for b in ("add", "remove", "reset"):
        assert f"ls-button-{b}" in ui.controls[b]._dom_classes
    for factory, slider in ((pia_ui, "k"), (pia_ui, "omega"), (bspline_interpolation_ui, "degree"),
                            (natural_spline_ui, "n")):
        assert f"ls-slider-{slider}" in factory(interactive=False).controls[slider]._dom_classes
    for factory in FACTORIES.values():  # every demo: the previous-curve checkbox, off by default
        toggle = factory(interactive=False).controls["previous"]
        assert isinstance(toggle, w.Checkbox) and "ls-toggle-previous" in toggle._dom_classes
        assert toggle.value is False


class FrameDecoder:
    """A browser view of the figure widget, decoding frames as _figure.js does: it keeps
    the image it shows, applies a delta only to the frame the delta names (``base``) and
    otherwise asks for the whole image (``resync``, in ``asked``)."""

    def __init__(self):
        self.seq, self.pixels, self.asked = None, None, []

    def __call__(self, content, buffers):
        """Apply one frame message; return the image shown after it (h, w, 4)."""
        width, height, base = content["width"], content["height"], content["base"]
        if base is not None and (self.pixels is None or self.seq != base or self.pixels.shape != (height * width,)):
            self.asked.append({"type": "resync"})
            return self.image(content)
        values = np.frombuffer(buffers[0], dtype=np.uint32)
        lengths = np.frombuffer(buffers[1], dtype="<u4").astype(np.int64)
        skip = lengths >= 1 << 31
        counts = np.where(skip, lengths - (1 << 31), lengths)
        assert counts.sum() == width * height and values.size == (~skip).sum()
        if base is None:
            assert not skip.any()  # a whole frame sets every pixel
            self.pixels = np.zeros(width * height, np.uint32)
        ends = np.cumsum(counts)
        for value, start, end in zip(values, (ends - counts)[~skip], ends[~skip]):
            self.pixels[start:end] = value
        self.seq = content["seq"]
        return self.image(content)

    def image(self, content):
        return None if self.pixels is None else self.pixels.view(np.uint8).reshape(content["height"], content["width"], 4)


def decode_frame(content, buffers):
    """A whole frame (the first a view gets) as the browser decodes it (_figure.js)."""
    assert content["base"] is None, "a delta frame: decode it with the FrameDecoder of the view that got the frames before"
    return FrameDecoder()(content, buffers).copy()


def sent_messages(ui, monkeypatch):
    """Messages the figure widget sends to the browser, as (content, buffers)."""
    sent = []
    monkeypatch.setattr(ui.canvas.view, "send", lambda content, buffers=None: sent.append((content, buffers)))
    return sent


def browser_says(ui, content):
    """A message from the browser to the figure widget (the path _figure.js takes)."""
    ui.canvas.view._handle_message(ui.canvas.view, content, [])


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_figure_widget_sends_exact_frames_once_a_browser_is_ready(monkeypatch):
    from lecture_splines.widgets._figure import FrameCanvas

    ui = catmull_rom_ui()
    assert ui.interactive and isinstance(ui.canvas, FrameCanvas)
    assert ui.canvas.view._size == CANVAS_PX
    sent = sent_messages(ui, monkeypatch)
    ui.controls["tau"].value = 0.7
    assert sent == []  # no browser view yet (a notebook run by nbclient): no frames
    browser_says(ui, {"type": "ready", "ratio": 1})
    ui.controls["tau"].value = 0.8  # a slider move blits and sends one frame
    frames = [(c, b) for c, b in sent if c["type"] == "frame"]
    assert len(frames) == 2  # the current image on "ready", then the new one
    view = FrameDecoder()
    before = view(*frames[0]).copy()
    assert before.shape == (CANVAS_PX[1], CANVAS_PX[0], 4)
    assert frames[1][0]["base"] == frames[0][0]["seq"]  # the second is a delta on the first
    np.testing.assert_array_equal(view(*frames[1]), np.asarray(ui.canvas.buffer_rgba()))
    assert not np.array_equal(before, view.image(frames[1][0])) and view.asked == []


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_figure_widget_at_a_device_pixel_ratio(monkeypatch):
    """A browser at 150 % zoom: the figure is drawn at 1.5x the pixels, the same CSS
    size and geometry; nonsense ratios count as 1."""
    ui = natural_spline_ui()
    px = ui.points_px()
    sent = sent_messages(ui, monkeypatch)
    browser_says(ui, {"type": "ready", "ratio": 1.5})
    assert ui.fig.dpi == 1.5 * DPI
    (content, buffers), = [(c, b) for c, b in sent if c["type"] == "frame"]
    assert (content["width"], content["height"]) == (1.5 * CANVAS_PX[0], 1.5 * CANVAS_PX[1])
    np.testing.assert_array_equal(decode_frame(content, buffers), np.asarray(ui.canvas.buffer_rgba()))
    np.testing.assert_allclose(ui.points_px(), px)
    assert json.loads(ui.geometry.value)["canvas"] == CANVAS_PX
    image = np.asarray(ui.canvas.buffer_rgba()).copy()
    ui.update(full=True)
    np.testing.assert_array_equal(np.asarray(ui.canvas.buffer_rgba()), image)  # nothing stale
    for bad in ("x", None, float("nan"), 0, -2, 1e9):
        browser_says(ui, {"type": "ready", "ratio": bad})
        assert ui.fig.dpi == DPI


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_figure_widget_answers_every_mouse_message_after_its_frame(monkeypatch):
    """The browser sends the next move only after the "ack" of the previous one, so
    every message is answered exactly once, even a malformed one: by the last frame it
    drew, flagged "ack" (the frame equal to the figure then), or by a bare "ack"."""
    ui = catmull_rom_ui()
    sent = sent_messages(ui, monkeypatch)
    browser_says(ui, {"type": "ready", "ratio": 1})
    view = FrameDecoder()
    view(*sent.pop())
    x, y = pixel(ui, ui.points[1])
    for name, dx in (("press", 0), ("move", 10), ("move", 20), ("release", 25)):
        browser_says(ui, {"type": "mouse", "name": name, "x": x + dx, "y": HEIGHT_PX - y, "button": 1})
        if name == "press":  # a press draws nothing
            assert [c for c, _ in sent] == [{"type": "ack"}]
        else:
            (content, buffers), = sent
            assert content["type"] == "frame" and content["ack"] is True
            np.testing.assert_array_equal(view(content, buffers), np.asarray(ui.canvas.buffer_rgba()))
        sent.clear()
    ui.controls["tau"].value = 0.3  # outside a mouse message: a frame with no ack
    (content, _), = sent
    assert content["type"] == "frame" and "ack" not in content
    sent.clear()
    np.testing.assert_allclose(ui.points[1], ui.ax.transData.inverted().transform((x + 25, y)))
    check_state(ui)
    for bad in ({"type": "mouse"}, {"type": "mouse", "name": "move", "x": "a", "y": 1},
                {"type": "mouse", "name": "jump", "x": 1, "y": 1}, {"type": "mouse", "name": "move", "x": np.nan, "y": 1}):
        browser_says(ui, bad)
        assert [c["type"] for c, _ in sent] == ["ack"]
        sent.clear()
    browser_says(ui, "not a dict")
    browser_says(ui, {"type": "unknown"})
    assert sent == []


@pytest.mark.parametrize(
    "factory, kw, match",
    [
        (catmull_rom_ui, dict(ends="open"), "ends must be one of"),
        (catmull_rom_ui, dict(points=[[0, 0, 0], [1, 1, 1]]), "2-D points"),
        (catmull_rom_ui, dict(points=[[0, np.nan], [1, 1]]), "must be finite"),
        (bspline_interpolation_ui, dict(parameterization="arc"), "parameterization must be one of"),
        (bspline_interpolation_ui, dict(degree=0), "degree must be >= 1"),
        (pia_ui, dict(k=151), "k must be <= K"),
        (natural_spline_ui, dict(f="cos"), "f must be one of"),
        (natural_spline_ui, dict(nodes="gauss"), "nodes must be one of"),
        (natural_spline_ui, dict(show=("f", "S'''")), "show must be one of"),
        (natural_spline_ui, dict(drag="x"), "drag must be one of"),
    ],
)
def test_bad_arguments_raise_clear_errors(factory, kw, match):
    with pytest.raises(ValueError, match=match):
        factory(interactive=False, **kw)


def test_bad_argument_types():
    with pytest.raises(TypeError, match="tau must be a real number"):
        catmull_rom_ui(tau="0.5", interactive=False)
    with pytest.raises(TypeError, match="n must be an integer"):
        natural_spline_ui(n=8.0, interactive=False)


def test_bad_programmatic_edits_raise():
    ui = catmull_rom_ui(interactive=False)
    with pytest.raises(ValueError, match=r"i must be a point index in \[0, 6\]"):
        ui.drag(7, (0, 0))
    with pytest.raises(ValueError, match="xy must be finite"):
        ui.drag(1, (np.inf, 0))
    with pytest.raises(ValueError, match="2-D points"):
        ui.set_points(np.zeros((3, 3)))
    check_state(ui)


# ------------------------------------------------------------------- sweep
@pytest.mark.parametrize("interactive", MODES)
@pytest.mark.parametrize("name", FACTORIES)
def test_every_control_value_updates_in_place(name, interactive):
    ui = FACTORIES[name](interactive=interactive)
    before = snapshot(ui)
    for cname, widget in ui.controls.items():
        if isinstance(widget, w.Button):
            continue
        for value in control_values(widget):
            widget.value = value
            check_state(ui)
            assert caption_names(ui, cname, widget.value), (cname, value, ui.caption.value)
            same_objects(before, ui)


@pytest.mark.parametrize("name", FACTORIES)
def test_every_control_combined_with_degenerate_points(name):
    """Each option also with a too-short point list: a message, never an exception."""
    ui = FACTORIES[name](interactive=False)
    while len(ui.points) > 1:
        ui.remove_point()
    for cname, widget in ui.controls.items():
        if isinstance(widget, w.Button) or cname in ("f", "n", "nodes"):
            continue  # these resample the nodes (tested above)
        for value in control_values(widget):
            widget.value = value
            assert check_state(ui) is None
            assert caption_names(ui, cname, widget.value)


# ---------------------------------------------------------- point editing
@pytest.mark.parametrize("interactive", MODES)
@pytest.mark.parametrize("name", ["catmull_rom", "bspline", "pia"])
def test_degenerate_point_edits_on_curves(name, interactive):
    ui = FACTORIES[name](interactive=interactive)
    before = snapshot(ui)
    ui.drag(2, ui.points[1])  # two points onto each other
    ref = check_state(ui)
    if name != "catmull_rom":  # chord-length parameters need distinct points
        assert ref is None and "points[2] repeats points[1]" in ui.message
    ui.drag(2, ui.points[1] + (0.5, 0.5))  # valid again: curves come back
    assert check_state(ui) is not None and ui.artists["curve"].get_visible()
    ui.set_points(np.column_stack([np.arange(6.0), 2 * np.arange(6.0)]))  # collinear
    check_state(ui)
    ui.drag(1, (1e6, -1e6))  # far away: the view grows to show it
    check_state(ui)
    (x0, x1), (y0, y1) = ui.ax.get_xlim(), ui.ax.get_ylim()
    assert x0 <= 1e6 <= x1 and y0 <= -1e6 <= y1
    ui.reset()
    check_state(ui)
    assert ui.ax.get_xlim()[1] < 100
    while len(ui.points) > 1:  # too few points for the degree
        ui.remove_point()
        check_state(ui)
    assert ui.message and len(ui.points) == 1
    ui.remove_point()  # at the minimum: nothing happens
    assert len(ui.points) == 1
    while len(ui.points) < 5:
        ui.add_point()
        check_state(ui)
    assert ui.message == ""
    same_objects(before, ui)


def test_bspline_degrees_the_points_cannot_support_are_off():
    ui = bspline_interpolation_ui(interactive=False)
    slider = ui.controls["degree"]
    assert (slider.min, slider.max, slider.value) == (1, 5, 3) and ui.degree_note.value == ""
    slider.value = 5
    while len(ui.points) > 3:
        ui.remove_point()
        check_state(ui)
    # 3 points: degree 2 at most; the slider offers 1..2 and the note says why
    assert (slider.max, slider.value) == (2, 2) and ui.message == ""
    assert "at least p + 1 points (3 here)" in ui.degree_note.value and "above 2" in ui.degree_note.value
    assert "degree p = 2" in ui.caption.value and check_state(ui) is not None
    ui.remove_point()
    assert (slider.max, slider.value, slider.disabled) == (1, 1, True)  # nothing to choose
    ui.remove_point()  # one point: no degree is possible
    assert slider.disabled and "more than degree = 1" in ui.message and check_state(ui) is None
    while len(ui.points) < 7:
        ui.add_point()
        check_state(ui)
    # enough points again: the degree asked for (5) comes back, the note goes
    assert (slider.max, slider.value, slider.disabled) == (5, 5, False) and ui.degree_note.value == ""
    ui.reset()
    assert slider.value == 5 and check_state(ui) is not None


def test_bspline_degree_note_is_beside_the_slider():
    ui = bspline_interpolation_ui(points=[(0, 0), (1, 1), (2, 0)], degree=3, interactive=False)
    assert ui.controls["degree"].value == 2 and ui.message == ""  # lowered, not an error
    assert "ls-note-degree" in ui.degree_note._dom_classes
    assert ui.degree_note in ui._top.children[0].children
    assert ui.controls["degree"] in ui._top.children[0].children


def view_box(ui):
    (x0, x1), (y0, y1) = ui.ax.get_xlim(), ui.ax.get_ylim()
    return np.array([x0, y0]), np.array([x1, y1])


def assert_fitted(ui):
    """Data and control points inside the view, filling at least 70 % of it each way."""
    content = np.vstack([ui.points, ui.state.curve.control_points])
    lo, hi = view_box(ui)
    assert (content >= lo).all() and (content <= hi).all(), (content, lo, hi)
    used = (content.max(axis=0) - content.min(axis=0)) / (hi - lo)
    assert (used >= 0.7).all(), used


@pytest.mark.parametrize("interactive", MODES)
def test_bspline_view_fits_data_and_control_points_at_every_edit(interactive):
    ui = bspline_interpolation_ui(interactive=interactive)
    assert_fitted(ui)
    for degree in (5, 4, 2, 1, 3):
        ui.controls["degree"].value = degree
        assert_fitted(ui)
    for parameterization in ("uniform", "centripetal", "chord"):
        ui.controls["parameterization"].value = parameterization
        assert_fitted(ui)
    ui.controls["degree"].value = 5
    ui.drag(2, (2.0, 6.0))  # pulls the control points far out (P_2 above 6, below -6)
    assert ui.state.curve.control_points[:, 1].max() > 6
    assert_fitted(ui)
    ui.drag(2, (3.0, 3.0))  # back: the view shrinks again
    assert_fitted(ui)
    ui.remove_point()
    assert_fitted(ui)
    ui.add_point()
    assert_fitted(ui)
    check_state(ui)


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_bspline_view_stays_fixed_while_a_point_is_dragged():
    from matplotlib.backend_bases import MouseEvent

    ui = bspline_interpolation_ui()
    ui.controls["degree"].value = 5
    before = view_box(ui)
    x, y = ui.ax.transData.transform(ui.points[2])
    ui._on_press(MouseEvent("button_press_event", ui.canvas, x, y, button=1))
    x2, y2 = ui.ax.transData.transform((2.0, 6.0))
    ui._on_motion(MouseEvent("motion_notify_event", ui.canvas, x2, y2, button=1))
    np.testing.assert_array_equal(view_box(ui), before)  # the pixel mapping stays valid
    ui._on_release(MouseEvent("button_release_event", ui.canvas, x2, y2, button=1))
    assert_fitted(ui)


@pytest.mark.parametrize("interactive", MODES)
def test_natural_change_panel_shows_global_control_on_a_log_scale(interactive):
    ui = natural_spline_ui(interactive=interactive)
    cax, line = ui.change_ax, ui.artists["change"]
    assert cax.get_yscale() == "log" and cax.get_visible() and line.axes is cax
    assert line.get_visible() and np.isnan(line.get_ydata()).all()  # no edit yet: nothing changed
    # the panel is under the other two, on the same x range
    top, middle, bottom = (a.get_position() for a in (ui.ax, ui.axes[1], cax))
    assert top.y0 > middle.y1 and middle.y0 > bottom.y1 and bottom.y0 > 0
    assert cax.get_xlim() == ui.ax.get_xlim()
    before = snapshot(ui)
    ui.drag(3, (ui.points[3, 0], ui.points[3, 1] + 0.5))
    ref = check_state(ui)  # the panel shows max |S - S_before| per piece (reference)
    change = np.asarray(ref["change"][1][:-1])
    assert (change > 0).all()  # every piece changed: global control
    # the two pieces at node 3 change by 0.5 (the move); away from it the change falls on
    # both sides, piece by piece, by about 2 - sqrt 3
    np.testing.assert_allclose(change[2:4], 0.5)
    assert (np.diff(change[3:]) < 0).all() and (np.diff(change[:3]) > 0).all()
    assert 0.15 < change[-1] / change[-2] < 0.45
    lo, hi = cax.get_ylim()
    assert lo < change.min() and change.max() < hi  # every piece on the axis
    same_objects(before, ui)
    # while the panel is on, a drag redraws it live (mouse moves: the same artist)
    ui.controls["drag"].value = "xy"
    ui.drag(5, ui.points[5] + (0.05, -0.3))
    check_state(ui)
    ui.controls["change"].value = False
    assert not cax.get_visible() and "change off" in ui.caption.value
    assert ui.ax.get_position().bounds == before[0].axes[0].get_position().bounds
    np.testing.assert_allclose(ui.axes[1].get_position().y0, ui._positions[False][1].y0)
    check_state(ui)
    ui.controls["change"].value = True
    assert cax.get_visible() and "change on" in ui.caption.value
    check_state(ui)
    same_objects(before, ui)


def test_natural_change_panel_off_and_end_conditions_without_it():
    ui = natural_spline_ui(show_change=False, interactive=False)
    assert not ui.change_ax.get_visible() and "change off" in ui.caption.value
    np.testing.assert_allclose(ui.ax.get_position().bounds, ui._positions[False][0].bounds)
    ef = end_conditions_ui(interactive=False)
    assert ef.controls["change"].value is False and not ef.change_ax.get_visible()
    ef.controls["change"].value = True
    ef.drag(2, ef.points[2] + (0, 0.3))
    assert ef.change_ax.get_visible() and np.isfinite(ef.artists["change"].get_ydata()).any()


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_natural_change_panel_adds_no_full_draw_while_dragging(monkeypatch):
    """The change is one more artist's data: a mouse move blits, as without the panel."""
    from matplotlib.backend_bases import MouseEvent

    def full_draws(show_change):
        ui = natural_spline_ui(show_change=show_change)
        ui.canvas.draw()
        count = []
        monkeypatch.setattr(ui.canvas, "draw", lambda *a, **k: count.append(1))
        x, y = ui.ax.transData.transform(ui.points[3])
        ui._on_press(MouseEvent("button_press_event", ui.canvas, x, y, button=1))
        for k in range(1, 15):
            ui._on_motion(MouseEvent("motion_notify_event", ui.canvas, x, y + 2 * k, button=1))
        data = ui.artists["change"].get_ydata().copy()
        ui._on_release(MouseEvent("button_release_event", ui.canvas, x, y + 30, button=1))
        return len(count), data

    with_panel, data = full_draws(True)
    without, _ = full_draws(False)
    assert with_panel == without
    assert np.isfinite(data).all()  # live: the panel had the change before the release


@pytest.mark.parametrize("interactive", MODES)
def test_degenerate_point_edits_on_natural_spline(interactive):
    ui = natural_spline_ui(interactive=interactive)
    x0 = ui.points[:, 0].copy()
    ui.drag(3, (5.0, 0.7))  # default drag: y only
    np.testing.assert_array_equal(ui.points[:, 0], x0)
    assert ui.points[3, 1] == 0.7
    check_state(ui)
    ui.controls["drag"].value = "xy"
    ui.drag(3, ui.points[2])  # two nodes onto each other
    assert check_state(ui) is None and "strictly increasing" in ui.message
    ui.drag(3, (ui.points[1, 0] - 0.01, 0.0))  # past its neighbour
    assert check_state(ui) is None
    ui.drag(3, (x0[3], 0.0))
    assert check_state(ui) is not None
    ui.drag(0, (-30.0, 50.0))  # far away: view grows, shading and tangent follow
    check_state(ui)
    assert ui.ax.get_xlim()[0] <= -30 and ui.ax.get_ylim()[1] >= 50
    ui.set_points(np.column_stack([np.linspace(-1, 1, 6), np.linspace(0, 1, 6)]))  # collinear
    ref = check_state(ui)
    np.testing.assert_allclose(ref["d2"][1], 0, atol=1e-12)
    while len(ui.points) > 1:
        ui.remove_point()
        check_state(ui)
        assert ui.controls["n"].value == max(len(ui.points), ui.controls["n"].min)
    assert ui.message
    ui.add_point()
    check_state(ui)
    ui.add_point()
    assert check_state(ui) is not None and len(ui.points) == 3


def test_natural_resampling_controls():
    ui = natural_spline_ui(interactive=False)
    for f in FUNCTIONS:
        for nodes in ("uniform", "chebyshev", "random"):
            ui.controls["f"].value = f
            ui.controls["nodes"].value = nodes
            ui.controls["n"].value = 11
            np.testing.assert_allclose(ui.points, sample_nodes(f, 11, nodes, 0))
            check_state(ui)
    x = sample_nodes("runge", 9, "chebyshev")[:, 0]
    np.testing.assert_allclose(x, np.sort(np.cos((2 * np.arange(9) + 1) * np.pi / 18)), atol=1e-15)
    r1, r2 = sample_nodes("sin", 9, "random", seed=3), sample_nodes("sin", 9, "random", seed=3)
    np.testing.assert_array_equal(r1, r2)
    assert r1[0, 0] == -1 and r1[-1, 0] == 1 and np.all(np.diff(r1[:, 0]) > 0)


def test_add_point_midpoint_of_longest_chord():
    P = np.array([[0, 0], [1, 0], [5, 0], [6, 1.0]])
    ui = catmull_rom_ui(points=P, interactive=False)
    ui.add_point()
    np.testing.assert_array_equal(ui.points[2], [3, 0])
    ui.remove_point(2)
    np.testing.assert_array_equal(ui.points, P)
    ui.remove_point()
    np.testing.assert_array_equal(ui.points, P[:3])


def test_pia_k_beyond_convergence_shows_last_iterate():
    ui = pia_ui(points=[[0, 0], [1, 1], [2, 0], [3, 1]], degree=1, interactive=False)
    # degree 1 interpolates at once: P^0 = Q converges at k = 0
    ui.controls["k"].value = 7
    assert "k = 7 (converged at k = 0)" in ui.caption.value
    check_state(ui)


def test_pia_controls_reach_divergence_and_convergence():
    ui = pia_ui(interactive=False)
    c = ui.controls
    assert c["omega"].max >= 2.2 and c["k"].max >= 120
    c["k"].value = c["k"].max  # omega = 1: enough steps to reach the tolerance
    assert ui.state.fit.relative_residuals[ui.state.k] <= 1e-10 and "converged at k = " in ui.caption.value
    c["omega"].value = c["omega"].max  # |1 - omega lambda| > 1 for the largest interior lambda
    check_state(ui)
    r = ui.state.fit.residuals
    assert ui.state.k == c["k"].max and r[-1] > 10 * r[0] and "converged" not in ui.caption.value
    c["k"].value = 5
    check_state(ui)


def test_pia_k_moves_reuse_the_fit():
    ui = pia_ui(interactive=False)
    fit = ui.state.fit
    ui.controls["k"].value = 12
    assert ui.state.fit is fit
    ui.drag(1, (1.5, 2.5))
    assert ui.state.fit is not fit
    check_state(ui)


# ------------------------------------------------------------------- pixels
@pytest.mark.parametrize("interactive", MODES)
@pytest.mark.parametrize("name", FACTORIES)
def test_blitted_image_equals_full_redraw(name, interactive):
    ui = FACTORIES[name](interactive=interactive)
    slider = next(c for c in ui.controls.values() if isinstance(c, (w.FloatSlider, w.IntSlider)))
    slider.value = slider.max if slider.value != slider.max else slider.min
    ui.drag(1, ui.points[1] + 0.05)
    blitted = np.asarray(ui.canvas.buffer_rgba()).copy()
    ui.update(full=True)
    np.testing.assert_array_equal(np.asarray(ui.canvas.buffer_rgba()), blitted)


@pytest.mark.parametrize("interactive", MODES)
def test_view_change_redraws_only_the_upper_axes_with_the_full_draws_pixels(interactive, monkeypatch):
    """A new degree refits the B-spline view: after the first time only the upper axes
    is drawn again, on the cached rest of the figure (no full draw), and the canvas is
    the full draw's pixel for pixel, at every degree; a full draw drops the cache."""
    ui = bspline_interpolation_ui(interactive=interactive)
    full = []
    draw = ui.canvas.draw
    monkeypatch.setattr(ui.canvas, "draw", lambda: (full.append(1), draw())[1])
    slider = ui.controls["degree"]
    views = set()
    for step, degree in enumerate((5, 2, 4, 1, 3, 5)):
        slider.value = degree
        views.add((ui.ax.get_xlim(), ui.ax.get_ylim()))
        assert ui._without  # the partial path ran
        image = np.asarray(ui.canvas.buffer_rgba()).copy()
        if step % 2:  # (a full draw now and then: the cache is dropped and built again)
            ui.update(full=True)
            np.testing.assert_array_equal(np.asarray(ui.canvas.buffer_rgba()), image)
            assert ui._without == {}
            full.clear()
        else:
            assert not full
    assert len(views) >= 4  # the view did change with the degree
    assert_fitted(ui)


@pytest.mark.parametrize("interactive", MODES)
def test_views_seen_before_come_back_without_drawing_the_axes(interactive, monkeypatch):
    """Degrees 3 and 4 back and forth (a student comparing them): once each view has
    been drawn, its background comes back from the cache - the upper axes is not drawn
    again - and the canvas is the full draw's, pixel for pixel. A view whose axes
    shows something else (here a new label) is drawn again, not taken from the cache."""
    ui = bspline_interpolation_ui(interactive=interactive)
    slider = ui.controls["degree"]
    drawn = []
    ax_draw = ui.ax.draw
    monkeypatch.setattr(ui.ax, "draw", lambda renderer: (drawn.append(1), ax_draw(renderer))[1])
    for degree in (4, 3):
        slider.value, slider.value = 7 - degree, degree  # both views drawn once, then back
        drawn.clear()
        slider.value = 7 - degree
        slider.value = degree
        assert not drawn, degree  # from the cache
        image = np.asarray(ui.canvas.buffer_rgba()).copy()
        ui.update(full=True)
        np.testing.assert_array_equal(np.asarray(ui.canvas.buffer_rgba()), image)
        # a full draw drops the cache: only its own image is left, as a view of each axes
        assert len(ui._views) == len(ui.fig.axes) and all(v is ui._background for v in ui._views.values())
    slider.value, slider.value = 4, 3
    ui.ax.set_xlabel("x (new)")
    drawn.clear()
    slider.value = 4
    assert drawn  # another label: drawn again
    image = np.asarray(ui.canvas.buffer_rgba()).copy()
    ui.update(full=True)
    np.testing.assert_array_equal(np.asarray(ui.canvas.buffer_rgba()), image)


def test_the_view_cache_keeps_the_last_views_only():
    from lecture_splines.widgets._core import VIEW_CACHE

    ui = bspline_interpolation_ui(interactive=False)
    for step in range(VIEW_CACHE + 4):  # ever new views (the points pulled further)
        ui.set_points(ui.points * (1 + 0.5 * (step % 2)) + (step, 0))
        assert len(ui._views) <= VIEW_CACHE


@pytest.mark.parametrize("interactive", MODES)
@pytest.mark.parametrize("factory", [natural_spline_ui, end_conditions_ui])
def test_lower_panel_rescale_redraws_only_that_axes_with_the_full_draws_pixels(factory, interactive, monkeypatch):
    """Dragging a node out grows the lower panel's limits, the release after dragging it
    back shrinks them: after the first time only that axes is drawn again, on the cached
    rest of the figure (no draw of the whole figure), and the canvas is the full draw's
    pixel for pixel."""
    ui = factory(interactive=interactive)
    draws = []
    fig_draw = ui.fig.draw
    monkeypatch.setattr(ui.fig, "draw", lambda renderer: (draws.append(1), fig_draw(renderer))[1])
    lower = ui.axes[1]
    limits = []
    for rep in range(3):
        for dy in (0.8, -0.8):
            x, y = ui.ax.transData.transform(ui.points[3])
            x2, y2 = ui.ax.transData.transform(ui.points[3] + (0, dy))
            ui._on_press(MouseEvent("button_press_event", ui.canvas, x, y, button=1))
            ui._on_motion(MouseEvent("motion_notify_event", ui.canvas, x2, y2, button=1))
            ui._on_release(MouseEvent("button_release_event", ui.canvas, x2, y2, button=1))
            limits.append(lower.get_ylim())
            if rep:
                assert not draws, (rep, dy)
            draws.clear()
            check_state(ui)
    assert len(set(limits)) >= 2  # the limits did change
    image = np.asarray(ui.canvas.buffer_rgba()).copy()
    ui.update(full=True)
    np.testing.assert_array_equal(np.asarray(ui.canvas.buffer_rgba()), image)


def test_axes_limits_fixed_while_dragging():
    ui = catmull_rom_ui(interactive=False)
    lims = ui.ax.get_xlim(), ui.ax.get_ylim()
    for xy in [(1.2, 2.1), (1.5, 2.4), (0.5, 1.0)]:
        ui.drag(1, xy)
        assert (ui.ax.get_xlim(), ui.ax.get_ylim()) == lims
    ui.set_points(ui.points + 0.1)
    assert (ui.ax.get_xlim(), ui.ax.get_ylim()) == lims


def test_geometry_maps_points_to_canvas_pixels():
    ui = catmull_rom_ui(interactive=False)
    g = json.loads(ui.geometry.value)
    px = np.array(g["points_px"])
    # back through matplotlib's transform: display y is measured from the bottom
    data = ui.ax.transData.inverted().transform(np.column_stack([px[:, 0], HEIGHT_PX - px[:, 1]]))
    np.testing.assert_allclose(data, ui.points, atol=0.02)
    assert np.all((px >= 0) & (px <= CANVAS_PX))


# -------------------------------------------------------------------- mouse
def pixel(ui, xy):
    """Whole display pixels of a data point (matplotlib's events carry ints)."""
    return np.round(ui.ax.transData.transform(xy))


def send(ui, kind, x, y, button=1, dblclick=False):
    """A mouse event as the canvas gets it: the browser's message, or matplotlib's."""
    if ui.interactive:  # the path _figure.js takes (CSS pixels, y from the top)
        name = {"button_press": "press", "motion_notify": "move", "button_release": "release"}[kind]
        browser_says(ui, {"type": "mouse", "name": name, "x": x, "y": HEIGHT_PX - y, "button": button,
                          "dblclick": dblclick})
    else:
        name = kind + "_event"
        kw = dict(button=button, dblclick=dblclick) if kind != "motion_notify" else {}
        MouseEvent(name, ui.canvas, x, y, **kw)._process()


@pytest.mark.parametrize("interactive", MODES)
def test_mouse_drag_handles_release_and_late_moves(interactive):
    ui = catmull_rom_ui(interactive=interactive)
    P0 = ui.points
    x, y = pixel(ui, P0[1])
    send(ui, "motion_notify", x + 30, y)  # nothing grabbed: ignored
    np.testing.assert_array_equal(ui.points, P0)
    send(ui, "button_press", x + 3, y - 3)  # within the pick radius
    caption, geometry = ui.caption.value, ui.geometry.value
    image = np.asarray(ui.canvas.buffer_rgba()).copy()
    send(ui, "motion_notify", x + 20, y + 10)  # live update while dragging
    live = ui.points[1]
    assert not np.allclose(live, P0[1])
    assert not np.array_equal(np.asarray(ui.canvas.buffer_rgba()), image)  # the figure follows
    np.testing.assert_allclose(ui.artists["points"].get_xydata()[1], live)
    assert (ui.caption.value, ui.geometry.value) == (caption, geometry)  # the readouts at the release
    send(ui, "button_release", x + 40, y + 25)
    target = ui.ax.transData.inverted().transform((x + 40, y + 25))
    np.testing.assert_allclose(ui.points[1], target)
    send(ui, "motion_notify", x + 90, y + 90)  # a late move after the release: ignored
    np.testing.assert_allclose(ui.points[1], target)
    np.testing.assert_array_equal(np.delete(ui.points, 1, 0), np.delete(P0, 1, 0))
    check_state(ui)


@pytest.mark.parametrize("interactive", MODES)
def test_mouse_press_off_points_and_right_click(interactive):
    ui = catmull_rom_ui(interactive=interactive)
    P0 = ui.points
    x, y = pixel(ui, P0[1])
    send(ui, "button_press", x + 40, y + 40)  # no point there: nothing grabbed
    send(ui, "button_release", x + 60, y + 60)
    np.testing.assert_array_equal(ui.points, P0)
    send(ui, "button_press", x, y, button=3)  # right click removes
    np.testing.assert_array_equal(ui.points, np.delete(P0, 1, 0))
    send(ui, "button_press", 600, 300, dblclick=True)  # double click adds there
    assert len(ui.points) == len(P0)
    check_state(ui)


def test_mouse_release_outside_axes_still_lands():
    ui = catmull_rom_ui(interactive=False)
    x, y = pixel(ui, ui.points[1])
    target = ui.ax.transData.inverted().transform((2, 2))  # bottom-left corner, outside the axes
    send(ui, "button_press", x, y)
    send(ui, "button_release", 2, 2)
    np.testing.assert_allclose(ui.points[1], target)
    assert ui.ax.get_xlim()[0] <= target[0]  # the point left the view: it grew
    check_state(ui)


def test_natural_mouse_drag_moves_y_only():
    ui = natural_spline_ui(interactive=False)
    P0 = ui.points
    x, y = pixel(ui, P0[2])
    send(ui, "button_press", x, y)
    send(ui, "button_release", x + 25, y + 30)
    assert ui.points[2, 0] == P0[2, 0] and ui.points[2, 1] > P0[2, 1]
    check_state(ui)


# ----------------------------------------------------------- static fallback
def test_static_fallback_renders_pngs_through_a_display_handle(monkeypatch):
    import IPython.display

    shown, updates = [], []

    class Handle:
        def update(self, obj):
            updates.append(obj)

    def fake_display(*objs, display_id=None, **kw):
        shown.extend(objs)
        return Handle() if display_id else None

    monkeypatch.setattr(IPython.display, "display", fake_display)
    ui = catmull_rom_ui(interactive=False)
    assert isinstance(ui.canvas, FigureCanvasAgg) and not ui.interactive
    ui._ipython_display_()
    images = [o for o in shown if isinstance(o, IPython.display.Image)]
    assert len(images) == 1 and images[0].data.startswith(b"\x89PNG")
    assert ui.caption in shown[-1].children and ui.controls["tau"] in shown[0].children[0].children
    ui.controls["tau"].value = 1.2
    assert len(updates) == 1 and updates[0].data != images[0].data
    assert "τ = 1.20" in ui.caption.value


@pytest.mark.skipif(not interactive_available(), reason="needs anywidget")
def test_interactive_display_shows_the_canvas_alone(monkeypatch):
    import IPython.display

    shown = []
    monkeypatch.setattr(IPython.display, "display", lambda *objs, **kw: shown.extend(objs))
    ui = pia_ui()
    ui._ipython_display_()
    assert shown[1] is ui.canvas.view  # not inside a Box: its bundle keeps the static PNG
    bundle = ui.canvas.view._repr_mimebundle_()
    bundle = bundle[0] if isinstance(bundle, tuple) else bundle
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"] == f"Figure({CANVAS_PX[0]}x{CANVAS_PX[1]})"
    import base64
    import io

    from PIL import Image

    png = np.asarray(Image.open(io.BytesIO(base64.b64decode(bundle["image/png"]))))
    np.testing.assert_array_equal(png, np.asarray(ui.canvas.buffer_rgba())[..., :3])


def test_interactive_true_without_anywidget(monkeypatch):
    import lecture_splines.widgets._core as core

    monkeypatch.setattr(core, "interactive_available", lambda: False)
    with pytest.raises(ValueError, match="needs anywidget"):
        catmull_rom_ui(interactive=True)
    assert catmull_rom_ui().interactive is False  # default falls back to static


# ------------------------------------------- notebook 06: the two extra demos
def test_beyond_defaults_captions_and_dom_classes():
    ui = beyond_curves_ui(interactive=False)
    assert ui.caption.value == (
        "τ = 0.50 · ends = lecture · tangents off · α = 0.5 · TCB = (0.00, 0.00, 0.00) · previous off · 7 points")
    for name in ("tau", "T", "C", "B"):
        assert f"ls-slider-{name}" in ui.controls[name]._dom_classes
    assert "ls-dropdown-alpha" in ui.controls["alpha"]._dom_classes
    assert "ls-caption" in ui.caption._dom_classes
    assert [v for _, v in ui.controls["alpha"].options] == [0.0, 0.5, 1.0]
    assert ui.state.curve.alpha == 0.5 and ui.state.kb_curve.tcb.tolist() == [[0.0, 0.0, 0.0]] * 7
    ef = end_conditions_ui(interactive=False)
    assert ef.caption.value.startswith("f = sin · n = 8 · nodes = uniform · show = f, f − S")
    assert ef.caption.value.endswith(" · bc = not-a-knot · previous off · 8 points")
    assert "ls-dropdown-bc" in ef.controls["bc"]._dom_classes and "ls-slider-n" in ef.controls["n"]._dom_classes
    assert list(ef.controls["bc"].options) == list(BC)
    assert ef.state.spline.bc == "not-a-knot"


def test_beyond_arguments_reach_the_controls():
    ui = beyond_curves_ui(alpha=0.25, tcb=(0.3, -1.5, 0.1), tau=0.4, ends="closed", interactive=False)
    c = ui.controls
    assert c["alpha"].value == 0.25 and (c["alpha"].options[-1] == ("α = 0.25", 0.25))
    assert (c["T"].value, c["C"].value, c["B"].value) == (0.3, -1.5, 0.1)
    assert c["C"].min == -1.5  # the range grows to hold the given value
    assert "α = 0.25 · TCB = (0.30, -1.50, 0.10)" in ui.caption.value
    check_state(ui)
    ef = end_conditions_ui(f="runge", n=11, nodes="chebyshev", bc="clamped", interactive=False)
    np.testing.assert_allclose(ef.points, sample_nodes("runge", 11, "chebyshev"))
    assert ef.state.spline.bc == "clamped"
    check_state(ef)


@pytest.mark.parametrize(
    "factory, kw, match",
    [
        (beyond_curves_ui, dict(alpha=-0.5), "alpha must be >= 0"),
        (beyond_curves_ui, dict(alpha=np.inf), "alpha must be finite"),
        (beyond_curves_ui, dict(tcb=(0, 0)), r"tcb must be one triple \(T, C, B\) of shape \(3,\)"),
        (beyond_curves_ui, dict(tcb=(0, np.nan, 0)), "tcb must be finite"),
        (beyond_curves_ui, dict(ends="open"), "ends must be one of"),
        (beyond_curves_ui, dict(points=[[0, 0, 0], [1, 1, 1]]), "2-D points"),
        (end_conditions_ui, dict(bc="free"), "bc must be one of"),
        (end_conditions_ui, dict(f="cos"), "f must be one of"),
        (end_conditions_ui, dict(nodes="gauss"), "nodes must be one of"),
    ],
)
def test_beyond_bad_arguments_raise_clear_errors(factory, kw, match):
    with pytest.raises(ValueError, match=match):
        factory(interactive=False, **kw)


def test_beyond_bad_argument_types():
    with pytest.raises(TypeError, match="alpha must be a real number"):
        beyond_curves_ui(alpha="0.5", interactive=False)
    with pytest.raises(TypeError, match="tcb must be an array of real numbers"):
        beyond_curves_ui(tcb=("a", 0, 0), interactive=False)
    with pytest.raises(TypeError, match="n must be an integer"):
        end_conditions_ui(n=8.0, interactive=False)


def test_beyond_controls_change_the_right_curve():
    ui = beyond_curves_ui(interactive=False)
    curve = np.asarray(ui.artists["curve"].get_data())
    kb = np.asarray(ui.artists["kb"].get_data())
    # TCB = (0, 0, 0) is Catmull-Rom with tau = 1/2 on uniform knots
    ui.controls["alpha"].value = 0.0
    np.testing.assert_allclose(ui.artists["kb"].get_data(), ui.artists["curve"].get_data(), atol=1e-14)
    ui.controls["alpha"].value = 0.5
    np.testing.assert_array_equal(ui.artists["curve"].get_data(), curve)
    ui.controls["T"].value = 0.5  # moves the KB curve only
    np.testing.assert_array_equal(ui.artists["curve"].get_data(), curve)
    assert not np.allclose(ui.artists["kb"].get_data(), kb)
    ui.controls["alpha"].value = 1.0  # moves the Catmull-Rom curve only
    assert not np.allclose(ui.artists["curve"].get_data(), curve)
    check_state(ui)


@pytest.mark.parametrize("interactive", MODES)
def test_degenerate_point_edits_on_beyond_curves(interactive):
    ui = beyond_curves_ui(interactive=interactive)
    before = snapshot(ui)
    ui.drag(2, ui.points[1])  # two points onto each other: no knot interval for alpha > 0
    assert check_state(ui) is None and "must not repeat consecutively" in ui.message
    assert "points[2] = points[1]" in ui.message
    ui.controls["alpha"].value = 0.0  # uniform knots accept it, both curves come back
    assert check_state(ui) is not None and ui.artists["kb"].get_visible()
    ui.controls["alpha"].value = 1.0
    assert check_state(ui) is None
    ui.drag(2, ui.points[1] + (0.5, 0.5))
    assert check_state(ui) is not None and ui.artists["curve"].get_visible()
    for ends in ("lecture", "closed", "reflected"):
        ui.controls["ends"].value = ends
        ui.set_points(np.column_stack([np.arange(6.0), 2 * np.arange(6.0)]))  # collinear
        check_state(ui)
        ui.set_points(np.array([[0, 0], [1, 0], [0, 0], [1, 0.0]]))  # back and forth
        check_state(ui)
    ui.drag(1, (1e6, -1e6))  # far away: the view grows to show it
    check_state(ui)
    (x0, x1), (y0, y1) = ui.ax.get_xlim(), ui.ax.get_ylim()
    assert x0 <= 1e6 <= x1 and y0 <= -1e6 <= y1
    ui.reset()
    check_state(ui)
    while len(ui.points) > 1:  # too few points
        ui.remove_point()
        check_state(ui)
    assert ui.message and not ui.valid
    while len(ui.points) < 5:
        ui.add_point()
        check_state(ui)
    assert ui.message == ""
    same_objects(before, ui)


@pytest.mark.parametrize("interactive", MODES)
def test_degenerate_point_edits_on_end_conditions(interactive):
    ui = end_conditions_ui(interactive=interactive)
    before = snapshot(ui)
    x0 = ui.points[:, 0].copy()
    for bc in BC:
        ui.controls["bc"].value = bc
        assert check_state(ui) is not None, (bc, ui.message)  # sin(πx) on [-1, 1]: all valid
        assert isinstance(ui.state.spline, CubicSpline) and ui.state.spline.bc == bc
    ui.controls["drag"].value = "xy"
    for bc in BC:
        ui.controls["bc"].value = bc
        ui.drag(3, ui.points[2])  # two nodes onto each other
        assert check_state(ui) is None and "strictly increasing" in ui.message
        ui.drag(3, (ui.points[1, 0] - 0.01, 0.0))  # out of order
        assert check_state(ui) is None and "strictly increasing" in ui.message
        ui.drag(3, (x0[3], 0.0))
        check_state(ui)
    ui.controls["bc"].value = "periodic"
    ui.drag(0, (-1.0, 0.5))  # y[0] != y[-1]: a message, no exception
    assert check_state(ui) is None and "y[0] == y[-1]" in ui.message
    ui.controls["bc"].value = "clamped"  # the same nodes are fine for the others
    assert check_state(ui) is not None
    ui.controls["bc"].value = "periodic"
    ui.controls["f"].value = "step"  # resampled nodes, y[0] = 0 != 1 = y[-1]
    assert check_state(ui) is None and "y[0] == y[-1]" in ui.message
    ui.controls["f"].value = "runge"  # f(-1) == f(1): valid again
    assert check_state(ui) is not None
    for bc in BC:
        ui.controls["bc"].value = bc
        ui.set_points(np.column_stack([np.linspace(-1, 1, 6), np.linspace(0, 1, 6)]))  # collinear
        check_state(ui)
        ui.set_points(np.column_stack([np.linspace(-1, 1, 4), np.zeros(4)]))  # flat
        check_state(ui)
        while len(ui.points) > 1:  # too few nodes, for every bc
            ui.remove_point()
            check_state(ui)
        assert ui.message
        ui.add_point()
        check_state(ui)
        ui.add_point()
        check_state(ui)
    same_objects(before, ui)


def test_end_conditions_clamped_uses_f_prime():
    derivatives = {
        "sin": lambda x: np.pi * np.cos(np.pi * x),
        "runge": lambda x: -50 * x / (1 + 25 * x * x) ** 2,
        "abs": np.sign,
        "step": np.zeros_like,
    }
    x = np.array([-1.0, -0.3, 1.0])
    for f, df in derivatives.items():
        np.testing.assert_allclose(clamped_slopes(f, x), df(x[[0, -1]]), rtol=0, atol=1e-8)
    ui = end_conditions_ui(bc="clamped", interactive=False)
    a, b = ui.points[0, 0], ui.points[-1, 0]
    np.testing.assert_allclose(ui.state.spline.slopes, derivatives["sin"](np.array([a, b])), atol=1e-8)
    np.testing.assert_allclose(ui.state.spline([a, b], nu=1), ui.state.spline.slopes, atol=1e-12)
    with pytest.raises(ValueError, match="f must be one of"):
        clamped_slopes("cos", x)
    with pytest.raises(ValueError, match="x must hold at least one node"):
        clamped_slopes("sin", [])


def test_end_conditions_bc_changes_the_spline_and_its_continuation():
    ui = end_conditions_ui(interactive=False)
    data = {}
    for bc in BC:
        ui.controls["bc"].value = bc
        ref = check_state(ui)
        data[bc] = np.asarray(ui.artists["S_beyond"].get_data()[1])
        assert f"max|f − S| = {ref['max_error']:.3e}" in ui.caption.value
    assert not np.allclose(data["natural"], data["not-a-knot"], equal_nan=True)
    # periodic continues periodically: S(a - d) == S(b - d)
    ui.controls["bc"].value = "periodic"
    s, (a, b) = ui.state.spline, (ui.points[0, 0], ui.points[-1, 0])
    np.testing.assert_allclose(s([a - 0.2]), s([b - 0.2]), atol=1e-13)


@pytest.mark.parametrize("factory", [beyond_curves_ui, end_conditions_ui])
def test_beyond_static_fallback(monkeypatch, factory):
    import IPython.display

    shown, updates = [], []

    class Handle:
        def update(self, obj):
            updates.append(obj)

    def fake_display(*objs, display_id=None, **kw):
        shown.extend(objs)
        return Handle() if display_id else None

    monkeypatch.setattr(IPython.display, "display", fake_display)
    ui = factory(interactive=False)
    assert isinstance(ui.canvas, FigureCanvasAgg)
    ui._ipython_display_()
    images = [o for o in shown if isinstance(o, IPython.display.Image)]
    assert len(images) == 1 and images[0].data.startswith(b"\x89PNG")
    name = "T" if "T" in ui.controls else "bc"
    ui.controls[name].value = 0.5 if name == "T" else "clamped"
    assert len(updates) == 1 and updates[0].data != images[0].data
    assert ("TCB = (0.50" if name == "T" else "bc = clamped") in ui.caption.value


@pytest.mark.parametrize("interactive", MODES)
def test_beyond_mouse_drag(interactive):
    ui = beyond_curves_ui(interactive=interactive)
    P0 = ui.points
    x, y = pixel(ui, P0[2])
    send(ui, "button_press", x, y)
    send(ui, "motion_notify", x + 15, y + 5)
    check_state(ui)
    send(ui, "button_release", x + 30, y + 20)
    np.testing.assert_allclose(ui.points[2], ui.ax.transData.inverted().transform((x + 30, y + 20)))
    check_state(ui)
    ef = end_conditions_ui(interactive=interactive)
    x, y = pixel(ef, ef.points[2])
    send(ef, "button_press", x, y)
    send(ef, "button_release", x + 25, y + 30)  # drag y only (the default)
    assert ef.points[2, 0] == sample_nodes("sin", 8, "uniform")[2, 0]
    check_state(ef)


# ------------------------------------------------------- the previous curve
MAIN = {"natural": "S", "end_conditions": "S"}  # else "curve"


def shown_data(ui, name):
    return np.asarray(ui.artists[name].get_data(), dtype=float)


def assert_shows(ui, name, data):
    want = np.asarray(data, dtype=float)
    np.testing.assert_allclose(shown_data(ui, name), want, rtol=1e-12,
                               atol=1e-12 * max(1.0, float(np.nanmax(np.abs(want)))), equal_nan=True)


def differs(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape != b.shape or not np.allclose(a, b, rtol=0, atol=1e-9, equal_nan=True)


@pytest.mark.parametrize("interactive", MODES)
@pytest.mark.parametrize("name", FACTORIES)
def test_previous_curve_is_the_curve_before_the_drag(name, interactive):
    """While a point is dragged (and after the release) the previous curve is the curve
    for the points before the press -- not the curve being dragged, not a moment ago."""
    ui = FACTORIES[name](interactive=interactive, show_previous=True)
    P0 = ui.points
    before = reference(ui, P0)["_previous"]
    assert_shows(ui, "previous", before)  # no edit yet: the curve itself, not drawn
    assert not ui.artists["previous"].get_visible()
    assert "before the last edit" in [t.get_text() for t in ui.fig.legends[0].get_texts()]
    x, y = pixel(ui, P0[2])
    send(ui, "button_press", x, y)
    for k in range(1, 4):  # live moves: the previous curve stays the pre-press one
        send(ui, "motion_notify", x + 6 * k, y + 9 * k)
        check_state(ui)
        assert_shows(ui, "previous", before)
        assert differs(shown_data(ui, "previous"), reference(ui)["_previous"])
        assert ui.artists["previous"].get_visible()
    send(ui, "button_release", x + 24, y + 36)
    P1 = ui.points
    assert differs(P1, P0)
    assert_shows(ui, "previous", before)
    assert ui.artists["previous"].get_visible()
    # The next edit: the previous curve is the one after the first drag, not the first one.
    after_first = reference(ui, P1)["_previous"]
    ui.drag(4, P1[4] + (0.0, 0.3))
    assert_shows(ui, "previous", after_first)
    assert differs(after_first, before)
    # A control changes: same previous points, current controls.
    slider = next(c for c in ui.controls.values() if isinstance(c, (w.FloatSlider, w.IntSlider)))
    if slider is not ui.controls.get("n"):  # n resamples the nodes (an edit, tested below)
        slider.value = slider.max
        check_state(ui)
        assert_shows(ui, "previous", reference(ui, P1)["_previous"])


def test_previous_curve_shows_local_control_of_catmull_rom():
    """Moving p_3 of seven points changes Catmull-Rom segments 1..4 only (t in [1, 5]);
    a natural spline through the same nodes changes on every piece."""
    ui = catmull_rom_ui(interactive=False, show_previous=True)
    ui.drag(3, ui.points[3] + (0.5, 1.0))
    (x0, y0), (x1, y1) = shown_data(ui, "previous"), shown_data(ui, "curve")
    t = np.linspace(0, 6, 40 * 6 + 1)
    moved = (np.abs(x1 - x0) + np.abs(y1 - y0)) > 1e-12
    inner = (t > 1) & (t < 5) & ((t % 1 != 0) | (t == 3))  # the curve still passes p_2 and p_4
    assert moved[inner].all()
    assert not moved[(t <= 1) | (t >= 5) | (t == 2) | (t == 4)].any()
    nat = natural_spline_ui(interactive=False, show_previous=True, beyond=False)
    nat.drag(3, nat.points[3] + (0.0, 0.5))
    xg, S_prev = shown_data(nat, "previous")
    _, S_now = shown_data(nat, "S")
    nodes = nat.points[:, 0]
    for a, b in zip(nodes[:-1], nodes[1:]):  # every piece changed
        inside = (xg > a) & (xg < b)
        assert (np.abs(S_now - S_prev)[inside] > 1e-6).any()


@pytest.mark.parametrize("name", FACTORIES)
def test_previous_toggle_edits_and_invalid_previous_points(name):
    ui = FACTORIES[name](interactive=False)
    assert not ui.artists["previous"].get_visible() and "previous off" in ui.caption.value
    P0 = ui.points
    ui.add_point()  # an edit while the toggle is off ...
    ui.controls["previous"].value = True  # ... is shown once it is turned on
    assert "previous on" in ui.caption.value
    check_state(ui)
    assert_shows(ui, "previous", reference(ui, P0)["_previous"])
    ui.remove_point()  # back to P0: the previous curve has one point more
    assert len(ui._previous_points) == len(P0) + 1
    assert_shows(ui, "previous", reference(ui, ui._previous_points)["_previous"])
    ui.reset()
    check_state(ui)
    while len(ui.points) > 1:
        ui.remove_point()
    ui.add_point()
    ui.add_point()
    ui.add_point()
    ui.add_point()  # from 4 points the previous curve (3 points) ...
    check_state(ui)
    try:
        reference(ui, ui._previous_points)
    except ValueError:  # ... may be invalid for the topic: then it is hidden
        assert ui.valid is False or not ui.artists["previous"].get_visible()
    else:
        assert ui.valid and ui.artists["previous"].get_visible()


def test_natural_resampling_is_an_edit_for_the_previous_curve():
    ui = natural_spline_ui(interactive=False, show_previous=True)
    P0 = ui.points
    ui.controls["n"].value = 12
    assert len(ui.points) == 12
    assert_shows(ui, "previous", reference(ui, P0)["_previous"])


def test_previous_curve_is_not_recomputed_on_every_mouse_move():
    ui = pia_ui(interactive=False, show_previous=True)
    ui.drag(1, ui.points[1] + (0.2, 0.2))  # so that the press below changes the previous points
    calls = []
    compute = ui._compute
    ui._compute = lambda: calls.append(1) or compute()
    x, y = pixel(ui, ui.points[2])
    send(ui, "button_press", x, y)
    for k in range(1, 6):
        send(ui, "motion_notify", x + 4 * k, y + 4 * k)
    send(ui, "button_release", x + 24, y + 24)
    assert len(calls) == 6 + 1  # five moves and the release, plus the previous curve once
    ui.controls["k"].value = 9  # k moves reuse both fits (the current and the previous points)
    fits = ui._fit_key, ui._older[0]
    ui.controls["k"].value = 10
    assert {ui._fit_key, ui._older[0]} == set(fits)


# ------------------------------------------------------------------- legibility
@pytest.mark.parametrize("name", FACTORIES)
def test_text_is_legible_and_the_legend_is_off_the_data(name):
    """12 pt or more at 100 dpi (the size shown); one legend above every axes."""
    ui = FACTORIES[name](interactive=False, show_previous=True)
    for cname, c in ui.controls.items():  # everything on: the longest legend
        if isinstance(c, w.Checkbox):
            c.value = True
    ui.drag(1, ui.points[1] + (0.0, 0.2))
    (legend,) = ui.fig.legends
    renderer = ui.canvas.get_renderer()
    box = legend.get_window_extent(renderer)
    assert all(t.get_fontsize() >= 12 for t in legend.get_texts())
    assert len(legend.get_texts()) >= 3
    for ax in ui.axes:
        assert box.y0 >= ax.get_window_extent(renderer).y1, "legend overlaps an axes"
        for label in ax.get_xticklabels() + ax.get_yticklabels():
            assert label.get_fontsize() >= 12
    assert box.x0 >= 0 and box.x1 <= ui.fig.bbox.width and box.y1 <= ui.fig.bbox.height
    labels = {t.get_text() for t in legend.get_texts()}
    assert "before the last edit" in labels and "data points" in labels


def test_widget_artists_use_the_course_style():
    from lecture_splines import style

    ui = bspline_interpolation_ui(interactive=False)
    for name, role in (("curve", "curve"), ("polygon", "polygon"), ("knots", "knots"),
                       ("previous", "previous"), ("points", "data")):
        line, want = ui.artists[name], style.kw(role)
        assert line.get_linewidth() == want.get("lw", line.get_linewidth())
        if "color" in want:
            assert line.get_color() == want["color"], name
        if "marker" in want:
            assert line.get_marker() == want["marker"], name
    assert ui.artists["points"].get_markerfacecolor() == "white"


@pytest.mark.parametrize("interactive", MODES)
def test_layout_stays_fixed_after_savefig_under_the_course_style(interactive):
    """savefig (a student's own, or a display that calls it) restores the figure's layout
    engine; under style.use() (constrained layout) a figure without an engine of its
    own would then be re-laid out and the browser's pixel mapping would be wrong."""
    import io

    import matplotlib as mpl

    from lecture_splines import style

    with mpl.rc_context():
        style.use()
        ui = catmull_rom_ui(interactive=interactive)
        box = ui.ax.get_position().bounds
        px = ui.points_px()
        ui.fig.savefig(io.BytesIO(), format="png")
        if interactive:
            ui.canvas.view._repr_mimebundle_()
        ui.controls["tau"].value = 0.7
        ui.update(full=True)
        assert ui.ax.get_position().bounds == box
        np.testing.assert_allclose(ui.points_px(), px)


def test_natural_drag_pulling_the_error_out_redraws_in_full_rarely():
    """A drag that keeps growing f - S grows the lower panel at least twofold at a
    time: two full redraws (~45 ms each) for eight mouse moves, not eight (the
    browser's drag release waited for all of them), and none at the release."""
    ui = natural_spline_ui(interactive=False)
    x, y = pixel(ui, ui.points[1])
    full_draws = []
    cid = ui.canvas.mpl_connect("draw_event", lambda event: full_draws.append(1))
    send(ui, "button_press", x, y)
    for k in range(1, 9):
        send(ui, "motion_notify", x, y + 30 * k / 8)
        check_state(ui)
    during = len(full_draws)
    send(ui, "button_release", x, y + 30)
    ui.canvas.mpl_disconnect(cid)
    assert 1 <= during <= 2
    assert len(full_draws) == during
    lo, hi = ui.axes[1].get_ylim()
    assert lo == -hi and np.abs(ui.state.error).max() <= hi  # the curve is inside


def test_natural_drag_keeps_blitting_while_the_error_changes_sign():
    """The lower panel's limits are symmetric and only grow while a node is dragged:
    a drag up and down does not force a full redraw (~40 ms) per mouse move."""
    ui = natural_spline_ui(interactive=False)
    x, y = pixel(ui, ui.points[1])
    send(ui, "button_press", x, y)
    send(ui, "motion_notify", x, y + 12)
    send(ui, "motion_notify", x, y - 12)  # the limits now hold both signs
    full_draws = []
    cid = ui.canvas.mpl_connect("draw_event", lambda event: full_draws.append(1))
    for k in range(6):
        send(ui, "motion_notify", x, y + (10 if k % 2 else -10))
        check_state(ui)
    ui.canvas.mpl_disconnect(cid)
    assert full_draws == []
    lo, hi = ui.axes[1].get_ylim()
    assert lo == -hi
    send(ui, "button_release", x, y)
