"""Issue 15: a Polish topic notebook in JupyterLab: it runs, and its demo speaks Polish.

The English notebook and its Polish twin (notebooks/pl/) are opened and run in turn;
the Polish one must show its Polish title, the demo's caption, control labels, and the
figure's legend and axis labels (read from the kernel: they are drawn on a canvas) in
Polish: other words than the English notebook shows, with Polish letters, and the demo
must still respond (a slider step renames the caption's value and redraws). A
screenshot is saved to tests/browser/screenshots/pl-02_catmull_rom.png.
"""
import ast
import re

import pytest

import lab
from conftest import SCREENSHOTS

pytestmark = pytest.mark.browser

NAME = "02_catmull_rom.ipynb"
POLISH = set("ąćęłńóśźżĄĆĘŁŃÓŚŹŻ")
FIGURE_TEXT = ("[t.get_text() for leg in ui.fig.legends for t in leg.get_texts()]"
               " + [a.get_xlabel() for a in ui.fig.axes] + [a.get_title() for a in ui.fig.axes]")
LABELS_JS = (lab.JS_HELPERS + "() => [...lsUiCell().querySelectorAll('.widget-label, button, .widget-checkbox')]"
             ".map(e => e.innerText.trim()).filter(t => t)")
TITLE_JS = f"() => document.querySelector('{lab.PANEL} .jp-MarkdownOutput h1')?.innerText.trim()"


def _shown(page, server, name):
    nb = lab.Notebook(page, server, name).open()
    nb.run_all()
    problems = nb.problems()
    assert not problems, f"errors in {name}:\n" + "\n".join(problems)
    nb.wait_ui()
    return nb, {
        "title": page.evaluate(TITLE_JS) or "",
        "caption": nb.caption(),
        "labels": page.evaluate(LABELS_JS),
        "figure": [t for t in ast.literal_eval(server.kernel_eval(name, FIGURE_TEXT)) if t.strip()],
        "language": ast.literal_eval(server.kernel_eval(name, "__import__('lecture_splines').get_language()")),
    }


def test_polish_notebook_runs_and_its_demo_speaks_polish(lab_server, page):
    assert (lab_server.notebook_dir / "pl" / NAME).exists()
    _, english = _shown(page, lab_server, NAME)
    # the students' lab (as `make lab` / `make lab-pl` start it): no nbgrader instructor tools
    menus = page.locator(".lm-MenuBar-itemLabel").all_inner_texts()
    assert "File" in menus and not [m for m in menus if "grader" in m.lower()], menus
    buttons = " ".join(page.locator(f"{lab.PANEL} .jp-Toolbar").all_inner_texts())
    assert "Validate" not in buttons and "Assignment" not in buttons, buttons
    assert lab_server.request("/formgrader")[0] == 404
    nb, polish = _shown(page, lab_server, f"pl/{NAME}")
    assert (english["language"], polish["language"]) == ("en", "pl")
    for what in ("title", "caption"):
        assert polish[what] != english[what], (what, polish[what])
    import nbformat

    heading = nbformat.read(lab.NOTEBOOKS / "pl" / NAME, as_version=4).cells[0].source.splitlines()[0]
    assert polish["title"] == heading.lstrip("# ").strip(), (polish["title"], heading)
    # (a canvas label such as "Figure 0" would be the widget library's, not the lesson's)
    words = lambda texts: {t for t in texts if sum(ch.isalpha() for ch in t) >= 3  # noqa: E731
                           and not re.fullmatch(r"Figure \d+", t)}
    assert words(polish["labels"]), polish["labels"]
    untranslated = words(polish["labels"]) & words(english["labels"])
    assert not untranslated, f"control labels still in English: {sorted(untranslated)}"
    assert words(polish["figure"]), polish["figure"]
    untranslated = words(polish["figure"]) & words(english["figure"])
    assert not untranslated, f"figure text still in English: {sorted(untranslated)}"
    assert POLISH & set(" ".join(polish["figure"] + [polish["caption"]] + polish["labels"]))

    # the Polish demo responds like the English one
    slider = nb.slider_names()[0]
    caption, image = nb.caption(), nb.image_hash()
    nb.press_slider(slider)
    nb.wait_caption_not(caption, f"= {nb.slider_readout(slider)}")
    nb.wait_image_not(image)
    nb.wait_image_quiet()
    nb.screenshot(SCREENSHOTS / f"pl-{NAME.removesuffix('.ipynb')}.png")
    assert page.lab_errors == [], f"JavaScript errors: {page.lab_errors}"
