"""Run All of every topic notebook (00-06) against a minimal notebook, side by side.

The target (issue 23; 3x in issue 12): Run All from a fresh kernel takes at most 2x the time of a
minimal notebook that imports numpy, sympy, matplotlib and lecture_splines and draws
one figure. The minimal notebook is written to a temp dir here. Each run starts a
fresh kernel (nbclient, the ``python3`` kernel of this environment) and executes every
cell; the time counted is kernel start + all cells + the kernel's exit (nbclient waits for
the process to end, checking every 0.1 s), as a student's "Restart Kernel and Run All"
takes after a first Run All (the restart waits for the old kernel's exit). Ours and the
minimal notebook run alternately (so load drift hits both); the ratio is
min(ours) / min(minimal).

``python -m benchmarks notebooks`` (all) or
``python -m benchmarks.bench_notebooks 06`` (notebooks whose name contains 06);
``python -m benchmarks.bench_notebooks --cells 06`` prints where the time goes (the
slowest cells of one run), ``--gc 06`` every full garbage collection of one run (the cell it
fell in, its time, the objects it freed; ``--gc minimal`` for the minimal notebook). Set
``BENCH_NOTEBOOK_REPEAT`` for more than 3 runs each. Each row also gives the range of
the run-by-run ratios (each run of ours over the minimal run after it): rows whose
range spans 2x pass or miss with the machine's drift.
"""
from __future__ import annotations

import ast
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
TOPICS = sorted(p.name for p in NOTEBOOKS.glob("0[0-6]_*.ipynb"))
TARGET = 2.0  # issue 23 (was 3x, issue 12)

MINIMAL_CELLS = [
    "%matplotlib inline\n"
    "import matplotlib.pyplot as plt\n"
    "import numpy as np\n"
    "import sympy as sp\n"
    "import lecture_splines",
    "x = np.linspace(0, 1, 101)\n"
    "fig, ax = plt.subplots()\n"
    "ax.plot(x, np.sin(2 * np.pi * x))\n"
    "plt.show()",
]


def minimal_notebook(directory: Path) -> Path:
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(src) for src in MINIMAL_CELLS]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = Path(directory) / "minimal.ipynb"
    nbformat.write(nb, path)
    return path


def _execute(nb, directory: Path, timeout: int = 600, record_timing: bool = False) -> float:
    """Seconds for a fresh kernel to start and run every cell of ``nb`` (in place) in ``directory``."""
    client = NotebookClient(
        nb, kernel_name="python3", timeout=timeout, store_widget_state=False,
        resources={"metadata": {"path": str(directory)}}, record_timing=record_timing,
    )
    t0 = time.perf_counter()
    client.execute(stderr=subprocess.DEVNULL)  # no kernel start-up warnings
    return time.perf_counter() - t0


def _topic(name: str) -> Path:
    """The topic notebook whose name contains ``name``."""
    (path,) = [NOTEBOOKS / n for n in TOPICS if name in n]
    return path


def run_notebook(path: Path, timeout: int = 600, cells: list | None = None) -> float:
    """Seconds for a fresh kernel to start and run every cell of ``path``.

    With ``cells`` (a list), append (seconds, cell index, first source line) per code cell.
    """
    nb = nbformat.read(path, as_version=4)
    total = _execute(nb, path.parent, timeout, record_timing=cells is not None)
    if cells is not None:
        from datetime import datetime

        for i, cell in enumerate(nb.cells):
            timing = cell.metadata.get("execution", {})
            if cell.cell_type == "code" and "iopub.status.busy" in timing:
                start = datetime.fromisoformat(timing["iopub.status.busy"].replace("Z", "+00:00"))
                end = datetime.fromisoformat(timing["shell.execute_reply"].replace("Z", "+00:00"))
                first = cell.source.strip().splitlines()[0] if cell.source.strip() else ""
                cells.append(((end - start).total_seconds(), i, first[:60]))
    return total


def profile(name: str, top: int = int(os.environ.get("BENCH_TOP_CELLS", "8"))):
    """The slowest code cells of one Run All of the notebook whose name contains ``name``."""
    path = _topic(name)
    cells: list = []
    total = run_notebook(path, cells=cells)
    yield f"{path.name}: {total:.2f} s in all (kernel start included), {sum(c[0] for c in cells):.2f} s in cells"
    for seconds, i, first in sorted(cells, reverse=True)[:top]:
        yield f"  cell {i:3d} {seconds:6.2f} s  {first}"


# Put first in the notebook: records each generation-2 (full) collection in the kernel.
_GC_PROBE = """\
import gc as _gc, time as _time
_ls_full = []; _ls_cell = [-1]; _ls_t0 = [0.0]
def _ls_gc(phase, info):
    if info["generation"] == 2:
        if phase == "start":
            _ls_t0[0] = _time.perf_counter()
        else:
            _ls_full.append((_ls_cell[0], _time.perf_counter() - _ls_t0[0], info["collected"]))
_gc.callbacks.append(_ls_gc)
get_ipython().events.register("pre_run_cell", lambda info: _ls_cell.__setitem__(0, _ls_cell[0] + 1))
"""


def gc_profile(name: str):
    """Every full garbage collection of one Run All of the notebook whose name contains
    ``name`` (or of the minimal notebook): the code cell it fell in, its time, what it freed."""
    with tempfile.TemporaryDirectory() as tmp:
        path = minimal_notebook(Path(tmp)) if name == "minimal" else _topic(name)
        nb = nbformat.read(path, as_version=4)
        code = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"]
        nb.cells.insert(0, nbformat.v4.new_code_cell(_GC_PROBE))
        nb.cells.append(nbformat.v4.new_code_cell(
            "_gc.callbacks.remove(_ls_gc); print(repr(_ls_full), len(_gc.get_objects()))"))
        _execute(nb, path.parent)
        text = "".join(o.get("text", "") for o in nb.cells[-1].outputs)
        full, _, objects = text.strip().rpartition(" ")
        rows = ast.literal_eval(full)
        yield (f"{path.name}: {len(rows)} full collections, {sum(r[1] for r in rows):.2f} s; "
               f"{int(objects)} objects tracked at the end")
        for k, seconds, freed in rows:
            where = f"cell {code[k]:3d}" if 0 <= k < len(code) else "after the last cell"
            yield f"  {where}  {seconds * 1e3:6.0f} ms  freed {freed} objects"


def run(names=None, repeat: int | None = None):
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("PYTHONHASHSEED", "0")
    repeat = repeat or int(os.environ.get("BENCH_NOTEBOOK_REPEAT", "3"))
    names = [n for n in TOPICS if not names or any(a in n for a in names)]
    with tempfile.TemporaryDirectory() as tmp:
        minimal = minimal_notebook(Path(tmp))
        run_notebook(minimal)  # warm the file-system caches (imports) once
        for name in names:
            ours, peer = [], []
            for _ in range(repeat):
                ours.append(run_notebook(NOTEBOOKS / name))
                peer.append(run_notebook(minimal))
            ratio = min(ours) / min(peer)
            # Each run of ours over the minimal run right after it: how far the machine's
            # drift moves the ratio (the verdict is on min / min).
            pairs = sorted(a / b for a, b in zip(ours, peer))
            yield (f"Run All {name:<40s} ours {min(ours):6.2f} s  minimal {min(peer):6.2f} s  "
                   f"ratio {ratio:6.3f}x  target <= {TARGET:g}x  {'ok' if ratio <= TARGET else 'MISSED'}"
                   f"  (run by run {pairs[0]:.3f}-{pairs[-1]:.3f}x)")


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--cells"]:
        lines = profile(args[1])
    elif args[:1] == ["--gc"]:
        lines = gc_profile(args[1])
    else:
        lines = run(args)
    for line in lines:
        print(line, flush=True)
