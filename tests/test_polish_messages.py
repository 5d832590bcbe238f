"""The checkers' and notebooks' wording the Polish review asked for (issue 24)."""
from __future__ import annotations

import pytest
import sympy as sp

from lecture_splines import get_language, set_language, yes_no
from lecture_splines.exercises import check
from lecture_splines.exercises._core import AnswerError, _describe_shape, to_array, to_expr


@pytest.fixture
def polish():
    before = get_language()
    set_language("pl")
    yield
    set_language(before)


def test_yes_no_is_a_word_in_polish_and_python_in_english(polish):
    assert (yes_no(True), yes_no(0), yes_no(sp.Integer(1) == 1)) == ("tak", "nie", "tak")
    set_language("en")
    assert (yes_no(True), yes_no(False)) == ("True", "False")


@pytest.mark.parametrize("cols, words", [(1, "po 1 liczbie"), (3, "po 3 liczby"), (5, "po 5 liczb"),
                                         (12, "po 12 liczb"), (22, "po 22 liczby")])
def test_rows_of_numbers_agree_with_both_counts(polish, cols, words):
    assert _describe_shape((5, cols)) == f"5 wierszy {words}"
    assert _describe_shape((2, cols)) == f"2 wiersze {words}"


def test_an_unreadable_formula_gets_an_example_in_the_task_own_names():
    names = {"c_im1": sp.Symbol("c_im1"), "c_i": sp.Symbol("c_i")}
    with pytest.raises(AnswerError) as error:
        to_expr("c_im1 + (", names)
    assert 'e.g. "2*c_im1 - c_i"' in str(error.value) and "p_im1" not in str(error.value)


def test_a_name_where_numbers_are_asked_for_is_said_once(polish):
    with pytest.raises(AnswerError) as error:
        to_array("abc", what="twoja wartość S")
    message = str(error.value)
    assert "`abc` nie jest liczbą" in message and ":" not in message


@pytest.fixture
def shell():
    from IPython.core.interactiveshell import InteractiveShell

    InteractiveShell.clear_instance()
    ip = InteractiveShell.instance()
    ip.run_cell("from lecture_splines.exercises import check", store_history=True)
    yield ip
    InteractiveShell.clear_instance()


def test_a_syntax_error_in_the_answer_cell_is_named(shell, capsys):
    shell.run_cell("answer = (20, 18)", store_history=True)
    shell.run_cell("r1 = check.natural_condition_count(answer, n=5)", store_history=True)
    shell.run_cell("answer = (1, ", store_history=True)  # task 2's answer cell: never runs
    shell.run_cell("r2 = check.natural_tridiagonal_row(answer)", store_history=True)
    r2 = shell.user_ns["r2"]
    assert not r2.ok and r2.message.startswith("The answer cell did not run (a syntax error)")
    assert "still holds" not in r2.message
    capsys.readouterr()


def test_an_interrupted_answer_cell_is_named(shell, capsys):
    shell.run_cell("answer = check.NO_ANSWER", store_history=True)
    shell.run_cell("raise KeyboardInterrupt", store_history=True)  # what the timeout's interrupt leaves
    shell.run_cell("r1 = check.natural_condition_count(answer, n=5)", store_history=True)
    r1 = shell.user_ns["r1"]
    assert not r1.ok and "stopped before it finished" in r1.message
    assert "KeyboardInterrupt" not in r1.message
    capsys.readouterr()


def test_the_end_rules_are_shown_in_polish_and_kept_in_code(polish):
    import matplotlib

    matplotlib.use("Agg")
    from lecture_splines.widgets import catmull_rom_ui

    ui = catmull_rom_ui(ends="closed")
    dropdown = ui.controls["ends"]
    assert dropdown.options == (("z wykładu", "lecture"), ("krzywa zamknięta", "closed"), ("odbite", "reflected"))
    assert dropdown.value == "closed" and "końce: krzywa zamknięta" in ui.caption_text()
    set_language("en")
    assert "ends = lecture" in catmull_rom_ui().caption_text()
