"""The course's language: the package's own strings in English or Polish (gettext).

Every string the package shows a person (widget labels and captions, figure titles,
axis labels and legends, printed reports, the exercise checkers' feedback) goes
through :func:`gettext` (imported as ``_`` in the package, as :func:`tr` in the
notebooks), looked up in the message catalogue of the current language::

    lecture_splines/locale/pl/LC_MESSAGES/lecture_splines.po   (the translations)
    lecture_splines/locale/pl/LC_MESSAGES/lecture_splines.mo   (compiled from it)

The language is ``LECTURE_SPLINES_LANG`` (``en`` or ``pl``) when the package is
imported, else English; :func:`set_language` changes it (what is drawn or printed
afterwards uses it). Exceptions stay in English: that is what Python users search
for.

>>> from lecture_splines import set_language, tr
>>> set_language("pl")
'pl'
>>> tr("nodes")
'węzły'
>>> set_language("en")
'en'
>>> tr("nodes")
'nodes'

Maintaining the catalogue (Babel, a dev dependency): ``python -m
lecture_splines.teaching.catalog`` (``make catalog``) collects the strings the package and the
English notebooks use, merges them into the ``.po`` file and compiles the ``.mo``;
``tests/test_i18n.py`` fails when a used string has no translation.
"""
from __future__ import annotations

import gettext as _gettext
import os
from pathlib import Path

__all__ = ["DOMAIN", "LANGUAGES", "LOCALE_DIR", "NP_", "N_", "get_language", "gettext", "grouped",
           "ngettext", "pgettext", "set_language", "tr", "yes_no"]

#: The languages the course is written in (the first is the source language).
LANGUAGES = ("en", "pl")
DOMAIN = "lecture_splines"
LOCALE_DIR = Path(__file__).resolve().parent / "locale"
ENV_VAR = "LECTURE_SPLINES_LANG"

_catalogues: dict[str, _gettext.NullTranslations] = {}
_current = "en"


def _catalogue(language: str) -> _gettext.NullTranslations:
    if language not in _catalogues:
        if language == LANGUAGES[0]:
            _catalogues[language] = _gettext.NullTranslations()
        else:
            # fallback=False: a missing compiled catalogue is a packaging error, not English
            _catalogues[language] = _gettext.translation(DOMAIN, LOCALE_DIR, [language])
    return _catalogues[language]


def _check(language) -> str:
    if not isinstance(language, str) or language.strip().lower() not in LANGUAGES:
        raise ValueError(f"language must be one of {', '.join(map(repr, LANGUAGES))}; "
                         f"got {language!r}")
    return language.strip().lower()


def set_language(language: str | None = None) -> str:
    """Use ``language`` (``"en"`` or ``"pl"``) for what the package draws and prints
    from now on; ``None``: the ``LECTURE_SPLINES_LANG`` environment variable, else
    English. Returns the language now in use.

    Examples
    --------
    >>> set_language("pl"), set_language("en")
    ('pl', 'en')
    """
    global _current
    if language is None:
        language = os.environ.get(ENV_VAR, "").strip() or LANGUAGES[0]
        try:
            language = _check(language)
        except ValueError:
            raise ValueError(f"{ENV_VAR} must be one of {', '.join(LANGUAGES)}; "
                             f"got {os.environ.get(ENV_VAR)!r}") from None
    else:
        language = _check(language)
    _catalogue(language)
    _current = language
    return _current


def get_language() -> str:
    """The language in use (``"en"`` or ``"pl"``)."""
    return _current


def gettext(message: str) -> str:
    """``message`` in the current language (the English text when not translated)."""
    return _catalogue(_current).gettext(message)


def ngettext(singular: str, plural: str, n: int) -> str:
    """The singular or plural form for ``n`` in the current language (Polish has three)."""
    return _catalogue(_current).ngettext(singular, plural, n)


def pgettext(context: str, message: str) -> str:
    """``message`` in the current language, in ``context`` (one English word that
    needs two Polish ones: "uniform" nodes are *równomierne*, a "uniform"
    parameterization is *równomierna*)."""
    return _catalogue(_current).pgettext(context, message)


def NP_(context: str, message: str) -> str:
    """:func:`N_` with a context: translate it with ``pgettext(context, message)``."""
    return message


def grouped(number: int) -> str:
    """A whole number with its digits grouped by thousands as the current language
    writes it: ``7,992`` in English, ``7 992`` in Polish (a no-break space; a comma
    there would read as a decimal comma).

    >>> set_language("pl"), grouped(664668666), set_language("en"), grouped(664668666)
    ('pl', '664\xa0668\xa0666', 'en', '664,668,666')
    """
    text = f"{int(number):,d}"
    return text if _current == "en" else text.replace(",", "\u00a0")


def yes_no(flag) -> str:
    """A truth value as a sentence in the current language writes it: ``"tak"`` /
    ``"nie"`` in Polish, ``"True"`` / ``"False"`` in English (there the printed rows
    keep the value a reader would get from Python: ``np.allclose(...)`` is ``True``).

    >>> set_language("pl"), yes_no(1 == 1), yes_no(False), set_language("en"), yes_no(True)
    ('pl', 'tak', 'nie', 'en', 'True')
    """
    # TRANSLATORS: a truth value in a printed sentence ("agrees with ...: True")
    return gettext("True") if bool(flag) else gettext("False")


#: The decimal sign each language prints (CONTRIBUTING, "Decimal separators"): a point in
#: both, as the lecture writes τ = 0.5 and as Python reads and prints numbers; a comma
#: would be ambiguous in a list ("0,5, 1,5"). Answers with a decimal comma are still read.
DECIMAL_SIGN = {"en": ".", "pl": "."}


class Number(float):
    """A number for a message: formatted (``{x:g}``, ``{x:.4f}``) with the current
    language's decimal sign (:data:`DECIMAL_SIGN`).

    >>> set_language("pl"), "{x:.3f}".format(x=Number(0.5)), set_language("en"), str(Number(0.5))
    ('pl', '0.500', 'en', '0.5')
    """

    def __format__(self, spec: str) -> str:
        text = float.__format__(self, spec or "g")
        return text.replace(".", DECIMAL_SIGN[_current])

    def __str__(self) -> str:
        return self.__format__("g")


def number(value, spec: str = "g") -> str:
    """``format(value, spec)`` with the current language's decimal sign (:class:`Number`)."""
    return format(Number(value), spec)


def N_(message: str) -> str:
    """Mark ``message`` for the catalogue without translating it now (module-level
    tables); translate it with :func:`gettext` where it is shown."""
    return message


#: The notebooks' name for :func:`gettext` (``_`` is IPython's last result there).
tr = gettext

try:
    set_language(None)
except ValueError as error:  # a typo in the environment must not stop the import
    import warnings

    warnings.warn(f"{error}; using English", stacklevel=2)
