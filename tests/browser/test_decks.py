"""Issue 13: the topic notebooks as decks (jupyterlab-slideshow) with live demos.

Per notebook and screen: open the notebook, Run All, select the first cell and start
the deck from the notebook toolbar; the deck starts at the title slide. Step with
Space, the key that visits every fragment, subslide and slide (at most
lab.DECK_STEP_LIMIT presses), until the demo's caption is on the
current slide, whatever the slide metadata in between (06: its first demo, then on to
its second, each checked as below). On that slide: the text and the
demo are presentation-sized and the whole demo output fits on the screen; one key on
the first slider (τ on notebook 02) changes the caption, a drag moves data point 1, and
after each the canvas equals the kernel's figure pixel for pixel.

Screens: 1280x720 at 100 % zoom, and 1920x1080 at 150 % browser zoom (the README's
advice), which lays the slide out in the same 1280x720 CSS pixels at 1.5 device pixels
each. Screenshots: tests/browser/screenshots/deck-<notebook>-<W>x<H>.png (the Polish
deck of 02 too: deck-pl-02_catmull_rom-...; 06: deck-06_beyond_the_lecture-<demo>-...).
"""
import time

import pytest

import lab
from conftest import SCREENSHOTS, screenshot_if_failed
from test_notebooks_in_browser import _assert_browser_shows_kernel_figure, _drag_and_wait, _drag_vector, _within

pytestmark = pytest.mark.browser

# Every deck with a demo (lab.DEMOS), and the Polish deck of 02 (longer words, the same
# slides); 06's two demos are on two slides: the deck is stepped to each in turn.
DECKS = (*lab.DEMOS, "pl/02_catmull_rom.ipynb")
SCREENS = {  # name -> (CSS viewport, device pixels per CSS pixel)
    "1280x720": ({"width": 1280, "height": 720}, 1),
    "1920x1080": ({"width": 1280, "height": 720}, 1.5),
}
# Presentation sizes (CSS px; jupyterlab/overrides.json sets them while presenting).
MIN_TEXT_PX = 20  # markdown text
MIN_WIDGET_TEXT_PX = 17  # captions, slider labels
MIN_CANVAS_SHARE = 0.4  # the demo's figure is at least this share of the screen width


@pytest.fixture
def deck_page(browser, lab_server, request):
    viewport, scale = SCREENS[request.param]
    page = lab.new_page(browser, viewport=viewport, device_scale_factor=scale)
    yield page
    screenshot_if_failed(page, request)
    deck = getattr(page, "lab_deck", None)
    if deck is not None:
        try:
            deck.stop()
        except Exception:  # the page may be gone; the stored setting is reset below
            pass
    page.context.close()
    lab.reset_deck_setting(lab_server)  # the next page must not open in a deck
    lab_server.shutdown_kernels()


def _slide_starts(path) -> list[int]:
    """Indices of the cells that start a slide (the first cell always does)."""
    import nbformat

    cells = nbformat.read(path, as_version=4).cells
    return [0] + [i for i, c in enumerate(cells) if i and (c.metadata.get("slideshow") or {}).get(
        "slide_type") in ("slide", "subslide")]


def _font_px(page, selector_js: str) -> float:
    return page.evaluate(f"() => {{ const e = {selector_js}; return e ? parseFloat(getComputedStyle(e).fontSize) : 0; }}")


@pytest.mark.parametrize("deck_page", list(SCREENS), indirect=True)
@pytest.mark.parametrize("name", DECKS)
def test_deck_reaches_the_demo_and_it_is_live(lab_server, deck_page, name, request):
    page = deck_page
    screen = request.node.callspec.params["deck_page"]
    t0 = time.monotonic()
    nb = lab.Notebook(page, lab_server, name).open()
    nb.run_all()
    problems = nb.problems()
    assert not problems, "errors in the notebook:\n" + "\n".join(problems)
    t_run = time.monotonic()

    deck = page.lab_deck = lab.Deck(nb).start()
    assert deck.onscreen() and deck.onscreen()[0] == 0, (
        f"the deck did not start at the first cell (on screen: {deck.onscreen()})")
    first_text = f"document.querySelector('{lab.PANEL} .jp-Cell .jp-RenderedMarkdown p')"
    text_px = _font_px(page, first_text)
    assert text_px >= MIN_TEXT_PX, f"slide text is {text_px} px, want >= {MIN_TEXT_PX} (overrides.json installed?)"
    demos = lab.DEMOS.get(name.removeprefix("pl/"), ("ui",))
    steps = []
    for index, variable in enumerate(demos):
        if len(demos) > 1:
            nb.select_demo(index, variable, scroll=False)
        steps.append(_demo_in_deck_is_live(nb, deck, lab_server, name, screen, first=index == 0))
    deck.stop()
    assert not deck.presenting(), "Esc (and the stop button) did not leave the deck"
    assert page.lab_errors == [], f"JavaScript errors: {page.lab_errors}"
    print(f"\n{name} {screen}: open + Run All {t_run - t0:.1f} s, {steps} steps to the demo(s), "
          f"deck + demo {time.monotonic() - t_run:.1f} s")


def _demo_in_deck_is_live(nb, deck, lab_server, name, screen, first):
    """Step the deck on to the selected demo's slide: the demo is presentation-sized and
    on the screen, and a slider key and a drag work there (the canvas then equal to the
    kernel's figure). Returns the deck's steps so far."""
    page = nb.page
    steps = deck.step_to_demo()
    slides = _slide_starts(lab_server.notebook_dir / name)
    if len(slides) > 1 and first:  # the notebook is cut into slides: the demo is not on the title slide
        assert steps >= 1, f"the demo was on the title slide (slides start at cells {slides})"
    assert deck.presenting(), "the deck stopped presenting while stepping"
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        nb.wait_ui()
    except PlaywrightTimeout:
        pytest.fail(f"the demo {nb.ui_var}'s canvas showed no image on its slide; problems: {nb.problems()}",
                    pytrace=False)

    # Presentation-sized, and the whole demo output on the screen.
    caption_px = float(nb.ui_cell.locator(".ls-caption").first.evaluate(
        "e => parseFloat(getComputedStyle(e).fontSize)"))
    assert caption_px >= MIN_WIDGET_TEXT_PX, f"the caption is {caption_px} px, want >= {MIN_WIDGET_TEXT_PX}"
    out = nb.ui_output()
    out.scroll_into_view_if_needed()
    box, height = out.bounding_box(), page.viewport_size["height"]
    assert box and box["height"] <= height, f"the demo output is {box and box['height']:.0f} px tall, the screen {height}"
    canvas = nb.top_canvas_box()
    assert canvas["width"] >= MIN_CANVAS_SHARE * page.viewport_size["width"], canvas
    shot = SCREENSHOTS / f"deck-{name.removesuffix('.ipynb').replace('/', '-')}{nb.demo_suffix}-{screen}.png"
    SCREENSHOTS.mkdir(exist_ok=True)

    # The slider: τ where there is one, else the first.
    names = nb.slider_names()
    assert names, "the demo has no .ls-slider-* slider"
    slider = "tau" if "tau" in names else names[0]
    caption, image = nb.caption(), nb.image_hash()
    key = nb.press_slider(slider)
    readout = nb.slider_readout(slider)
    what = f"{key} on slider {slider!r} in the deck (readout {readout!r}, caption was {caption!r})"
    _within(f"the caption to name the new value after {what}", nb.wait_caption_not, caption,
            nb.caption_value(readout))
    _within(f"the figure to change after {what}", nb.wait_image_not, image)
    _assert_browser_shows_kernel_figure(nb, f"{what}")

    # A drag of data point 1.
    geometry, image = nb.geometry(), nb.image_hash()
    _, _, what = _drag_and_wait(nb, 1, *_drag_vector(geometry, 1))
    what += " in the deck"
    _within(f"the figure to change after {what}", nb.wait_image_not, image)
    _assert_browser_shows_kernel_figure(nb, what)
    assert deck.presenting() and deck.demo_on_slide(), "the deck left the demo's slide during the demo"
    page.screenshot(path=str(shot))
    return steps
