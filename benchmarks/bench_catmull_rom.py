"""Catmull-Rom: ours vs ``splines.CatmullRom(P, alpha=0)`` (same curve for tau = 0.5
on the interior segments; the ends differ, which does not change the work).

``python -m benchmarks catmull_rom``
"""
from __future__ import annotations

import numpy as np
import splines

from lecture_splines import CatmullRom

from ._timing import compare

N_POINTS = 1_000
N_PARAMS = 20_000


def run():
    rng = np.random.default_rng(2024)
    P = np.cumsum(rng.normal(size=(N_POINTS, 2)), axis=0)
    t = rng.uniform(0, N_POINTS - 1, size=N_PARAMS)  # random order: no sorted-query help
    ours = CatmullRom(P, 0.5)
    peer = splines.CatmullRom(P, alpha=0)

    yield compare(
        f"evaluate {N_POINTS} points 2-D at {N_PARAMS} t",
        lambda: ours(t),
        lambda: peer.evaluate(t),
        "splines",
        target=1 / 250,  # issue 23: >= 250x faster
        repeat=3,
    )
    yield compare(
        f"first derivative {N_POINTS} points 2-D at {N_PARAMS} t",
        lambda: ours(t, nu=1),
        lambda: peer.evaluate(t, 1),
        "splines",
        target=0.01,
        repeat=3,
    )
    yield compare(
        f"construct from {N_POINTS} points 2-D",
        lambda: CatmullRom(P, 0.5),
        lambda: splines.CatmullRom(P, alpha=0),
        "splines",
        target=0.1,
    )
