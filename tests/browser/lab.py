"""Start JupyterLab and drive it in headless Chromium (shared by tests and benchmarks).

Used by tests/browser (pytest fixtures in conftest.py) and benchmarks/bench_browser.py.
Facts behind the choices here: /work/shared/notes/jupyter-testing.md ("JupyterLab in a
real browser"). The demos' figure is lecture_splines/widgets/_figure.js (raw frames).

The DOM contract of the widget toolkit (lecture_splines/widgets/):
``.ls-caption`` names every control's value, ``.ls-message``, sliders
``.ls-slider-<name>``, a hidden ``.ls-geometry`` HTML widget with JSON
``{"canvas": [w, h], "points_px": [[x, y], ...]}`` (canvas CSS pixels, origin top-left),
and the figure ``.ls-figure`` (lecture_splines/widgets/_figure.js: the image on the
first canvas, mouse events on the second).
"""
from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
TOPIC_NOTEBOOKS = (
    "01_natural_cubic_spline.ipynb",
    "02_catmull_rom.ipynb",
    "03_bspline_global_interpolation.ipynb",
    "04_bspline_iterative_pia.ipynb",
)
#: Every notebook with demos -> the kernel variables of its demos, in page order (the
#: k-th code cell whose output holds a caption shows the k-th): 01-04 one each, 06 two.
DEMOS = {name: ("ui",) for name in TOPIC_NOTEBOOKS} | {
    "06_beyond_the_lecture.ipynb": ("curves_ui", "functions_ui"),
}
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1280, "height": 1000}
PANEL = ".jp-NotebookPanel:not(.lm-mod-hidden)"  # the notebook in front

# JupyterLab user settings that keep dialogs and toasts out of the way; windowing off so
# every cell is in the DOM (the tests read prompts and outputs of all cells).
LAB_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker": {
        "autoStartDefaultKernel": True,
        # every cell laid out and painted, on screen or not: the tests read any cell
        "windowingMode": "none",
    },
    "@jupyterlab/apputils-extension/notification": {
        "fetchNews": "false",
        "checkForUpdates": False,
    },
    # The server works on a throw-away copy; no need for the browser to write it.
    "@jupyterlab/docmanager-extension/plugin": {"autosave": False},
    # jupyterlab-slideshow stores "presenting" here; a page must not open in a deck.
    "jupyterlab-slideshow/plugin": {"active": False},
}

#: The lecture room's settings (what `make lab` gives, jupyterlab/overrides.json aside):
#: JupyterLab's default windowing, where cells off screen are skipped by the browser's
#: layout and paint (``content-visibility``). The speed bench measures this page.
LECTURE_ROOM_SETTINGS = {
    plugin: ({k: v for k, v in values.items() if k != "windowingMode"}
             if plugin == "@jupyterlab/notebook-extension/tracker" else values)
    for plugin, values in LAB_SETTINGS.items()
}

SERVER_START_TIMEOUT = 90  # s; a cold start on 2 busy cores takes ~5-15 s
KERNEL_IDLE_TIMEOUT = 90
RUN_ALL_TIMEOUT = 120
UPDATE_TIMEOUT = 20  # one slider step / drag -> caption and image


def browser_unavailable_reason() -> str | None:
    """Why the browser tests cannot run here, or None when they can."""
    if not Path(CHROMIUM).exists():
        return f"{CHROMIUM} not found (apt-get install chromium fonts-dejavu-core)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError as exc:
        return f"Python playwright is not importable ({exc}); pip install playwright"
    return None


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# --------------------------------------------------------------------------- server


@dataclass
class LabServer:
    """One JupyterLab server on 127.0.0.1 with a random token, on a copy of notebooks."""

    workdir: Path  # holds notebooks/ (the copy), the jupyter dirs and the log
    port: int = 0
    token: str = field(default_factory=lambda: secrets.token_hex(24))
    proc: subprocess.Popen | None = None
    settings: dict = field(default_factory=lambda: LAB_SETTINGS)  # user settings, by plugin

    @property
    def notebook_dir(self) -> Path:
        return self.workdir / "notebooks"

    @property
    def runtime_dir(self) -> Path:
        return self.workdir / "jupyter" / "runtime"

    @property
    def log_path(self) -> Path:
        return self.workdir / "jupyterlab.log"

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    # -- start / stop

    @classmethod
    def start(cls, workdir: Path, source: Path | None = None, settings: dict | None = None) -> "LabServer":
        """Copy ``source`` (default notebooks/) to ``workdir/notebooks`` and serve it.

        ``settings``: the user settings by plugin (default :data:`LAB_SETTINGS`)."""
        workdir = Path(workdir)
        source = NOTEBOOKS if source is None else source
        workdir.mkdir(parents=True, exist_ok=True)
        shutil.copytree(
            source, workdir / "notebooks", ignore=shutil.ignore_patterns(".ipynb_checkpoints")
        )
        last_error = None
        for _ in range(3):  # the free port may be taken between probe and bind
            server = cls(workdir, port=free_port(), settings=LAB_SETTINGS if settings is None else settings)
            try:
                server._launch()
                return server
            except RuntimeError as exc:
                last_error = exc
                server.stop()
        raise last_error

    def _env(self) -> dict:
        j = self.workdir / "jupyter"
        dirs = {
            "JUPYTERLAB_SETTINGS_DIR": j / "lab-settings",
            "JUPYTERLAB_WORKSPACES_DIR": j / "lab-workspaces",
            "JUPYTER_RUNTIME_DIR": j / "runtime",
            "JUPYTER_CONFIG_DIR": j / "config",
            "JUPYTER_DATA_DIR": j / "data",
            "IPYTHONDIR": j / "ipython",
        }
        env = dict(os.environ)
        for name, path in dirs.items():
            path.mkdir(parents=True, exist_ok=True)
            env[name] = str(path)
        # the students' lab, as `make lab` starts it: no nbgrader instructor tools
        from lecture_splines.teaching.lab import student_config

        student_config(dirs["JUPYTER_CONFIG_DIR"])
        for plugin, values in self.settings.items():
            f = dirs["JUPYTERLAB_SETTINGS_DIR"] / f"{plugin}.jupyterlab-settings"
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text(json.dumps(values, indent=1))
        env.setdefault("OPENBLAS_NUM_THREADS", "1")
        env.setdefault("PYTHONHASHSEED", "0")
        env.pop("JUPYTER_TOKEN", None)  # the token comes from the command line only
        return env

    def command(self) -> list[str]:
        cmd = [
            sys.executable, "-m", "jupyterlab",
            "--no-browser",
            "--ServerApp.ip=127.0.0.1",
            f"--ServerApp.port={self.port}",
            "--ServerApp.port_retries=0",
            f"--ServerApp.root_dir={self.notebook_dir}",
            f"--IdentityProvider.token={self.token}",
            "--LabApp.extension_manager=readonly",
        ]
        if os.geteuid() == 0:
            cmd.append("--allow-root")  # else Lab exits silently as root
        return cmd

    def _launch(self) -> None:
        log = open(self.log_path, "ab")
        self.proc = subprocess.Popen(
            self.command(),
            cwd=self.notebook_dir,
            env=self._env(),
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,  # own process group: stop() can kill all of it
        )
        log.close()
        deadline = time.monotonic() + SERVER_START_TIMEOUT
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"JupyterLab exited with {self.proc.returncode}:\n{self.log_tail()}")
            try:
                if self.request("/api/status")[0] == 200:
                    return
            except OSError:
                pass
            time.sleep(0.25)
        raise RuntimeError(f"JupyterLab did not answer within {SERVER_START_TIMEOUT} s:\n{self.log_tail()}")

    def log_tail(self, n: int = 40) -> str:
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return "(no log)"

    def stop(self) -> None:
        """Shut down kernels and server; kill the process group and any stray kernel."""
        if self.proc is None:
            return
        if self.proc.poll() is None:
            try:
                self.request("/api/shutdown", method="POST", timeout=20)
            except OSError:
                pass
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pass
        for sig in (signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                continue
        # Kernels run in their own session (jupyter_client); find ours by connection file.
        for pid in self.kernel_pids():
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.proc = None

    def kernel_pids(self) -> list[int]:
        """Processes whose command line names this server's runtime dir (its kernels)."""
        marker = str(self.runtime_dir).encode()
        pids = []
        for entry in Path("/proc").iterdir():
            if not entry.name.isdigit() or int(entry.name) == os.getpid():
                continue
            try:
                if marker in (entry / "cmdline").read_bytes():
                    pids.append(int(entry.name))
            except OSError:
                continue
        return pids

    # -- REST

    def request(self, path: str, method: str = "GET", token: bool = True, timeout: float = 10):
        """(status, headers, body) of a request; never follows redirects."""
        req = urllib.request.Request(self.base_url + path, method=method)
        if token:
            req.add_header("Authorization", f"token {self.token}")
        if method == "POST":
            req.data = b"{}"
            req.add_header("Content-Type", "application/json")
        opener = urllib.request.build_opener(_NoRedirect)
        try:
            with opener.open(req, timeout=timeout) as resp:
                return resp.status, dict(resp.headers), resp.read()
        except urllib.error.HTTPError as err:
            return err.code, dict(err.headers), err.read()

    def api(self, path: str):
        status, _, body = self.request(path)
        if status != 200:
            raise RuntimeError(f"GET {path} -> {status}: {body[:300]!r}")
        return json.loads(body)

    def wait_kernel_idle(self, notebook: str, timeout: float = KERNEL_IDLE_TIMEOUT) -> dict:
        """Wait until /api/sessions shows an idle kernel for ``notebook``; return the session."""
        deadline = time.monotonic() + timeout
        sessions = []
        while time.monotonic() < deadline:
            sessions = self.api("/api/sessions")
            for s in sessions:
                if s.get("path") == notebook and (s.get("kernel") or {}).get("execution_state") == "idle":
                    return s
            time.sleep(0.25)
        raise TimeoutError(f"no idle kernel for {notebook} after {timeout} s; sessions: {sessions}")

    def kernel_eval(self, notebook: str, expression: str, timeout: float = 30) -> str:
        """Evaluate ``expression`` in the notebook's kernel; return its repr.

        A second client on the kernel's connection file sends a silent execute request
        with a user expression: nothing reaches the notebook's outputs or history."""
        from jupyter_client import BlockingKernelClient

        (session,) = [s for s in self.api("/api/sessions") if s["path"] == notebook]
        client = BlockingKernelClient(connection_file=str(self.runtime_dir / f"kernel-{session['kernel']['id']}.json"))
        client.load_connection_file()
        client.start_channels(iopub=False, stdin=False, hb=False, control=False)
        try:
            msg_id = client.execute("", silent=True, store_history=False, user_expressions={"x": expression})
            deadline = time.monotonic() + timeout
            while True:
                reply = client.get_shell_msg(timeout=max(0.1, deadline - time.monotonic()))
                if reply["parent_header"].get("msg_id") == msg_id:
                    break
        finally:
            client.stop_channels()
        result = reply["content"]["user_expressions"]["x"]
        if result.get("status") != "ok":
            raise RuntimeError(f"{expression!r} failed in the kernel: {result.get('ename')}: {result.get('evalue')}")
        return result["data"]["text/plain"]

    def shutdown_kernels(self) -> None:
        for s in self.api("/api/sessions"):
            self.request(f"/api/sessions/{s['id']}", method="DELETE")

    def listening_addresses(self) -> list[str]:
        """Local addresses of LISTEN sockets on this server's port (from /proc/net/tcp*)."""
        found = []
        for table in ("/proc/net/tcp", "/proc/net/tcp6"):
            try:
                lines = Path(table).read_text().splitlines()[1:]
            except OSError:
                continue
            for line in lines:
                local, state = line.split()[1], line.split()[3]
                addr, port = local.split(":")
                if state == "0A" and int(port, 16) == self.port:  # 0A = LISTEN
                    found.append(_decode_address(addr))
        return found


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    def redirect_request(self, *args, **kwargs):
        return None


def _decode_address(hexaddr: str) -> str:
    raw = bytes.fromhex(hexaddr)
    # /proc/net stores each 32-bit word in host (little-endian) order
    words = [raw[i:i + 4][::-1] for i in range(0, len(raw), 4)]
    raw = b"".join(words)
    return socket.inet_ntop(socket.AF_INET if len(raw) == 4 else socket.AF_INET6, raw)


# --------------------------------------------------------------------------- browser


def launch_browser(playwright):
    return playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)


def new_page(browser, timeout_ms: int = 30_000, viewport: dict | None = None, device_scale_factor: float = 1):
    """A page in a fresh context; ``viewport`` in CSS pixels (default VIEWPORT).

    ``device_scale_factor`` 1.5 with a 1280x720 viewport is what a 1920x1080 screen
    shows at 150 % browser zoom."""
    context = browser.new_context(viewport=viewport or VIEWPORT, device_scale_factor=device_scale_factor)
    context.set_default_timeout(timeout_ms)
    page = context.new_page()
    page.lab_errors = []  # uncaught JS exceptions
    page.lab_console = []  # console errors (widget rendering failures end up here)
    page.on("pageerror", lambda exc: page.lab_errors.append(str(exc)))
    page.on("console", lambda msg: msg.type == "error" and page.lab_console.append(msg.text))
    return page


class Notebook:
    """One notebook open in JupyterLab in ``page``."""

    def __init__(self, page, server: LabServer, name: str):
        self.page, self.server, self.name = page, server, name
        # The demo the helpers act on: the last one (``ui``) until select_demo().
        self.demo_index, self.ui_var = None, "ui"

    def select_demo(self, index: int, variable: str, scroll: bool = True) -> "Notebook":
        """Act on the ``index``-th demo of the page (0-based, in page order), which is
        ``variable`` in the kernel; the page's helpers (lsUiCell) follow. ``scroll``:
        bring it on screen (not in a deck, where the deck shows one slide at a time)."""
        self.demo_index, self.ui_var = index, variable
        self.page.evaluate("(k) => { window.lsDemoIndex = k; }", index)
        cell = self.ui_cell
        cell.wait_for(state="attached", timeout=60_000)
        if scroll:
            cell.scroll_into_view_if_needed()  # on screen, as the student sees it
        return self

    @property
    def demo_suffix(self) -> str:
        """``-<variable>`` for a selected demo other than ``ui`` (06's), else ``""``: what
        screenshot names add after the notebook's."""
        return "" if self.ui_var == "ui" else f"-{self.ui_var}"

    # -- open / run

    def open(self) -> "Notebook":
        page = self.page
        # The token in the URL logs the browser in (a cookie); the server keeps its token.
        # A new, reset workspace per page: Lab would otherwise reopen earlier notebooks.
        workspace = f"ls-{secrets.token_hex(4)}"
        page.goto(
            f"{self.server.base_url}/lab/workspaces/{workspace}/tree/{self.name}"
            f"?reset&token={self.server.token}"
        )
        page.locator(f"{PANEL} .jp-Notebook").first.wait_for(state="visible", timeout=90_000)
        self.server.wait_kernel_idle(self.name)
        # The frontend's own view of the kernel (it shows idle before the kernel exists,
        # hence the /api/sessions wait above): the execution indicator, which
        # jupyterlab/overrides.json puts on the status bar (of the current notebook).
        page.locator('.jp-Notebook-ExecutionIndicator[data-status="idle"]').first.wait_for(
            state="attached", timeout=30_000
        )
        return self

    def menu(self, top: str, item: str) -> None:
        page = self.page
        page.locator(".lm-MenuBar-item", has_text=top).first.click()
        entry = page.locator(".lm-Menu-content .lm-Menu-item:not(.lm-mod-disabled)", has_text=item).first
        entry.wait_for(state="visible")
        entry.click()

    def run_all(self, timeout: float = RUN_ALL_TIMEOUT) -> None:
        """Clear outputs, Run All, wait until every code cell ran (or one failed)."""
        self.menu("Edit", "Clear Outputs of All Cells")
        self.page.wait_for_function(
            f"() => document.querySelectorAll('{PANEL} .jp-CodeCell .jp-OutputArea-output').length === 0"
        )
        self.menu("Run", "Run All Cells")
        self.page.wait_for_function(_RUN_FINISHED_JS, timeout=timeout * 1000, polling=250)
        # The kernel runs requests in order: this silent one returns after every queued
        # cell (collapsed cells show no prompt number to wait for in the page).
        self.server.kernel_eval(self.name, "None", timeout=timeout)
        self.server.wait_kernel_idle(self.name, timeout=timeout)

    def problems(self) -> list[str]:
        """Tracebacks, error outputs and widget rendering errors in the notebook
        (with the browser console's errors when there is any)."""
        found = self.page.evaluate(_PROBLEMS_JS)
        if found and self.page.lab_console:
            found.append("browser console errors:\n" + "\n".join(self.page.lab_console[-10:]))
        return found

    def prompts(self) -> list[str]:
        return self.page.evaluate(
            f"() => [...document.querySelectorAll('{PANEL} .jp-CodeCell .jp-InputPrompt')]"
            ".map(e => e.textContent.trim())"
        )

    def collapsed(self) -> list[int]:
        """Indices (among code cells, as in prompts()) of the cells whose input is
        collapsed (jupyter.source_hidden): they show no prompt number."""
        return self.page.evaluate(
            f"() => [...document.querySelectorAll('{PANEL} .jp-CodeCell')]"
            ".map((c, i) => c.querySelector('.jp-InputPlaceholder') ? i : -1).filter(i => i >= 0)"
        )

    # -- the interactive demo

    @property
    def ui_cell(self):
        """The code cell whose output holds the caption of the selected demo (the last
        one unless select_demo() chose another)."""
        cells = self.page.locator(f"{PANEL} .jp-CodeCell:has(.ls-caption)")
        return cells.last if self.demo_index is None else cells.nth(self.demo_index)

    def ui_output(self):
        return self.ui_cell.locator(".jp-Cell-outputArea").first

    def wait_ui(self, timeout: float = 60) -> None:
        cell = self.ui_cell
        cell.wait_for(state="attached", timeout=timeout * 1000)
        cell.locator(".ls-figure canvas").nth(1).wait_for(state="visible", timeout=timeout * 1000)
        # The first image has arrived when the image canvas is not blank.
        self.page.wait_for_function(
            JS_HELPERS + "() => { const c = lsImageCanvas(); return c && c.width > 0 && !lsBlank(c); }",
            timeout=timeout * 1000,
            polling=100,
        )

    def caption(self) -> str:
        return self.ui_cell.locator(".ls-caption").first.inner_text().strip()

    def message(self) -> str:
        loc = self.ui_cell.locator(".ls-message")
        return loc.first.inner_text().strip() if loc.count() else ""

    def geometry(self) -> dict:
        text = self.ui_cell.locator(".ls-geometry").first.text_content()
        return json.loads(text)

    def slider_names(self) -> list[str]:
        return self.page.evaluate(
            JS_HELPERS
            + "() => [...lsUiCell().querySelectorAll('[class*=\"ls-slider-\"]')]"
            ".map(e => [...e.classList].find(c => c.startsWith('ls-slider-')).slice(10))"
        )

    def slider(self, name: str):
        return self.ui_cell.locator(f".ls-slider-{name}").first

    def slider_readout(self, name: str) -> str:
        return self.slider(name).locator(".widget-readout").first.inner_text().strip()

    def image_hash(self) -> int:
        """Hash of the pixels of the figure's image canvas (changes iff the image changes)."""
        return self.page.evaluate(JS_HELPERS + "() => lsHash(lsImageCanvas())")

    def wait_image_not(self, old_hash: int, timeout: float = UPDATE_TIMEOUT) -> int:
        self.page.wait_for_function(
            JS_HELPERS + "(old) => lsHash(lsImageCanvas()) !== old", arg=old_hash,
            timeout=timeout * 1000, polling=50,
        )
        return self.image_hash()

    def wait_caption_not(self, old: str, contains: str | tuple = "", timeout: float = UPDATE_TIMEOUT) -> str:
        """Wait until the caption differs from ``old`` and holds ``contains`` (a string,
        or a tuple of strings: any one of them)."""
        parts = [contains] if isinstance(contains, str) else list(contains)
        self.page.wait_for_function(
            JS_HELPERS
            + "([old, parts]) => { const c = lsUiCell().querySelector('.ls-caption');"
            " const t = c ? c.innerText.trim() : ''; return t !== old && parts.some(p => t.includes(p)); }",
            arg=[old, parts], timeout=timeout * 1000, polling=50,
        )
        return self.caption()

    @staticmethod
    def caption_value(readout: str) -> tuple:
        """How a caption names a slider's value: ``name = 0.55``, or as an entry of a
        triple, ``TCB = (0.05, 0.00, 0.00)`` (06's Kochanek-Bartels sliders)."""
        return (f"= {readout}", f"({readout},", f", {readout},", f", {readout})")

    def press_slider(self, name: str, key: str | None = None) -> str:
        """Focus the slider's handle and press one arrow key; return the key pressed.

        ArrowRight unless the handle is at its maximum (then ArrowLeft)."""
        handle = self.slider(name).locator(".noUi-handle").first
        handle.scroll_into_view_if_needed()
        if key is None:
            now, top = handle.get_attribute("aria-valuenow"), handle.get_attribute("aria-valuemax")
            key = "ArrowLeft" if now is not None and top is not None and float(now) >= float(top) else "ArrowRight"
        handle.focus()
        self.page.keyboard.press(key)
        return key

    def top_canvas_box(self) -> dict:
        canvas = self.ui_cell.locator(".ls-figure canvas").nth(1)
        canvas.scroll_into_view_if_needed()
        box = canvas.bounding_box()
        if box is None:
            raise RuntimeError("the figure's mouse canvas has no bounding box (not visible)")
        return box

    def to_page(self, geometry: dict, xy) -> tuple[float, float]:
        """Canvas CSS pixels (origin top-left) -> page pixels, from the top canvas's box."""
        box = self.top_canvas_box()  # taken right before the mouse is used
        w, h = geometry["canvas"]
        return box["x"] + xy[0] * box["width"] / w, box["y"] + xy[1] * box["height"] / h

    def drag(self, index: int, dx: float, dy: float, steps: int = 8) -> tuple[list, list]:
        """Drag data point ``index`` by (dx, dy) canvas pixels; return (start, target) in canvas px."""
        geo = self.geometry()
        start = geo["points_px"][index]
        target = [start[0] + dx, start[1] + dy]
        x0, y0 = self.to_page(geo, start)
        x1, y1 = self.to_page(geo, target)
        mouse = self.page.mouse
        mouse.move(x0, y0)
        mouse.down()
        mouse.move(x1, y1, steps=steps)
        mouse.up()
        return start, target

    def wait_image_quiet(self, quiet_ms: int = 500, timeout: float = UPDATE_TIMEOUT) -> None:
        """Wait until the image canvas has not changed for ``quiet_ms``."""
        self.page.wait_for_function(
            JS_HELPERS
            + "(quiet) => { const h = lsHash(lsImageCanvas()), now = performance.now(), s = window.__lsQuiet;"
            " if (!s || s.h !== h) { window.__lsQuiet = {h, t: now}; return false; }"
            " return now - s.t >= quiet; }",
            arg=quiet_ms, timeout=timeout * 1000, polling=50,
        )
        self.page.evaluate("() => { window.__lsQuiet = null; }")

    def browser_image(self):
        """The image canvas's pixels (RGBA uint8 array), as the student sees them."""
        data = self.page.evaluate(JS_HELPERS + "() => lsImageCanvas().toDataURL('image/png')")
        return _png_array(data.split(",", 1)[1])

    def kernel_image(self, variable: str | None = None):
        """What the kernel's figure holds now (RGBA uint8 array of ``ui.fig.canvas``;
        ``variable`` defaults to the selected demo's)."""
        import ast
        import base64

        import numpy as np

        variable = variable or self.ui_var
        rgba = f"__import__('numpy').asarray({variable}.fig.canvas.buffer_rgba())"
        expr = f"({rgba}.shape, __import__('base64').b64encode({rgba}.tobytes()).decode())"
        shape, b64 = ast.literal_eval(self.server.kernel_eval(self.name, expr))
        return np.frombuffer(base64.b64decode(b64), dtype=np.uint8).reshape(shape)

    def screenshot(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.ui_output().screenshot(path=str(path))


def _png_array(b64: str):
    import base64
    import io

    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(base64.b64decode(b64))).convert("RGBA"))


def image_mismatch(a, b) -> float:
    """Fraction of pixels that differ by more than 8 levels in any channel (1.0 if the
    sizes differ)."""
    import numpy as np

    if a.shape != b.shape:
        return 1.0
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > 8).mean())


# In-page helpers. The demo cell is the last code cell holding a caption, or the
# window.lsDemoIndex-th (Notebook.select_demo); its image canvas is the first canvas of
# its .ls-figure div.
JS_HELPERS = f"const PANEL = '{PANEL}';" + r"""
const lsUiCell = () => {
  const cells = [...document.querySelectorAll(PANEL + ' .jp-CodeCell')]
    .filter(c => c.querySelector('.ls-caption'));
  const k = window.lsDemoIndex;
  if (k !== undefined && k !== null) return cells[k] || null;
  return cells.length ? cells[cells.length - 1] : null;
};
const lsImageCanvas = () => {
  const cell = lsUiCell();
  return cell ? cell.querySelector('.ls-figure canvas') : null;
};
const lsHash = (canvas) => {
  if (!canvas || !canvas.width || !canvas.height) return 0;
  const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  const words = new Uint32Array(data.buffer);
  let h = 2166136261 >>> 0;
  for (let i = 0; i < words.length; i++) { h = Math.imul(h ^ words[i], 16777619) >>> 0; }
  return h;
};
const lsBlank = (canvas) => {
  const words = new Uint32Array(
    canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data.buffer);
  const first = words[0];
  for (let i = 1; i < words.length; i++) { if (words[i] !== first) return false; }
  return true;
};
"""

_RUN_FINISHED_JS = JS_HELPERS + r"""() => {
  const cells = [...document.querySelectorAll(PANEL + ' .jp-CodeCell')];
  if (!cells.length) return false;
  const failed = document.querySelector(
    PANEL + ' .jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]');
  const indicator = document.querySelector('.jp-Notebook-ExecutionIndicator');
  const idle = !indicator || indicator.getAttribute('data-status') === 'idle';
  if (failed && /Traceback|Error/.test(failed.textContent) && idle) return true;
  return idle && cells.every(c => {
    // A collapsed input (jupyter.source_hidden) shows a placeholder and no prompt number;
    // run_all() then waits for the kernel itself to finish the queue.
    if (c.querySelector('.jp-InputPlaceholder')) return true;
    const prompt = c.querySelector('.jp-InputPrompt');
    const text = prompt ? prompt.textContent.trim() : '';
    if (/^\[\d+\]:$/.test(text)) return true;
    const src = c.querySelector('.cm-content');
    return text === '[ ]:' && src && src.textContent.trim() === '';  // empty cells never run
  });
}"""

_PROBLEMS_JS = JS_HELPERS + r"""() => {
  const out = [];
  const cells = [...document.querySelectorAll(PANEL + ' .jp-CodeCell')];
  cells.forEach((cell, i) => {
    cell.querySelectorAll('.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]')
      .forEach(o => {
        const t = o.textContent;
        if (/Traceback|Error:|Exception/.test(t)) out.push(`code cell ${i}: ${t.slice(0, 1500)}`);
      });
    cell.querySelectorAll('.jp-OutputArea-output').forEach(o => {
      if (/Error displaying widget|Error rendering|model not found/i.test(o.textContent))
        out.push(`code cell ${i}: widget error: ${o.textContent.slice(0, 300)}`);
    });
    cell.querySelectorAll('.jupyter-widgets-error-widget').forEach(o => {
      out.push(`code cell ${i}: a widget failed to render (JavaScript error): ${o.innerText.slice(0, 300)}`);
    });
  });
  return out;
}"""


# --------------------------------------------------------------------------- latency probes
#
# A probe wraps drawImage of the image canvas's 2D context (the figure's view draws each new
# frame with one drawImage) and records [t, hash] after every draw, with t from
# performance.now(). The start time is taken in the page too: the keydown on the slider
# handle or the mouseup on the top canvas (capture listeners on window).

PROBE_INSTALL_JS = JS_HELPERS + r"""(kind) => {
  const canvas = lsImageCanvas();
  const ctx = canvas.getContext('2d');
  if (window.__lsProbe) window.__lsProbe.remove();
  const probe = { t0: null, frames: [], base: lsHash(canvas), kind };
  const original = ctx.drawImage;
  ctx.drawImage = function (...args) {
    const r = original.apply(this, args);
    probe.frames.push([performance.now(), lsHash(canvas)]);
    return r;
  };
  const start = (ev) => { if (probe.t0 === null) probe.t0 = performance.now(); };
  const type = kind === 'key' ? 'keydown' : 'mouseup';
  window.addEventListener(type, start, true);
  probe.remove = () => { ctx.drawImage = original; window.removeEventListener(type, start, true); };
  window.__lsProbe = probe;
  return probe.base;
}"""

PROBE_RESULT_JS = r"""() => {
  const p = window.__lsProbe;
  p.remove();
  window.__lsProbe = null;
  return { t0: p.t0, base: p.base, frames: p.frames };
}"""


def settle(nb: Notebook, quiet_ms: int = 400, timeout: float = UPDATE_TIMEOUT) -> None:
    """Wait until the probe saw no new frame for ``quiet_ms`` (and at least one frame)."""
    nb.page.wait_for_function(
        "(quiet) => { const p = window.__lsProbe; if (!p || p.t0 === null || !p.frames.length) return false;"
        " return performance.now() - p.frames[p.frames.length - 1][0] > quiet; }",
        arg=quiet_ms, timeout=timeout * 1000, polling=50,
    )


def latency_ms(result: dict) -> float:
    """Time from the start event until the canvas last became its final image.

    0 if the final image was already shown when the start event came (possible for a
    drag whose last motion was drawn before the release)."""
    frames, t0 = result["frames"], result["t0"]
    if t0 is None or not frames:
        raise RuntimeError("no start event or no frame recorded")
    final = frames[-1][1]
    if final == result["base"]:
        raise RuntimeError("the image did not change")
    shown = frames[-1][0]
    for t, h in reversed(frames):
        if h != final:
            break
        shown = t
    return max(0.0, shown - t0)


# --------------------------------------------------------------------------- decks
#
# jupyterlab-slideshow presents the live notebook panel: cells of the current slide
# get the class jp-deck-mod-onscreen (fragments shown so far: jp-deck-mod-visible), the
# body gets data-jp-deck-mode="presenting". Space / Shift+Space step through everything
# (fragments, subslides, slides); ArrowRight / ArrowLeft go slide to slide and skip
# subslides, ArrowDown / ArrowUp go through fragments and subslides.

DECK_STEP_LIMIT = 150  # Space presses allowed to reach the demo's slide
DECK_STEP_TIMEOUT = 0.8  # s for one step to show a different slide or fragment
DECK_STUCK_STEPS = 8  # this many presses in a row that change nothing: the end of the deck

# An expression: which cells are on screen ('o') / shown ('v'), e.g. "o3,ov4".
_DECK_STATE = "[...document.querySelectorAll('" + PANEL + r""" .jp-Notebook .jp-Cell')]
  .map((c, i) => (c.classList.contains('jp-deck-mod-onscreen') ? 'o' : '')
    + (c.classList.contains('jp-deck-mod-visible') ? 'v' : '') + i)
  .filter(s => !/^\d/.test(s)).join(',')"""

_DEMO_ON_SLIDE_JS = JS_HELPERS + r"""() => {
  const cell = lsUiCell();
  if (!cell || !cell.classList.contains('jp-deck-mod-onscreen')) return false;
  const cap = cell.querySelector('.ls-caption');
  if (!cap) return false;
  const r = cap.getBoundingClientRect();
  return r.width > 0 && r.height > 0 && getComputedStyle(cell).visibility !== 'hidden';
}"""


class Deck:
    """The jupyterlab-slideshow deck of a Notebook that has been opened (and run)."""

    def __init__(self, nb: Notebook):
        self.nb, self.page = nb, nb.page
        self.steps = 0

    def presenting(self) -> bool:
        return self.page.evaluate("() => document.body.dataset.jpDeckMode === 'presenting'")

    def start(self) -> "Deck":
        """Select the first cell (the deck starts at the active cell) and start the deck
        with the notebook toolbar's deck button."""
        page = self.page
        first = page.locator(f"{PANEL} .jp-Notebook .jp-Cell").first
        first.scroll_into_view_if_needed()
        first.click(position={"x": 3, "y": 3})
        page.keyboard.press("Escape")  # command mode: arrows are not typed into a cell
        button = page.locator(f'{PANEL} .jp-Toolbar [data-command="deck:toggle"]').first
        try:
            button.wait_for(state="visible", timeout=30_000)
        except Exception as exc:
            raise RuntimeError("the notebook toolbar has no deck button: is jupyterlab-slideshow installed?") from exc
        button.click()
        page.wait_for_function(
            "() => document.body.dataset.jpDeckMode === 'presenting'", timeout=20_000, polling=100)
        page.wait_for_function(f"() => ({_DECK_STATE}) !== ''", timeout=20_000, polling=100)
        return self

    def state(self) -> str:
        """Which cells are on screen / shown ('o3,ov4' ...)."""
        return self.page.evaluate(f"() => {_DECK_STATE}")

    def onscreen(self) -> list[int]:
        return [int(s.lstrip("ov")) for s in self.state().split(",") if s.startswith("o")]

    def demo_on_slide(self) -> bool:
        return self.page.evaluate(_DEMO_ON_SLIDE_JS)

    def stop(self, timeout: float = 10) -> None:
        """Leave the deck (Esc in the notebook) and reset the stored "presenting" setting,
        so that the next page does not open in a deck."""
        page = self.page
        from playwright.sync_api import TimeoutError as PlaywrightTimeout

        left = "() => document.body.dataset.jpDeckMode !== 'presenting'"
        if self.presenting():
            # Esc is bound to a focused cell (after a demo the canvas or a slider has it).
            page.evaluate(f"() => {{ const c = document.querySelector('{PANEL} .jp-Cell.jp-mod-active'); if (c) c.focus(); }}")
            page.keyboard.press("Escape")
            try:
                page.wait_for_function(left, timeout=timeout * 1000, polling=100)
            except PlaywrightTimeout:  # the remote's stop button, bottom right
                page.locator(".jp-Deck-Remote .jp-deck-mod-stop").first.click(timeout=timeout * 1000)
                page.wait_for_function(left, timeout=timeout * 1000, polling=100)
        reset_deck_setting(self.nb.server)

    def step(self, key: str = "Space", timeout: float = DECK_STEP_TIMEOUT) -> bool:
        """Press ``key``; True when the cells on screen / shown changed within ``timeout``."""
        from playwright.sync_api import TimeoutError as PlaywrightTimeout

        before = self.state()
        self.page.keyboard.press(key)
        self.steps += 1
        try:
            self.page.wait_for_function(f"(old) => ({_DECK_STATE}) !== old", arg=before,
                                        timeout=timeout * 1000, polling=50)
        except PlaywrightTimeout:
            return False
        return True

    def step_to_demo(self, limit: int = DECK_STEP_LIMIT) -> int:
        """Step forward until the demo's caption is on the current slide; return the steps.

        A press may change nothing in the cells' classes (the deck also steps through
        layers); only DECK_STUCK_STEPS such presses in a row mean the end of the deck."""
        still = 0
        for _ in range(limit):
            if self.demo_on_slide():
                return self.steps
            still = 0 if self.step() else still + 1
            if still >= DECK_STUCK_STEPS and not self.demo_on_slide():
                raise AssertionError(
                    f"the deck stopped moving after {self.steps} steps (cells on screen: {self.onscreen()}) "
                    "and the demo's slide was not reached")
        if self.demo_on_slide():
            return self.steps
        raise AssertionError(f"the demo's slide was not reached in {limit} steps (on screen: {self.onscreen()})")


def reset_deck_setting(server: LabServer) -> None:
    """Write jupyterlab-slideshow's stored setting back to "not presenting"."""
    path = server.workdir / "jupyter" / "lab-settings" / "jupyterlab-slideshow" / "plugin.jupyterlab-settings"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(LAB_SETTINGS["jupyterlab-slideshow/plugin"], indent=1))
