"""Issue 22: every step of every deck fits on the screen.

For each topic notebook 01-06 in both languages (notebooks/ and notebooks/pl/): open it
(one JupyterLab server and one browser page for the whole module), Run All once (the
demos are live widgets: their stored outputs hold no widget state, so only a kernel
draws what the lecturer shows), then for each screen start the deck at the title cell
and press Space until the deck ends. After every step, every element of the cells
shown on the current slide must lie inside the viewport (nothing past the right or
bottom edge, nothing scrolled away above the top) and no element of theirs may need
scrolling (an output or a code block wider or taller than its box). A failing step is
saved as tests/browser/screenshots/overflow-<notebook>-<screen>-step<N>.png, and the
test lists every failing step of the deck, not only the first.

Screens: 1280x720 at 100 %, and 1920x1080 at 150 % browser zoom (the README's advice).
The latter is the same 1280x720 CSS pixels at 1.5 device pixels each; the page keeps
its kernel and outputs and only its device scale factor changes (Chrome DevTools
Protocol, Emulation.setDeviceMetricsOverride), which is what the browser's zoom does
to the layout.
"""
import time

import pytest

import lab
from conftest import SCREENSHOTS

pytestmark = pytest.mark.browser

TOPICS = (
    "01_natural_cubic_spline.ipynb",
    "02_catmull_rom.ipynb",
    "03_bspline_global_interpolation.ipynb",
    "04_bspline_iterative_pia.ipynb",
    "05_lecture_formula_checks.ipynb",
    "06_beyond_the_lecture.ipynb",
)
DECKS = TOPICS + tuple(f"pl/{n}" for n in TOPICS)
SCREENS = {"1280x720": 1, "1920x1080": 1.5}  # name -> device pixels per CSS pixel
VIEWPORT = {"width": 1280, "height": 720}
STEP_LIMIT = 200  # Space presses per deck
STEP_TIMEOUT = 3.0  # s for a press to change the slide, the fragment or the active cell (2 busy cores)
TOLERANCE = 1  # px (sub-pixel rounding)

# What the deck shows now: cells on screen ('o'), shown ('v'), active ('a').
_STATE = "[...document.querySelectorAll('" + lab.PANEL + r""" .jp-Notebook .jp-Cell')]
  .map((c, i) => (c.classList.contains('jp-deck-mod-onscreen') ? 'o' : '')
    + (c.classList.contains('jp-deck-mod-visible') ? 'v' : '')
    + (c.classList.contains('jp-mod-active') ? 'a' : '') + i)
  .filter(s => !/^\d/.test(s)).join(',')"""

# Elements of the shown cells that leave the viewport or need scrolling.
_OVERFLOW_JS = "(tol) => { const PANEL = '" + lab.PANEL + r"""';
  const W = window.innerWidth, H = window.innerHeight, found = [];
  const cells = [...document.querySelectorAll(PANEL + ' .jp-Notebook .jp-Cell')];
  const name = (e) => {
    const cls = typeof e.className === 'string' ? e.className.split(/\s+/).filter(c => c).slice(0, 2).join('.') : '';
    const text = (e.innerText || e.textContent || '').trim().replace(/\s+/g, ' ').slice(0, 60);
    return `${e.tagName.toLowerCase()}${cls ? '.' + cls : ''}${text ? ' "' + text + '"' : ''}`;
  };
  const sc = document.scrollingElement;
  if (sc.scrollHeight > sc.clientHeight + tol || sc.scrollWidth > sc.clientWidth + tol)
    found.push({cell: -1, what: `the page scrolls (${sc.scrollWidth}x${sc.scrollHeight})`});
  cells.forEach((cell, i) => {
    if (!cell.classList.contains('jp-deck-mod-onscreen') || !cell.classList.contains('jp-deck-mod-visible')) return;
    if (getComputedStyle(cell).visibility === 'hidden' || getComputedStyle(cell).display === 'none') return;
    let worst = null;
    // Rectangles and scroll sizes are cheap once laid out; styles are read only for the
    // few elements that look out of bounds.
    for (const e of [cell, ...cell.querySelectorAll('*')]) {
      const r = e.getBoundingClientRect();
      if (r.width < 1 || r.height < 1) continue;
      const out = r.bottom > H + tol || r.right > W + tol || r.top < -tol;
      const scrolls = e.scrollWidth > e.clientWidth + tol || e.scrollHeight > e.clientHeight + tol;
      if (!out && !(scrolls && e.clientHeight > 0)) continue;
      if (e.closest('mjx-assistive-mml')) continue;  // MathJax's hidden MathML for screen readers
      const st = getComputedStyle(e);
      if (st.visibility === 'hidden' || st.position === 'fixed') continue;
      let why = null;
      if (r.bottom > H + tol) why = `bottom at ${Math.round(r.bottom)} px > ${H}`;
      else if (r.right > W + tol) why = `right edge at ${Math.round(r.right)} px > ${W}`;
      else if (r.top < -tol) why = `top at ${Math.round(r.top)} px (scrolled away)`;
      else if (/(auto|scroll)/.test(st.overflowX + st.overflowY))
        why = `needs scrolling (${e.scrollWidth}x${e.scrollHeight} in ${e.clientWidth}x${e.clientHeight})`;
      if (why) { worst = {cell: i, what: `${name(e)}: ${why}`}; if (e !== cell) break; }
    }
    if (worst) found.push(worst);
  });
  return found;
}"""


@pytest.fixture(scope="module")
def walk_page(browser, lab_server):
    page = lab.new_page(browser, viewport=VIEWPORT)
    page.lab_cdp = page.context.new_cdp_session(page)
    yield page
    page.context.close()
    lab.reset_deck_setting(lab_server)


def _set_scale(page, scale: float) -> None:
    page.lab_cdp.send("Emulation.setDeviceMetricsOverride", {
        **VIEWPORT, "deviceScaleFactor": scale, "mobile": False})
    page.wait_for_function(f"() => window.devicePixelRatio === {scale}", timeout=10_000)


def _state(page) -> str:
    return page.evaluate(f"() => {_STATE}")


def _settled(page) -> None:
    """Two animation frames: the deck's layout for this step is done."""
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def _walk(page, deck: lab.Deck, label: str) -> tuple[int, list[str]]:
    """Press Space to the end of the deck; return (steps, failures)."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    failures, steps = [], 0
    for step in range(STEP_LIMIT + 1):
        _settled(page)
        found = page.evaluate(_OVERFLOW_JS, TOLERANCE)
        if found:
            shot = SCREENSHOTS / f"overflow-{label}-step{step:03d}.png"
            SCREENSHOTS.mkdir(exist_ok=True)
            page.screenshot(path=str(shot))
            for f in found:
                failures.append(f"step {step} (cell {f['cell']}): {f['what']} [{shot.name}]")
        before = _state(page)
        page.keyboard.press("Space")
        try:
            page.wait_for_function(f"(old) => ({_STATE}) !== old", arg=before,
                                   timeout=STEP_TIMEOUT * 1000, polling=30)
        except PlaywrightTimeout:
            # A second press to be sure this is the end, not a slow step.
            page.keyboard.press("Space")
            try:
                page.wait_for_function(f"(old) => ({_STATE}) !== old", arg=before,
                                       timeout=STEP_TIMEOUT * 1000, polling=30)
            except PlaywrightTimeout:
                return steps, failures
        steps += 1
    raise AssertionError(f"{label}: the deck did not end within {STEP_LIMIT} steps")


def _last_shown_cell(path) -> int:
    import nbformat

    cells = nbformat.read(path, as_version=4).cells
    return max(i for i, c in enumerate(cells)
               if (c.metadata.get("slideshow") or {}).get("slide_type") not in ("skip", "notes"))


@pytest.mark.parametrize("name", DECKS)
def test_every_step_of_the_deck_fits(lab_server, walk_page, name):
    page = walk_page
    t0 = time.monotonic()
    _set_scale(page, 1)
    nb = lab.Notebook(page, lab_server, name).open()
    nb.run_all()
    problems = nb.problems()
    assert not problems, "errors in the notebook:\n" + "\n".join(problems)
    t_run = time.monotonic()
    failures, report = [], []
    last = _last_shown_cell(lab_server.notebook_dir / name)
    try:
        for screen, scale in SCREENS.items():
            _set_scale(page, scale)
            deck = lab.Deck(nb).start()
            assert deck.onscreen()[:1] == [0], f"the deck did not start at the title cell: {deck.onscreen()}"
            label = f"{name.removesuffix('.ipynb').replace('/', '-')}-{screen}"
            t = time.monotonic()
            steps, found = _walk(page, deck, label)
            assert last in deck.onscreen(), (
                f"{screen}: the walk ended after {steps} steps before the last cell {last} (on screen: {deck.onscreen()})")
            failures += [f"{screen} {f}" for f in found]
            report.append(f"{screen}: {steps} steps in {time.monotonic() - t:.1f} s")
            deck.stop()
    finally:
        _set_scale(page, 1)
        lab_server.shutdown_kernels()
    print(f"\n{name}: open + Run All {t_run - t0:.1f} s; " + "; ".join(report))
    assert page.lab_errors == [], f"JavaScript errors: {page.lab_errors}"
    assert not failures, f"{len(failures)} overflows in the deck of {name}:\n" + "\n".join(failures)
