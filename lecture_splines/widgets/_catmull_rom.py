"""Catmull-Rom demo: drag the points, move tau, pick the end rule (issue 7)."""
from __future__ import annotations

from types import SimpleNamespace

import ipywidgets as w
import numpy as np

from .. import catmull_rom as _cr
from .. import style
from ..i18n import NP_, N_, pgettext
from ..i18n import gettext as _
from .._validate import check_choice, check_real
from ._core import PointEditor

#: The seven points of the lecture's demonstration (shared by the curve demos).
LECTURE_POINTS = np.array([(0, 0), (1, 2), (3, 3), (4, 1), (5, 0.5), (7, 2), (10, 3)], dtype=float)
TAU_RANGE = (-0.5, 1.5)
SAMPLES_PER_SEGMENT = 40
#: The end rules as a student reads them (the code keeps the values of ``catmull_rom.ENDS``).
# TRANSLATORS: the end rules of a Catmull-Rom curve, dropdown "ends" and caption: the lecture's
# auxiliary points p₋₁ = p₀, a closed curve, points reflected at the ends
ENDS_LABELS = {"lecture": NP_("ends", "lecture"), "closed": NP_("ends", "closed"),
               "reflected": NP_("ends", "reflected")}


class CatmullRomUI(PointEditor):
    """See :func:`catmull_rom_ui`."""

    title = N_("Catmull-Rom curve")

    def __init__(self, points=None, *, tau=0.5, ends="lecture", show_tangents=False, **kw):
        self._tau0 = check_real(tau, "tau")
        self._ends0 = check_choice(ends, "ends", _cr.ENDS)
        self._tangents0 = bool(show_tangents)
        super().__init__(LECTURE_POINTS if points is None else points, **kw)

    def _build(self):
        lo, hi = min(TAU_RANGE[0], self._tau0), max(TAU_RANGE[1], self._tau0)
        self._slider("tau", w.FloatSlider, self._tau0, lo, hi, 0.05, _("tension τ"), ".2f")
        # TRANSLATORS: label of the dropdown choosing the end rule (lecture, closed, reflected)
        labels = [(pgettext("ends", ENDS_LABELS[e]), e) for e in _cr.ENDS]
        self._dropdown("ends", labels, self._ends0, _("ends"))
        self._toggle("tangents", self._tangents0, _("tangent vectors"))
        self._line(self.ax, "curve", **style.kw("curve", label=_("Catmull-Rom curve")))
        self._line(self.ax, "tangents", lambda: self.controls["tangents"].value,
                   **style.kw("tangent", label=_("tangents τ(pᵢ₊₁ − pᵢ₋₁)")))

    def _compute(self):
        cr = _cr.CatmullRom(self._points, tau=self.controls["tau"].value, ends=self.controls["ends"].value)
        t = np.linspace(0.0, cr.n_segments, SAMPLES_PER_SEGMENT * cr.n_segments + 1)
        xy = cr(t)
        P, T = cr.points, cr.tangents
        # One line for all tangent vectors: p_i -> p_i + T_i, NaN-separated.
        seg = np.full((len(P), 3, 2), np.nan)
        seg[:, 0], seg[:, 1] = P, P + T
        return SimpleNamespace(curve=cr, t=t, xy=xy, tangent_xy=seg.reshape(-1, 2))

    def _apply(self, s):
        self.artists["curve"].set_data(s.xy[:, 0], s.xy[:, 1])
        self.artists["tangents"].set_data(s.tangent_xy[:, 0], s.tangent_xy[:, 1])

    def _caption_parts(self):
        c = self.controls
        # TRANSLATORS: caption parts; {ends} is the end rule's label (lecture, closed, reflected)
        ends = pgettext("ends", ENDS_LABELS[c["ends"].value])
        return [f"τ = {c['tau'].value:.2f}", _("ends = {ends}").format(ends=ends),
                _("tangents on") if c["tangents"].value else _("tangents off")]


def catmull_rom_ui(*, points=None, tau=0.5, ends="lecture", show_tangents=False, show_previous=False,
                   interactive=None, figsize=None, dpi=None):
    """Interactive Catmull-Rom curve (lecture: "Krzywe sklejane Catmulla-Roma").

    Drag the data points, add/remove points, move the tension τ from −0.5
    to 1.5 (0: the curve stops at every point; above 1: overshoot and loops) and
    pick the end rule (``lecture``, ``closed``, ``reflected``).

    Parameters
    ----------
    points : array_like (m, 2), optional
        Default: the lecture's seven points.
    tau : float
    ends : {"lecture", "closed", "reflected"}
    show_tangents : bool
        Draw the tangent vectors τ(p_{i+1} − p_{i−1}) at the points.
    show_previous : bool
        Also draw the curve as it was before the last edit (drag, add, remove):
        moving one point changes at most four segments (local control).
    interactive : bool or None
        None: the interactive canvas if anywidget imports, else a static PNG.

    Returns
    -------
    CatmullRomUI
        Display it (last expression of a cell). Test surface: ``controls``,
        ``caption``, ``message``, ``points``, ``set_points``, ``drag``,
        ``add_point``, ``remove_point``, ``fig``, ``update``, ``artists``.

    Examples
    --------
    >>> ui = catmull_rom_ui(interactive=False)
    >>> ui.caption_text()
    'τ = 0.50 · ends = lecture · tangents off · previous off · 7 points'
    """
    kw = {k: v for k, v in dict(figsize=figsize, dpi=dpi).items() if v is not None}
    return CatmullRomUI(points, tau=tau, ends=ends, show_tangents=show_tangents,
                        show_previous=show_previous, interactive=interactive, **kw)
