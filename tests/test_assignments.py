"""The committed student and solution notebooks are what the nbgrader source generates.

One source per assignment (assignments/source/<assignment>/<notebook>.ipynb); the
student copies in notebooks/exercises/ and the worked solutions in notebooks/solutions/
are generated from it (`make assignments`). This test regenerates both in memory
(nbgrader's own generate_assignment preprocessors) and fails on any difference in
cells, sources or metadata; outputs are compared by nbval.
"""
import nbformat

from lecture_splines.teaching import course


def test_committed_copies_are_generated_from_the_source():
    problems = course.differences()
    assert not problems, "\n".join(problems)


def _task(cell) -> str:
    """The grade_id of the task text of a written answer cell ("task6_written": "task6_text")."""
    return cell.metadata["nbgrader"]["grade_id"].split("_")[0] + "_text"


def test_every_assignment_has_enough_tasks():
    for name, notebooks in course.assignments().items():
        for path in notebooks:
            cells = nbformat.read(path, 4).cells
            graded = [c for c in cells if c.metadata.get("nbgrader", {}).get("grade")]
            text = {c.metadata["nbgrader"]["grade_id"]: c.source for c in cells
                    if c.metadata.get("nbgrader", {}).get("grade_id", "").endswith("_text")}
            written = [c for c in graded if c.cell_type == "markdown"]
            predict = [c for c in written if "Predict" in text[_task(c)] and "demo" in text[_task(c)]]
            conceptual = [c for c in written if c not in predict]
            assert len(graded) >= 5, (name, len(graded))
            assert len(conceptual) >= 2, (name, len(conceptual))   # explain or prove
            assert predict, name                                   # predict, then check
            for c in written:  # a model answer, removed from the student copy
                assert c.source.startswith("### BEGIN SOLUTION"), (name, _task(c))
                assert c.source.rstrip().endswith("### END SOLUTION"), (name, _task(c))
                assert len(c.source) > 200, (name, _task(c))
            assert all(c.metadata["nbgrader"]["points"] > 0 for c in graded)


def test_student_copy_has_no_solutions_and_solution_copy_no_markers():
    for notebooks in course.assignments().values():
        for path in notebooks:
            ex = nbformat.read(course.EXERCISES / path.name, 4)
            so = nbformat.read(course.SOLUTIONS / path.name.replace("_exercises", "_solutions"), 4)
            ex_text = "\n".join(c.source for c in ex.cells)
            so_text = "\n".join(c.source for c in so.cells)
            for marker in ("BEGIN SOLUTION", "HIDDEN TESTS", "assert check."):
                assert marker not in ex_text and marker not in so_text, (path.name, marker)
            assert course.CODE_STUB in ex_text
            assert "try first!." not in ex_text
