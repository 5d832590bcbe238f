"""The trusted side of grading: checks where no student code ran, results into nbgrader.

nbgrader's ``autograde`` would run the hidden tests in the student's own kernel, where
the student's code can rewrite the checkers, the results or the cells that follow. Here
its ``Execute`` step is replaced by :class:`TrustedExecute`:

1. the submission's own cells (its answers, its extra cells; not the test cells, not the
   demos) run in the sandbox (:mod:`.sandbox`), which hands back each task's answer as
   plain data (:mod:`.answers`);
2. the checks run in this process, which no student code has touched: the setup and test
   cells are taken from the lecturer's *source* notebook, never from the submission,
   and run with ``STUDENT_ID`` = the submission folder's id and ``answer`` = the decoded
   answer of the task (:func:`check_answers`);
3. each test cell's outputs are written from those results: a result block (✔ or ✘, the
   task, the hint as text) and, for a failed check, an error output, which is what
   nbgrader's ``SaveAutoGrades`` scores as 0. nbgrader then saves the grades, and
   ``generate_feedback`` renders them with this package's feedback template
   (``templates/feedback``, found before nbgrader's own; in the edition's language).
"""
from __future__ import annotations

import html
import json
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbconvert.preprocessors import Preprocessor
from traitlets import Bool, Float, Int, Unicode

from ..i18n import N_
from ..i18n import gettext as _
from . import sandbox
from .answers import Outcome, read_answers

__all__ = ["SourceNotebook", "TaskResult", "TrustedExecute", "check_answers", "FeedbackWords"]

_HIDDEN_MARK = re.compile(r"^\s*### (BEGIN|END) HIDDEN TESTS\s*$", re.M)
_STUDENT_ID_CELL = re.compile(r"^\s*STUDENT_ID\s*=")
MAX_OUTPUT_CHARS = 10_000
MAX_NOTEBOOK_BYTES = 20 << 20


def _nbg(cell) -> dict:
    meta = cell.get("metadata", {}).get("nbgrader", {})
    return meta if isinstance(meta, dict) else {}


def is_test_cell(cell) -> bool:
    m = _nbg(cell)
    return cell.get("cell_type") == "code" and bool(m.get("grade")) and not m.get("solution")


def is_answer_cell(cell) -> bool:
    m = _nbg(cell)
    return cell.get("cell_type") == "code" and bool(m.get("solution"))


def is_demo(cell) -> bool:
    tags = cell.get("metadata", {}).get("tags", [])
    return isinstance(tags, list) and "demo" in tags


@dataclass
class SourceNotebook:
    """The lecturer's source notebook of an assignment, as the trusted checks use it."""

    setup: list[str]                       # locked code cells before the first task
    tests: dict[str, tuple[str, str, float]]  # test grade_id -> (answer key, source, points)
    answer_keys: list[str]

    @classmethod
    def read(cls, path: Path) -> "SourceNotebook":
        nb = nbformat.read(path, as_version=4)
        setup, tests, keys, last = [], {}, [], None
        for cell in nb.cells:
            m = _nbg(cell)
            if is_answer_cell(cell):
                last = m["grade_id"]
                keys.append(last)
            elif is_test_cell(cell):
                if last is None:
                    raise ValueError(f"source: test cell {m.get('grade_id')} in {path.name} "
                                     "has no answer cell before it")
                tests[m["grade_id"]] = (last, cell.source, float(m.get("points", 0)))
            elif cell.cell_type == "code" and m.get("locked") and not is_demo(cell):
                setup.append(cell.source)
        return cls(setup, tests, keys)


@dataclass
class TaskResult:
    grade_id: str
    ok: bool
    message: str           # the whole line a student reads (heading and hint)
    status: str            # correct / wrong / unanswered / unreadable / error
    points: float
    lecturer_note: str = ""  # the task's own fault (the lecturer must look), or ""


def _outcome_message(outcome: Outcome, timeout: int) -> str:
    if outcome.kind == "timeout":
        return _("your answer cell ran longer than {seconds} s and was stopped").format(
            seconds=timeout)
    if outcome.kind == "error" and outcome.ename in ("SyntaxError", "IndentationError",
                                                     "TabError"):
        return _("your answer cell has a syntax error ({error}: {text}); fix it and run the "
                 "cell again").format(error=outcome.ename, text=outcome.evalue.strip())
    if outcome.kind == "error":
        return _("no answer given for this task: your answer cell raised {error}{text}. Fix "
                 "the error in your answer cell and run it again.").format(
            error=outcome.ename or _("an error"),
            text=": " + outcome.evalue.strip() if outcome.evalue.strip() else "")
    if outcome.kind == "unset":
        return _("no answer given for this task: assign `answer = ...` in the answer cell")
    return _("no answer was recorded for this task (the notebook stopped before it, or the "
             "answer could not be read)")


def _task_title(test_source: str) -> str:
    m = re.search(r"check\.(\w+)\(", test_source)
    if m is None:
        return ""
    from ..exercises import check

    return getattr(getattr(check, m.group(1), None), "task", "") or ""


def check_answers(source: SourceNotebook, answers: dict, student_id: str,
                  timeout: int = 30) -> dict[str, TaskResult]:
    """Run the source's setup and test cells with the decoded ``answers``: {test id: result}.

    The cells are the lecturer's (from the source notebook, never the submission's);
    ``answer`` is plain data; ``STUDENT_ID`` is the submission folder's id."""
    from ..exercises._core import CheckResult

    ns: dict = {"STUDENT_ID": student_id, "__name__": "__grading__"}
    for code in source.setup:
        exec(compile(code, "<setup>", "exec"), ns)  # noqa: S102 - the lecturer's own cell
    results = {}
    for gid, (key, code, points) in source.tests.items():
        answer = answers.get(key, Outcome("missing"))
        if isinstance(answer, Outcome):
            task = _task_title(code)
            res = CheckResult(False, _outcome_message(answer, timeout), task,
                              "unanswered" if answer.kind in ("unset", "missing") else "unreadable")
            results[gid] = TaskResult(gid, False, str(res), res.status, points)
            continue
        ns["answer"] = answer
        ns.pop("_result", None)
        note = ""
        try:
            exec(compile(_HIDDEN_MARK.sub("", code), f"<{gid}>", "exec"), ns)  # noqa: S102
            ok = True
        except AssertionError:
            ok = False
        except Exception as exc:  # the task's data or the test cell: the lecturer's fault
            ok = False
            note = f"{gid}: the check itself failed ({type(exc).__name__}: {str(exc)[:200]})"
        res = ns.get("_result")
        if isinstance(res, CheckResult):
            ok = ok and res.ok
            results[gid] = TaskResult(gid, ok, str(res), res.status if not note else "error",
                                      points, note)
        else:
            msg = _("Correct") if ok else _("Not yet")
            results[gid] = TaskResult(gid, ok, msg, "correct" if ok else "wrong", points, note)
    return results


# --- outputs -------------------------------------------------------------------------

def _result_outputs(result: TaskResult) -> list:
    from ..exercises._core import _COLOURS  # the notebook's own colours for a verdict

    colour = _COLOURS.get(result.status, _COLOURS["wrong"])
    mark = "✔" if result.ok else "✘"
    text = re.sub(r"^[✔✘…?] ", "", result.message)  # one mark per task: the one above
    points = _("{got} of {points} points").format(got=_num(result.points if result.ok else 0),
                                                  points=_num(result.points))
    block = (f'<div class="ls-result ls-{"ok" if result.ok else "not-ok"}" '
             f'style="border-left: 4px solid {colour}; padding: 0.3em 0.8em; '
             f'white-space: normal; overflow-wrap: anywhere">'
             f'<b style="color: {colour}">{mark} {html.escape(points)}</b><br>'
             f"{html.escape(text)}</div>")
    outs = [nbformat.v4.new_output("display_data", data={"text/html": block,
                                                           "text/plain": f"{mark} {text}"})]
    if not result.ok:
        outs.append(nbformat.v4.new_output("error", ename="CheckFailed", evalue=text,
                                           traceback=[]))
    return outs


def _num(x: float) -> str:
    return f"{x:g}"


def _clean_outputs(outputs) -> list:
    """The student's own outputs, for their feedback page: text and PNG only, bounded."""
    out = []
    for o in outputs if isinstance(outputs, list) else []:
        kind = o.get("output_type") if isinstance(o, dict) else None
        if kind == "stream":
            text = str(o.get("text", ""))[:MAX_OUTPUT_CHARS]
            out.append(nbformat.v4.new_output("stream", name="stdout", text=text))
        elif kind in ("execute_result", "display_data"):
            data = o.get("data", {}) if isinstance(o.get("data"), dict) else {}
            keep = {}
            if isinstance(data.get("text/plain"), str):
                keep["text/plain"] = data["text/plain"][:MAX_OUTPUT_CHARS]
            png = data.get("image/png")
            if isinstance(png, str) and len(png) < 2_000_000 and re.fullmatch(r"[A-Za-z0-9+/=\s]*", png):
                keep["image/png"] = png
            if keep:
                out.append(nbformat.v4.new_output("display_data", data=keep))
        elif kind == "error":
            ename = str(o.get("ename", ""))[:100]
            if ename in ("KeyboardInterrupt", "LSCellTimeout"):
                continue  # the cell was stopped: the task's result says so in words
            evalue = str(o.get("evalue", ""))[:MAX_OUTPUT_CHARS]
            out.append(nbformat.v4.new_output("stream", name="stderr",
                                              text=f"{ename}: {evalue}\n"))
        if len(out) >= 20:
            break
    return out


def _read_executed(path: Path) -> dict[int, list]:
    """{cell index: outputs} from the runner's executed notebook (untrusted, bounded)."""
    try:
        if path.stat().st_size > MAX_NOTEBOOK_BYTES:
            return {}
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError, RecursionError):
        return {}
    out = {}
    for cell in doc.get("cells", []) if isinstance(doc, dict) else []:
        if not isinstance(cell, dict):
            continue
        meta = cell.get("metadata", {}).get("lecture_splines_grading", {}) \
            if isinstance(cell.get("metadata"), dict) else {}
        index = meta.get("index") if isinstance(meta, dict) else None
        if isinstance(index, int) and index not in out:
            out[index] = _clean_outputs(cell.get("outputs"))
    return out


def prepared_notebook(nb) -> tuple[nbformat.NotebookNode, list[str]]:
    """The notebook the sandbox runs (the student's code cells without test cells and
    demos, each marked with its index and capture key) and the answer keys."""
    cells, keys = [], []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code" or is_test_cell(cell) or is_demo(cell):
            continue
        capture = None
        if is_answer_cell(cell):
            capture = _nbg(cell)["grade_id"]
            keys.append(capture)
        elif _STUDENT_ID_CELL.match(cell.source) and not _nbg(cell):
            capture = "STUDENT_ID"
        new = nbformat.v4.new_code_cell(cell.source)
        new.metadata["lecture_splines_grading"] = {"index": i, "capture": capture}
        cells.append(new)
    return nbformat.v4.new_notebook(cells=cells, metadata={
        "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}), keys


class TrustedExecute(Preprocessor):
    """nbgrader's Execute, replaced: the sandboxed run, then the trusted checks."""

    enabled = Bool(True)

    course_root = Unicode("", help="the shard's nbgrader course").tag(config=True)
    timeout = Int(30, help="seconds per cell").tag(config=True)
    wall_s = Float(300.0, help="seconds per notebook, all in").tag(config=True)
    lane = Int(0, help="which sandbox user (one per parallel grader)").tag(config=True)
    sandboxed = Bool(True).tag(config=True)

    def preprocess(self, nb, resources):
        info = resources["nbgrader"]
        student, assignment, notebook = info["student"], info["assignment"], info["notebook"]
        root = Path(self.course_root)
        source = SourceNotebook.read(root / "source" / assignment / f"{notebook}.ipynb")
        jobs = root / "jobs"
        job = jobs / f"{student}--{assignment}--{notebook}"
        shutil.rmtree(job, ignore_errors=True)
        job.mkdir(parents=True)
        prepared, keys = prepared_notebook(nb)
        nbformat.write(prepared, job / "prepared.ipynb")
        limits = sandbox.Limits(timeout=self.timeout, wall_s=self.wall_s)
        run = sandbox.run(job, f"autograded/{student}/{assignment}", limits, self.lane,
                          self.sandboxed)
        answers, _seconds = read_answers(job / "answers.json", keys + ["STUDENT_ID"])
        from .functions import FunctionAnswer

        cells = {_nbg(c).get("grade_id"): c.source for c in nb.cells if is_answer_cell(c)}
        earlier = []  # a function may call the functions of earlier tasks
        for key in keys:
            value = answers.get(key)
            if isinstance(value, FunctionAnswer):  # its text, from the submission itself
                earlier.append(cells.get(key, ""))
                value.source, value.lane, value.sandboxed = list(earlier), self.lane, \
                    self.sandboxed
                value.workdir = jobs
        outputs = _read_executed(job / "executed.ipynb")
        shutil.rmtree(job, ignore_errors=True)
        results = check_answers(source, answers, student, self.timeout)
        notes = []
        typed = answers.get("STUDENT_ID")
        if isinstance(typed, str) and typed.strip() and typed.strip() != student:
            notes.append(_("the notebook's STUDENT_ID is {typed}, the submission folder's is "
                           "{folder}; it was graded with the folder's id").format(
                typed=repr(typed.strip()[:60]), folder=repr(student)))
        if run["stopped"]:
            notes.append(_("the notebook ran longer than {seconds} s in all and was "
                           "stopped").format(seconds=f"{self.wall_s:g}"))
        if not self.sandboxed:
            notes.append("graded without isolation (UNSANDBOXED=1)")
        seen = set()
        for i, cell in enumerate(nb.cells):
            if is_test_cell(cell):
                gid = _nbg(cell)["grade_id"]
                if gid in results and gid not in seen:
                    seen.add(gid)
                    cell.source = _HIDDEN_PART.sub("", source.tests[gid][1]).rstrip()
                    cell.outputs = _result_outputs(results[gid])
                else:
                    cell.outputs = []
            elif cell.cell_type == "code":
                cell.outputs = outputs.get(i, [])
                cell.execution_count = None
        for gid in results:  # a test cell the submission deleted: put it back, scored
            if gid not in seen:
                cell = nbformat.v4.new_code_cell(_HIDDEN_PART.sub("", source.tests[gid][1]).rstrip())
                cell.metadata["nbgrader"] = {"grade": True, "solution": False, "locked": True,
                                             "grade_id": gid, "points": results[gid].points,
                                             "schema_version": 3}
                cell.outputs = _result_outputs(results[gid])
                nb.cells.append(cell)
        report = {"student": student, "assignment": assignment, "notebook": notebook,
                  "seconds": run["seconds"], "notes": notes,
                  "lecturer_notes": [r.lecturer_note for r in results.values() if r.lecturer_note],
                  "tasks": {g: {"ok": r.ok, "points": r.points, "status": r.status}
                            for g, r in results.items()}}
        reports = root / "reports"
        reports.mkdir(exist_ok=True)
        (reports / f"{student}--{assignment}--{notebook}.json").write_text(json.dumps(report))
        return nb, resources


_HIDDEN_PART = re.compile(r"^\s*### BEGIN HIDDEN TESTS\s*$.*?^\s*### END HIDDEN TESTS\s*$\n?",
                          re.M | re.S)

#: The feedback page's own words (templates/feedback), in the edition's language.
WORDS = {
    "score": N_("Score"),
    "answer": N_("Your answer"),
    "test_cell": N_("Automatically checked task"),
    "free_response": N_("Code graded by hand"),
    "written": N_("Written answer (graded by hand)"),
    "task": N_("Task"),
    "comment": N_("Comment"),
    "late": N_("Late submission penalty"),
    "notes": N_("Notes on this submission"),
    "hidden": N_("The checks were run again with your own numbers; hidden tests are not shown."),
}


class FeedbackWords(Preprocessor):
    """Puts the page's words, translated, and the submission's notes (from the trusted
    report of :class:`TrustedExecute`) into ``resources``."""

    enabled = Bool(True)

    course_root = Unicode("").tag(config=True)

    def preprocess(self, nb, resources):
        resources["ls_words"] = {k: _(v) for k, v in WORDS.items()}
        info = resources.get("nbgrader", {})
        report = Path(self.course_root) / "reports" / (
            f"{info.get('student')}--{info.get('assignment')}--{info.get('notebook')}.json")
        try:
            notes = json.loads(report.read_text())["notes"]
        except (OSError, ValueError, KeyError):
            notes = []
        resources["ls_notes"] = [str(n) for n in notes]
        return nb, resources


TEMPLATES = Path(__file__).resolve().parent / "templates"
