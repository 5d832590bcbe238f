"""Interactive demos, one per topic notebook, on one shared toolkit (:mod:`._core`).

=============================  ====================================================
``natural_spline_ui()``        natural cubic spline of f: nodes, error, S', S''
``catmull_rom_ui()``           Catmull-Rom curve: tension τ, end rules, tangents
``bspline_interpolation_ui()`` global B-spline interpolation: degree, parameters,
                               control polygon, knots, basis functions
``pia_ui()``                   progressive-iterative approximation: iterate k, ω
``beyond_curves_ui()``         notebook 06: Catmull-Rom with α (centripetal,
                               chordal) beside a Kochanek-Bartels curve (T, C, B)
``end_conditions_ui()``        notebook 06: cubic spline of f with end condition bc
=============================  ====================================================

Each returns a UI object; show it as the last expression of a cell::

    ui = catmull_rom_ui(points=P)
    ui

Every demo has a checkbox "previous curve" (``show_previous=True`` turns it on): the
curve before the last edit is drawn dotted, so a drag shows what one point controls
(a few segments of a Catmull-Rom curve, all of a natural spline or an interpolating
B-spline). Colours and line styles are :mod:`lecture_splines.style`'s.

Points are dragged with the mouse when anywidget is installed (no ``%matplotlib
widget`` needed; the figure gets its own canvas widget), else the figure is a
static PNG re-rendered after every change. Tests: ``tests/test_widgets.py``
(headless), the browser tests (real JupyterLab).
"""
from ._core import PointEditor, interactive_available
from ._catmull_rom import CatmullRomUI, catmull_rom_ui
from ._natural import NaturalSplineUI, natural_spline_ui
from ._bspline import BSplineInterpolationUI, bspline_interpolation_ui
from ._pia import PIAUI, pia_ui
from ._beyond import BeyondCurvesUI, EndConditionsUI, beyond_curves_ui, clamped_slopes, end_conditions_ui
from ._catmull_rom import LECTURE_POINTS
from ._natural import FUNCTIONS, sample_nodes

__all__ = [
    "BSplineInterpolationUI",
    "BeyondCurvesUI",
    "EndConditionsUI",
    "FUNCTIONS",
    "LECTURE_POINTS",
    "CatmullRomUI",
    "NaturalSplineUI",
    "PIAUI",
    "PointEditor",
    "beyond_curves_ui",
    "bspline_interpolation_ui",
    "catmull_rom_ui",
    "clamped_slopes",
    "end_conditions_ui",
    "interactive_available",
    "natural_spline_ui",
    "pia_ui",
    "sample_nodes",
]
