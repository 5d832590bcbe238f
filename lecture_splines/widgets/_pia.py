"""Progressive-iterative approximation demo: iterate k, weight ω, residual vectors."""
from __future__ import annotations

from types import SimpleNamespace

import ipywidgets as w
import numpy as np

from .. import bspline as _bs
from .. import pia as _pia
from .. import style
from .._validate import check_choice, check_int, check_real
from ..i18n import N_
from ..i18n import gettext as _
from ._catmull_rom import LECTURE_POINTS
from ._core import PointEditor

SAMPLES = 301
# Reaches past 2 / lambda_max (>= 2): there the iteration diverges, and the demo shows it.
OMEGA_RANGE = (0.05, 2.2)
K_DEFAULT = 150  # omega = 1 reaches TOL (relative) on the default points in about 100 steps
TOL = 1e-10

# The caption's word for each checkbox, on and off (translated where shown)
_TOGGLE_CAPTIONS = {
    # TRANSLATORS: widget caption: the control polygon P^k is drawn / hidden
    ("polygon", True): N_("polygon on"),
    ("polygon", False): N_("polygon off"),
    # TRANSLATORS: widget caption: the residual vectors Q_i - C^k(u_i) are drawn / hidden
    ("residuals", True): N_("residuals on"),
    ("residuals", False): N_("residuals off"),
}


def _any_omega_fit(points, degree, parameterization, omega, K):
    """P^{k+1} = P^k + omega (Q - N P^k) for any omega (pia_fit admits only (0, 2)).

    The fields of pia_fit's result that the demo reads; stops by pia_fit's rule (the
    residual at most TOL times the radius of the data about its centroid) or after K steps.
    """
    Q, u, U, p = _pia._setup(points, degree, parameterization)  # pia_fit's validation
    N = _bs.collocation_matrix(u, U, p, format="dense")
    size = _pia._normalized(Q)[-1]  # pia_fit's measure of the data, overflow-free
    history, residuals = [Q.copy()], []
    while True:
        r = Q - N @ history[-1]
        residuals.append(float(np.sqrt((r * r).sum(axis=1).max())))
        if residuals[-1] <= TOL * size or len(history) > K:
            break
        history.append(history[-1] + omega * r)
    residuals = np.array(residuals)
    return SimpleNamespace(history=np.array(history), residuals=residuals, size=size,
                           relative_residuals=residuals / size if size > 0 else residuals,
                           iterations=len(history) - 1, params=u, knots=U, points=Q, degree=p)


class PIAUI(PointEditor):
    """See :func:`pia_ui`."""

    title = "PIA"

    def __init__(self, points=None, *, omega=1.0, k=5, K=K_DEFAULT, degree=3, parameterization="chord",
                 show_polygon=True, show_residuals=True, **kw):
        self._omega0 = check_real(omega, "omega")
        self._K = check_int(K, "K", minimum=1)
        self._k0 = check_int(k, "k", minimum=0)
        if self._k0 > self._K:
            raise ValueError(f"k must be <= K = {self._K}, got {self._k0}")
        self._degree = check_int(degree, "degree", minimum=1)
        self._param = check_choice(parameterization, "parameterization", _bs.PARAMETERIZATIONS)
        self._shows0 = (bool(show_polygon), bool(show_residuals))
        self._fit_key = None
        self._older = None  # (key, cache) of the other fit (the previous curve's points)
        super().__init__(LECTURE_POINTS if points is None else points, **kw)

    def _build(self):
        c = self.controls
        self._slider("k", w.IntSlider, self._k0, 0, self._K, 1, _("iteration k"))
        lo, hi = OMEGA_RANGE
        self._slider("omega", w.FloatSlider, self._omega0, min(lo, self._omega0), max(hi, self._omega0),
                     0.05, _("weight ω"), ".2f")
        self._toggle("polygon", self._shows0[0], _("control polygon P^k"))
        self._toggle("residuals", self._shows0[1], _("residual vectors"))
        self._line(self.ax, "curve", **style.kw("curve", label="$C^k(u)$"))
        self._line(self.ax, "polygon", lambda: c["polygon"].value, **style.kw("polygon", label="$P^k$"))
        self._line(self.ax, "residuals", lambda: c["residuals"].value,
                   **style.kw("error", label="$Q_i - C^k(u_i)$"))

    def _fit(self):
        """pia_fit for the points and ω, reused while only k moves (the fit of the
        points before the last edit, for the previous curve, is kept as a second entry)."""
        omega = self.controls["omega"].value
        key = (self._points.tobytes(), self._points.shape, omega)
        if key != self._fit_key:
            older = self._older
            if older is not None and older[0] == key:
                self._older = (self._fit_key, self._cache) if self._fit_key is not None else None
                self._fit_key, self._cache = older
                return self._cache
            if self._fit_key is not None:
                self._older = (self._fit_key, self._cache)
            self._fit_key = None
            if 0.0 < omega < 2.0:
                fit = _pia.pia_fit(self._points, degree=self._degree, parameterization=self._param,
                                   omega=omega, tol=TOL, max_iter=self._K)
            else:  # beyond pia_fit's range, to show the divergence
                fit = _any_omega_fit(self._points, self._degree, self._param, omega, self._K)
            u = np.linspace(0.0, 1.0, SAMPLES)
            self._cache = SimpleNamespace(
                fit=fit, u=u,
                B=_bs.collocation_matrix(u, fit.knots, fit.degree, format="dense"),
                N=_bs.collocation_matrix(fit.params, fit.knots, fit.degree, format="dense"),
            )
            self._fit_key = key
        return self._cache

    def _compute(self):
        c = self._fit()
        fit = c.fit
        k = min(self.controls["k"].value, fit.iterations)  # converged early: the last iterate
        P = fit.history[k]
        xy = c.B @ P
        at_params = c.N @ P
        seg = np.full((len(P), 3, 2), np.nan)
        seg[:, 0], seg[:, 1] = at_params, fit.points
        return SimpleNamespace(fit=fit, k=k, u=c.u, xy=xy, control_points=P,
                               residual_xy=seg.reshape(-1, 2), residual=float(fit.residuals[k]))

    def _apply(self, s):
        a = self.artists
        a["curve"].set_data(s.xy[:, 0], s.xy[:, 1])
        a["polygon"].set_data(s.control_points[:, 0], s.control_points[:, 1])
        a["residuals"].set_data(s.residual_xy[:, 0], s.residual_xy[:, 1])

    def _caption_parts(self):
        c = self.controls
        k = c["k"].value
        toggles = [_(_TOGGLE_CAPTIONS[name, bool(c[name].value)]) for name in ("polygon", "residuals")]
        omega = f"ω = {c['omega'].value:.2f}"
        if not self.valid:
            # TRANSLATORS: widget caption when the points give no curve (no residual)
            return [f"k = {k}", _("residual = —"), omega] + toggles
        s = self.state
        head = f"k = {k}" if s.k == k else _("k = {k} (converged at k = {last})").format(k=k, last=s.k)
        return [head, _("residual = {residual:.3e}").format(residual=s.residual), omega] + toggles


def pia_ui(*, points=None, omega=1.0, k=5, K=K_DEFAULT, degree=3, parameterization="chord",
           show_polygon=True, show_residuals=True, show_previous=False, interactive=None, figsize=None,
           dpi=None):
    """Interactive progressive-iterative approximation (Lin et al.).

    The slider k = 0..K shows the iterate C^k with its control polygon P^k
    (P^0 = Q, the data points) and the residual vectors Q_i − C^k(u_i); the
    caption gives the residual max_i |Q_i − C^k(u_i)|. ω weights the
    update P^{k+1} = P^k + ω (Q − N P^k); the slider reaches past 2, where
    |1 − ωλ_max| > 1 and the iterates diverge. Dragging a point restarts the iteration;
    ``show_previous`` also draws C^k for the points before the last edit.

    Examples
    --------
    >>> ui = pia_ui(interactive=False)
    >>> ui.caption_text()[:5]
    'k = 5'
    """
    kw = {k_: v for k_, v in dict(figsize=figsize, dpi=dpi).items() if v is not None}
    return PIAUI(points, omega=omega, k=k, K=K, degree=degree, parameterization=parameterization,
                 show_polygon=show_polygon, show_residuals=show_residuals,
                 show_previous=show_previous, interactive=interactive, **kw)
