"""Task data seeded from the student's id: neighbours get different numbers.

Each topic has one function, ``natural(student_id)``, ``catmull_rom(student_id)``,
``bspline(student_id)`` and ``pia(student_id)``, returning a :class:`TaskData`
(attribute access, printed as the task's data). The seed is a SHA-256 of the topic
and the id (:func:`seed`), never Python's salted ``hash()``, so the same id gives
the same numbers on every machine and in every session.

While ``nbgrader autograde`` runs a submission its working directory is
``autograded/<student_id>/<assignment>/``; there the id is taken from that folder
(:func:`grading_student_id`), whatever id the notebook typed, so a copied notebook
is graded with its submitter's own numbers.

>>> d = natural("s123456")
>>> d == natural("s123456"), d == natural("s123457")
(True, False)
>>> seed("natural", "s1") == seed("natural", "s1 ")  # ids are stripped
True
"""
from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np

from ..i18n import gettext as _

__all__ = ["EXAMPLE_ID", "TaskData", "bspline", "catmull_rom", "grading_student_id",
           "natural", "pia", "seed", "student_id"]

#: Used while the notebook's STUDENT_ID is still ``...`` (the numbers are an example).
EXAMPLE_ID = "example"


class TaskData(dict):
    """The data of one assignment: a dict with attribute access; shows as a table."""

    __getattr__ = dict.__getitem__

    def __repr__(self) -> str:
        who = self.get("student_id", "?")
        # TRANSLATORS: the heading of the task data shown under the setup cell; {id} is the
        # student id in quotes (or 'example' while STUDENT_ID is still ...)
        lines = [_("task data for student id {id}:").format(id=repr(who))]
        for key, value in self.items():
            if key == "student_id":
                continue
            lines.append(f"  {key} = {_show(value)}")
        return "\n".join(lines)

    __str__ = __repr__


def _show(value) -> str:
    if isinstance(value, tuple):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def seed(topic: str, student_id: str) -> int:
    """A 64-bit seed from ``topic`` and ``student_id`` (SHA-256; stable everywhere)."""
    if not isinstance(student_id, str):
        raise TypeError(f"student_id must be a str, got {type(student_id).__name__}")
    digest = hashlib.sha256(f"lecture-splines/{topic}/{student_id.strip()}".encode()).digest()
    return int.from_bytes(digest[:8], "little")


def grading_student_id(cwd: Path | None = None) -> str | None:
    """The student id when nbgrader autograde runs the notebook, else None.

    nbgrader executes ``autograded/<student_id>/<assignment>/<notebook>.ipynb`` with that
    folder as the working directory.
    """
    cwd = Path.cwd() if cwd is None else Path(cwd)
    if len(cwd.parts) >= 3 and cwd.parent.parent.name == "autograded":
        return cwd.parent.name
    return None


def student_id(typed) -> str:
    """The id whose numbers the tasks use: nbgrader's when grading, else ``typed``
    (``...`` or an empty string: :data:`EXAMPLE_ID`)."""
    grading = grading_student_id()
    if grading is not None:
        return grading
    if typed is ... or typed is None or not str(typed).strip():
        return EXAMPLE_ID
    return str(typed).strip()


def _rng(topic, typed):
    sid = student_id(typed)
    return sid, np.random.default_rng(seed(topic, sid))


def _tension(rng, low=1, high=15000) -> float:
    """A tension with four decimals in (0, 1.5), never the classic 0.5 (14 998 values)."""
    while True:
        k = int(rng.integers(low, high))
        if k != 5000:
            return k / 10000


def natural(typed_id) -> TaskData:
    """Data of the natural-spline assignment: ``n`` pieces (task 1, 10..20009), three
    consecutive nodes ``xi`` with values ``yi`` for row i (task 2, unequal steps 1..9,
    values -9..9), nodes ``x`` with unequal integer steps and values ``y`` (tasks 3-5),
    ``at`` beyond the last node."""
    sid, rng = _rng("natural", typed_id)
    n = int(rng.integers(10, 20010))
    while True:
        steps = rng.integers(1, 4, size=3)
        if len(set(steps.tolist())) >= 2:  # unequal steps: swapping h's is detectable
            break
    x = tuple(int(v) for v in np.concatenate([[0], np.cumsum(steps)]) + int(rng.integers(-2, 3)))
    while True:
        y = tuple(int(v) for v in rng.integers(-3, 4, size=4))
        if len(set(np.diff(y) / steps)) > 1:  # not on one line (else all c_i are 0)
            break
    at = x[-1] + int(rng.integers(1, 3))
    while True:
        h = rng.integers(1, 10, size=2)
        if h[0] != h[1]:
            break
    x0 = int(rng.integers(-5, 6))
    xi = (x0, x0 + int(h[0]), x0 + int(h[0] + h[1]))
    while True:
        yi = tuple(int(v) for v in rng.integers(-9, 10, size=3))
        if (yi[2] - yi[1]) * h[0] != (yi[1] - yi[0]) * h[1]:  # a nonzero right-hand side
            break
    return TaskData(student_id=sid, n=n, xi=xi, yi=yi, x=x, y=y, at=at)


def catmull_rom(typed_id) -> TaskData:
    """Data of the Catmull-Rom assignment: the tension ``tau`` (four decimals in (0, 1.5),
    not 0.5) for c2, c3 and M(tau) (tasks 1-3) and the curve (task 5), ``u`` (two
    decimals) and ``tau_b`` for the basis values (task 4), ``points`` and the parameter
    ``t`` on the segment from points[1] to points[2] (task 5)."""
    sid, rng = _rng("catmull_rom", typed_id)
    tau = _tension(rng)
    tau_b = _tension(rng)
    u = int(rng.integers(1, 100)) / 100
    while True:
        pts = rng.integers(-4, 5, size=(5, 2))
        if np.all(np.linalg.norm(np.diff(pts, axis=0), axis=1) > 0):
            break
    points = tuple(tuple(int(v) for v in p) for p in pts)
    t = 1 + float(rng.choice([0.25, 0.5, 0.75]))
    return TaskData(student_id=sid, tau=tau, u=u, tau_b=tau_b, points=points, t=t)


_STEPS = ((3, 4), (4, 3), (5, 0), (0, 5), (6, 8), (8, 6), (5, 12), (12, 5), (0, 3), (4, 0))


def bspline(typed_id) -> TaskData:
    """Data of the global-interpolation assignment: five ``points`` whose chords have
    whole lengths (so the chord parameters are fractions, tasks 1, 3, 4), seven
    parameters ``params`` (task 2) and the row ``k`` (task 3)."""
    sid, rng = _rng("bspline", typed_id)
    while True:
        idx = rng.integers(0, len(_STEPS), size=4)
        signs = rng.choice([-1, 1], size=(4, 2))
        steps = np.array([_STEPS[i] for i in idx]) * signs
        pts = np.concatenate([[[0, 0]], np.cumsum(steps, axis=0)]) + rng.integers(-3, 4, size=2)
        if len({tuple(p) for p in pts.tolist()}) == 5:
            break
    points = tuple(tuple(int(v) for v in p) for p in pts)
    inner = np.sort(rng.choice(np.arange(1, 20), size=5, replace=False)) / 20
    params = (0.0,) + tuple(float(v) for v in inner) + (1.0,)
    k = int(rng.integers(1, 4))
    return TaskData(student_id=sid, points=points, params=params, k=k)


def pia(typed_id) -> TaskData:
    """Data of the PIA assignment: seven ``points`` (x increasing) and the reduction
    ``factor`` of task 3, chosen so that rho rounded to 3 digits gives the same count."""
    sid, rng = _rng("pia", typed_id)
    from .. import pia as _pia

    factor = float(rng.choice([1e-3, 1e-4, 1e-6]))
    while True:
        xs = np.concatenate([[0], np.cumsum(rng.integers(1, 4, size=6))])
        ys = rng.integers(0, 7, size=7) / 2
        points = tuple((int(a), float(b)) for a, b in zip(xs, ys))
        rho = _pia.pia_spectrum(np.asarray(points, dtype=float)).rho
        ratio = math.log(factor) / math.log(rho)
        rounded = math.log(factor) / math.log(round(rho, 3))
        if math.ceil(ratio) == math.ceil(rounded) and ratio - math.floor(ratio) > 0.05:
            break
    return TaskData(student_id=sid, points=points, factor=factor)
