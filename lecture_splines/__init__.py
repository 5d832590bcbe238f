"""lecture-splines: a Jupyter teaching package for a lecture on cubic splines.

The lecture ("Funkcje sklejane trzeciego stopnia") has three sections and the
package teaches all of them; each formula is derived in :mod:`.symbolic`, turned
into numeric code by :mod:`.codegen`, and held against an independent reference in
``tests/``.

=================================  ==============================================
``NaturalCubicSpline(x, y)``       natural cubic spline of a function (module
                                   :mod:`.natural`)
``CatmullRom(points, tau, ends)``  Catmull-Rom curve with tension tau
                                   (:mod:`.catmull_rom`); ``alpha=0.5``
                                   centripetal, ``alpha=1`` chordal
``KochanekBartels(points, tcb)``   tension-continuity-bias curves
                                   (:mod:`.kochanek_bartels`)
``CubicSpline(x, y, bc, slopes)``  cubic spline with natural / clamped /
                                   not-a-knot / periodic ends
                                   (:mod:`.cubic_spline`)
``BSplineCurve(knots, P, degree)`` B-spline curve (:mod:`.bspline`)
``interpolate_bspline(points)``    global B-spline interpolation, NURBS Book A9.1
``pia_fit(points)``                progressive-iterative approximation (Lin et al.)
``pia_spectrum(points)``           eigenvalues of N, rate rho(I - N), optimal omega
``check_lecture()``                every printed formula of the lecture, checked
``set_language("pl")``             figures, reports and feedback in Polish;
                                   ``yes_no(ok)``: "tak"/"nie" in Polish prose
                                   (:mod:`.i18n`; ``LECTURE_SPLINES_LANG``)
=================================  ==============================================
"""
from . import codegen, symbolic
from .bspline import BSplineCurve, interpolate_bspline
from .catmull_rom import CatmullRom
from .i18n import get_language, pgettext, set_language, tr, yes_no
from .cubic_spline import CubicSpline
from .kochanek_bartels import KochanekBartels
from .lecture_checks import check_lecture
from .natural import NaturalCubicSpline
from .pia import pia_fit, pia_spectrum

__version__ = "0.1.0"

__all__ = [
    "BSplineCurve",
    "CatmullRom",
    "CubicSpline",
    "KochanekBartels",
    "NaturalCubicSpline",
    "check_lecture",
    "codegen",
    "get_language",
    "interpolate_bspline",
    "pia_fit",
    "pgettext",
    "pia_spectrum",
    "set_language",
    "symbolic",
    "tr",
    "yes_no",
]
