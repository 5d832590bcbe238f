"""Input checks shared by every algorithm.

Each check raises ``ValueError`` (or ``TypeError``) naming the argument and what was
wrong, so that bad input never turns into a wrong answer or a stray
ZeroDivisionError / IndexError / LinAlgError deep inside an algorithm.
"""
from __future__ import annotations

import numbers
import numpy as np

__all__ = [
    "as_real_array",
    "as_points",
    "check_finite",
    "check_strictly_increasing",
    "check_non_decreasing",
    "check_choice",
    "check_int",
    "check_real",
    "check_nu",
    "chord_lengths",
    "exponent",
    "times_pow2",
]


def as_real_array(value, name: str) -> np.ndarray:
    """``value`` as a float array; TypeError for anything that is not real numbers."""
    if type(value) is np.ndarray and value.dtype == _F64:
        return value  # (what the checks below would return, without their cost)
    try:
        arr = np.asarray(value)
    except Exception as exc:  # ragged lists and the like
        raise ValueError(f"{name} must be an array of real numbers ({exc})") from None
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.number) or arr.dtype == bool
    ):
        raise TypeError(f"{name} must be an array of real numbers, got dtype {arr.dtype}")
    if np.iscomplexobj(arr):
        raise TypeError(f"{name} must be real, got complex values")
    return arr.astype(float, copy=False)


_F64 = np.dtype(np.float64)


def check_finite(arr: np.ndarray, name: str) -> None:
    """ValueError naming the first NaN or infinite entry of ``arr``."""
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        where = idx[0] if len(idx) == 1 else idx
        raise ValueError(f"{name} must be finite; {name}[{where}] = {arr[idx]}")


def as_points(points, name: str = "points", min_count: int = 2) -> np.ndarray:
    """A finite 2-D array (count, dimension) with at least ``min_count`` rows."""
    arr = as_real_array(points, name)
    if arr.ndim != 2:
        raise ValueError(
            f"{name} must be a 2-D array of shape (count, dimension), got shape {arr.shape}"
        )
    if arr.shape[1] < 1:
        raise ValueError(f"{name} must have dimension d >= 1, got shape {arr.shape}")
    if arr.shape[0] < min_count:
        raise ValueError(
            f"{name} must have at least {min_count} rows, got {arr.shape[0]}"
        )
    check_finite(arr, name)
    return arr


def check_strictly_increasing(x: np.ndarray, name: str = "x") -> None:
    """ValueError naming the first pair that is not strictly increasing."""
    steps = np.diff(x)
    bad = np.flatnonzero(~(steps > 0))
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{i + 1}] = {x[i + 1]} "
            f"follows {name}[{i}] = {x[i]}"
        )


def check_non_decreasing(x: np.ndarray, name: str) -> None:
    """ValueError naming the first pair that decreases (knot vectors, parameters)."""
    bad = np.flatnonzero(np.diff(x) < 0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name} must be non-decreasing; {name}[{i + 1}] = {x[i + 1]} "
            f"follows {name}[{i}] = {x[i]}"
        )


def check_choice(value, name: str, choices) -> str:
    """``value`` if it is one of ``choices``; ValueError listing them otherwise."""
    if not isinstance(value, str) or value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {listed}; got {value!r}")
    return value


def check_int(value, name: str, minimum: int | None = None) -> int:
    """An integer (bools refused) not below ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return value


def check_real(value, name: str) -> float:
    """A finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    return value


def check_nu(nu, maximum: int) -> int:
    """Derivative order 0..maximum."""
    nu = check_int(nu, "nu")
    if not 0 <= nu <= maximum:
        raise ValueError(f"nu must be between 0 and {maximum}, got {nu}")
    return nu


def exponent(value: float) -> int:
    """e with 2^(e-1) <= value < 2^e (0 for value 0): dividing by 2^e is exact.

    The scale of a set of numbers as a power of two, for normalizing data without
    rounding (and so without making any result depend on the data's units).
    """
    return int(np.frexp(value)[1]) if value > 0 else 0


def times_pow2(a, k: int, out=None):
    """``a * 2**k``, exactly as ``np.ldexp(a, k)`` (both are correctly rounded).

    A multiplication by the float 2.0**k when that is a normal number (vectorized,
    several times faster than ldexp's per-element call); ldexp otherwise.
    """
    k = int(k)
    if k == 0:
        if out is None:
            return np.array(a, dtype=float)
        np.copyto(out, a)
        return out
    if -1022 <= k <= 1023:
        return np.multiply(a, 2.0**k, out=out)
    return np.ldexp(a, k, out=out)


# Squared chord lengths within [_TINY2, _HUGE2] neither underflowed nor overflowed
# (with margin for the sum over coordinates): the plain formula is exact enough.
_TINY2, _HUGE2 = 2.0**-960, 2.0**960


def chord_lengths(points: np.ndarray):
    """(d, e): the chord lengths |p_k - p_{k-1}|_2, k = 1..n, are d * 2^e.

    Neither overflows nor underflows for any finite points. The plain sqrt of the
    sum of squares (e = 0) when every square is well inside the floating-point range
    (the common case, one pass to check); otherwise the points are first divided by
    a power of two 2^e ~ max |p| (exact), so that the differences cannot overflow,
    and each difference by a power of two ~ its largest component before squaring
    (as np.hypot does), so that no square underflows. d[k - 1] is 0 exactly when
    the two points are equal (up to differences below 2^-1074 of max |p|).
    """
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        dP = points[1:] - points[:-1]
        d = _squared_norms(dP)
        if d.size == 0 or (_TINY2 <= d.min() and d.max() <= _HUGE2):
            return np.sqrt(d, out=d), 0
    e = exponent(float(np.max(np.abs(points))))
    dP = np.ldexp(points[1:], -e) - np.ldexp(points[:-1], -e)
    eb = np.frexp(np.max(np.abs(dP), axis=1))[1]  # per chord: its largest component
    d = np.sqrt(_squared_norms(np.ldexp(dP, -eb[:, None])))
    return np.ldexp(d, eb), e


def _squared_norms(dP):
    """Row sums of squares (``dP`` is a fresh array; the plane squares it in place)."""
    if dP.shape[1] == 2:  # the plane: x^2 + y^2, the same sum einsum forms, fewer calls
        np.multiply(dP, dP, out=dP)
        return dP[:, 0] + dP[:, 1]
    return np.einsum("ij,ij->i", dP, dP)
