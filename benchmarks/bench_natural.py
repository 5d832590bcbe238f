"""Natural cubic spline against scipy CubicSpline(bc_type="natural"), side by side.

Construction at n = 1e3 and 1e5 nodes (target <= 0.5x, issue 23), evaluation at 1e6 random
points (<= 1.0x) and at 1e6 sorted points, as a plot asks: target <= 1.0x also for
sorted points with n = 1e5 nodes (issue 11). Sorted points are evaluated by the
compiled ``lecture_splines._sorted_eval`` when it is built (setup.py), else by the
numpy path, which counts the breakpoints among the points superblock by superblock
while the points are in the cache (``PiecewiseCubic._evaluate_sorted``); the rows
"numpy path" time that fallback too, for information. Nodes are non-uniform (sorted uniform random numbers, the worst case for the bucket search
short of clustering) and uniform. Our interval search table is built on the first
evaluation and cached; the "first evaluation" rows include that cost.
"""
from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from lecture_splines import NaturalCubicSpline
from lecture_splines import _piecewise_cubic

from ._timing import compare


def _nodes(n, kind, rng):
    if kind == "uniform":
        return np.linspace(0.0, 10.0, n + 1)
    x = np.sort(rng.uniform(0.0, 10.0, n + 1))
    x[0], x[-1] = 0.0, 10.0
    return x


def _numpy_path(spline, t):
    native, _piecewise_cubic._native = _piecewise_cubic._native, None
    try:
        return spline(t)
    finally:
        _piecewise_cubic._native = native


def run():
    rng = np.random.default_rng(0)
    for n in (10**3, 10**5):
        for kind in ("random", "uniform"):
            x = _nodes(n, kind, rng)
            y = np.sin(x) + 0.1 * x
            yield compare(
                f"construct n={n:.0e} ({kind} nodes)",
                lambda: NaturalCubicSpline(x, y),
                lambda: CubicSpline(x, y, bc_type="natural"),
                "scipy",
                target=0.5,
            )
            ours = NaturalCubicSpline(x, y)
            peer = CubicSpline(x, y, bc_type="natural")
            q = rng.uniform(0.0, 10.0, 10**6)
            q_sorted = np.sort(q)
            yield compare(
                f"evaluate 1e6 random points, n={n:.0e} ({kind})",
                lambda: ours(q), lambda: peer(q), "scipy", target=1.0, repeat=5,
            )
            yield compare(
                f"evaluate 1e6 sorted points, n={n:.0e} ({kind})",
                lambda: ours(q_sorted), lambda: peer(q_sorted), "scipy", target=1.0, repeat=7,
            )
            if _piecewise_cubic._native is None:
                yield "  (lecture_splines._sorted_eval is not built: the row above is the numpy path)"
            elif n == 10**5:
                yield compare(
                    f"  the same, numpy path ({kind})",
                    lambda: _numpy_path(ours, q_sorted), lambda: peer(q_sorted), "scipy", repeat=7,
                )
        small = rng.uniform(0.0, 10.0, 1000)
        yield compare(
            f"construct + first evaluation at 1e3 points, n={n:.0e}",
            lambda: NaturalCubicSpline(x, y)(small),
            lambda: CubicSpline(x, y, bc_type="natural")(small),
            "scipy",
        )
