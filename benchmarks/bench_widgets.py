"""Interactive demos (issue 7): kernel-side cost of each callback at the defaults.

The target is the *compute* part of a callback (the numeric API plus the artist
data), <= 5 ms. For information, the whole kernel-side callback is timed too:
compute + set_data + blit (or full draw) + geometry/caption widgets, once with the
static Agg canvas and once with the interactive figure widget, including the frame it
encodes for the browser (as when a browser view is connected). The browser adds the
websocket round trip on top (``python -m benchmarks browser`` measures it).

``python -m benchmarks widgets``
"""
from __future__ import annotations

from lecture_splines.widgets import (
    beyond_curves_ui,
    bspline_interpolation_ui,
    end_conditions_ui,
    catmull_rom_ui,
    interactive_available,
    natural_spline_ui,
    pia_ui,
)
from lecture_splines.widgets._natural import sample_nodes

from ._timing import single

# (topic, factory, slider moved in the callback, the two values it alternates)
CASES = [
    ("catmull_rom", catmull_rom_ui, "tau", (0.45, 0.55)),
    ("natural", natural_spline_ui, "n", (8, 9)),
    ("bspline", bspline_interpolation_ui, "degree", (3, 2)),
    ("pia", pia_ui, "k", (5, 6)),
    # notebook 06: CatmullRom(alpha=0.5) + KochanekBartels; CubicSpline(bc="not-a-knot")
    ("beyond_curves", beyond_curves_ui, "T", (0.0, 0.1)),
    ("end_conditions", end_conditions_ui, "n", (8, 9)),
]


def _alternate(fn, values):
    state = [0]

    def step():
        state[0] ^= 1
        fn(values[state[0]])

    return step


def _set(ui, name):
    return lambda v: setattr(ui.controls[name], "value", v)


def _drag(ui):
    p = ui.points[1]
    return _alternate(lambda dy: ui.drag(1, (p[0], p[1] + dy)), (0.02, -0.02))


def run():
    for topic, factory, name, values in CASES:
        ui = factory(interactive=False)
        yield single(f"{topic}: compute at defaults", ui._compute, target_ms=5)
        if topic == "pia":
            def refit(ui=ui):  # what ω moves and drags pay: a new pia_fit (K = 30)
                ui._fit_key = None
                ui._compute()
            yield single("pia: compute after ω move / drag (new fit)", refit, target_ms=5)
        if topic == "natural":
            def resample(ui=ui):  # what f / n / nodes changes pay
                ui._points = sample_nodes("sin", 8, "uniform")
                ui._compute()
            yield single("natural: compute after n / f / nodes change", resample, target_ms=5)
        if topic == "end_conditions":
            for bc in ("clamped", "periodic"):  # the other solves (clamped: + slopes)
                ui.controls["bc"].value = bc
                yield single(f"end_conditions: compute at defaults, bc={bc}", ui._compute, target_ms=5)

    yield "-- whole kernel-side callback (information) --"
    modes = [("Agg", False)] + ([("widget", True)] if interactive_available() else [])
    for label, interactive in modes:
        for topic, factory, name, values in CASES:
            ui = factory(interactive=interactive)
            if interactive:  # as with a browser view connected: every frame is encoded and sent
                ui.canvas._front_end_ready(1.0)
            yield single(f"{topic}: slider {name} callback, {label}", _alternate(_set(ui, name), values))
            yield single(f"{topic}: drag-release callback, {label}", _drag(ui))
            yield single(f"{topic}: full redraw, {label}", lambda ui=ui: ui.update(full=True), repeat=3)
