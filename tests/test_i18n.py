"""The package's own strings in Polish (issue 15): set_language and the catalogue.

``test_catalogue_is_complete`` is the drift guard for the package's strings: it fails
when the code (modules or English notebooks' code cells) uses a string that the Polish
catalogue does not translate, when a translation is fuzzy or loses a ``{placeholder}``,
and when the compiled ``.mo`` is out of step with the ``.po``.
"""
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lecture_splines
from lecture_splines import i18n, set_language, tr
from lecture_splines.teaching import catalog as _catalog

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def english_afterwards():
    yield
    set_language("en")


def test_catalogue_is_complete():
    problems = _catalog.problems()
    assert not problems, "\n".join(problems[:40]) + (
        f"\n... and {len(problems) - 40} more" if len(problems) > 40 else "")


def test_the_catalogue_is_not_empty():
    template = _catalog.extract()
    ids = [m.id for m in template if m.id]
    assert len(ids) > 300  # widgets, reports, checkers and notebooks all use it
    set_language("pl")
    translated = sum(tr(m) != m for m in ids if isinstance(m, str))
    assert translated > 0.9 * len(ids)


def test_set_language_switches_what_is_shown():
    assert lecture_splines.set_language("pl") == "pl" == lecture_splines.get_language()
    assert tr("nodes") == "węzły"
    assert set_language("en") == "en"
    assert tr("nodes") == "nodes"
    assert set_language(" PL ") == "pl"


@pytest.mark.parametrize("bad", ["de", "", None, 3, "polish"])
def test_a_language_we_do_not_have_is_an_error(bad):
    if bad is None:
        return  # None means: from the environment
    with pytest.raises(ValueError, match=r"language must be one of 'en', 'pl'; got"):
        set_language(bad)
    assert i18n.get_language() == "en"


def test_polish_plural_forms():
    set_language("pl")
    plural = i18n._catalogue("pl").plural
    assert [plural(n) for n in (1, 2, 4, 5, 12, 22, 25, 101)] == [0, 1, 1, 2, 2, 1, 2, 2]


def _language_in_subprocess(value):
    env = dict(os.environ)
    env.pop(i18n.ENV_VAR, None)
    if value is not None:
        env[i18n.ENV_VAR] = value
    out = subprocess.run([sys.executable, "-W", "always", "-c",
                          "import lecture_splines as ls; print(ls.get_language(), ls.tr('nodes'))"],
                         capture_output=True, text=True, env=env, check=True, timeout=120)
    return out.stdout.split(), out.stderr


def test_the_environment_variable_chooses_the_default():
    assert _language_in_subprocess(None)[0] == ["en", "nodes"]
    assert _language_in_subprocess("pl")[0] == ["pl", "węzły"]
    (shown, warning) = _language_in_subprocess("klingon")
    assert shown == ["en", "nodes"]
    assert "LECTURE_SPLINES_LANG must be one of en, pl; got 'klingon'; using English" in warning


def test_exceptions_stay_english():
    set_language("en")
    with pytest.raises(ValueError) as english:
        lecture_splines.NaturalCubicSpline([0.0, 1.0, 1.0], [1.0, 2.0, 3.0])
    set_language("pl")
    with pytest.raises(ValueError) as polish:
        lecture_splines.NaturalCubicSpline([0.0, 1.0, 1.0], [1.0, 2.0, 3.0])
    assert str(polish.value) == str(english.value)
    assert not set("ąćęłńóśźż") & set(str(polish.value))


def test_reports_follow_the_language():
    """A printed report and a figure label made after set_language("pl") are Polish."""
    points = np.array([[0, 0], [1, 2], [3, 3], [4, 1], [6, 2], [7, 0], [9, 1]], float)
    set_language("en")
    english = lecture_splines.check_lecture().table()
    history_en = str(lecture_splines.pia_fit(points, tol=1e-6))
    set_language("pl")
    polish = lecture_splines.check_lecture().table()
    history_pl = str(lecture_splines.pia_fit(points, tol=1e-6))
    assert polish != english and set("ąćęłńóśźż") & set(polish)
    assert history_pl != history_en


# --- the checks themselves can fail ---------------------------------------------------

def _tiny_project(tmp_path, msgstr, msgid="Hello {name}"):
    """A package using one string, and a Polish catalogue translating it as msgstr."""
    from babel.messages.catalog import Catalog
    from babel.messages.mofile import write_mo
    from babel.messages.pofile import write_po

    package = tmp_path / "pkg"
    package.mkdir()
    (package / "m.py").write_text(f"from x import _\nprint(_({msgid!r}))\n", encoding="utf-8")
    locale = tmp_path / "locale"
    folder = locale / "pl" / "LC_MESSAGES"
    folder.mkdir(parents=True)
    catalog = Catalog(locale="pl", domain=i18n.DOMAIN)
    if msgstr is not None:
        catalog.add(msgid, msgstr)
    buf = io.BytesIO()
    write_po(buf, catalog)
    (folder / f"{i18n.DOMAIN}.po").write_bytes(buf.getvalue())
    buf = io.BytesIO()
    write_mo(buf, catalog)
    (folder / f"{i18n.DOMAIN}.mo").write_bytes(buf.getvalue())
    return dict(root=tmp_path, package=package, locale_dir=locale)


def test_catalogue_check_finds_a_missing_string(tmp_path):
    found = _catalog.problems(**_tiny_project(tmp_path, None))
    assert len(found) == 1 and "'Hello {name}'" in found[0] and "not in the catalogue" in found[0]


def test_catalogue_check_finds_an_empty_translation(tmp_path):
    found = _catalog.problems(**_tiny_project(tmp_path, ""))
    assert len(found) == 1 and "has no translation" in found[0]


def test_catalogue_check_finds_a_lost_placeholder(tmp_path):
    found = _catalog.problems(**_tiny_project(tmp_path, "Cześć {imie}"))
    assert len(found) == 1 and "placeholders" in found[0]


def test_catalogue_check_passes_a_good_translation(tmp_path):
    assert _catalog.problems(**_tiny_project(tmp_path, "Cześć, {name}")) == []


def test_catalogue_check_finds_a_stale_mo(tmp_path):
    where = _tiny_project(tmp_path, "Cześć, {name}")
    po = where["locale_dir"] / "pl" / "LC_MESSAGES" / f"{i18n.DOMAIN}.po"
    po.write_text(po.read_text(encoding="utf-8").replace("Cześć, {name}", "Witaj, {name}"),
                  encoding="utf-8")
    found = _catalog.problems(**where)
    assert len(found) == 1 and "out of step" in found[0]


def test_printed_curves_follow_the_language_and_repr_does_not():
    curve = lecture_splines.CatmullRom([[0, 0], [1, 2], [3, 3], [4, 1], [6, 2]], tau=0.5)
    english = repr(curve)
    assert str(curve) == english == ("CatmullRom(5 points in 2-D, tau=0.5, ends='lecture', "
                                      "4 segments, t in [0, 4])")
    set_language("pl")
    assert repr(curve) == english
    assert str(curve) == "CatmullRom(5 punktów w 2D, tau=0.5, ends='lecture', 4 segmenty, t w [0, 4])"
