"""Grading a class: seconds per graded notebook, sandboxed, against executing it with nbclient.

A made-up class of BENCH_GRADING_STUDENTS (default 4) all-correct submissions of
assignment 01 is graded by ``grade_class`` with one job and with every core,
alternately BENCH_GRADING_REPEAT (default 2) times; the best of each is reported.
Reported:

- per notebook inside a grader (the sandboxed run, the trusted checks, nbgrader's
  autograde bookkeeping and generate_feedback) against executing the same submitted
  notebook with nbclient, unsandboxed (a kernel start plus all its cells; grading leaves
  out the ungraded ``demo`` cells); the goal for the wall time per notebook on all
  cores is at most 1.5x;
- the wall time of the whole class with 1 job and with N jobs (the speed-up), which
  includes the fixed cost of making the course (generate_assignment) once.

Slow (a minute or more): run it alone with ``python -m benchmarks grading``.
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

import nbformat

from ._timing import Row

ASSIGNMENT = "01_natural_cubic_spline"
NOTEBOOK = f"{ASSIGNMENT}_exercises.ipynb"


def _class(root: Path, n: int) -> Path:
    from lecture_splines.teaching import course

    src = nbformat.read(course.SOURCE / ASSIGNMENT / NOTEBOOK, 4)
    sol = {c.metadata["nbgrader"]["grade_id"]: course.solution_notebook(
               nbformat.v4.new_notebook(cells=[c])).cells[0].source
           for c in src.cells if c.metadata.get("nbgrader", {}).get("solution")}
    for i in range(n):
        nb = nbformat.read(course.EXERCISES / NOTEBOOK, 4)
        for c in nb.cells:
            gid = c.metadata.get("nbgrader", {}).get("grade_id")
            if gid in sol:
                c.source = sol[gid]
        folder = root / f"s{i:03d}" / ASSIGNMENT
        folder.mkdir(parents=True)
        nbformat.write(nb, folder / NOTEBOOK)
    return root


def _nbclient_seconds(path: Path) -> float:
    from nbclient import NotebookClient

    nb = nbformat.read(path, 4)
    t0 = time.perf_counter()
    NotebookClient(nb, kernel_name="python3", timeout=120,
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    return time.perf_counter() - t0


def run():
    from lecture_splines.teaching.grade import grade_class

    n = int(os.environ.get("BENCH_GRADING_STUDENTS", "4"))
    repeat = int(os.environ.get("BENCH_GRADING_REPEAT", "2"))
    cores = os.cpu_count() or 1
    runs = {1: [], cores: []}
    peers = []
    with tempfile.TemporaryDirectory(prefix="ls-bench-grade-") as tmp:
        tmp = Path(tmp)
        for r in range(repeat):  # alternately, so that load drift hits both
            for jobs in runs:
                runs[jobs].append(grade_class(_class(tmp / f"r{r}j{jobs}", n), jobs=jobs,
                                              log=lambda *a: None))
            sample = tmp / f"r{r}j1" / "s000" / ASSIGNMENT / NOTEBOOK
            peers.append(_nbclient_seconds(sample))
    one = min(runs[1], key=lambda s: s["seconds"])
    many = min(runs[cores], key=lambda s: s["seconds"])
    peer = min(peers)
    inside = sorted(one["per_notebook"])[len(one["per_notebook"]) // 2]
    yield Row(f"graded notebook, sandboxed (run + checks + feedback), median of {n}", inside,
              peer, "nbclient run")
    yield Row(f"class of {n}: wall per notebook, 1 job", one["seconds"] / n, peer, "nbclient run")
    yield Row(f"class of {n}: wall per notebook, {many['jobs']} jobs (sandboxed)",
              many["seconds"] / n, peer, "nbclient run", target=1.5)
    yield (f"parallel speed-up, {many['jobs']} jobs vs 1: "
           f"{one['seconds'] / many['seconds']:.2f}x  (wall {one['seconds']:.1f} s -> "
           f"{many['seconds']:.1f} s for {n} notebooks; {cores} cores)")


if __name__ == "__main__":
    for line in run():
        print(line if isinstance(line, str) else line.line())
    sys.exit(0)
