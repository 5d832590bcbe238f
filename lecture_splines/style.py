"""One visual style for every figure of the course: the static figures of the
notebooks, the handouts and the interactive demos.

Each kind of thing a figure shows has one *role* with one look, so a student who
has seen a data point, a control polygon or a knot once recognises it everywhere:

============  =====================================================
role          what it draws
============  =====================================================
``data``      the data / interpolation points (x_i, y_i) or p_i
``curve``     the spline or curve being taught (S, p(u), C(u))
``previous``  the curve before the last change (local vs global control)
``other``     a second curve to compare with (another method, scipy)
``function``  the function f that is interpolated
``polygon``   the control polygon P_0 ... P_n
``knots``     curve points at the knots C(u_j)
``params``    parameter values u_k of the data points
``tangent``   tangent vectors
``error``     an error f - S
``d1, d2, d3`` first, second and third derivatives
============  =====================================================

Sizes are chosen for reading on a laptop *and* on a projector: figures are at most
:data:`MAX_WIDTH` inches wide at 100 dpi (so the notebook shows them at their own
size, not shrunk), and text is at least 12 pt at that size.

Examples
--------
>>> from lecture_splines import style
>>> style.kw("data")["marker"]
'o'
>>> style.kw("curve", label="S")["label"]
'S'
>>> style.RC["font.size"] >= 12
True
"""
from __future__ import annotations

import contextlib
import warnings

__all__ = ["COLORS", "BASIS_COLORS", "RC", "MAX_WIDTH", "kw", "use", "context", "legend_outside",
           "figure_png"]

#: Colours of the roles (colour-blind safe Okabe-Ito palette where it matters).
COLORS = {
    "data": "#000000",
    "curve": "#0072b2",
    "previous": "#5aa9e0",  # a lighter curve colour: the curve's ghost
    "other": "#e69f00",
    "function": "#7f7f7f",
    "polygon": "#7f7f7f",
    "knots": "#d55e00",
    "params": "#cc79a7",
    "tangent": "#009e73",
    "error": "#d55e00",
    "d1": "#009e73",
    "d2": "#cc79a7",
    "d3": "#e69f00",
}

#: Colours for families of curves (basis functions, one curve per parameter value).
BASIS_COLORS = ["#0072b2", "#e69f00", "#009e73", "#cc79a7", "#d55e00", "#56b4e9",
                "#999933", "#000000"]  # Okabe-Ito, with olive for yellow (unreadable on white)

_ROLE_KW = {
    "data": dict(ls="none", marker="o", ms=8, mfc="white", mec=COLORS["data"], mew=1.8, zorder=5),
    "curve": dict(lw=2.4, color=COLORS["curve"], zorder=3),
    "previous": dict(lw=2.2, ls=(0, (1.5, 1.2)), color=COLORS["previous"], zorder=2.5),
    "other": dict(lw=1.8, ls="--", color=COLORS["other"], zorder=3),
    "function": dict(lw=1.3, color=COLORS["function"], zorder=1),
    "polygon": dict(lw=1.2, ls="--", marker="s", ms=6, color=COLORS["polygon"], zorder=2),
    "knots": dict(ls="none", marker="D", ms=6, color=COLORS["knots"], zorder=4),
    "params": dict(ls="none", marker="|", ms=12, mew=2, color=COLORS["params"], zorder=4),
    "tangent": dict(lw=1.6, color=COLORS["tangent"], zorder=3),
    "error": dict(lw=1.6, color=COLORS["error"], zorder=3),
    "d1": dict(lw=1.8, color=COLORS["d1"], zorder=3),
    "d2": dict(lw=1.8, color=COLORS["d2"], zorder=3),
    "d3": dict(lw=1.8, color=COLORS["d3"], zorder=3),
}

#: Figures are at most this many inches wide (at 100 dpi: shown at their own size).
MAX_WIDTH = 9.0

#: matplotlib settings of the course: legible text, quiet axes.
RC = {
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "figure.figsize": (7.5, 4.0),
    "figure.constrained_layout.use": True,
    "font.size": 13,
    "axes.titlesize": 14,
    "axes.labelsize": 13,
    "xtick.labelsize": 12,
    "ytick.labelsize": 12,
    "legend.fontsize": 12,
    "legend.frameon": False,
    "figure.titlesize": 15,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": True,
    "grid.color": "0.9",
    "grid.linewidth": 0.8,
    "axes.prop_cycle": None,  # filled in below (needs cycler)
    "lines.linewidth": 2.0,
    "image.cmap": "viridis",
}


def _rc():
    from cycler import cycler

    rc = dict(RC)
    rc["axes.prop_cycle"] = cycler(color=BASIS_COLORS)
    return rc


def kw(role: str, **overrides) -> dict:
    """Keyword arguments for ``ax.plot`` that draw `role` in the course's style.

    Parameters
    ----------
    role : str
        One of the roles in the module docstring (``"data"``, ``"curve"``, ...).
    **overrides
        Keyword arguments that replace or extend the role's (``label=...``).

    Examples
    --------
    >>> kw("polygon", label="control polygon")["ls"]
    '--'
    """
    try:
        base = _ROLE_KW[role]
    except KeyError:
        raise ValueError(f"role: unknown role {role!r}; expected one of {sorted(_ROLE_KW)}") from None
    out = dict(base)
    out.update(overrides)
    return out


def use() -> None:
    """Apply the course's matplotlib settings (call once, in a notebook's first cell).

    In IPython (a notebook's kernel) this also shows figures through
    :func:`figure_png`: the same cropped image as IPython's own, drawn once instead of twice.
    """
    import matplotlib as mpl

    mpl.rcParams.update(_rc())
    _show_figures_with_figure_png()


def figure_png(fig, pad_inches=None) -> bytes | None:
    """The figure as PNG bytes, cropped to its contents plus ``pad_inches`` of margin:
    the image a notebook shows, drawn once.

    IPython's inline backend crops with ``bbox_inches="tight"``: it lays the figure
    out, measures its contents, then draws it again with a new renderer at the cropped
    size, which measures every text and parses every ``$...$`` label a second time.
    Here the figure is drawn once at its own size (constrained layout,
    ``figure.constrained_layout.use``, already fits titles, labels and the legends of
    :func:`legend_outside` inside it) and the pixels are cropped to those that are not
    the figure's background, with ``pad_inches`` (default ``savefig.pad_inches``, as
    IPython) of background around them: Run All of 03_bspline_global_interpolation
    (ten figures) takes 5.5 s instead of 6.2 s. Unlike a tight bounding box, anything
    drawn outside the figure is not shown: it warns when the contents reach an edge.

    ``None`` for a figure with nothing in it (as IPython, which shows no image then).
    """
    import io

    import matplotlib as mpl
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import to_rgba
    from PIL import Image

    if not fig.axes and not fig.lines:
        return None
    if pad_inches is None:
        pad_inches = mpl.rcParams["savefig.pad_inches"]
    if isinstance(fig.canvas, FigureCanvasAgg):  # pyplot's figures in a notebook
        # One draw, which runs the layout engine; savefig would lay the figure out in
        # a draw of its own first.
        FigureCanvasAgg.draw(fig.canvas)  # (not a subclass's draw: a demo's sends a frame)
        pixels = np.asarray(fig.canvas.buffer_rgba())
    else:  # another canvas (a Figure made without pyplot): Agg's pixels through savefig
        with io.BytesIO() as raw:
            fig.savefig(raw, format="rgba", dpi=fig.dpi, facecolor=fig.get_facecolor(),
                        edgecolor=fig.get_edgecolor())
            width = int(fig.bbox.width)  # the width of the Agg renderer that drew it
            pixels = np.frombuffer(raw.getvalue(), np.uint8).reshape(-1, width, 4)
    background = np.round(np.array(to_rgba(fig.get_facecolor())) * 255).astype(np.uint8)
    content = np.any(pixels != background, axis=2)
    rows, cols = np.flatnonzero(content.any(axis=1)), np.flatnonzero(content.any(axis=0))
    if rows.size:
        height, width = content.shape
        edges = [side for side, at_edge in (
            ("top", rows[0] == 0), ("bottom", rows[-1] == height - 1),
            ("left", cols[0] == 0), ("right", cols[-1] == width - 1)) if at_edge]
        if edges:
            warnings.warn(
                f"figure_png: the figure's contents reach its {' and '.join(edges)} edge, so "
                "something there is cut off: make the figure bigger or its legend or titles "
                "shorter", UserWarning, stacklevel=2)
        pixels = pixels[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]
    pad = max(0, round(pad_inches * fig.dpi))
    out = np.empty((pixels.shape[0] + 2 * pad, pixels.shape[1] + 2 * pad, 4), np.uint8)
    out[...] = background
    out[pad:pad + pixels.shape[0], pad:pad + pixels.shape[1]] = pixels
    with io.BytesIO() as png:
        Image.fromarray(out, "RGBA").save(png, format="png")
        return png.getvalue()


def _figure_png_base64(fig):
    import base64

    data = figure_png(fig)
    return None if data is None else base64.b64encode(data).decode("ascii")


def _show_figures_with_figure_png() -> None:
    """In IPython, display matplotlib figures as :func:`figure_png` (image/png)."""
    import sys

    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is None:
        return
    from matplotlib.figure import Figure

    shell.display_formatter.formatters["image/png"].for_type(Figure, _figure_png_base64)


@contextlib.contextmanager
def context():
    """The course's matplotlib settings for the figures made inside a ``with`` block."""
    import matplotlib as mpl

    with mpl.rc_context(_rc()):
        yield


def legend_outside(target, *, where="top", ncols=None, **kwargs):
    """A legend that never covers the data: above the axes (``where="top"``) or to
    their right (``where="right"``).

    Parameters
    ----------
    target : matplotlib Axes or Figure
        For a Figure, the handles of all its axes are collected (one legend for
        a column of panels).
    where : {"top", "right"}
    ncols : int, optional
        Columns of a top legend (default: all handles in one row, at most 4); fewer
        while a row would be wider than the figure (long labels, the Polish edition).
    """
    if where not in ("top", "right"):
        raise ValueError(f"where: expected 'top' or 'right', got {where!r}")
    axes = target.axes if hasattr(target, "axes") and isinstance(target.axes, list) else [target]
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if not handles:
        return None
    if where == "top":
        kwargs.setdefault("loc", "lower center")
        kwargs.setdefault("bbox_to_anchor", (0.5, 1.0))
        kwargs.setdefault("ncols", ncols or min(len(handles), 4))
    else:
        kwargs.setdefault("loc", "upper left")
        kwargs.setdefault("bbox_to_anchor", (1.01, 1.0))
    kwargs.setdefault("frameon", False)
    if len(axes) > 1 or axes[0] is not target:
        # a Figure: place relative to the figure; constrained layout makes room
        kwargs["loc"] = "outside upper center" if where == "top" else "outside right upper"
        kwargs.pop("bbox_to_anchor", None)
    legend = target.legend(handles, labels, **kwargs)
    if where == "top":
        # Fewer columns while the row is wider than the figure (long labels, the
        # Polish edition): a legend must not be cut off at the figure's edges.
        fig = legend.figure
        renderer = getattr(fig.canvas, "get_renderer", lambda: None)()
        room = fig.bbox.width - 2 * 4 * fig.dpi / 72  # 4 pt a side (constrained layout pads 3)
        while renderer is not None and kwargs["ncols"] > 1 \
                and legend.get_window_extent(renderer).width > room:
            legend.remove()
            kwargs["ncols"] -= 1
            legend = target.legend(handles, labels, **kwargs)
    return legend
