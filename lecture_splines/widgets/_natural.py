"""Natural cubic spline demo: f, nodes, error, S', S'' and the tangent continuation."""
from __future__ import annotations

from types import SimpleNamespace

import ipywidgets as w
import numpy as np
from matplotlib.gridspec import GridSpec
from matplotlib.patches import Rectangle
from matplotlib.ticker import LogLocator, NullLocator

from .. import natural as _nat
from .. import style
from .._validate import check_choice, check_int
from ..i18n import N_
from ..i18n import gettext as _
from ._core import MARGINS, PointEditor

#: The functions to interpolate, on [-1, 1]: key -> (label, f). The labels are the
#: English text of the dropdown (translated where shown: ``gettext(label)``).
FUNCTIONS = {
    "sin": (r"sin(πx)", lambda x: np.sin(np.pi * x)),
    # TRANSLATORS: choice of the function f in the natural spline demo
    "runge": (N_("Runge 1/(1+25x²)"), lambda x: 1.0 / (1.0 + 25.0 * x * x)),
    "abs": ("|x|", np.abs),
    # TRANSLATORS: choice of the function f: the unit step function
    "step": (N_("step (0 for x < 0, 1 for x ≥ 0)"), lambda x: np.where(x < 0, 0.0, 1.0)),
}
NODES = ("uniform", "chebyshev", "random")
#: The node placements as the dropdown shows them (translated where shown).
NODE_LABELS = {
    # TRANSLATORS: placement of the nodes (dropdown "placement"): equally spaced
    "uniform": N_("uniform"),
    # TRANSLATORS: placement of the nodes: the Chebyshev nodes (roots of T_n)
    "chebyshev": N_("chebyshev"),
    # TRANSLATORS: placement of the nodes: random (seeded)
    "random": N_("random"),
}
#: The caption's part for f and for the placement (whole phrases: each translated as one).
F_CAPTIONS = {"sin": "f = sin", "runge": N_("f = runge"), "abs": "f = abs", "step": N_("f = step")}
NODE_CAPTIONS = {"uniform": N_("nodes = uniform"), "chebyshev": N_("nodes = chebyshev"),
                 "random": N_("nodes = random")}
SHOW = ("f", "error", "d1", "d2")
SHOW_ALIASES = {"S'": "d1", "S''": "d2", "f - S": "error", "f − S": "error"}
SHOW_LABELS = {"f": "f", "error": "f − S", "d1": "S'", "d2": "S''"}
N_RANGE = (2, 25)
DOMAIN = (-1.0, 1.0)
BEYOND = 0.25  # the view extends this fraction of b - a beyond each end
#: the change panel: samples per piece, and the decades it shows below its top
CHANGE_SAMPLES = 33
CHANGE_DECADES = 8
#: heights of the three panels (S, f - S / S' / S'', change per piece) when it is shown
CHANGE_RATIOS = (2.2, 0.95, 0.8)


def change_per_piece(x, spline, before, samples=CHANGE_SAMPLES):
    """max |S(t) - S_before(t)| over each piece [x_i, x_{i+1}] of ``spline`` (at
    ``samples`` equally spaced t per piece, ends included), shape (n - 1,)."""
    t = np.linspace(x[:-1], x[1:], samples, axis=1)  # (pieces, samples)
    return np.abs(spline(t.ravel()) - before(t.ravel())).reshape(t.shape).max(axis=1)


def sample_nodes(f="sin", n=8, nodes="uniform", seed=0, domain=DOMAIN):
    """The nodes (x_i, f(x_i)), shape (n, 2), that the demo starts from.

    ``uniform``: equally spaced including a and b; ``chebyshev``: the n roots of
    T_n mapped to [a, b] (the ends are not nodes); ``random``: a and b plus n − 2
    seeded uniform draws.
    """
    a, b = domain
    if nodes == "uniform":
        x = np.linspace(a, b, n)
    elif nodes == "chebyshev":
        k = np.arange(n)
        x = np.sort(a + (b - a) * (1 - np.cos((2 * k + 1) * np.pi / (2 * n))) / 2)
    else:
        inner = np.random.default_rng(seed).uniform(a, b, max(n - 2, 0))
        x = np.concatenate([[a], np.sort(inner), [b]])[: max(n, 2)] if n >= 2 else np.array([a])
    return np.column_stack([x, FUNCTIONS[f][1](x)])


class NaturalSplineUI(PointEditor):
    """See :func:`natural_spline_ui`."""

    title = "natural cubic spline"
    height_ratios = (2.2, 1)
    equal_aspect = False
    show_change_default = True  # the change panel (global control), shown unless asked not to

    def __init__(self, *, f="sin", n=8, nodes="uniform", show=("f", "error"), beyond=True,
                 drag="y", seed=0, points=None, show_change=None, **kw):
        self._f0 = check_choice(f, "f", tuple(FUNCTIONS))
        self._n0 = check_int(n, "n", minimum=1)
        self._nodes0 = check_choice(nodes, "nodes", NODES)
        show = (show,) if isinstance(show, str) else tuple(show)
        self._show0 = {check_choice(SHOW_ALIASES.get(s, s), "show", SHOW) for s in show}
        self._beyond0 = bool(beyond)
        self._drag0 = check_choice(drag, "drag", ("y", "xy"))
        self._seed = check_int(seed, "seed", minimum=0)
        self._change0 = self.show_change_default if show_change is None else bool(show_change)
        self._before = (None, None)  # (points' bytes, spline) of the points before the last edit
        P = sample_nodes(self._f0, self._n0, self._nodes0, self._seed) if points is None else points
        super().__init__(P, **kw)

    # -------------------------------------------------------------- building
    def _build(self):
        c = self.controls
        self._dropdown("f", [(_(label), key) for key, (label, _f) in FUNCTIONS.items()], self._f0, "f")
        self._slider("n", w.IntSlider, min(max(self._n0, N_RANGE[0]), max(N_RANGE[1], self._n0)),
                     N_RANGE[0], max(N_RANGE[1], self._n0), 1,
                     # TRANSLATORS: slider of the number of nodes n
                     _("nodes n"))
        # TRANSLATORS: dropdown of the node placement (uniform, Chebyshev, random)
        self._dropdown("nodes", [(_(NODE_LABELS[key]), key) for key in NODES], self._nodes0, _("placement"))
        for key in SHOW:
            # TRANSLATORS: checkbox: draw the curve {curve} (f, f − S, S' or S'')
            self._toggle(f"show_{key}", key in self._show0, _("show {curve}").format(curve=SHOW_LABELS[key]))
        # TRANSLATORS: checkbox: show the spline outside [a, b] (its tangent lines)
        self._toggle("beyond", self._beyond0, _("beyond [a, b]"))
        # TRANSLATORS: dropdown "edit": a drag moves a node vertically only, or freely
        drags = [(_("drag y only"), "y"), (_("drag x and y"), "xy")]
        # TRANSLATORS: dropdown of how a drag edits the nodes ("drag y only" / "drag x and y")
        self._dropdown("drag", drags, self._drag0, _("edit"))
        # TRANSLATORS: checkbox: a third panel with the change of every piece since the last edit (log scale)
        self._toggle("change", self._change0, _("change per piece"))

        ax, bax = self.axes
        # The change panel under the others, sharing x (log scale): the positions of
        # the panels with and without it (fixed: the pixel mapping changes only when
        # the checkbox does, with a full draw)
        self._positions = {False: [a.get_position() for a in self.axes]}
        grid = GridSpec(3, 1, height_ratios=CHANGE_RATIOS, hspace=0.25, **MARGINS)
        self._positions[True] = [grid[i].get_position(self.fig) for i in range(3)]
        cax = self.change_ax = self.fig.add_axes(self._positions[True][2])
        cax.set_yscale("log")
        cax.yaxis.set_major_locator(LogLocator(numticks=4))
        cax.yaxis.set_minor_locator(NullLocator())
        cax.set_ylabel(r"$|\Delta S|$", labelpad=2)
        cax.set_xlabel("x", labelpad=0)
        # TRANSLATORS: label in the change panel: max |S_new − S_before| on each piece, since the last edit
        cax.text(0.99, 0.06, _("per piece, since the last edit"), transform=cax.transAxes, ha="right",
                 va="bottom", fontsize=style.RC["legend.fontsize"],
                 bbox=dict(facecolor="white", edgecolor="none", alpha=0.75, pad=1))
        self._line(cax, "change", lambda: c["change"].value,
                   **style.kw("other", ls="-", lw=2.2, drawstyle="steps-post", label="_change"))
        beyond = lambda: c["beyond"].value  # noqa: E731
        # The shaded regions beyond [a, b] are background (behind the legend), not
        # animated: they change only when an end node moves sideways (full draw).
        self._shades = [ax.add_patch(Rectangle((0, 0), 0, 1, transform=ax.get_xaxis_transform(),
                                               color="0.92", zorder=0, visible=False))
                        for _side in range(2)]
        self._line(ax, "f", lambda: c["show_f"].value, **style.kw("function", label="f"))
        self._line(ax, "S", **style.kw("curve", label=_("S on [a, b]")))
        # TRANSLATORS: legend: S beyond [a, b], i.e. the tangent lines at a and at b (dashed)
        self._line(ax, "S_beyond", beyond, **style.kw("curve", ls="--", label=_("tangent beyond")))
        self._line(bax, "error", lambda: c["show_error"].value, **style.kw("error", label="f − S"))
        self._line(bax, "d1", lambda: c["show_d1"].value, **style.kw("d1", label="S'"))
        self._line(bax, "d2", lambda: c["show_d2"].value, **style.kw("d2", label="S''"))
        bax.axhline(0, color="0.6", lw=0.8, zorder=0)
        bax.set_xlabel("x", labelpad=0)

    # ------------------------------------------------------------------ view
    def _view_limits(self):
        x, y = self._points[:, 0], self._points[:, 1]
        a, b = min(x.min(), DOMAIN[0]), max(x.max(), DOMAIN[1])
        e = BEYOND * (b - a)
        xs = np.linspace(a - e, b + e, 201)
        fy = FUNCTIONS[self.controls["f"].value][1](xs)
        lo, hi = min(fy.min(), y.min()), max(fy.max(), y.max())
        pad = max(0.15 * (hi - lo), 0.2)
        return (a - e, b + e), (lo - pad, hi + pad)

    def _set_view(self):
        changed = super()._set_view()
        self.axes[1].set_xlim(self.ax.get_xlim())
        self._layout()
        return changed

    def _layout(self):
        """Two panels, or three with the change panel; its log axis spans
        CHANGE_DECADES decades below twice the upper panel's height."""
        on = bool(self.controls["change"].value)
        cax, bax = self.change_ax, self.axes[1]
        for axis, pos in zip((self.ax, bax, cax), self._positions[on]):
            axis.set_position(pos)
        cax.set_visible(on)
        cax.set_xlim(self.ax.get_xlim())
        y0, y1 = self.ax.get_ylim()
        top = 2.0 * (y1 - y0)
        cax.set_ylim(top * 10.0**-CHANGE_DECADES, top)
        bax.tick_params(axis="x", labelbottom=not on)
        bax.set_xlabel("" if on else "x", labelpad=0)

    # --------------------------------------------------------------- numbers
    def _spline(self, x, y):
        """The spline the demo shows (a hook: the end-conditions demo swaps it)."""
        return _nat.NaturalCubicSpline(x, y)

    def _compute(self):
        c = self.controls
        x, y = self._points[:, 0], self._points[:, 1]
        s = self._spline(x, y)
        f = FUNCTIONS[c["f"].value][1]
        a, b = float(x[0]), float(x[-1])
        lo, hi = self.ax.get_xlim()
        x_in = np.linspace(a, b, 301)
        left = np.linspace(min(lo, a), a, 41)
        right = np.linspace(b, max(hi, b), 41)
        x_out = np.concatenate([left, [np.nan], right])
        S_in = s(x_in)
        S_out = np.full_like(x_out, np.nan)
        ok = ~np.isnan(x_out)
        S_out[ok] = s(x_out[ok])
        xg = np.concatenate([left[:-1], x_in, right[1:]]) if c["beyond"].value else x_in
        xf = np.linspace(lo, hi, 401)
        change = self._change(x, s) if c["change"].value else np.full(len(x), np.nan)
        return SimpleNamespace(
            change_x=x.astype(float), change=change,
            spline=s, a=a, b=b, x_in=x_in, S_in=S_in, x_out=x_out, S_out=S_out,
            # the error on [a, b] only: beyond, S is a tangent line and f - S there would
            # swamp the panel's scale (S', S'' continue beyond as drawn on top)
            xf=xf, fx=f(xf), xg=xg, error=f(x_in) - S_in, d1=s(xg, nu=1), d2=s(xg, nu=2),
            max_error=float(np.max(np.abs(f(x_in) - S_in))),
        )

    def _change(self, x, s):
        """Per piece max |S - S_before| (S_before: the points before the last edit),
        then repeated for the last node (a step line); NaN where nothing changed (the
        log axis has no 0) or when the points before gave no spline."""
        key = self._previous_points.tobytes()
        if self._before[0] != key:
            try:
                before = self._spline(self._previous_points[:, 0], self._previous_points[:, 1])
            except ValueError:
                before = None
            self._before = (key, before)
        before = self._before[1]
        if before is None or len(x) < 2:
            return np.full(len(x), np.nan)
        d = change_per_piece(x, s, before)
        d = np.where(d > 0, d, np.nan)
        return np.append(d, d[-1])

    def _apply(self, s):
        a = self.artists
        a["change"].set_data(s.change_x, s.change)
        a["f"].set_data(s.xf, s.fx)
        a["S"].set_data(s.x_in, s.S_in)
        a["S_beyond"].set_data(s.x_out, s.S_out)
        a["error"].set_data(s.x_in, s.error)
        for key in ("d1", "d2"):
            a[key].set_data(s.xg, getattr(s, key))

    def _after_apply(self):
        """Move the shades; rescale the lower axes when its curves leave it or shrink
        below a quarter of it. True when the background changed (full draw), the lower
        axes alone when only its limits did (it is drawn again on its own)."""
        lo, hi = self.ax.get_xlim()
        show = self.valid and self.controls["beyond"].value
        bounds = [(lo, 0, max(self.state.a - lo, 0), 1), (self.state.b, 0, max(hi - self.state.b, 0), 1)] if self.valid else [None, None]
        changed = False
        for patch, bound in zip(self._shades, bounds):
            if patch.get_visible() != show:
                patch.set_visible(show)
                changed = True
            if show and patch.get_bbox().bounds != bound:
                patch.set_bounds(*bound)
                changed = True
        if changed:
            return True
        return [self.axes[1]] if self._rescale_lower() else False

    def _rescale_lower(self):
        """Symmetric limits [-L, L] for the lower axes (f - S, S', S'' swing around 0):
        grown when a curve leaves them, shrunk when the curves use less than a quarter
        of them (not while a node is dragged, so that a drag keeps blitting). While a
        node is dragged they grow at least twofold and to at least a quarter of the
        upper panel's height (f - S grows like the node's displacement, from nearly
        0): a drag that keeps pulling a curve out redraws in full (~45 ms) once or
        twice, not at every mouse move."""
        if not self.valid:
            return False
        shown = [getattr(self.state, k) for k in ("error", "d1", "d2") if self.controls[f"show_{k}"].value]
        if not shown:
            return False
        vals = np.concatenate(shown)
        vals = vals[np.isfinite(vals)]
        if not vals.size:
            return False
        top = max(float(np.abs(vals).max()), 1e-9)
        lo, hi = self.axes[1].get_ylim()
        limit = max(abs(lo), abs(hi))
        dragging = self._drag_index is not None
        if top > limit or lo != -hi:
            new = 1.15 * top
            if dragging and lo == -hi:  # room for the drag to go on pulling
                y0, y1 = self.ax.get_ylim()
                new = max(new, 2 * limit, 0.25 * (y1 - y0))
        elif not dragging and top < 0.25 * limit:
            new = 1.15 * top
        else:
            return False
        self.axes[1].set_ylim(-new, new)
        return True

    def _previous_data(self, s):
        """S with its tangent continuation (as shown) for the nodes before the last edit."""
        return s.xg, s.spline(s.xg)

    def _caption_parts(self):
        c = self.controls
        shown = [SHOW_LABELS[k] for k in SHOW if c[f"show_{k}"].value]
        parts = [_(F_CAPTIONS[c["f"].value]), f"n = {c['n'].value}", _(NODE_CAPTIONS[c["nodes"].value]),
                 # TRANSLATORS: caption: the curves drawn besides S ({curves}: "f, f − S"; none: "S only")
                 _("show = {curves}").format(curves=", ".join(shown) or _("S only")),
                 # TRANSLATORS: caption: the checkbox "beyond [a, b]" is on / off
                 _("beyond on") if c["beyond"].value else _("beyond off"),
                 # TRANSLATORS: caption: how a drag moves a node, {drag} is "y" or "xy"
                 _("drag = {drag}").format(drag=c["drag"].value),
                 # TRANSLATORS: caption: the checkbox "change per piece" is on / off
                 _("change on") if c["change"].value else _("change off")]
        if self.valid:
            parts.append(f"max|f − S| = {self.state.max_error:.3e}")
        return parts

    # --------------------------------------------------------------- editing
    def _control_changed(self, name):
        if name == "change":
            self._layout()
            super()._control_changed(name)
        elif name in ("f", "n", "nodes"):
            c = self.controls
            self._begin_edit()
            self._points = sample_nodes(c["f"].value, c["n"].value, c["nodes"].value, self._seed)
            self._initial = self._points.copy()
            self.update(full=self._set_view())
        else:
            super()._control_changed(name)

    def _points_changed(self):
        n = len(self._points)
        slider = self.controls["n"]
        if n > slider.max:
            slider.max = n
        self._set_control("n", max(n, slider.min))

    def _constrain(self, i, xy):
        if self.controls["drag"].value == "y":
            return np.array([self._points[i, 0], xy[1]])
        return np.asarray(xy, dtype=float)

    def _insert_position(self):
        P = self._points
        f = FUNCTIONS[self.controls["f"].value][1]
        if len(P) < 2:
            x = DOMAIN[1] if len(P) == 0 or P[0, 0] < DOMAIN[1] else DOMAIN[0]
            j = 0 if len(P) and x < P[0, 0] else len(P)
            return j, np.array([x, float(f(np.array(x)))])
        gaps = np.diff(P[:, 0])
        j = int(np.argmax(gaps))
        x = (P[j, 0] + P[j + 1, 0]) / 2
        return j + 1, np.array([x, float(f(np.array(x)))])

    def _add_at(self, xy):
        j = int(np.searchsorted(self._points[:, 0], xy[0]))
        self._begin_edit()
        self._points = np.insert(self._points, j, np.asarray(xy, dtype=float), axis=0)
        self._points_changed()
        self.update()


def natural_spline_ui(*, f="sin", n=8, nodes="uniform", show=("f", "error"), beyond=True, drag="y",
                      seed=0, points=None, show_previous=False, show_change=True, interactive=None,
                      figsize=None, dpi=None):
    """Interactive natural cubic spline of a function (lecture: "Naturalna funkcja sklejana").

    Parameters
    ----------
    f : {"sin", "runge", "abs", "step"}
        sin(πx), Runge's 1/(1 + 25x²), |x| or a unit step, on [-1, 1].
    n : int
        Number of nodes.
    nodes : {"uniform", "chebyshev", "random"}
        Node placement (random: seeded with ``seed``).
    show : iterable of {"f", "error", "d1", "d2"}
        What to draw besides S: f (top), and below f − S (on [a, b]), S', S''
        (aliases "S'", "S''" accepted).
    beyond : bool
        Show the region beyond [a, b] where S continues as its tangent line.
    drag : {"y", "xy"}
        Dragging moves a node vertically only, or freely.
    points : array_like (m, 2), optional
        Start from these nodes (x increasing) instead of sampling f.
    show_previous : bool
        Also draw S for the nodes before the last edit (a drag, an added or
        removed node, a new f / n / placement): a natural spline changes
        everywhere when one node moves.
    show_change : bool
        A third panel, on a log scale: max |S − S_before| on every piece, S_before
        the spline before the last edit (live while a node is dragged). Every piece
        changes, by a factor of about 2 − √3 ≈ 0.27 less per piece away from the
        moved node: global control, visible over many decades.

    Examples
    --------
    >>> ui = natural_spline_ui(interactive=False)
    >>> ui.caption_text().split(" · ")[:3]
    ['f = sin', 'n = 8', 'nodes = uniform']
    """
    kw = {k: v for k, v in dict(figsize=figsize, dpi=dpi).items() if v is not None}
    return NaturalSplineUI(f=f, n=n, nodes=nodes, show=show, beyond=beyond, drag=drag, seed=seed,
                           points=points, show_previous=show_previous, show_change=show_change,
                           interactive=interactive, **kw)
