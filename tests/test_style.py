"""lecture_splines.style: the notebook's figure images (figure_png) and legend_outside."""
import base64
import io
import types
import warnings

import matplotlib

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from lecture_splines import style  # noqa: E402


@pytest.fixture(autouse=True)
def course_style():
    with style.context():
        yield
    plt.close("all")


def _figure(labels=("$C(u)$", "data points $Q_k$"), legend=True):
    fig, ax = plt.subplots(figsize=(6, 3))
    for k, label in enumerate(labels):
        ax.plot([0, 1, 2], [0, k, 1], label=label)
    ax.set(title="a title", xlabel="$u$", ylabel="$y(u)$")
    if legend:
        style.legend_outside(ax)
    return fig


def _pixels(png):
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def test_figure_png_is_ipythons_tight_crop_drawn_once(monkeypatch):
    fig = _figure()
    with io.BytesIO() as out:
        fig.savefig(out, format="png", bbox_inches="tight", dpi=fig.dpi)  # what IPython shows
        tight = _pixels(out.getvalue())
    draws = []
    original = type(fig).draw
    def counted(self, renderer):
        draws.append(1)
        return original(self, renderer)

    monkeypatch.setattr(type(fig), "draw", counted)
    ours = _pixels(style.figure_png(fig))
    assert len(draws) == 1
    # the same picture: the tight box is measured from the artists, ours from the pixels
    assert np.all(np.abs(np.subtract(ours.shape[:2], tight.shape[:2])) <= 12), (ours.shape, tight.shape)
    pad = round(matplotlib.rcParams["savefig.pad_inches"] * fig.dpi)
    content = np.any(ours != 255, axis=2)
    rows, cols = np.flatnonzero(content.any(axis=1)), np.flatnonzero(content.any(axis=0))
    assert (rows[0], cols[0]) == (pad, pad)  # pad of background on every side
    assert (rows[-1], cols[-1]) == (ours.shape[0] - 1 - pad, ours.shape[1] - 1 - pad)
    # and every coloured pixel of the figure is in it (nothing cropped off)
    full = np.asarray(fig.canvas.buffer_rgba())
    assert np.any(full != 255, axis=2).sum() == content.sum()


def test_figure_png_warns_naming_the_edge_a_figure_is_cut_off_at():
    fig = _figure()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        style.figure_png(fig)  # the course's figures fit: no warning
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, 1])
    ax.text(0.5, 0.5, "a text that is much wider than this small figure is", transform=ax.transAxes,
            in_layout=False)
    with pytest.warns(UserWarning, match=r"figure_png: the figure's contents reach its right edge"):
        style.figure_png(fig)


def test_figure_png_of_a_figure_made_without_pyplot_is_the_same_image():
    from matplotlib.figure import Figure

    def draw(fig):
        ax = fig.subplots()
        ax.plot([0, 1, 2], [0, 1, 0], label="$C(u)$")
        ax.set_title("a title")
        style.legend_outside(ax)
        return style.figure_png(fig)

    without_pyplot = _pixels(draw(Figure(figsize=(6, 3))))
    assert np.array_equal(without_pyplot, _pixels(draw(plt.figure(figsize=(6, 3)))))


def test_figure_png_of_an_empty_figure_is_none_as_ipythons():
    assert style.figure_png(plt.figure()) is None


def test_use_shows_figures_in_ipython_through_figure_png(monkeypatch):
    import IPython
    from IPython.core.formatters import PNGFormatter

    png_formatter = PNGFormatter()
    formatters = types.SimpleNamespace(formatters={"image/png": png_formatter})
    shell = types.SimpleNamespace(display_formatter=formatters)
    with style.context():
        monkeypatch.setattr(IPython, "get_ipython", lambda: shell)
        style.use()
    fig = _figure()
    assert base64.b64decode(png_formatter(fig)) == style.figure_png(fig)


def test_use_outside_ipython_changes_no_formatter(monkeypatch):
    import IPython

    monkeypatch.setattr(IPython, "get_ipython", lambda: None)
    with style.context():
        style.use()  # no shell: nothing to register, no error


def test_top_legend_takes_fewer_columns_when_its_labels_are_long():
    short = style.legend_outside(_figure(["a", "b", "c"], legend=False).axes[0])
    assert short._ncols == 3
    fig = _figure([f"a rather long label, number {k}, of this legend" for k in range(3)], legend=False)
    legend = style.legend_outside(fig, ncols=3)
    assert legend._ncols < 3
    renderer = fig.canvas.get_renderer()
    assert legend.get_window_extent(renderer).width <= fig.bbox.width
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        style.figure_png(fig)  # not cut off
