"""Piecewise polynomials in local coordinates, evaluated by Horner's rule.

Every curve in the package ends as a table ``coef[j, k, ...]`` of power-basis
coefficients, piece ``j``, power ``k`` of the local variable (``u`` for curves,
``x - x_j`` for functions). One vectorized evaluator serves them all, so the hot
path is a handful of elementwise numpy operations (no tall-skinny matrix
products, which OpenBLAS threads badly).
"""
from __future__ import annotations

import numpy as np


def derivative_coefficients(coef: np.ndarray, nu: int) -> np.ndarray:
    """Coefficients of the ``nu``-th derivative along axis 1 (powers)."""
    for _ in range(nu):
        k = coef.shape[1]
        if k == 1:
            return np.zeros_like(coef)
        powers = np.arange(1, k, dtype=float).reshape((1, k - 1) + (1,) * (coef.ndim - 2))
        coef = coef[:, 1:] * powers
    return coef


def horner(coef: np.ndarray, piece: np.ndarray, s: np.ndarray, nu: int = 0) -> np.ndarray:
    """Evaluate piece ``piece[m]`` of ``coef`` at local ``s[m]`` (the plain reference).

    Hot paths build a :func:`power_major` table once and call :func:`horner_rows`.

    ``coef`` has shape (pieces, powers, *trailing); ``piece`` and ``s`` are 1-D of
    equal length. Returns shape (len(s), *trailing).
    """
    c = derivative_coefficients(coef, nu)
    if c.ndim > 2:
        s = s.reshape(s.shape + (1,) * (c.ndim - 2))
    # Gather one power at a time: cheaper than copying the whole (m, powers, ...) block.
    out = c[piece, -1]
    for k in range(c.shape[1] - 2, -1, -1):
        out = out * s
        out += c[piece, k]
    return out


def power_major(coef: np.ndarray, nu: int = 0) -> np.ndarray:
    """The ``nu``-th derivative's table stored power-major: shape (powers, pieces, ...).

    Built once per curve and derivative order, for :func:`horner_rows`.
    """
    c = derivative_coefficients(coef, nu)
    return np.ascontiguousarray(np.moveaxis(c, 1, 0))


def horner_rows(by_power: np.ndarray, piece: np.ndarray, s: np.ndarray) -> np.ndarray:
    """:func:`horner` on a :func:`power_major` table: the fast path.

    ``take`` of whole rows from one contiguous (pieces, ...) table per power is
    about 4x faster than the fancy index ``coef[piece, k]`` (measured, 2e4 random
    parameters); ``tests/test_ppoly.py`` holds the two equal.
    """
    if by_power.ndim > 2:
        s = s.reshape(s.shape + (1,) * (by_power.ndim - 2))
    out = by_power[-1].take(piece, axis=0)
    for k in range(len(by_power) - 2, -1, -1):
        out *= s
        out += by_power[k].take(piece, axis=0)
    return out


def bucket_table(breaks: np.ndarray, a: float, b: float, per_breakpoint: int = 4, max_load: int = 8):
    """The table of :func:`locate` for sorted ``breaks`` in (about) [a, b], or False.

    Uniform buckets over [a, b], ``per_breakpoint`` of them per breakpoint:
    bucket(t) = clip(floor((t - a) * scale), 0, top). False (use np.searchsorted)
    when [a, b] gives no finite positive scale, there are no breakpoints, or some
    bucket holds more than ``max_load`` breakpoints (strongly clustered breakpoints).
    """
    count = per_breakpoint * breaks.size
    if count == 0:
        return False
    scale = count / (b - a)
    if not np.isfinite(scale) or scale <= 0:
        return False
    top = count - 1
    # Exactly the operations locate applies to the points (monotone map).
    j = np.subtract(breaks, a)
    j *= scale
    bucket = np.empty(breaks.size, dtype=np.intp)
    np.clip(j, 0, top, out=bucket, casting="unsafe")
    per_bucket = np.bincount(bucket, minlength=count)
    load = int(per_bucket.max())
    if load > max_load:
        return False
    start = np.cumsum(per_bucket) - per_bucket
    padded = np.append(breaks, np.inf)  # padded[p] = the next breakpoint not counted
    return a, scale, top, start, padded, load


def locate(table, breaks: np.ndarray, t: np.ndarray) -> np.ndarray:
    """#(breaks <= t) for each (finite) point of the 1-D ``t``, exactly.

    ``table`` from :func:`bucket_table`. Uniform buckets over [a, b]:
    bucket(t) = clip(floor((t - a) * scale)) is monotone in t (each floating-point
    step is), so every breakpoint in a lower bucket is <= t and every one in a
    higher bucket is > t. Starting from the count of breakpoints below t's bucket,
    at most ``load`` comparisons with the breakpoints inside the bucket finish the
    count. Same answer as ``np.searchsorted(breaks, t, side="right")``, bit for bit,
    in O(1) per point instead of a binary search's cache misses.
    """
    if table is False:
        return np.searchsorted(breaks, t, side="right")
    a, scale, top, start, padded, load = table
    j = np.subtract(t, a)
    j *= scale
    piece = np.empty(t.size, dtype=np.intp)
    np.clip(j, 0, top, out=piece, casting="unsafe")  # truncation = floor for j >= 0
    np.take(start, piece, out=piece)
    for _ in range(load):
        piece += np.take(padded, piece) <= t
    return piece
