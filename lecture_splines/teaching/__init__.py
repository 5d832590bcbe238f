"""The lecturer's tools, apart from what a student imports.

A student's notebook imports :mod:`lecture_splines` and :mod:`lecture_splines.exercises`
(the checkers and the task data). Everything here is for the lecturer and the
developers, and none of it is visible to a submission while it is graded (the grading
sandbox hides this folder):

- :mod:`.course`: the nbgrader course (student and solution copies from one source);
- :mod:`.grade`: grading a class (``make grade``);
- :mod:`.sandbox`: the isolated run of one submission (bubblewrap);
- :mod:`.answers`: the plain answer data a submission hands to the trusted checks;
- :mod:`.trusted`: the checks, run where no student code ran, and the feedback;
- :mod:`.handouts`: the PDF handouts (``make handouts``);
- :mod:`.notebook_i18n`, :mod:`.catalog`: the Polish edition (``make notebooks``,
  ``make catalog``);
- :mod:`.execute_notebooks`: re-executing notebooks from a fresh kernel.
"""
from ._runner import defer_iri_syntax

defer_iri_syntax()  # (1.5-2 s less for every lecturer's process that reads a notebook)
