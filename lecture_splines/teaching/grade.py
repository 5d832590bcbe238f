"""Grade a whole class with nbgrader, in parallel, without JupyterHub or network.

``python -m lecture_splines.teaching.grade SUBMISSIONS [--jobs N] [--timeout S]``
(``make grade SUBMISSIONS=DIR JOBS=N``). ``SUBMISSIONS`` holds
``<student_id>/<assignment>/<notebook>.ipynb`` (nbgrader's ``submitted/`` layout, as an
LMS export or JupyterHub's collection gives it). The result:

- ``SUBMISSIONS/grades.csv``: nbgrader's export columns, one row per student and
  assignment (an assignment a student did not hand in scores 0, as in ``nbgrader
  export``);
- ``SUBMISSIONS/feedback/<student_id>/<assignment>/<notebook>.html``: nbgrader's
  feedback, one page per notebook.

The Polish edition: ``--language pl`` (``make grade ... EDITION=pl``) grades against
``assignments/pl/source``, so the feedback is in Polish.

How: one nbgrader course is made from ``assignments/source`` (``generate_assignment``
fills its gradebook). The submissions are dealt round-robin into ``N`` shards; each
shard is a copy of that course in its own temporary folder with its own SQLite
gradebook, graded by its own process (``autograde``, then ``generate_feedback``), so
no two processes ever write one gradebook. The shards' scores are merged into the CSV. Cells tagged ``demo`` (the interactive
demos) are not run while grading.

Bounds: nbgrader runs a cell at most ``--timeout`` seconds (then interrupts it and
moves on); a shard as a whole gets a budget of ``120 s + 4 timeout`` per notebook
and is killed beyond it, its remaining submissions then score 0 with a note. The shard
processes run with their temporary folder as working directory and HOME. The
checkers never evaluate an answer string (see :mod:`._parse`); code that a student
writes into an answer cell *is* run by nbgrader, as always with nbgrader: grade
untrusted classes inside a container or as an unprivileged user.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import course

__all__ = ["CSV_COLUMNS", "find_submissions", "grade_class"]

#: The columns of ``nbgrader export`` (CsvExportPlugin), in its order.
CSV_COLUMNS = ("assignment", "duedate", "timestamp", "student_id", "last_name", "first_name",
               "email", "raw_score", "late_submission_penalty", "score", "max_score")
_SKIP = {"feedback", "grades.csv"}


def _safe_name(name: str) -> bool:
    return bool(name) and not name.startswith((".", "_")) and name not in _SKIP \
        and all(ch.isalnum() or ch in "-_.@+" for ch in name)


def find_submissions(submissions: Path, known: set[str]) -> tuple[list[tuple[str, str]], list[str]]:
    """([(student_id, assignment)], [notes on what was skipped]) in ``submissions``."""
    submissions = Path(submissions)
    if not submissions.is_dir():
        raise ValueError(f"SUBMISSIONS must be a folder of <student_id>/<assignment>/ "
                         f"folders; {submissions} is not a folder")
    pairs, notes = [], []
    for sdir in sorted(submissions.iterdir()):
        if sdir.name in _SKIP or sdir.name.startswith("."):
            continue
        if not sdir.is_dir() or sdir.is_symlink() or not _safe_name(sdir.name):
            notes.append(f"skipped {sdir.name!r}: not a student folder")
            continue
        for adir in sorted(sdir.iterdir()):
            if not adir.is_dir() or adir.is_symlink():
                continue
            if not any(f.suffix == ".ipynb" and f.is_file() for f in adir.iterdir()):
                notes.append(f"skipped {sdir.name}/{adir.name}: no notebook in it")
                continue
            if adir.name not in known:
                notes.append(f"skipped {sdir.name}/{adir.name}: no such assignment "
                             f"(known: {', '.join(sorted(known))})")
                continue
            pairs.append((sdir.name, adir.name))
    return pairs, notes


def _copy_submission(src: Path, dest: Path) -> None:
    """Only the regular files a submission needs (notebooks, nbgrader's timestamp.txt);
    no symlinks, no subfolders. Cells tagged ``demo`` (the interactive demos: ungraded,
    about a quarter of a notebook's run time) are left out of the graded copy."""
    import nbformat

    dest.mkdir(parents=True, exist_ok=True)
    for f in sorted(src.iterdir()):
        if not f.is_file() or f.is_symlink():
            continue
        if f.name == "timestamp.txt":
            shutil.copyfile(f, dest / f.name)
        elif f.suffix == ".ipynb":
            try:
                nb = nbformat.read(f, as_version=4)
            except Exception:  # not a notebook: nbgrader reports it as it is
                shutil.copyfile(f, dest / f.name)
                continue
            nb.cells = [c for c in nb.cells if "demo" not in c.metadata.get("tags", [])]
            nbformat.write(nb, dest / f.name)


def _notebooks_of(source: Path) -> dict[str, list[str]]:
    return {a: [p.stem for p in nbs] for a, nbs in course.assignments(source).items()}


# --- one shard (runs in its own process) -----------------------------------------

def _rows_from_gradebook(root: Path, pairs) -> list[dict]:
    """grades.csv rows for ``pairs`` from the shard's gradebook (nbgrader export's rules)."""
    from nbgrader.api import Gradebook, MissingEntry

    rows = []
    with Gradebook(f"sqlite:///{root / 'gradebook.db'}") as gb:
        for student, assignment in pairs:
            a = gb.find_assignment(assignment)
            row = {"assignment": assignment, "duedate": a.duedate, "student_id": student,
                   "last_name": None, "first_name": None, "email": None,
                   "max_score": a.max_score}
            try:
                sub = gb.find_submission(assignment, student)
            except MissingEntry:
                continue  # not graded: the caller scores it 0 with a note
            pen = sub.late_submission_penalty
            row.update(timestamp=sub.timestamp, raw_score=sub.score,
                       late_submission_penalty=pen, score=max(0.0, sub.score - pen),
                       needs_manual_grade=bool(sub.needs_manual_grade))
            rows.append({k: ("" if v is None else str(v) if k in ("timestamp", "duedate") else v)
                         for k, v in row.items()})
    return rows


def _grade_shard(root: Path, timeout: int) -> None:
    """Autograde and give feedback for every submission in the shard course at ``root``;
    write ``root/result.json`` (rows and timing)."""
    api = course.nbgrader_api(root, timeout)
    pairs = sorted((s.name, a.name) for s in (root / "submitted").iterdir()
                   for a in s.iterdir())
    done, seconds, errors = [], [], {}
    for student, assignment in pairs:
        t0 = time.perf_counter()
        res = api.autograde(assignment, student)
        if res.get("success"):
            fb = api.generate_feedback(assignment, student)
            if not fb.get("success"):
                errors[f"{student}/{assignment}"] = "feedback failed"
        else:
            errors[f"{student}/{assignment}"] = (res.get("error") or "")[-400:]
        seconds.append(time.perf_counter() - t0)
        done.append([student, assignment])
        (root / "progress.json").write_text(json.dumps(done))
    rows = _rows_from_gradebook(root, pairs)
    (root / "result.json").write_text(json.dumps({"rows": rows, "seconds": seconds,
                                                  "errors": errors}))


# --- the class ------------------------------------------------------------------

def _languages_of(folder: Path) -> set[str]:
    found = set()
    for nb in folder.glob("*.ipynb"):
        try:
            meta = json.loads(nb.read_text(encoding="utf-8")).get("metadata", {})
        except (OSError, ValueError, AttributeError):
            continue  # nbgrader reports a broken notebook itself
        found.add(meta.get("lecture_splines", {}).get("language", "en")
                  if isinstance(meta, dict) else "en")
    return found


def grade_class(submissions, jobs: int | None = None, timeout: int = 30,
                source: Path | None = None, log=print,
                budget_per_notebook: float | None = None, language: str = "en") -> dict:
    """Grade every submission in ``submissions`` (see the module docstring).

    ``language``: the edition handed out, ``"en"`` (``assignments/source``) or ``"pl"``
    (``assignments/pl/source``, Polish feedback); ``source`` overrides its folder. A
    submission of the other edition is still graded (the same tasks and tests), in the
    graded edition's language, with a note.

    ``budget_per_notebook`` (seconds, default ``120 + 4 timeout``) bounds a shard's
    wall time: ``len(shard) * budget_per_notebook``.

    Returns a summary: ``rows`` (as written to grades.csv), ``notebooks`` graded,
    ``seconds`` (wall time), ``per_notebook`` (seconds inside the shards), ``notes``.
    """
    submissions = Path(submissions).resolve()
    if jobs is None:
        jobs = os.cpu_count() or 1
    if not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs must be a whole number >= 1, got {jobs!r}")
    if not isinstance(timeout, int) or timeout < 1:
        raise ValueError(f"timeout must be a whole number of seconds >= 1, got {timeout!r}")
    if language not in course.EDITIONS:
        raise ValueError(f"language must be one of {', '.join(course.EDITIONS)}, got {language!r}")
    if source is None:
        source = course.EDITIONS[language][0]
    notebooks = _notebooks_of(source)
    pairs, notes = find_submissions(submissions, set(notebooks))
    for student, assignment in pairs:
        other = _languages_of(submissions / student / assignment) - {language}
        if other:
            notes.append(f"{student}/{assignment}: handed in the {'/'.join(sorted(other))} "
                         f"edition; graded as the {language} one (--language)")
    for n in notes:
        log(n)
    t_start = time.perf_counter()
    students = sorted({s for s, _ in pairs})
    used = sorted({a for _, a in pairs})
    rows_by_key = {}
    per_notebook = []
    with tempfile.TemporaryDirectory(prefix="ls-grade-") as tmp:
        tmp = Path(tmp)
        master = tmp / "course"
        if used:
            course.make_course(master, source, used, timeout)
        shards = [pairs[i::jobs] for i in range(min(jobs, len(pairs)))]
        procs = []
        for i, shard in enumerate(shards):
            root = tmp / f"shard{i}"
            shutil.copytree(master, root)
            (root / "home").mkdir()
            for student, assignment in shard:
                _copy_submission(submissions / student / assignment,
                                 root / "submitted" / student / assignment)
            env = dict(os.environ, HOME=str(root / "home"), MPLBACKEND="Agg",
                       JUPYTER_RUNTIME_DIR=str(root / "home" / "runtime"),
                       MPLCONFIGDIR=str(root / "home" / "mpl"), PYTHONHASHSEED="0",
                       OPENBLAS_NUM_THREADS="1", LECTURE_SPLINES_LANG=language)
            per = budget_per_notebook if budget_per_notebook is not None else 120 + 4 * timeout
            budget = len(shard) * per  # a stuck kernel: its cells time out in turn
            cmd = [sys.executable, "-m", "lecture_splines.teaching.grade", "--shard",
                   str(root), "--timeout", str(timeout)]
            out = open(root / "log.txt", "w")
            p = subprocess.Popen(cmd, cwd=root, env=env, stdout=out, stderr=subprocess.STDOUT,
                                 start_new_session=True)
            procs.append((p, root, shard, time.monotonic() + budget, out))
        for p, root, shard, deadline, out in procs:
            try:
                p.wait(timeout=max(1.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
                notes.append(f"shard {root.name} ran out of time and was stopped")
                progress = root / "progress.json"
                finished = [tuple(x) for x in json.loads(progress.read_text())] \
                    if progress.exists() else []
                for row in _rows_from_gradebook(root, finished):  # keep what was graded
                    rows_by_key[(row["student_id"], row["assignment"])] = row
            out.close()
            result = root / "result.json"
            if result.exists():
                data = json.loads(result.read_text())
                for row in data["rows"]:
                    rows_by_key[(row["student_id"], row["assignment"])] = row
                per_notebook += data["seconds"]
                for key, err in data["errors"].items():
                    notes.append(f"{key}: nbgrader could not grade it ({err.strip()[-200:]})")
            else:
                log((root / "log.txt").read_text()[-2000:])
            for student, assignment in shard:
                fb = root / "feedback" / student / assignment
                if fb.is_dir():
                    dest = submissions / "feedback" / student / assignment
                    shutil.rmtree(dest, ignore_errors=True)
                    shutil.copytree(fb, dest)
                if (student, assignment) not in rows_by_key:
                    notes.append(f"{student}/{assignment}: not graded (scored 0)")
        max_scores = {r["assignment"]: r["max_score"] for r in rows_by_key.values()}
        rows = []
        for assignment in used:
            for student in students:
                row = rows_by_key.get((student, assignment))
                if row is None:
                    row = {"assignment": assignment, "duedate": "", "timestamp": "",
                           "student_id": student, "last_name": "", "first_name": "",
                           "email": "", "raw_score": 0.0, "late_submission_penalty": 0.0,
                           "score": 0.0, "max_score": max_scores.get(assignment, "")}
                rows.append(row)
    with open(submissions / "grades.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    manual = sum(1 for r in rows if r.get("needs_manual_grade"))
    summary = {"rows": rows, "notebooks": len(pairs), "seconds": time.perf_counter() - t_start,
               "per_notebook": per_notebook, "notes": notes, "jobs": min(jobs, max(1, len(pairs))),
               "needs_manual_grade": manual}
    for n in notes:
        log(n)
    log(f"graded {len(pairs)} notebooks of {len(students)} students in "
        f"{summary['seconds']:.1f} s with {summary['jobs']} jobs -> {submissions / 'grades.csv'}, "
        f"feedback in {submissions / 'feedback'}")
    if manual:
        log(f"{manual} submissions have answers graded by hand (explanations): their scores "
            "so far count only the automatic tasks")
    return summary


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m lecture_splines.teaching.grade",
                                 description="Grade <student_id>/<assignment>/<notebook>.ipynb "
                                             "submissions with nbgrader, in parallel.")
    ap.add_argument("submissions", nargs="?")
    ap.add_argument("--jobs", type=int, default=None,
                    help="parallel graders (default: the number of cores)")
    ap.add_argument("--timeout", type=int, default=30, help="seconds per cell (default 30)")
    ap.add_argument("--language", choices=sorted(course.EDITIONS), default="en",
                    help="the edition handed out: en (default) or pl (Polish feedback)")
    ap.add_argument("--shard", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.shard:
        _grade_shard(Path(args.shard), args.timeout)
        return 0
    if not args.submissions:
        ap.error("SUBMISSIONS is required")
    try:
        grade_class(args.submissions, args.jobs, args.timeout, language=args.language)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
