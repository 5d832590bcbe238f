"""Re-execute notebooks from a fresh kernel and store their outputs.

``python -m lecture_splines.teaching.execute_notebooks [PATH ...]`` (``make notebooks``).
Widget state is not stored (new model ids on every run would make noisy diffs);
cells tagged ``raises-exception`` may raise. Each notebook runs in its own folder,
with PYTHONHASHSEED fixed by the Makefile, so outputs are reproducible.
"""
from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient


WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def _tidy_outputs(cell) -> None:
    """Stable stored outputs: one stream output per name in a row, no widget views.

    Widget state is not stored, so a stored widget view points at a model that does
    not exist (and gets a new id on every run); without it a static renderer shows
    the output's static fallback (the demo figure's PNG), which is what it can show anyway.
    """
    tidy = []
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream" and tidy and tidy[-1].get("output_type") == "stream" \
                and tidy[-1].get("name") == out.get("name"):
            tidy[-1]["text"] += out["text"]
            continue
        data = out.get("data")
        if data is not None and WIDGET_VIEW in data:
            del data[WIDGET_VIEW]
            if not data:
                continue
        tidy.append(out)
    cell["outputs"] = tidy


def execute(path: Path, timeout: int = 600) -> None:
    nb = nbformat.read(path, as_version=4)
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3 (ipykernel)",
        "language": "python",
    }
    client = NotebookClient(
        nb,
        kernel_name="python3",
        timeout=timeout,
        resources={"metadata": {"path": str(path.parent)}},
        store_widget_state=False,
        record_timing=False,  # no per-cell timestamps: diffs show only real changes
    )
    client.execute()
    # An error raised while a figure is drawn (after the cell returned) leaves an
    # error output but an "ok" reply, which nbclient lets through: refuse it here.
    for i, cell in enumerate(nb.cells):
        if "raises-exception" in cell.metadata.get("tags", []):
            continue
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                raise RuntimeError(
                    f"{path}: cell {i} stored an error: {out.get('ename')}: {out.get('evalue')}"
                )
    for cell in nb.cells:
        if cell.cell_type == "code":
            _tidy_outputs(cell)
    nb.metadata.pop("widgets", None)
    nbformat.write(nb, path)


def main(argv: list[str]) -> int:
    targets = [Path(a) for a in argv] or [Path("notebooks")]
    paths: list[Path] = []
    for t in targets:
        if t.is_dir():
            paths += sorted(p for p in t.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)
        else:
            paths.append(t)
    for p in paths:
        print(f"executing {p}", flush=True)
        execute(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
