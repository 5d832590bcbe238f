"""Demos for notebook 06 (beyond the lecture): non-uniform Catmull-Rom with a
Kochanek-Bartels curve beside it, and the cubic spline of a function with a choice of
end conditions.

Both extend a topic demo rather than repeat it: :class:`BeyondCurvesUI` is the
Catmull-Rom demo (:mod:`._catmull_rom`) plus α and one (T, C, B) triple;
:class:`EndConditionsUI` is the natural-spline demo (:mod:`._natural`) plus the end
condition ``bc`` of :class:`lecture_splines.cubic_spline.CubicSpline`.
Tests: ``tests/test_widgets.py`` (the same headless sweep as the topic demos).
"""
from __future__ import annotations

from types import SimpleNamespace

import ipywidgets as w
import numpy as np

from .. import style
from ..catmull_rom import CatmullRom
from ..cubic_spline import BC, CubicSpline
from ..i18n import N_
from ..i18n import gettext as _
from ..kochanek_bartels import KochanekBartels
from .._validate import as_real_array, check_choice, check_finite, check_real
from ._catmull_rom import SAMPLES_PER_SEGMENT, CatmullRomUI
from ._natural import DOMAIN, FUNCTIONS, NaturalSplineUI

#: The named knot spacings |p_{j+1} - p_j|^α of the α dropdown.
# TRANSLATORS: the knot spacing (parametrization) of a Catmull-Rom curve, a dropdown option
ALPHAS = ((N_("uniform α = 0"), 0.0), (N_("centripetal α = 0.5"), 0.5), (N_("chordal α = 1"), 1.0))
TCB_RANGE = (-1.0, 1.0)
#: Step of the central difference for the clamped slopes: 1e-6 of the domain width
#: (truncation ~h² f'''/6 and rounding ~eps/h are both ~1e-10 for the demo's f).
SLOPE_STEP = 1e-6 * (DOMAIN[1] - DOMAIN[0])


def clamped_slopes(f, x):
    """(f'(x[0]), f'(x[-1])) by a central difference of ``f`` (a key of FUNCTIONS).

    What :class:`EndConditionsUI` gives ``CubicSpline(..., bc="clamped", slopes=)``:
    the FUNCTIONS table holds f only, not f', so f' is approximated with the step
    :data:`SLOPE_STEP` (error ~1e-10 for sin, Runge, |x| and the step away from 0).

    >>> s0, sn = clamped_slopes("sin", [-1.0, 1.0])
    >>> bool(abs(s0 + np.pi) < 1e-8 and abs(sn + np.pi) < 1e-8)
    True
    """
    fx = FUNCTIONS[check_choice(f, "f", tuple(FUNCTIONS))][1]
    x = as_real_array(x, "x").reshape(-1)
    if x.size == 0:
        raise ValueError("x must hold at least one node, got an empty array")
    ends = x[[0, -1]]
    return (fx(ends + SLOPE_STEP) - fx(ends - SLOPE_STEP)) / (2 * SLOPE_STEP)


# TRANSLATORS: the end conditions of a cubic spline (dropdown options, legends, tables),
# scipy's bc_type names; Polish: warunki brzegowe naturalne / zaciśnięte / not-a-knot / okresowe
BC_LABELS = (N_("natural"), N_("clamped"), N_("not-a-knot"), N_("periodic"))


def _bc_options():
    """The bc dropdown's options: the BC names, labelled in the current language
    (plain names when the labels are the names, as in English)."""
    labels = [_(name) for name in BC_LABELS]
    return list(BC) if labels == list(BC) else list(zip(labels, BC))


def _check_alpha(alpha):
    alpha = check_real(alpha, "alpha")
    if alpha < 0:
        raise ValueError(f"alpha must be >= 0 (0 uniform, 0.5 centripetal, 1 chordal), got {alpha}")
    return alpha


def _check_triple(tcb):
    arr = as_real_array(tcb, "tcb")
    if arr.shape != (3,):
        raise ValueError(f"tcb must be one triple (T, C, B) of shape (3,), got shape {arr.shape}")
    check_finite(arr, "tcb")
    return tuple(float(v) for v in arr)


class BeyondCurvesUI(CatmullRomUI):
    """See :func:`beyond_curves_ui`."""

    title = "Catmull-Rom (α) and Kochanek-Bartels"

    def __init__(self, points=None, *, tau=0.5, ends="lecture", alpha=0.5, tcb=(0, 0, 0),
                 show_tangents=False, **kw):
        self._alpha0 = _check_alpha(alpha)
        self._tcb0 = _check_triple(tcb)
        super().__init__(points, tau=tau, ends=ends, show_tangents=show_tangents, **kw)

    def _build(self):
        super()._build()
        options = [(_(label), value) for label, value in ALPHAS]
        if self._alpha0 not in dict(ALPHAS).values():
            options.append((f"α = {self._alpha0:g}", self._alpha0))
        self._dropdown("alpha", options, self._alpha0, "α")
        for name, value in zip("TCB", self._tcb0):
            lo, hi = min(TCB_RANGE[0], value), max(TCB_RANGE[1], value)
            self._slider(name, w.FloatSlider, value, lo, hi, 0.05, name, ".2f")
        self.artists["curve"].set_label(_("Catmull-Rom, chosen α"))
        self.artists["tangents"].set_label(_("Catmull-Rom tangents p'(tᵢ)"))
        self._line(self.ax, "kb", **style.kw("other", label=_("Kochanek-Bartels (TCB)")))

    def _compute(self):
        c = self.controls
        P, ends = self._points, c["ends"].value
        cr = CatmullRom(P, tau=c["tau"].value, ends=ends, alpha=c["alpha"].value)
        # One triple for every point; KB keeps the uniform knots (α does not apply).
        kb = KochanekBartels(P, (c["T"].value, c["C"].value, c["B"].value), ends=ends)
        t = np.linspace(*cr.domain, SAMPLES_PER_SEGMENT * cr.n_segments + 1)
        tk = np.linspace(*kb.domain, SAMPLES_PER_SEGMENT * kb.n_segments + 1)
        seg = np.full((len(cr.points), 3, 2), np.nan)  # p_i -> p_i + p'(t_i), NaN-separated
        seg[:, 0], seg[:, 1] = cr.points, cr.points + cr.tangents
        return SimpleNamespace(curve=cr, kb_curve=kb, t=t, xy=cr(t), tk=tk, kb=kb(tk),
                               tangent_xy=seg.reshape(-1, 2))

    def _apply(self, s):
        super()._apply(s)
        self.artists["kb"].set_data(s.kb[:, 0], s.kb[:, 1])

    def _caption_parts(self):
        c = self.controls
        return super()._caption_parts() + [
            f"α = {c['alpha'].value:g}",
            f"TCB = ({c['T'].value:.2f}, {c['C'].value:.2f}, {c['B'].value:.2f})",
        ]


class EndConditionsUI(NaturalSplineUI):
    """See :func:`end_conditions_ui`."""

    title = "cubic spline: end conditions"
    show_change_default = False  # the change panel is the natural spline's lesson

    def __init__(self, *, bc="not-a-knot", **kw):
        self._bc0 = check_choice(bc, "bc", BC)
        super().__init__(**kw)

    def _build(self):
        super()._build()
        self._dropdown("bc", _bc_options(), self._bc0, _("end condition"))
        # the change per piece is the natural spline's lesson (01): no toggle for it here,
        # so the controls take one row less and the demo fits its slide
        self.controls["change"].layout.display = "none"
        self.artists["S"].set_label(_("S on [a, b]"))
        self.artists["S_beyond"].set_label(_("continuation beyond"))

    def _spline(self, x, y):
        bc = self.controls["bc"].value
        slopes = {"slopes": clamped_slopes(self.controls["f"].value, x)} if bc == "clamped" else {}
        return CubicSpline(x, y, bc, **slopes)

    def _caption_parts(self):
        return super()._caption_parts() + [_("bc = {bc}").format(bc=_(self.controls["bc"].value))]


def beyond_curves_ui(*, points=None, tau=0.5, ends="lecture", alpha=0.5, tcb=(0, 0, 0),
                     show_tangents=False, show_previous=False, interactive=None, figsize=None, dpi=None):
    """Catmull-Rom with non-uniform knots and a Kochanek-Bartels curve, interactive.

    Extends :func:`~lecture_splines.widgets.catmull_rom_ui` (lecture: "Krzywe
    sklejane Catmulla-Roma"): besides τ and the end rule, pick the knot spacing α
    (uniform 0 as in the lecture, centripetal 0.5, chordal 1) of
    ``CatmullRom(alpha=)``, and move T, C, B (one triple for every point, −1..1) of
    the ``KochanekBartels`` curve drawn dashed beside it (uniform knots, same ends).

    Parameters
    ----------
    points : array_like (m, 2), optional
        Default: the lecture's seven points.
    tau : float
    ends : {"lecture", "closed", "reflected"}
    alpha : float >= 0
        Added to the dropdown if it is none of 0, 0.5, 1.
    tcb : (T, C, B)
    show_tangents : bool
        Draw the Catmull-Rom tangents p'(t_i) (derivatives in the global t).
    show_previous : bool
        Also draw the Catmull-Rom curve as it was before the last edit.
    interactive : bool or None
        None: the interactive canvas if anywidget imports, else a static PNG.

    Returns
    -------
    BeyondCurvesUI
        Display it (last expression of a cell); test surface as
        :func:`~lecture_splines.widgets.catmull_rom_ui`, artists ``curve``,
        ``tangents``, ``kb``.

    Examples
    --------
    >>> ui = beyond_curves_ui(interactive=False)
    >>> ui.caption_text()
    'τ = 0.50 · ends = lecture · tangents off · α = 0.5 · TCB = (0.00, 0.00, 0.00) · previous off · 7 points'
    """
    kw = {k: v for k, v in dict(figsize=figsize, dpi=dpi).items() if v is not None}
    return BeyondCurvesUI(points, tau=tau, ends=ends, alpha=alpha, tcb=tcb, show_tangents=show_tangents,
                          show_previous=show_previous, interactive=interactive, **kw)


def end_conditions_ui(*, f="sin", n=8, nodes="uniform", bc="not-a-knot", show=("f", "error"),
                      beyond=True, drag="y", seed=0, points=None, show_previous=False, interactive=None,
                      figsize=None, dpi=None):
    """Cubic spline of a function with a choice of end conditions, interactive.

    :func:`~lecture_splines.widgets.natural_spline_ui` (lecture: "Naturalna funkcja
    sklejana") with one more dropdown, the end condition of
    ``CubicSpline(x, y, bc)``. Beyond [a, b] it draws what ``CubicSpline`` continues
    with: tangent lines (natural), the end cubics (clamped, not-a-knot), the
    periodic continuation (periodic). Clamped takes f'(a), f'(b) from f by a central
    difference (:func:`clamped_slopes`); periodic needs y[0] == y[-1] and otherwise
    shows a message (e.g. the step, or sin at Chebyshev nodes).

    Parameters
    ----------
    bc : {"natural", "clamped", "not-a-knot", "periodic"}
        Default "not-a-knot" (scipy's default).
    f, n, nodes, show, beyond, drag, seed, points, show_previous, interactive
        As :func:`~lecture_splines.widgets.natural_spline_ui`.

    Returns
    -------
    EndConditionsUI

    Examples
    --------
    >>> ui = end_conditions_ui(interactive=False)
    >>> ui.caption_text().split(" · ")[-3:]
    ['bc = not-a-knot', 'previous off', '8 points']
    """
    kw = {k: v for k, v in dict(figsize=figsize, dpi=dpi).items() if v is not None}
    return EndConditionsUI(f=f, n=n, nodes=nodes, bc=bc, show=show, beyond=beyond, drag=drag,
                           seed=seed, points=points, show_previous=show_previous,
                           interactive=interactive, **kw)
