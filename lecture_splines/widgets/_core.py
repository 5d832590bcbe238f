"""The shared toolkit behind every interactive demo: draggable points on one figure.

One :class:`PointEditor` owns a small matplotlib figure, a row of ipywidgets
controls, a caption, a message line and a hidden geometry widget. Subclasses (one
per topic) only say which artists exist, how to compute their data from the points
and the controls (:meth:`PointEditor._compute`, pure numerics through the package
API), and how to put the result on the artists (:meth:`PointEditor._apply`).

Why it feels instant
    * The figure is built once; every change only calls ``set_data`` on a few
      artists. The artists that change are *animated* (left out of the normal
      draw), so after the first full draw a change restores the cached background
      and draws just those artists (blitting, ~1-3 ms instead of ~30 ms).
    * The interactive canvas (:mod:`._figure`) sends every drawn or blitted frame
      to the browser at once, as raw pixels: no PNG is encoded in the kernel or
      decoded in the browser, and there is no draw_idle round trip.
    * A full draw happens only when something in the background changes (axes
      limits, legend); limits stay fixed while dragging, so the browser's
      pixel -> data mapping stays valid. When only the view of the main axes
      changes, that axes alone is drawn again over a cached image of the rest.
    * Mouse moves are coalesced in the browser: it sends the next move only when
      the kernel has answered the previous one (keeping just the latest position
      meanwhile), so moves never queue up behind a slow frame.

Interactive or static
    ``interactive=None`` (default) uses the toolkit's own canvas widget
    (:class:`._figure.FrameCanvas`, an anywidget) when anywidget imports (without
    ``matplotlib.use``: the notebook may stay ``%matplotlib inline``); displayed
    without a front end (nbconvert, nbclient) it stores the figure as a PNG, so
    static renders still show it. ``interactive=False`` (or no anywidget) uses a
    plain Agg canvas and shows a PNG through a display handle that is re-rendered
    after every change; the controls still work, dragging needs the widget.

The previous curve (local versus global control)
    Every demo has a checkbox ``previous`` (``.ls-toggle-previous``, off by
    default, ``show_previous=True`` turns it on). When on, the curve is also drawn
    for the points as they were *before the last edit* (style role ``previous``):
    a mouse drag counts as one edit from press to release, and so do
    :meth:`PointEditor.drag`, :meth:`~PointEditor.set_points`, adding, removing and
    resetting points. It is computed with the current controls, so the gap
    between the two curves is exactly what the edit changed: a few segments of a
    Catmull-Rom curve, all of a natural spline. It is recomputed only when the
    previous points or a control change, not on every mouse move.

Style
    Colours, markers and line styles come from :mod:`lecture_splines.style` (the
    roles ``data``, ``curve``, ``previous``, ...), the same as the notebooks'
    static figures; the figure is :data:`FIGSIZE` at :data:`DPI` with text of at
    least 12 pt and one legend above the axes, never on the data.

DOM contract (tested in a real browser by tests/browser/)
    caption ``.ls-caption`` (text names every control's value, set after the
    figure is updated), message ``.ls-message``, sliders ``.ls-slider-<name>``,
    dropdowns ``.ls-dropdown-<name>``, checkboxes ``.ls-toggle-<name>``, buttons
    ``.ls-button-add|remove|reset``, and a hidden HTML ``.ls-geometry`` holding
    JSON ``{"canvas": [w, h], "points_px": [[x, y], ...]}`` in CSS pixels of the
    canvas (origin top-left). The figure layout is fixed (no layout engine, fixed
    margins), so the pixel mapping changes only when the axes limits do.
"""
from __future__ import annotations

import html
import json

import ipywidgets as w
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine
from matplotlib.lines import Line2D

from .. import style
from .._validate import as_points, as_real_array
from ._figure import FrameCanvas, interactive_available, png_bytes
from ..i18n import gettext as _
from ..i18n import ngettext

__all__ = ["PointEditor", "FIGSIZE", "DPI", "interactive_available"]

FIGSIZE = (8.0, 5.2)  # inches; 800 x 520 CSS pixels at DPI (fits a 1280 x 720 slide)
DPI = 100
PICK_RADIUS = 12  # CSS pixels around a point that grab it
#: Fixed margins (figure fractions): room for two legend rows of 12 pt text on top.
MARGINS = dict(left=0.095, right=0.97, bottom=0.085, top=0.84)
LEGEND_COLUMNS = 4


def _html_text(text: str) -> str:
    return html.escape(text, quote=False)


#: backgrounds of views seen before that _redraw_axes keeps (each a copy of the canvas:
#: 1.7 MB at 800x520 px, 3.7 MB at 150 % zoom)
VIEW_CACHE = 8


class PointEditor:
    """Base class: a figure with draggable data points, controls and a caption.

    Subclasses define ``_build`` (axes artists and controls), ``_compute`` (numbers
    from the API; raise ValueError for a bad state), ``_apply`` (set artist data)
    and ``_caption_parts``.

    Attributes (the test surface)
    -----------------------------
    controls : dict name -> ipywidget
    caption : ipywidgets.HTML (class ``ls-caption``)
    message : str, "" when the state is valid
    points : ndarray (m, 2), the current data points (a copy)
    fig, ax : the figure and the axes holding the draggable points
    artists : dict name -> artist whose data the tests check
    interactive : bool, True when the canvas is the interactive widget's
    """

    title = "points"
    min_points = 1  # never remove below this; fewer than the math needs shows a message
    height_ratios = None  # e.g. (2.2, 1) for a second axes below
    equal_aspect = True
    view_pad = None  # margin as a fraction of the larger extent (None: the default margins)

    def __init__(self, points, *, interactive=None, show_previous=False, figsize=FIGSIZE, dpi=DPI):
        P = as_points(points, "points", min_count=self.min_points)
        if P.shape[1] != 2:
            raise ValueError(f"points must be 2-D points of shape (m, 2), got shape {P.shape}")
        self._points = P.astype(float).copy()
        self._initial = self._points.copy()
        self._previous_points = self._points.copy()  # the points before the last edit
        self._previous_key = None  # what the previous curve was computed for
        self._previous_ok = False  # the previous points gave a valid curve
        self._show_previous0 = bool(show_previous)
        self.message = ""
        self.controls = {}
        self.artists = {}
        self._dynamic = []  # animated artists, drawn by blitting
        self._curves = {}  # name -> (artist, shown() -> bool); hidden when invalid
        self._background = None
        self._without = {}  # axes ids -> (key, pixels): the figure without those axes (see _redraw_axes)
        self._views = {}  # view key -> background pixels, the last VIEW_CACHE views (see _redraw_axes)
        self._drawing_without = False
        self._drag_index = None
        self._suspend = 0  # >0 while the toolkit itself sets control values
        self._handle = None  # static display handle
        self.state = None
        self.valid = False
        self.interactive = interactive_available() if interactive is None else bool(interactive)
        if self.interactive and not interactive_available():
            raise ValueError("interactive=True needs anywidget, which does not import here")

        with style.context():  # fonts and tick sizes are fixed when the artists are made
            self._make_figure(figsize, dpi)
        self._make_common_widgets()
        for name, widget in self.controls.items():
            if hasattr(widget, "value") and not isinstance(widget, w.Button):
                widget.observe(lambda change, name=name: self._on_control(name), names="value")
        self._set_view()
        self.canvas.mpl_connect("draw_event", self._on_draw)
        self.canvas.mpl_connect("button_press_event", self._on_press)
        self.canvas.mpl_connect("motion_notify_event", self._on_motion)
        self.canvas.mpl_connect("button_release_event", self._on_release)
        self.update(full=True)

    def _make_figure(self, figsize, dpi):
        # A layout engine that does nothing, so the pixel mapping stays fixed. Not
        # layout=None / "none": savefig (a student's own ``ui.fig.savefig``) restores
        # a None engine as the rcParams default, which is constrained layout under
        # lecture_splines.style.
        self.fig = Figure(figsize=figsize, dpi=dpi,
                          layout=PlaceHolderLayoutEngine(adjust_compatible=True, colorbar_gridspec=True))
        if self.interactive:
            self.canvas = FrameCanvas(self.fig)
            # the browser's device pixel ratio changed the dpi: draw everything again
            self.canvas.on_ratio = lambda: self.update(full=True)
        else:
            self.canvas = FigureCanvasAgg(self.fig)
        if self.height_ratios:
            gs = self.fig.add_gridspec(len(self.height_ratios), 1, height_ratios=self.height_ratios, hspace=0.3)
            self.axes = [self.fig.add_subplot(g) for g in gs]
        else:
            self.axes = [self.fig.add_subplot()]
        self.ax = self.axes[0]
        self.fig.subplots_adjust(**MARGINS)
        self._build()
        # The curve as it was before the last edit: under the curve, above the rest.
        # TRANSLATORS: checkbox of every demo: also draw the curve as it was before the last edit
        self._toggle("previous", self._show_previous0, _("previous curve"))
        # TRANSLATORS: legend entry of that earlier curve (the points before the last drag or edit)
        previous_label = _("before the last edit")
        self._line(self.ax, "previous", self._previous_shown, **style.kw("previous", label=previous_label))
        self._points_line = self._line(self.ax, "points", None, **style.kw("data", label=_("data points")))

    # ------------------------------------------------------------- subclass API
    def _build(self):
        raise NotImplementedError

    def _compute(self):
        raise NotImplementedError

    def _apply(self, state):
        raise NotImplementedError

    def _caption_parts(self):
        return []

    def _previous_data(self, state):
        """(x, y) of the curve to draw as "previous" from a state of :meth:`_compute`."""
        return state.xy[:, 0], state.xy[:, 1]

    def _constrain(self, i, xy):
        """The point a drag of point i to xy actually moves it to."""
        return np.asarray(xy, dtype=float)

    def _insert_position(self):
        """(index, point) for :meth:`add_point`: midpoint of the longest chord."""
        P = self._points
        if len(P) == 0:
            return 0, np.array([0.0, 0.0])
        if len(P) == 1:
            return 1, P[0] + np.array([1.0, 0.0])
        chords = np.hypot(*np.diff(P, axis=0).T)
        j = int(np.argmax(chords))
        return j + 1, (P[j] + P[j + 1]) / 2

    def _view_content(self):
        """The points the view must show (a hook: a demo may add its control points)."""
        return self._points

    def _view_limits(self):
        """(xlim, ylim) that show all points with a margin (equal scales if asked)."""
        P = self._view_content()
        lo, hi = P.min(axis=0), P.max(axis=0)
        span = hi - lo
        if self.view_pad is not None:
            pad = np.maximum(self.view_pad * (span.max() if self.equal_aspect else span), 0.25)
        else:
            pad = np.maximum(0.2 * span.max(), 0.5) if self.equal_aspect else np.maximum(0.15 * span, 0.25)
        lo, hi = lo - pad, hi + pad
        if self.equal_aspect:
            pos = self.ax.get_position()
            wpx = pos.width * self.fig.get_figwidth()
            hpx = pos.height * self.fig.get_figheight()
            scale = max((hi[0] - lo[0]) / wpx, (hi[1] - lo[1]) / hpx)
            mid = (lo + hi) / 2
            half = np.array([wpx, hpx]) * scale / 2
            lo, hi = mid - half, mid + half
        return (lo[0], hi[0]), (lo[1], hi[1])

    # ----------------------------------------------------------- artist helpers
    def _line(self, ax, name, shown=None, curve=True, **kw):
        """An animated Line2D registered under ``name`` (curve: hidden when invalid)."""
        (line,) = ax.plot([], [], animated=True, **kw)
        self.artists[name] = line
        self._dynamic.append(line)
        if curve and name != "points":
            self._curves[name] = (line, shown or (lambda: True))
        return line

    def _add_dynamic(self, name, artist, shown=None, curve=True):
        artist.set_animated(True)
        self.artists[name] = artist
        self._dynamic.append(artist)
        if curve:
            self._curves[name] = (artist, shown or (lambda: True))
        return artist

    def _previous_shown(self):
        """The previous curve is drawn when asked for, valid, and different (after an edit)."""
        return (self.controls["previous"].value and self._previous_ok
                and not np.array_equal(self._previous_points, self._points))

    def _legend_handles(self):
        # The previous curve's entry stays while the checkbox is on, even before an edit.
        # (a legend copies its handle's visibility: the entry is a stand-in line)
        handles = []
        for name, (artist, shown) in self._curves.items():
            if name == "previous" and self.controls["previous"].value:
                handles.append(Line2D([], [], **style.kw("previous", label=artist.get_label())))
            elif shown() and artist.get_label()[:1] != "_":
                handles.append(artist)
        return handles + [self._points_line]

    def _legend(self):
        """One figure legend above the axes: static background that no curve covers
        (an animated legend would cost ~12 ms of text rendering per blit)."""
        for leg in list(self.fig.legends):
            leg.remove()
        handles = self._legend_handles()
        if not handles:
            return
        left, right = MARGINS["left"], MARGINS["right"]
        renderer = self.canvas.get_renderer()
        for ncols in range(min(len(handles), LEGEND_COLUMNS), 0, -1):  # as many columns as fit
            leg = self.fig.legend(handles=handles, loc="upper center", bbox_to_anchor=((left + right) / 2, 1.0),
                                  ncols=ncols, fontsize=style.RC["legend.fontsize"], frameon=False,
                                  handlelength=1.8, columnspacing=1.0, borderaxespad=0.3)
            if ncols == 1 or leg.get_window_extent(renderer).width <= 0.99 * self.fig.bbox.width:
                return
            leg.remove()

    # ---------------------------------------------------------------- widgets
    def _slider(self, name, cls, value, lo, hi, step, description, fmt=None):
        kw = dict(value=value, min=lo, max=hi, step=step, description=description,
                  continuous_update=True, style={"description_width": "initial"},
                  layout=w.Layout(width="300px"))
        if fmt:
            kw["readout_format"] = fmt
        slider = cls(**kw)
        slider.add_class(f"ls-slider-{name}")
        self.controls[name] = slider
        return slider

    def _dropdown(self, name, options, value, description):
        dd = w.Dropdown(options=options, value=value, description=description,
                        style={"description_width": "initial"}, layout=w.Layout(width="auto"))
        dd.add_class(f"ls-dropdown-{name}")
        self.controls[name] = dd
        return dd

    def _toggle(self, name, value, description):
        cb = w.Checkbox(value=bool(value), description=description, indent=False,
                        layout=w.Layout(width="auto", margin="0 12px 0 0"))
        cb.add_class(f"ls-toggle-{name}")
        self.controls[name] = cb
        return cb

    def _make_common_widgets(self):
        for name, label, action in (
            # TRANSLATORS: button texts (imperative): insert / delete a data point, restore the initial points
            ("add", _("add point"), lambda button: self.add_point()),
            ("remove", _("remove point"), lambda button: self.remove_point()),
            ("reset", _("reset points"), lambda button: self.reset()),
        ):
            b = w.Button(description=label, layout=w.Layout(width="auto"))
            b.add_class(f"ls-button-{name}")
            b.on_click(action)
            self.controls[name] = b
        self.caption = w.HTML(value="")
        self.caption.add_class("ls-caption")
        self._message_widget = w.HTML(value="")
        self._message_widget.add_class("ls-message")
        self.geometry = w.HTML(value="{}", layout=w.Layout(display="none"))
        self.geometry.add_class("ls-geometry")
        wrap = w.Layout(flex_flow="row wrap", align_items="center")
        sliders = [c for c in self.controls.values() if isinstance(c, (w.FloatSlider, w.IntSlider))]
        buttons = [c for c in self.controls.values() if isinstance(c, w.Button)]
        others = [c for c in self.controls.values() if c not in sliders and c not in buttons]
        rows = [w.Box(sliders, layout=wrap), w.Box(others, layout=wrap), w.Box(buttons, layout=wrap)]
        self._top = w.VBox([r for r in rows if r.children])
        self._bottom = w.VBox([self.caption, self._message_widget, self.geometry])

    # ------------------------------------------------------------ public API
    @property
    def points(self) -> np.ndarray:
        return self._points.copy()

    def set_points(self, points):
        """Replace the data points (the view rescales only if one leaves it)."""
        P = as_points(points, "points", min_count=self.min_points)
        if P.shape[1] != 2:
            raise ValueError(f"points must be 2-D points of shape (m, 2), got shape {P.shape}")
        self._begin_edit()
        self._points = P.astype(float).copy()
        self._points_changed()
        self.update()

    def drag(self, i, xy):
        """Move point ``i`` to ``xy`` (data coordinates): one whole mouse drag (one edit)."""
        before = self._points.copy()
        self._move(i, xy)  # raises for a bad i or xy before anything changed
        self._previous_points = before
        self.update()

    def add_point(self):
        """Insert a point at the midpoint of the longest chord (or per topic rule)."""
        j, p = self._insert_position()
        self._begin_edit()
        self._points = np.insert(self._points, j, p, axis=0)
        self._points_changed()
        self.update()

    def remove_point(self, i=None):
        """Remove point ``i`` (default: the last); at least ``min_points`` stay."""
        m = len(self._points)
        if m <= self.min_points:
            return
        i = m - 1 if i is None else self._index(i)
        self._begin_edit()
        self._points = np.delete(self._points, i, axis=0)
        self._points_changed()
        self.update()

    def reset(self):
        """Back to the initial points and the initial view."""
        self._begin_edit()
        self._points = self._initial.copy()
        self._points_changed()
        self._set_view()
        self.update(full=True)

    def update(self, full=False, rescale=True, legend=False, readouts=True):
        """Recompute from the points and controls, redraw, then refresh the caption.

        ``full`` forces a full draw (else only the animated artists are redrawn),
        ``rescale`` lets the view grow when a point left it, ``legend`` rebuilds
        the legend (after the artists' visibility is set, which it copies).
        ``readouts=False`` (mouse moves while dragging) leaves the caption and the
        geometry as they are until the release: each of their changes costs the
        browser a layout of the whole notebook page (milliseconds per move). The
        message line is always set (it is sent only when its text changes).
        """
        self._points_line.set_data(self._points[:, 0], self._points[:, 1])
        view = False  # the view of self.ax changed (its axes must be drawn again)
        if self._background is None:
            self._set_view()
            full = legend = True
        elif rescale and self._out_of_view():
            view = self._set_view()  # before computing: some topics use the view
        try:
            with np.errstate(all="ignore"):
                state = self._compute()
                self._check_finite(state)
        except ValueError as exc:
            self._invalid(str(exc))
        except Exception as exc:  # a bug in the numerics must not kill the demo
            # TRANSLATORS: the demo's message line; {name} is a Python exception class, {error} its message
            self._invalid(_("unexpected error ({name}): {error}").format(name=type(exc).__name__, error=exc))
        else:
            self.state, self.valid, self.message = state, True, ""
            self._apply(state)
            self._update_previous()
            for artist, shown in self._curves.values():
                artist.set_visible(bool(shown()))
        if legend:
            self._legend()
        after = self._after_apply()
        changed = [self.ax] if view else []  # axes whose own view changed
        if isinstance(after, (list, tuple)):
            changed += [a for a in after if a not in changed]
            after = False
        full = bool(after) or full or legend
        if changed and not full:
            self._redraw_axes(changed)
        else:
            self._redraw(full)
        if readouts:
            self._update_geometry()
        self._message_widget.value = (
            "" if not self.message
            else f'<span style="color:#b00020">&#9888; {_html_text(self.message)}</span>'
        )
        # Last: a browser test waits for the caption, which must mean "figure ready".
        if readouts:
            self.caption.value = _html_text(self.caption_text())

    def caption_text(self) -> str:
        parts = list(self._caption_parts())
        # TRANSLATORS: caption of every demo: the checkbox "previous curve" is on / off
        parts.append(_("previous on") if self.controls["previous"].value else _("previous off"))
        m = len(self._points)
        parts.append(ngettext("{m} point", "{m} points", m).format(m=m))
        if self.message:
            # TRANSLATORS: caption of every demo when the points give no valid curve (the reason is shown below it)
            parts.append(_("invalid"))
        return " · ".join(parts)

    # ---------------------------------------------------------------- internals
    def _index(self, i):
        m = len(self._points)
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not -m <= i < m:
            raise ValueError(f"i must be a point index in [0, {m - 1}], got {i!r}")
        return int(i) % m

    def _move(self, i, xy):
        i = self._index(i)
        xy = as_real_array(xy, "xy")
        if xy.shape != (2,):
            raise ValueError(f"xy must be one point (x, y) of shape (2,), got shape {xy.shape}")
        if not np.isfinite(xy).all():
            raise ValueError(f"xy must be finite, got {xy.tolist()}")
        self._points[i] = self._constrain(i, xy)

    def _points_changed(self):
        """Hook: the number or order of points changed (e.g. sync a slider)."""

    def _begin_edit(self):
        """The points are about to change: what they are now is "before the last edit"."""
        self._previous_points = self._points.copy()

    def _previous_inputs(self):
        """Everything the previous curve depends on (recomputed only when it changes)."""
        controls = tuple((name, c.value) for name, c in self.controls.items()
                         if name != "previous" and not isinstance(c, w.Button))
        P = self._previous_points
        return (P.tobytes(), P.shape, controls, self.ax.get_xlim(), self.ax.get_ylim())

    def _update_previous(self):
        """Set the previous curve's data: :meth:`_compute` for the points before the last edit."""
        if not self.controls["previous"].value:
            return
        key = self._previous_inputs()
        if key == self._previous_key:
            return
        current = self._points
        self._points = self._previous_points
        try:
            with np.errstate(all="ignore"):
                state = self._compute()
                self._check_finite(state)
            x, y = self._previous_data(state)
            self._previous_ok = True
        except Exception:  # noqa: BLE001 - the previous points may be invalid (too few)
            x = y = np.empty(0)
            self._previous_ok = False
        finally:
            self._points = current
        self.artists["previous"].set_data(x, y)
        self._previous_key = key

    def _after_apply(self):
        """Hook after the artists are set: True asks for a full draw (background changed),
        a list of axes asks to draw just those again (their limits changed), False nothing."""
        return False

    def _check_finite(self, state):
        # NaN is the segment separator in line data; only inf means a blow-up.
        for value in getattr(state, "__dict__", {}).values():
            if isinstance(value, np.ndarray) and value.dtype.kind == "f" and np.isinf(value).any():
                raise ValueError("the computation gave infinite values for these points")

    def _invalid(self, text):
        self.state, self.valid, self.message = None, False, text
        for artist, _shown in self._curves.values():
            artist.set_visible(False)

    def _set_view(self) -> bool:
        """Set the view for the current points; True if the limits changed."""
        xlim, ylim = self._view_limits()
        old = np.array([self.ax.get_xlim(), self.ax.get_ylim()])
        new = np.array([xlim, ylim], dtype=float)
        if np.allclose(old, new, rtol=1e-12, atol=0):
            return False
        self.ax.set_xlim(*xlim)
        self.ax.set_ylim(*ylim)
        return True

    def _out_of_view(self):
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        x, y = self._points[:, 0], self._points[:, 1]
        return bool(((x < x0) | (x > x1) | (y < y0) | (y > y1)).any())

    # ---------------------------------------------------------------- drawing
    def _on_draw(self, event):
        if self.canvas.is_saving() or self._drawing_without:  # savefig draws animated artists itself
            return
        self._without = {}  # a full draw: whatever else changed, those images are stale
        self._background = self.canvas.copy_from_bbox(self.fig.bbox)
        # ... and this one is the view that _redraw_axes would make of any axes
        self._views = {(self._static_key([a]), self._view_key([a])): self._background for a in self.fig.axes}
        for artist in self._dynamic:
            self.fig.draw_artist(artist)

    def _static_key(self, changed):
        """Everything of the static image outside the axes ``changed`` that an update can
        change: the other axes' limits, positions and visibility, the positions of
        ``changed``, the legends. (Anything else that changes it asks for a full draw,
        which drops the cached images.)"""
        others = tuple((a.get_xlim(), a.get_ylim(), a.get_position().bounds, a.get_visible())
                       for a in self.fig.axes if a not in changed)
        return others, tuple(a.get_position().bounds for a in changed), tuple(map(id, self.fig.legends))

    def _redraw_axes(self, changed):
        """Only the limits of the axes ``changed`` changed (a refitted view, a rescaled
        lower panel): draw those axes again on a cached image of the rest of the figure,
        instead of the whole figure (the other panels and the legend are most of a full
        draw's text rendering). The result is the full draw's, pixel for pixel (tested):
        the axes overlap nothing else, so the order in which the parts are drawn does
        not matter.

        The last ``VIEW_CACHE`` backgrounds made this way are kept by what they show
        (:meth:`_view_key`): going back to a view seen before (a slider moved back, a
        point dragged out and back) restores its background instead of drawing the axes
        again - their tick labels are most of that draw (03's degree: an update of
        ~45 ms becomes ~9 ms).
        """
        key = self._static_key(changed)
        view = (key, self._view_key(changed))
        seen = self._views.pop(view, None)
        if seen is not None and self._background is not None:
            self._views[view] = self._background = seen  # (now the most recent)
            self._redraw(False)
            return
        ids = tuple(sorted(id(a) for a in changed))
        cached = self._without.get(ids)
        if self._background is None or cached is None or cached[0] != key:
            # the rest of the figure on its own, once (then each such change reuses it)
            renderer = self.canvas.get_renderer()
            visible = [a.get_visible() for a in changed]
            self._drawing_without = True
            try:
                for a in changed:
                    a.set_visible(False)
                renderer.clear()
                self.fig.draw(renderer)
            finally:
                for a, v in zip(changed, visible):
                    a.set_visible(v)
                self._drawing_without = False
            cached = self._without[ids] = (key, self.canvas.copy_from_bbox(self.fig.bbox))
        self.canvas.restore_region(cached[1])
        for a in changed:
            if a.get_visible():
                self.fig.draw_artist(a)  # (its animated artists are left out, as in a full draw)
        self._background = self.canvas.copy_from_bbox(self.fig.bbox)
        self._views[view] = self._background
        while len(self._views) > VIEW_CACHE:
            del self._views[next(iter(self._views))]  # the least recently used
        self._redraw(False)

    @staticmethod
    def _view_key(changed):
        """What the static image of the axes ``changed`` shows, besides the rest of the
        figure (:meth:`_static_key`): limits, visibility, scales, the labels and the
        texts, and each static artist's visibility and data. Two equal keys are the same
        pixels (tested against full draws)."""
        def static(artist):
            data = (getattr(artist, "get_xydata", None) or getattr(artist, "get_offsets", None)
                    or getattr(artist, "get_verts", None))
            text = getattr(artist, "get_text", None)
            return (id(artist), artist.get_visible(),
                    None if data is None else np.asarray(data(), dtype=float).tobytes(),
                    None if text is None else text())

        return tuple(
            (a.get_xlim(), a.get_ylim(), a.get_visible(), a.get_xscale(), a.get_yscale(),
             a.get_title(), a.get_xlabel(), a.get_ylabel(),
             tuple(static(c) for c in (*a.lines, *a.texts, *a.patches, *a.collections) if not c.get_animated()))
            for a in changed)

    def _redraw(self, full=False):
        if full or self._background is None:
            self.canvas.draw()  # the draw_event handler adds the animated artists
        else:
            self.canvas.restore_region(self._background)
            for artist in self._dynamic:
                self.fig.draw_artist(artist)
            self.canvas.blit(self.fig.bbox)  # the interactive canvas sends the frame now
        if not self.interactive and self._handle is not None:
            from IPython.display import Image

            self._handle.update(Image(data=self.png(), format="png"))

    def png(self) -> bytes:
        """The canvas as it is now, as PNG bytes (what the static display shows)."""
        return png_bytes(self.canvas)

    def _device_ratio(self):
        return float(getattr(self.canvas, "device_pixel_ratio", 1.0) or 1.0)

    def points_px(self) -> np.ndarray:
        """Each point in CSS pixels of the displayed canvas, origin top-left."""
        r = self._device_ratio()
        disp = self.ax.transData.transform(self._points) / r
        height = self.fig.bbox.height / r
        return np.column_stack([disp[:, 0], height - disp[:, 1]])

    def _update_geometry(self):
        r = self._device_ratio()
        size = [round(self.fig.bbox.width / r), round(self.fig.bbox.height / r)]
        px = np.round(self.points_px(), 2).tolist()
        self.geometry.value = json.dumps({"canvas": size, "points_px": px})

    # ------------------------------------------------------------------ mouse
    def _event_xy(self, event):
        # From pixels, not event.xdata: a release outside the axes has no xdata.
        return self.ax.transData.inverted().transform((event.x, event.y))

    def _nearest(self, event):
        if not len(self._points):
            return None
        disp = self.ax.transData.transform(self._points)
        dist = np.hypot(disp[:, 0] - event.x, disp[:, 1] - event.y)
        i = int(np.argmin(dist))
        return i if dist[i] <= PICK_RADIUS * self._device_ratio() else None

    def _on_press(self, event):
        if event.inaxes is not self.ax:
            return
        i = self._nearest(event)
        button = int(event.button) if event.button is not None else 0
        if button == 3 and i is not None:  # right click removes a point
            self.remove_point(i)
        elif button == 1 and i is not None:
            self._begin_edit()  # a whole drag, press to release, is one edit
            self._drag_index = i
        elif button == 1 and event.dblclick:  # double click on empty space adds one
            self._add_at(self._event_xy(event))

    def _on_motion(self, event):
        # Moves with nothing grabbed (a late one after the release) are ignored. The
        # browser sends the next move only after this one's frame (see _figure.py),
        # so every move is drawn at once and none waits behind another.
        if self._drag_index is None or event.x is None:
            return
        self._move(self._drag_index, self._event_xy(event))
        # limits stay fixed while dragging; the caption and geometry follow at the release
        self.update(rescale=False, readouts=False)

    def _on_release(self, event):
        if self._drag_index is None:
            return
        i, self._drag_index = self._drag_index, None
        if event.x is not None:
            self._move(i, self._event_xy(event))
        self.update()

    def _add_at(self, xy):
        """Insert a point at xy where it lengthens the polyline least."""
        P = self._points
        xy = np.asarray(xy, dtype=float)
        if len(P) < 2:
            j = len(P)
        else:
            ends = [np.hypot(*(xy - P[0])), np.hypot(*(xy - P[-1]))]
            chords = np.hypot(*np.diff(P, axis=0).T)
            via = np.hypot(*(P[:-1] - xy).T) + np.hypot(*(P[1:] - xy).T) - chords
            options = np.concatenate([[ends[0]], via, [ends[1]]])
            j = int(np.argmin(options))
        self._begin_edit()
        self._points = np.insert(P, j, self._constrain(j, xy), axis=0)
        self._points_changed()
        self.update()

    # -------------------------------------------------------------- controls
    def _on_control(self, name):
        if self._suspend:
            return
        self._control_changed(name)

    def _control_changed(self, name):
        toggle = isinstance(self.controls[name], w.Checkbox)
        self.update(full=toggle, legend=toggle)

    def _set_control(self, name, value):
        self._suspend += 1
        try:
            self.controls[name].value = value
        finally:
            self._suspend -= 1

    # --------------------------------------------------------------- display
    def _ipython_display_(self):
        from IPython.display import Image, display

        display(self._top)
        if self.interactive:
            # Displayed on its own, not inside a Box: its bundle's PNG is the static
            # figure of renders without a front end.
            display(self.canvas.view)
        else:
            self._handle = display(Image(data=self.png(), format="png"), display_id=True)
        display(self._bottom)

    def __repr__(self):
        return f"<{type(self).__name__}: {self.caption_text()}>"
