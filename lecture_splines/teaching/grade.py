"""Grade a whole class: each notebook in a sandbox, every check outside it.

``python -m lecture_splines.teaching.grade SUBMISSIONS [--jobs N] [--timeout S]``
(``make grade SUBMISSIONS=DIR JOBS=N``). ``SUBMISSIONS`` holds
``<student_id>/<assignment>/<notebook>.ipynb`` (nbgrader's ``submitted/`` layout, as an
LMS export or JupyterHub's collection gives it). The result:

- ``SUBMISSIONS/grades.csv``: nbgrader's export columns, one row per student and
  assignment (an assignment a student did not hand in scores 0, as in ``nbgrader
  export``);
- ``SUBMISSIONS/feedback/<student_id>/<assignment>/<notebook>.html``: the feedback page,
  one per notebook, in the edition's language.

The Polish edition: ``--language pl`` (``make grade ... EDITION=pl``) grades against
``assignments/pl/source``, so the feedback is in Polish.

How (see :mod:`.trusted` and :mod:`.sandbox`): one nbgrader course is made from the
source (``generate_assignment`` fills its gradebook). The submissions are dealt
round-robin into ``N`` shards, each a copy of that course with its own SQLite gradebook
and its own grader process, which runs nbgrader's ``autograde`` and
``generate_feedback``. nbgrader's Execute step is replaced: the submission's cells run in
a sandbox (no network, no view of the course, the other students or the gradebook, hard
limits; nothing survives it), which hands back each task's answer as plain data; the
checks run in the grader process with the lecturer's own test cells. Only when every
shard has ended does this process write the feedback pages and ``grades.csv``, each file
atomically (a temporary file, then a rename): an interrupted run leaves the previous
``grades.csv`` as it was.

Intake: the one ``.ipynb`` in an assignment folder is taken whatever its name (an LMS's
``… (1).ipynb``, a login prefix), with a note; an unreadable notebook scores 0 with a
one-line reason and a feedback page that says so; a typed ``STUDENT_ID`` other than the
folder's id is a warning (grading uses the folder's id).

Bounds: a cell runs at most ``--timeout`` seconds; a notebook at most ``60 s + 4 timeout
+ 2 s per cell``; a shard that hangs anyway is killed after ``120 s + 4 timeout`` per
notebook, its remaining submissions then score 0 with a note. Where no sandbox can be
made, grading refuses unless ``UNSANDBOXED=1`` is set (the notes then say so).
"""
from __future__ import annotations

import argparse
import csv
import html
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import course, sandbox

__all__ = ["CSV_COLUMNS", "find_submissions", "grade_class"]

#: The columns of ``nbgrader export`` (CsvExportPlugin), in its order.
CSV_COLUMNS = ("assignment", "duedate", "timestamp", "student_id", "last_name", "first_name",
               "email", "raw_score", "late_submission_penalty", "score", "max_score")
_SKIP = {"feedback", "grades.csv"}
#: The largest notebook file taken in (bytes).
MAX_NOTEBOOK_BYTES = 20 << 20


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
            if not any(f.suffix == ".ipynb" and f.is_file() and not f.is_symlink()
                       for f in adir.iterdir()):
                notes.append(f"skipped {sdir.name}/{adir.name}: no notebook in it")
                continue
            if adir.name not in known:
                notes.append(f"skipped {sdir.name}/{adir.name}: no such assignment "
                             f"(known: {', '.join(sorted(known))})")
                continue
            pairs.append((sdir.name, adir.name))
    return pairs, notes


def _pick_notebook(folder: Path, expected: str) -> tuple[Path | None, str]:
    """The submitted notebook in ``folder`` for the release name ``expected`` and a note
    ("" when it has that name): the expected name if present, else the only notebook,
    else the newest."""
    found = sorted((f for f in folder.iterdir()
                    if f.suffix == ".ipynb" and f.is_file() and not f.is_symlink()),
                   key=lambda f: f.name)
    if not found:
        return None, "no notebook in the folder"
    named = [f for f in found if f.name == expected]
    if named:
        return named[0], ""
    if len(found) == 1:
        return found[0], f"took {found[0].name!r} as {expected!r}"
    newest = max(found, key=lambda f: (f.stat().st_mtime, f.name))
    others = ", ".join(repr(f.name) for f in found if f != newest)
    return newest, f"took the newest notebook {newest.name!r} as {expected!r} (ignored {others})"


def _read_notebook(path: Path):
    """(notebook, None) or (None, a one-line reason it cannot be graded)."""
    import nbformat
    import nbformat.reader

    try:
        if path.stat().st_size > MAX_NOTEBOOK_BYTES:
            return None, f"the notebook is larger than {MAX_NOTEBOOK_BYTES >> 20} MB"
        with open(path, encoding="utf-8") as fh:
            nb = nbformat.read(fh, as_version=4)
        if not isinstance(nb.get("cells"), list):
            return None, "the file is not a notebook (no cells)"
        nbformat.validate(nb)
        return nb, None
    except UnicodeDecodeError:
        return None, "the file is not a notebook (not UTF-8 text)"
    except json.JSONDecodeError as exc:
        return None, f"the file is not a notebook (broken JSON at line {exc.lineno})"
    except nbformat.reader.NotJSONError:
        return None, "the file is not a notebook (broken JSON)"
    except Exception as exc:  # nbformat's own validation and reading errors
        text = str(exc).strip().splitlines()[0][:160] if str(exc).strip() else ""
        return None, f"the file is not a valid notebook ({type(exc).__name__}: {text})"


def _copy_submission(nb, timestamp: Path | None, dest: Path, name: str) -> None:
    """The graded copy: the notebook (without the ungraded ``demo`` cells) under the
    release name, and nbgrader's timestamp.txt; nothing else."""
    import nbformat

    dest.mkdir(parents=True, exist_ok=True)
    if timestamp is not None and timestamp.is_file() and not timestamp.is_symlink():
        shutil.copyfile(timestamp, dest / "timestamp.txt")
    nb.cells = [c for c in nb.cells if "demo" not in c.metadata.get("tags", [])]
    nbformat.write(nb, dest / name)


def _notebooks_of(source: Path) -> dict[str, list[str]]:
    return {a: [p.stem for p in nbs] for a, nbs in course.assignments(source).items()}


# --- one shard (a trusted process of its own) ------------------------------------------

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


def _shard_config(root: Path, timeout: int, lane: int, sandboxed: bool, wall_s: float):
    from nbconvert.preprocessors import ClearMetadataPreprocessor
    from nbgrader.preprocessors import (AssignLatePenalties, CheckCellMetadata, GetGrades,
                                        IgnorePattern, LimitOutput, SaveAutoGrades)
    from nbconvert.preprocessors import CSSHTMLHeaderPreprocessor
    from traitlets.config import Config

    from .trusted import TEMPLATES, FeedbackWords, TrustedExecute

    c = Config()
    c.Autograde.autograde_preprocessors = [TrustedExecute, IgnorePattern,
                                           ClearMetadataPreprocessor, LimitOutput,
                                           SaveAutoGrades, AssignLatePenalties,
                                           CheckCellMetadata]
    c.TrustedExecute.course_root = str(root)
    c.TrustedExecute.timeout = int(timeout)
    c.TrustedExecute.lane = int(lane)
    c.TrustedExecute.sandboxed = bool(sandboxed)
    c.TrustedExecute.wall_s = float(wall_s)
    c.GenerateFeedback.preprocessors = [GetGrades, CSSHTMLHeaderPreprocessor, FeedbackWords]
    c.FeedbackWords.course_root = str(root)
    c.HTMLExporter.template_name = "feedback"  # nbgrader's API insists on this name: ours comes first
    import nbgrader

    c.HTMLExporter.extra_template_basedirs = [
        str(TEMPLATES), str(Path(nbgrader.__file__).parent / "server_extensions" / "formgrader"
                            / "templates")]
    return c


def _grade_shard(root: Path, timeout: int, lane: int, sandboxed: bool, wall_s: float,
                 language: str) -> None:
    """Autograde and give feedback for every submission in the shard course at ``root``;
    write ``root/result.json`` (rows and timing)."""
    api = course.nbgrader_api(root, timeout, language,
                              extra=_shard_config(root, timeout, lane, sandboxed, wall_s))
    pairs = sorted((s.name, a.name) for s in (root / "submitted").iterdir()
                   for a in s.iterdir())
    done, seconds, errors = [], {}, {}
    for student, assignment in pairs:
        t0 = time.perf_counter()
        res = api.autograde(assignment, student)
        if res.get("success"):
            fb = api.generate_feedback(assignment, student)
            if not fb.get("success"):
                errors[f"{student}/{assignment}"] = "feedback failed: " + (fb.get("error") or "")[-300:]
        else:
            errors[f"{student}/{assignment}"] = (res.get("error") or "")[-400:]
        seconds[f"{student}/{assignment}"] = time.perf_counter() - t0
        done.append([student, assignment])
        (root / "progress.json").write_text(json.dumps(done))
    rows = _rows_from_gradebook(root, pairs)
    (root / "result.json").write_text(json.dumps({"rows": rows, "seconds": seconds,
                                                  "errors": errors}))


# --- the class ------------------------------------------------------------------

def _languages_of(nb) -> set[str]:
    meta = nb.get("metadata", {})
    if not isinstance(meta, dict):
        return {"en"}
    ls = meta.get("lecture_splines", {})
    return {ls.get("language", "en") if isinstance(ls, dict) else "en"}


def _atomic_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _unreadable_page(student: str, assignment: str, reason: str, language: str) -> bytes:
    from ..i18n import get_language, set_language
    from ..i18n import gettext as _

    before = get_language()
    set_language(language)
    try:
        title = _("Your notebook could not be graded")
        text = _("The file you handed in could not be read as a notebook, so it scored 0 "
                 "points. Open it in JupyterLab, save it again and hand it in once more, or "
                 "ask your lecturer.")
    finally:
        set_language(before)
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
            f"</title></head><body style='font-family: sans-serif; max-width: 50em; margin: 2em "
            f"auto'><h2>{html.escape(title)}</h2><p>{html.escape(student)} · "
            f"{html.escape(assignment)}</p><p>{html.escape(text)}</p><p><code>"
            f"{html.escape(reason)}</code></p></body></html>").encode("utf-8")


def _table(rows, notes_by_key, seconds_by_key) -> str:
    head = ("student", "assignment", "points", "notes", "seconds")
    lines = []
    for r in rows:
        key = (r["student_id"], r["assignment"])
        pts = f"{float(r['score'] or 0):g} / {float(r['max_score'] or 0):g}" \
            if r.get("max_score") not in ("", None) else f"{float(r['score'] or 0):g}"
        sec = seconds_by_key.get(key)
        lines.append((r["student_id"], r["assignment"], pts,
                      "; ".join(notes_by_key.get(key, [])) or "-",
                      f"{sec:.1f}" if sec is not None else "-"))
    widths = [max(len(h), *(len(x[i]) for x in lines)) if lines else len(h)
              for i, h in enumerate(head)]
    widths[3] = min(widths[3], 70)
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*head), fmt.format(*("-" * w for w in widths))]
    for x in lines:
        note = x[3] if len(x[3]) <= 70 else x[3][:67] + "..."
        out.append(fmt.format(x[0], x[1], x[2], note, x[4]))
    return "\n".join(out)


def grade_class(submissions, jobs: int | None = None, timeout: int = 30,
                source: Path | None = None, log=print,
                budget_per_notebook: float | None = None, language: str = "en",
                sandboxed: bool | None = None) -> dict:
    """Grade every submission in ``submissions`` (see the module docstring).

    ``language``: the edition handed out, ``"en"`` (``assignments/source``) or ``"pl"``
    (``assignments/pl/source``, Polish feedback); ``source`` overrides its folder. A
    submission of the other edition is still graded (the same tasks and tests), in the
    graded edition's language, with a note.

    ``sandboxed``: ``None`` (default) sandboxes every notebook, and refuses with a
    :class:`~.sandbox.SandboxUnavailable` where that cannot be done, unless
    ``UNSANDBOXED=1`` is set; ``False`` is that opt-out.

    ``budget_per_notebook`` (seconds, default ``120 + 4 timeout``) bounds a shard's
    wall time: ``len(shard) * budget_per_notebook``.

    Returns a summary: ``rows`` (as written to grades.csv), ``notebooks`` graded,
    ``seconds`` (wall time), ``per_notebook`` (seconds inside the shards), ``notes``,
    ``table`` (student, assignment, points, notes, seconds), ``sandboxed``.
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
    if sandboxed is None:
        reason = sandbox.available()
        if reason is None:
            sandboxed = True
        elif sandbox.unsandboxed_requested():
            sandboxed = False
        else:
            raise sandbox.SandboxUnavailable(
                f"{reason}. Without a sandbox a submission can rewrite its own and others' "
                "grades; install it, or grade on a Linux machine that has it. To grade "
                "without isolation anyway (a trusted class), set UNSANDBOXED=1.")
    if source is None:
        source = course.EDITIONS[language][0]
    notebooks = _notebooks_of(source)
    found, notes = find_submissions(submissions, set(notebooks))
    notes_by_key: dict[tuple[str, str], list[str]] = {}
    if not sandboxed:
        notes.append("graded WITHOUT isolation (UNSANDBOXED=1): a submission could have "
                     "changed these grades")
    t_start = time.perf_counter()
    used = sorted({a for _, a in found})
    rows_by_key, seconds_by_key = {}, {}
    pages: dict[Path, bytes] = {}
    per_notebook = []
    wall_s = 60 + 4 * timeout
    try:
        import matplotlib

        mpl_cache = matplotlib.get_cachedir()  # its font list saves each sandbox a rebuild
    except Exception:
        mpl_cache = ""
    with tempfile.TemporaryDirectory(prefix="ls-grade-") as tmp:
        tmp = Path(tmp)
        master = tmp / "course"
        if used:
            course.make_course(master, source, used, timeout)
        # intake: one readable notebook per (student, assignment)
        pairs, taken = [], {}
        for student, assignment in found:
            folder = submissions / student / assignment
            key = (student, assignment)
            expected = notebooks[assignment][0] + ".ipynb"
            path, note = _pick_notebook(folder, expected)
            if note:
                notes_by_key.setdefault(key, []).append(note)
            nb, reason = _read_notebook(path)
            if nb is None:
                notes_by_key.setdefault(key, []).append(f"0 points: {reason}")
                pages[submissions / "feedback" / student / assignment / expected.replace(
                    ".ipynb", ".html")] = _unreadable_page(student, assignment, reason, language)
                continue
            other = _languages_of(nb) - {language}
            if other:
                notes_by_key.setdefault(key, []).append(
                    f"handed in the {'/'.join(sorted(other))} edition; graded as the "
                    f"{language} one (--language)")
            cells = len(nb.cells)
            wall_s = max(wall_s, 60 + 4 * timeout + 2 * cells)
            taken[key] = (nb, folder / "timestamp.txt", expected)
            pairs.append(key)
        for n in notes:
            log(n)
        shards = [pairs[i::jobs] for i in range(min(jobs, len(pairs)))]
        procs = []
        for i, shard in enumerate(shards):
            root = tmp / f"shard{i}"
            shutil.copytree(master, root)
            (root / "home").mkdir()
            for student, assignment in shard:
                nb, stamp, expected = taken[(student, assignment)]
                _copy_submission(nb, stamp, root / "submitted" / student / assignment, expected)
            env = dict(os.environ, HOME=str(root / "home"), MPLBACKEND="Agg",
                       JUPYTER_RUNTIME_DIR=str(root / "home" / "runtime"),
                       MPLCONFIGDIR=str(root / "home" / "mpl"), PYTHONHASHSEED="0",
                       OPENBLAS_NUM_THREADS="1", LECTURE_SPLINES_LANG=language,
                       LECTURE_SPLINES_MPL_CACHE=mpl_cache)
            per = budget_per_notebook if budget_per_notebook is not None else 120 + 4 * timeout
            budget = len(shard) * per  # a stuck kernel: its cells time out in turn
            cmd = [sys.executable, "-m", "lecture_splines.teaching.grade", "--shard",
                   str(root), "--timeout", str(timeout), "--lane", str(i),
                   "--wall", str(wall_s), "--language", language]
            if not sandboxed:
                cmd.append("--unsandboxed")
            out = open(root / "log.txt", "w")
            p = subprocess.Popen(cmd, cwd=root, env=env, stdout=out, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, start_new_session=True)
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
        # every shard has ended, and with it every sandbox: now the results
        for p, root, shard, deadline, out in procs:
            result = root / "result.json"
            if result.exists():
                data = json.loads(result.read_text())
                for row in data["rows"]:
                    rows_by_key[(row["student_id"], row["assignment"])] = row
                for key, sec in data["seconds"].items():
                    s, a = key.split("/", 1)
                    seconds_by_key[(s, a)] = sec
                    per_notebook.append(sec)
                for key, err in data["errors"].items():
                    s, a = key.split("/", 1)
                    notes_by_key.setdefault((s, a), []).append(
                        f"nbgrader could not grade it ({err.strip()[-200:]})")
            else:
                log((root / "log.txt").read_text()[-2000:])
            for rep in sorted((root / "reports").glob("*.json")) if (root / "reports").is_dir() else []:
                r = json.loads(rep.read_text())
                key = (r["student"], r["assignment"])
                notes_by_key.setdefault(key, []).extend(r["notes"])
                notes_by_key[key].extend(r.get("lecturer_notes", []))
            for student, assignment in shard:
                fb = root / "feedback" / student / assignment
                if fb.is_dir():
                    for f in sorted(fb.glob("*.html")):
                        pages[submissions / "feedback" / student / assignment / f.name] = \
                            f.read_bytes()
                if (student, assignment) not in rows_by_key:
                    notes_by_key.setdefault((student, assignment), []).append(
                        "not graded (scored 0)")
        max_scores = {r["assignment"]: r["max_score"] for r in rows_by_key.values()}
        if used and len(max_scores) < len(used):
            from nbgrader.api import Gradebook

            with Gradebook(f"sqlite:///{master / 'gradebook.db'}") as gb:
                for a in used:
                    max_scores.setdefault(a, gb.find_assignment(a).max_score)
        students = sorted({s for s, _ in found})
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
    # written last, by this process only, each file replaced atomically
    for path, data in sorted(pages.items()):
        _atomic_write(path, data)
    import io

    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
    _atomic_write(submissions / "grades.csv", buf.getvalue().encode("utf-8"))
    manual = sum(1 for r in rows if r.get("needs_manual_grade"))
    for (s, a), ns in sorted(notes_by_key.items()):
        for n in ns:
            notes.append(f"{s}/{a}: {n}")
    table = _table(rows, notes_by_key, seconds_by_key)
    summary = {"rows": rows, "notebooks": len(found), "seconds": time.perf_counter() - t_start,
               "per_notebook": per_notebook, "notes": notes,
               "jobs": min(jobs, max(1, len(found))), "needs_manual_grade": manual,
               "table": table, "sandboxed": sandboxed, "notes_by_key": notes_by_key}
    log(table)
    log(f"graded {len(found)} notebooks of {len(students)} students in "
        f"{summary['seconds']:.1f} s with {summary['jobs']} jobs"
        f"{'' if sandboxed else ' WITHOUT isolation'} -> {submissions / 'grades.csv'}, "
        f"feedback in {submissions / 'feedback'}")
    if manual:
        log(f"{manual} submissions have answers graded by hand (explanations): their scores "
            "so far count only the automatic tasks")
    return summary


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m lecture_splines.teaching.grade",
                                 description="Grade <student_id>/<assignment>/<notebook>.ipynb "
                                             "submissions: each notebook in a sandbox, every "
                                             "check outside it, in parallel.")
    ap.add_argument("submissions", nargs="?")
    ap.add_argument("--jobs", type=int, default=None,
                    help="parallel graders (default: the number of cores)")
    ap.add_argument("--timeout", type=int, default=30, help="seconds per cell (default 30)")
    ap.add_argument("--language", choices=sorted(course.EDITIONS), default="en",
                    help="the edition handed out: en (default) or pl (Polish feedback)")
    ap.add_argument("--shard", help=argparse.SUPPRESS)
    ap.add_argument("--lane", type=int, default=0, help=argparse.SUPPRESS)
    ap.add_argument("--wall", type=float, default=300.0, help=argparse.SUPPRESS)
    ap.add_argument("--unsandboxed", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.shard:
        _grade_shard(Path(args.shard), args.timeout, args.lane, not args.unsandboxed,
                     args.wall, args.language)
        return 0
    if not args.submissions:
        ap.error("SUBMISSIONS is required")
    try:
        grade_class(args.submissions, args.jobs, args.timeout, language=args.language)
    except (ValueError, sandbox.SandboxUnavailable) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
