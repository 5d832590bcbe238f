"""Global B-spline interpolation and evaluation against scipy and geomdl.

- interpolation: ``interpolate_bspline(Q)`` (parameters + averaged knots + banded
  solve) against ``make_interp_spline(u, Q, k=3, t=knots)`` given the same u and knots
  (so scipy does less work than we do);
- evaluation of a 1e3-control-point cubic at 1e5 random u against scipy's BSpline;
- geomdl (pure Python) at n = 200: interpolation and evaluation.

Targets (issue 23): interpolation <= 0.8x scipy at n = 100 and 1e4, evaluation
<= 0.4x, interpolation >= 1000x faster than geomdl.
"""
from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline

from lecture_splines import interpolate_bspline

from ._timing import compare


def _spiral(n, seed=0):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 6 * np.pi, n))  # uneven spacing
    return np.c_[(1 + t) * np.cos(t), (1 + t) * np.sin(t)]


def run():
    for n in (100, 10_000):
        Q = _spiral(n)
        c = interpolate_bspline(Q, degree=3)
        u, U = c.params, c.knots
        yield compare(
            f"interpolate, cubic, n = {n}",
            lambda: interpolate_bspline(Q, degree=3),
            lambda: make_interp_spline(u, Q, k=3, t=U),
            "scipy make_interp_spline",
            target=0.8,
        )

    rng = np.random.default_rng(1)
    c = interpolate_bspline(_spiral(1000), degree=3)
    ref = BSpline(c.knots, c.control_points, 3)
    x = rng.uniform(0, 1, 100_000)
    c.curve(x)
    yield compare(
        "evaluate 1e3 control points at 1e5 random u",
        lambda: c.curve(x),
        lambda: ref(x),
        "scipy BSpline",
        target=0.4,
    )
    yield compare(
        "evaluate 1e3 control points at 1e5 random u, nu = 1",
        lambda: c.curve(x, nu=1),
        lambda: ref(x, nu=1),
        "scipy BSpline",
    )

    try:
        from geomdl import fitting
    except ImportError:  # pragma: no cover
        yield "geomdl not installed: skipped"
        return
    Q = _spiral(200)
    Ql = Q.tolist()
    yield compare(
        "interpolate, cubic, n = 200",
        lambda: interpolate_bspline(Q, degree=3),
        lambda: fitting.interpolate_curve(Ql, 3),
        "geomdl",
        target=0.001,
        repeat=3,
    )
    c = interpolate_bspline(Q, degree=3)
    g = fitting.interpolate_curve(Ql, 3)
    x = np.linspace(0, 1, 1000)
    xl = x.tolist()
    yield compare(
        "evaluate n = 200 curve at 1000 u",
        lambda: c.curve(x),
        lambda: g.evaluate_list(xl),
        "geomdl",
        target=0.01,
        repeat=3,
    )
