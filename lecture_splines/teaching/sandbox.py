"""The grading sandbox: one submission's notebook runs isolated (bubblewrap).

:func:`run` executes ``_runner.py`` on a job folder inside ``bwrap`` (Debian's
``bubblewrap``), as an unprivileged user, with:

- a private PID namespace (``/proc`` shows only the sandbox's own processes, nothing
  outside can be signalled) and ``--die-with-parent``: when the run ends or is stopped,
  nothing it started is alive;
- no network (a private network namespace), a private IPC and UTS namespace, a new
  session (no TIOCSTI into the grader's terminal);
- a private, size-bounded ``/tmp``; read-only ``/usr``, the Python installation, the
  virtual environment and the package, with the lecturer's subpackage
  ``lecture_splines/teaching`` hidden (an empty folder in its place);
- no view of the assignment source, the solutions, the class folder, the other students
  or the gradebook: only the job folder (the one notebook and the runner) is writable
  and visible;
- hard limits (``setrlimit``, inherited by the kernel): address space, CPU seconds,
  processes, file size; and a wall-clock bound, after which the whole sandbox is killed.

As root (CI, a grading server), the sandbox drops to a uid of its own with ``setpriv``:
each run claims a free one of 62000-62255 (a lock file held for the run), so that the
process limit counts that sandbox alone, and whatever still runs as that uid when the
run ends is killed, without touching another grading run's sandboxes; as another user,
bubblewrap makes a user namespace. Where neither works (macOS, user namespaces
switched off) :func:`available` says why, and grading refuses unless the lecturer opts
out with ``UNSANDBOXED=1`` (:func:`run` then starts the runner as a plain subprocess, and
the grading notes say so).
"""
from __future__ import annotations

import contextlib
import fcntl
import functools
import json
import os
import shutil
import signal
import subprocess
import sys
import sysconfig
import time
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Limits", "SandboxUnavailable", "available", "run", "unsandboxed_requested"]

PACKAGE = Path(__file__).resolve().parents[1]
RUNNER = Path(__file__).resolve().with_name("_runner.py")
#: Where the job folder appears inside the sandbox.
HOME = "/home/student"
UID_BASE = 62000
#: How many sandbox uids there are (62000-62255); each run holds one (a lock file).
UID_COUNT = 256


class SandboxUnavailable(RuntimeError):
    """No sandbox can be made on this machine (the message says why and what to do)."""


@dataclass(frozen=True)
class Limits:
    """Per-submission bounds. ``wall_s`` bounds the whole run (kernel start included)."""

    timeout: int = 30          # seconds per cell (then the cell is interrupted)
    wall_s: float = 300.0      # seconds for the whole notebook, then everything is killed
    memory_mb: int = 4096      # address space per process
    cpu_s: int = 600           # CPU seconds per process
    nproc: int = 256           # processes and threads of the sandbox's user
    fsize_mb: int = 64         # largest file it may write
    tmp_mb: int = 256          # size of its private /tmp


def unsandboxed_requested() -> bool:
    """The lecturer's explicit opt-out: ``UNSANDBOXED=1``."""
    return os.environ.get("UNSANDBOXED", "") == "1"


def _bwrap() -> str | None:
    return shutil.which("bwrap")


def _ro_paths() -> list[str]:
    """What a kernel needs, read-only: the system, the Python installation, the venv."""
    paths = ["/usr", "/bin", "/lib", "/lib32", "/lib64", "/sbin", "/etc/alternatives",
             "/etc/ld.so.cache", "/etc/localtime", "/etc/fonts", "/etc/ssl"]
    for p in {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix,
              sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}:
        paths.append(str(Path(p).resolve()))
    exe = Path(sys.executable)
    paths.append(str(exe.parent))
    paths.append(str(exe.resolve().parent.parent))
    # the editable install points at the project: only the package itself is bound
    out, seen = [], set()
    for p in paths:
        if p in seen or not os.path.exists(p):
            continue
        seen.add(p)
        out.append(p)
    return out


def _root() -> bool:
    return hasattr(os, "geteuid") and os.geteuid() == 0


def _command(job: Path, cwd: str, limits: Limits, uid: int, hide=(),
             script: str = "_runner.py") -> list[str]:
    bw = _bwrap()
    cmd = [bw, "--unshare-pid", "--unshare-net", "--unshare-ipc", "--unshare-uts",
           "--unshare-cgroup-try", "--die-with-parent", "--new-session"]
    if not _root():
        cmd += ["--unshare-user", "--uid", "65534", "--gid", "65534"]
    made = set()

    def parents(path: str):
        for parent in reversed(Path(path).parents):
            s = str(parent)
            if s != "/" and s not in made:
                made.add(s)
                cmd.extend(["--perms", "0755", "--dir", s])

    # the private /tmp first: a clone or a venv that lives under /tmp is bound on top of it
    cmd += ["--dev", "/dev", "--proc", "/proc", "--perms", "1777", "--size",
            str(limits.tmp_mb << 20), "--tmpfs", "/tmp"]
    made.update({"/tmp", "/dev", "/proc"})
    ro = sorted(_ro_paths(), key=lambda p: p.count("/"))
    for p in ro + [str(PACKAGE)]:
        parents(p)
        made.add(p)
        cmd.extend(["--ro-bind", p, p])
    cmd += ["--tmpfs", str(PACKAGE / "teaching")]   # the lecturer's tools: not there
    for path in hide:                                # what a student's function may not call
        cmd += ["--tmpfs", str(path)]
    parents(HOME)
    cmd += ["--bind", str(job), HOME, "--chdir", cwd, "--clearenv"]
    env = {"HOME": HOME, "USER": "student", "LOGNAME": "student", "PATH":
           f"{Path(sys.executable).parent}:/usr/bin:/bin", "LANG": "C.UTF-8",
           "TMPDIR": "/tmp", "MPLBACKEND": "Agg", "MPLCONFIGDIR": f"{HOME}/.mpl",
           "JUPYTER_RUNTIME_DIR": "/tmp/jupyter-runtime", "JUPYTER_CONFIG_DIR": "/tmp/jupyter",
           "JUPYTER_DATA_DIR": "/tmp/jupyter-data", "IPYTHONDIR": "/tmp/ipython",
           "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           "PYDEVD_DISABLE_FILE_VALIDATION": "1",
           "LECTURE_SPLINES_LANG": os.environ.get("LECTURE_SPLINES_LANG", "en")}
    for k, v in env.items():
        cmd += ["--setenv", k, v]
    if _root():
        cmd += [shutil.which("setpriv") or "/usr/bin/setpriv", f"--reuid={uid}", f"--regid={uid}",
                "--clear-groups", "--no-new-privs", "--inh-caps=-all", "--bounding-set=-all",
                "--"]
    cmd += [sys.executable, "-I", f"{HOME}/{script}", HOME]
    return cmd


@functools.lru_cache(maxsize=1)
def available() -> str | None:
    """None when a sandbox can be made here, else why not (a sentence for the lecturer)."""
    if not sys.platform.startswith("linux"):
        return f"the grading sandbox needs Linux (bubblewrap); this is {sys.platform}"
    if _bwrap() is None:
        return ("the grading sandbox needs bubblewrap (Debian/Ubuntu: apt-get install "
                "bubblewrap), which is not installed")
    if _root() and shutil.which("setpriv") is None:
        return "the grading sandbox needs setpriv (util-linux) to drop root"
    import tempfile

    with tempfile.TemporaryDirectory(prefix="ls-sbx-probe-") as tmp:
        job = Path(tmp)
        shutil.copyfile(RUNNER, job / "_runner.py")
        cmd = _command(job, HOME, Limits(), UID_BASE + UID_COUNT - 1)
        cmd = cmd[:cmd.index(sys.executable)] + [sys.executable, "-I", "-c", "print('ok')"]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return f"bubblewrap could not start a sandbox ({exc})"
        if p.returncode != 0 or p.stdout.strip() != "ok":
            return ("bubblewrap could not start a sandbox here (user namespaces switched off?): "
                    + (p.stderr.strip().splitlines() or ["no message"])[-1][:300])
    return None


def _prepare(job: Path, limits: Limits, uid: int | None, script: Path = RUNNER) -> None:
    shutil.copyfile(RUNNER, job / "_runner.py")
    if Path(script) != RUNNER:
        shutil.copyfile(script, job / Path(script).name)
    nproc = limits.nproc if uid is not None else 0  # counted per uid: ours alone
    (job / "settings.json").write_text(json.dumps({
        "timeout": limits.timeout, "memory_mb": limits.memory_mb, "cpu_s": limits.cpu_s,
        "nproc": nproc, "fsize_mb": limits.fsize_mb}))
    _font_cache(job / ".mpl")
    if uid is not None:
        for p in [job, *job.rglob("*")]:
            os.chown(p, uid, uid)


def _font_cache(dest: Path) -> None:
    """matplotlib's font list, so that a kernel does not rebuild it (a second or more)."""
    try:
        import matplotlib

        where = os.environ.get("LECTURE_SPLINES_MPL_CACHE") or matplotlib.get_cachedir()
        found = sorted(Path(where).glob("fontlist-*.json"))
    except Exception:  # no cache yet: the kernel makes its own
        return
    if found:
        dest.mkdir(exist_ok=True)
        shutil.copyfile(found[-1], dest / found[-1].name)


@contextlib.contextmanager
def _claimed_uid(start: int):
    """A sandbox uid no other run holds, held until the block ends; every process of it
    is killed before and after."""
    for k in range(UID_COUNT):
        uid = UID_BASE + (start + k) % UID_COUNT
        fh = open(f"/tmp/.lecture-splines-sandbox-{uid}.lock", "a")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.close()
            continue
        try:
            _kill_uid(uid)  # what a crashed earlier run may have left
            yield uid
        finally:
            _kill_uid(uid)
            fh.close()
        return
    raise SandboxUnavailable(f"all {UID_COUNT} sandbox uids are in use")


def _kill_uid(uid: int) -> int:
    """SIGKILL every process of ``uid`` (what a sandbox left, if anything); how many."""
    killed = 0
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if entry.stat().st_uid == uid:
                os.kill(int(entry.name), signal.SIGKILL)
                killed += 1
        except (OSError, ProcessLookupError):
            continue
    return killed


def run(job: Path, relative_cwd: str, limits: Limits, lane: int = 0,
        sandboxed: bool = True, hide=(), script: Path = RUNNER) -> dict:
    """Run ``script`` (the notebook runner, or the function runner of :mod:`.functions`)
    on ``job`` (a folder with its input); wait at most ``limits.wall_s``; return
    ``{"seconds", "returncode", "stopped", "log"}``.

    ``relative_cwd``: the working directory inside the job folder (nbgrader's
    ``autograded/<student>/<assignment>``, so the task data see the folder's id).
    ``lane``: where to start looking for a free sandbox uid (one per parallel grader).
    ``hide``: folders that are empty in the sandbox (packages a student's function may
    not call). When it returns, no process of the run is alive."""
    job = Path(job)
    (job / relative_cwd).mkdir(parents=True, exist_ok=True)
    name = Path(script).name
    if not sandboxed:
        _prepare(job, limits, None, script)
        cmd = [sys.executable, str(job / name), str(job)]
        env = dict(os.environ, MPLBACKEND="Agg", PYTHONHASHSEED="0", OPENBLAS_NUM_THREADS="1",
                   HOME=str(job), JUPYTER_RUNTIME_DIR=str(job / ".runtime"),
                   MPLCONFIGDIR=str(job / ".mpl"), IPYTHONDIR=str(job / ".ipython"))
        return _wait(cmd, env, job / relative_cwd, job, limits)
    reason = available()
    if reason is not None:
        raise SandboxUnavailable(reason)
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin")}
    where = f"{HOME}/{relative_cwd}"
    if not _root():
        _prepare(job, limits, None, script)
        return _wait(_command(job, where, limits, 0, hide, name), env, None, job, limits)
    with _claimed_uid(lane) as uid:
        _prepare(job, limits, uid, script)
        return _wait(_command(job, where, limits, uid, hide, name), env, None, job, limits)


def _wait(cmd, env, cwd, job: Path, limits: Limits) -> dict:
    log_path = job / "runner.log"
    t0 = time.monotonic()
    stopped = False
    with open(log_path, "wb") as log:
        p = subprocess.Popen(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True)
        try:
            p.wait(timeout=limits.wall_s)
        except subprocess.TimeoutExpired:
            stopped = True
        finally:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            p.wait()
    with open(log_path, "rb") as fh:
        text = fh.read(20000).decode("utf-8", "replace")
    return {"seconds": time.monotonic() - t0, "returncode": p.returncode, "stopped": stopped,
            "log": text}
