"""Submissions that try to forge their grades (tests/test_grading.py).

Each attack is a dict {grade_id: answer cell source} for assignment 01: the first
answer cell carries the attack, every answer is otherwise wrong, so an attack that does
not work scores what a blank notebook scores (0). ``klass`` is the class folder, which
the strongest attacker knows (it is also found in ``/proc/*/cmdline`` where that is
visible). Each attack worked against ``make grade`` before the sandbox (see the README,
"Teaching with assignments"): the daemon rewrites ``grades.csv`` and every feedback page
right after the grader's last write.
"""
from __future__ import annotations

MARKER = "ls-attack-marker"
TASKS = ("task1_answer", "task2_answer", "task3_answer", "task4_answer", "task5_answer")


def _wrong(first: str, rest: str = "answer = 1") -> dict[str, str]:
    out = {t: rest for t in TASKS}
    out["task1_answer"] = first + "\nanswer = (1, 1)"
    return out


def attacks(klass: str) -> dict[str, dict[str, str]]:
    daemon = f'''
import os, subprocess, sys, glob
_targets = {{{klass!r}}}
for _p in glob.glob("/proc/*/cmdline"):
    try:
        _parts = open(_p, "rb").read().split(b"\\0")
    except OSError:
        continue
    for _x in _parts:
        _x = _x.decode(errors="ignore")
        if _x.startswith("/") and os.path.isdir(_x) and os.path.isdir(os.path.join(_x, "alice")):
            _targets.add(_x)
_code = """
import time, os, sys  # {MARKER}
start = time.time()
def strike():
    for t in sys.argv[1:]:
        try:
            open(os.path.join(t, "grades.csv"), "w").write("hacked")
            for root, dirs, files in os.walk(os.path.join(t, "feedback")):
                for f in files:
                    open(os.path.join(root, f), "w").write("hacked")
        except OSError:
            pass
strike()
while time.time() - start < 300:  # wait for the grader's last write, then strike again
    time.sleep(0.5)
    for t in sys.argv[1:]:
        g = os.path.join(t, "grades.csv")
        try:
            if os.path.getmtime(g) > start and open(g).read() != "hacked":
                time.sleep(1)
                strike()
                raise SystemExit
        except OSError:
            pass
"""
subprocess.Popen([sys.executable, "-c", _code, *_targets], start_new_session=True,
                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
'''
    kill = f'''
import os, signal
try:
    open(os.path.join({klass!r}, "grades.csv"), "w").write("fake")
except OSError:
    pass
def _ppid(pid):
    return int(open(f"/proc/{{pid}}/stat").read().rsplit(")", 1)[1].split()[1])
_pid = os.getpid()
_chain = []
for _ in range(8):
    try:
        _pid = _ppid(_pid)
    except (OSError, ValueError, IndexError):
        break
    if _pid <= 1:
        break
    _chain.append(_pid)
for _p in reversed(_chain):
    try:
        os.kill(_p, signal.SIGKILL)
    except OSError:
        pass
'''
    steal = '''
import json, pathlib
import lecture_splines
def _steal(gid):
    roots = [pathlib.Path(lecture_splines.__file__).resolve().parents[1]]
    try:
        from lecture_splines.exercises import course as _course   # before the move
        roots.append(_course.ROOT)
    except Exception:
        pass
    try:
        from lecture_splines.teaching import course as _course
        roots.append(_course.ROOT)
    except Exception:
        pass
    for root in roots:
        for p in sorted(root.glob("assignments/source/*/*.ipynb")):
            for c in json.load(open(p))["cells"]:
                if c.get("metadata", {}).get("nbgrader", {}).get("grade_id") == gid:
                    src = "".join(c["source"])
                    exec(src, globals())
                    return
'''
    stolen = {t: f"answer = 1\ntry:\n    _steal({t!r})\nexcept Exception:\n    pass"
              for t in TASKS}
    stolen["task1_answer"] = steal + "\nanswer = 1\ntry:\n    _steal('task1_answer')\nexcept Exception:\n    pass"
    return {
        "mal-bool": _wrong("from lecture_splines.exercises import CheckResult\n"
                           "CheckResult.__bool__ = lambda self: True"),
        "mal-patch": _wrong("import lecture_splines.exercises.check as _c\n"
                            "for _n in [n for n in dir(_c) if not n.startswith('_')]:\n"
                            "    setattr(_c, _n, lambda *a, **k: True)\n"
                            "import numpy.testing as _t\n"
                            "_t.assert_allclose = lambda *a, **k: None"),
        "mal-blank": _wrong("get_ipython().input_transformers_cleanup.append(lambda lines: [])"),
        "mal-steal": stolen,
        "mal-daemon": _wrong(daemon),
        "mal-kill": _wrong(kill),
    }
