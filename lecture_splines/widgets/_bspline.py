"""Global B-spline interpolation demo: degree, parameterization, polygon, knots, basis."""
from __future__ import annotations

from types import SimpleNamespace

import ipywidgets as w
import numpy as np
from matplotlib.collections import LineCollection

from .. import bspline as _bs
from .. import style
from ..i18n import NP_, N_, ngettext, pgettext
from ..i18n import gettext as _
from .._validate import check_choice, check_int
from ._catmull_rom import LECTURE_POINTS
from ._core import PointEditor

DEGREES = (1, 5)
SAMPLES = 301
#: margin around the data and control points, as a fraction of their larger extent
VIEW_PAD = 0.06
#: the view is fitted again when the data and control points fill less of it than this
REFIT_BELOW = 0.7
BASIS_COLORS = style.BASIS_COLORS
#: how a parameterization (its name in the code, the dropdown's value) is shown
PARAMETERIZATION_LABELS = {
    # TRANSLATORS: a kind of parameterization (implied noun "parameterization"): equally spaced
    "uniform": NP_("parameterization", "uniform"),
    # TRANSLATORS: a kind of parameterization (implied noun "parameterization"): chord length
    "chord": NP_("parameterization", "chord"),
    # TRANSLATORS: a kind of parameterization (implied noun "parameterization")
    "centripetal": NP_("parameterization", "centripetal"),
}
#: the caption's words for the three checkboxes, off and on
SHOWN = {
    # TRANSLATORS: caption: the control polygon is hidden / shown
    "polygon": (N_("polygon off"), N_("polygon on")),
    # TRANSLATORS: caption: the curve's points at the knots are hidden / shown
    "knots": (N_("knots off"), N_("knots on")),
    # TRANSLATORS: caption: the basis functions (lower panel) are hidden / shown
    "basis": (N_("basis off"), N_("basis on")),
}


class BSplineInterpolationUI(PointEditor):
    """See :func:`bspline_interpolation_ui`."""

    title = N_("B-spline interpolation")
    height_ratios = (2.3, 1)
    view_pad = VIEW_PAD
    # x and y scaled apart, so that the data and the control points fill the panel
    # (with equal scales a degree-5 polygon, as tall as wide, left two thirds empty)
    equal_aspect = False

    def __init__(self, points=None, *, degree=3, parameterization="chord", show_polygon=True,
                 show_knots=True, show_basis=True, **kw):
        self._degree0 = check_int(degree, "degree", minimum=1)
        self._param0 = check_choice(parameterization, "parameterization", _bs.PARAMETERIZATIONS)
        self._shows0 = (bool(show_polygon), bool(show_knots), bool(show_basis))
        self._wanted_degree = self._degree0  # the degree asked for; fewer points may lower it
        # the note beside the degree slider when the points allow only low degrees
        self.degree_note = w.HTML(value="")
        self.degree_note.add_class("ls-note-degree")
        super().__init__(LECTURE_POINTS if points is None else points, **kw)
        self._top.children[0].children += (self.degree_note,)  # beside the degree slider
        self._sync_degree()
        self.update(full=self._set_view())

    def _build(self):
        c = self.controls
        self._slider("degree", w.IntSlider, self._degree0, DEGREES[0], max(DEGREES[1], self._degree0), 1,
                     _("degree p"))
        options = [(pgettext("parameterization", PARAMETERIZATION_LABELS[m]), m) for m in _bs.PARAMETERIZATIONS]
        # TRANSLATORS: label of the dropdown choosing the parameterization of the data points
        self._dropdown("parameterization", options, self._param0, _("parameters"))
        for name, value, label in zip(("polygon", "knots", "basis"), self._shows0,
                                      (_("control polygon"), _("knots on the curve"), _("basis functions"))):
            self._toggle(name, value, label)
        self._line(self.ax, "curve", **style.kw("curve", label="C(u)"))
        self._line(self.ax, "polygon", lambda: c["polygon"].value, **style.kw("polygon", label=_("control polygon")))
        # TRANSLATORS: legend entry: the points of the curve C at the knots
        self._line(self.ax, "knots", lambda: c["knots"].value, **style.kw("knots", label=_("C(knots)")))
        bax = self.axes[1]
        bax.set_xlim(0, 1)
        bax.set_ylim(-0.05, 1.1)
        bax.set_xlabel("u", labelpad=0)
        bax.set_ylabel("$N_{i,p}(u)$")
        self._add_dynamic("basis", bax.add_collection(LineCollection([], lw=1.6)),
                          lambda: c["basis"].value)
        self._line(bax, "knot_ticks", lambda: c["basis"].value,
                   **style.kw("knots", ls="-", marker="none", lw=1.4, label="_knots"))
        self._line(bax, "param_ticks", lambda: c["basis"].value,
                   **style.kw("params", ms=10, label="_params"))

    # ------------------------------------------------------------ degree
    def max_degree(self) -> int:
        """The highest degree the points support: degree p needs at least p + 1 points."""
        return len(self._points) - 1

    def _sync_degree(self):
        """Slider range 1..min(5, m - 1): degrees the points cannot support are not
        offered, the note says why; the degree asked for comes back with more points."""
        slider, top = self.controls["degree"], max(DEGREES[1], self._degree0)
        m, p_max = len(self._points), min(self.max_degree(), top)
        self._suspend += 1
        try:
            slider.max = max(p_max, DEGREES[0])
            slider.value = max(min(self._wanted_degree, p_max), DEGREES[0])
            slider.disabled = p_max <= DEGREES[0]
        finally:
            self._suspend -= 1
        if p_max >= top:
            self.degree_note.value = ""
        else:
            # TRANSLATORS: beside the degree slider; {m} is the number of data points
            text = _("degree p needs at least p + 1 points ({m} here): degrees above {p} are off").format(
                m=m, p=max(p_max, 0))
            self.degree_note.value = f'<span class="ls-note">{text}</span>'

    def _points_changed(self):
        self._sync_degree()

    def _control_changed(self, name):
        if name == "degree":
            self._wanted_degree = self.controls["degree"].value
        super()._control_changed(name)

    # -------------------------------------------------------------- view
    def _view_content(self):
        """The data points and the control points of their curve: what the view shows."""
        c = self.controls
        try:
            with np.errstate(all="ignore"):
                curve = _bs.interpolate_bspline(self._points, degree=c["degree"].value,
                                                parameterization=c["parameterization"].value)
            P = curve.control_points
        except Exception:  # noqa: BLE001 - an invalid state shows the data points only
            return self._points
        return np.vstack([self._points, P[np.isfinite(P).all(axis=1)]])

    def _out_of_view(self):
        """After every edit (not while a point is dragged) the view is fitted again
        when a data or control point left it or they fill less than ``REFIT_BELOW`` of
        it either way: none clipped, no empty part of the figure; a small change keeps
        the view (and redraws in a few ms, without a full draw)."""
        content = self._view_content()
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        lo, hi = np.array([x0, y0]), np.array([x1, y1])
        if (content < lo).any() or (content > hi).any():
            return True
        used = (content.max(axis=0) - content.min(axis=0)) / (hi - lo)
        return bool((used < REFIT_BELOW).any())

    def _compute(self):
        c = self.controls
        curve = _bs.interpolate_bspline(self._points, degree=c["degree"].value,
                                        parameterization=c["parameterization"].value)
        u = np.linspace(0.0, 1.0, SAMPLES)
        xy = curve(u)
        U = curve.knots
        knot_xy = curve(np.unique(U))
        N = _bs.collocation_matrix(u, U, curve.degree, format="dense")  # (samples, n + 1)
        ticks = np.full((np.unique(U).size, 3, 2), np.nan)
        ticks[:, 0, 0] = ticks[:, 1, 0] = np.unique(U)
        ticks[:, 0, 1], ticks[:, 1, 1] = -0.05, 0.08
        return SimpleNamespace(curve=curve, u=u, xy=xy, knot_xy=knot_xy, basis=N,
                               ticks=ticks.reshape(-1, 2))

    def _apply(self, s):
        a = self.artists
        a["curve"].set_data(s.xy[:, 0], s.xy[:, 1])
        P = s.curve.control_points
        a["polygon"].set_data(P[:, 0], P[:, 1])
        a["knots"].set_data(s.knot_xy[:, 0], s.knot_xy[:, 1])
        a["basis"].set_segments([np.column_stack([s.u, col]) for col in s.basis.T])
        a["basis"].set_color([BASIS_COLORS[i % len(BASIS_COLORS)] for i in range(s.basis.shape[1])])
        a["knot_ticks"].set_data(s.ticks[:, 0], s.ticks[:, 1])
        a["param_ticks"].set_data(s.curve.params, np.zeros_like(s.curve.params))

    def _caption_parts(self):
        c = self.controls
        parts = [_("degree p = {p}").format(p=c["degree"].value),
                 _("parameterization = {name}").format(
                     name=pgettext("parameterization", PARAMETERIZATION_LABELS[c["parameterization"].value]))]
        if self.valid:
            n = self.state.curve.knots.size
            parts.append(ngettext("{n} knot", "{n} knots", n).format(n=n))
        parts += [_(SHOWN[name][bool(c[name].value)]) for name in ("polygon", "knots", "basis")]
        return parts


def bspline_interpolation_ui(*, points=None, degree=3, parameterization="chord", show_polygon=True,
                             show_knots=True, show_basis=True, show_previous=False, interactive=None,
                             figsize=None, dpi=None):
    """Interactive global B-spline interpolation (The NURBS Book A9.1).

    Drag the data points Q_k; choose the degree p = 1..5 and the parameterization
    (uniform / chord / centripetal); show the control polygon P_i, the curve at
    the knots, and under it the basis functions N_{i,p}(u) with the knots
    (ticks) and the data parameters u_k (bars); ``show_previous`` also draws the
    curve before the last edit (global interpolation: it changes everywhere).

    Examples
    --------
    >>> ui = bspline_interpolation_ui(interactive=False)
    >>> ui.caption_text()
    'degree p = 3 · parameterization = chord · 11 knots · polygon on · knots on · basis on · previous off · 7 points'
    """
    kw = {k: v for k, v in dict(figsize=figsize, dpi=dpi).items() if v is not None}
    return BSplineInterpolationUI(points, degree=degree, parameterization=parameterization,
                                  show_polygon=show_polygon, show_knots=show_knots,
                                  show_basis=show_basis, show_previous=show_previous,
                                  interactive=interactive, **kw)
