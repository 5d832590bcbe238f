"""All exercise checkers: ``from lecture_splines.exercises import check``.

Each ``check.<task>(answer, **task_data)`` returns a
:class:`~lecture_splines.exercises.CheckResult` (``ok`` and a ``message``). Whatever the
answer is, it does not raise; for a wrong answer it says what is wrong and where to
look, without giving the solution away. Answer strings are read by a whitelisted
grammar (:mod:`._parse`), never evaluated, and a check gives up after
``TIME_LIMIT`` seconds spent on the answer (a watchdog thread, in any thread). A task that
asks for a function takes the function itself (``check.natural_thomas(thomas)``) and calls
it on inputs it draws (:mod:`._functions`). Invalid *task* data (the keyword
arguments, the lecturer's input) raises a ValueError naming the argument instead of
being blamed on the answer. The keyword arguments take the seeded data of
:mod:`lecture_splines.exercises.data`.

In a notebook, a check of the variable ``answer`` leaves it marked as checked for its
task (:class:`~lecture_splines.exercises.Checked`; the setup cell starts it as
``NO_ANSWER``): the next task's check then reports "no answer given" (naming the error
if the answer cell raised) rather than checking an earlier task's answer.

=====================================  ===============================================
natural cubic spline (notebook 01)     natural_condition_count, natural_tridiagonal_row,
                                       natural_c_values, natural_coefficients,
                                       natural_extrapolation; the student's own
                                       functions: natural_thomas, natural_c_function,
                                       natural_evaluate
Catmull-Rom (notebook 02)              catmull_rom_c2, catmull_rom_c3,
                                       catmull_rom_matrix, catmull_rom_basis_values,
                                       catmull_rom_point; the student's own functions:
                                       catmull_rom_coefficients_function,
                                       catmull_rom_tangent_function,
                                       catmull_rom_curve_function
global B-spline interpolation (03)     chord_parameters, averaged_knots,
                                       collocation_row, control_points; the student's
                                       own functions: find_span_function,
                                       bspline_basis_function, averaged_knots_function
PIA (notebook 04)                      pia_step, pia_rate, pia_iterations,
                                       pia_optimal_weight; the student's own functions:
                                       pia_residuals_function, pia_step_function,
                                       pia_steps_function
=====================================  ===============================================
"""
from ._core import NO_ANSWER  # noqa: F401  (the setup cell's `answer`)
from ._catmull_rom import (  # noqa: F401
    catmull_rom_basis_values,
    catmull_rom_c2,
    catmull_rom_c3,
    catmull_rom_matrix,
    catmull_rom_point,
)
from ._catmull_rom_functions import (  # noqa: F401
    catmull_rom_coefficients_function,
    catmull_rom_curve_function,
    catmull_rom_tangent_function,
)
from ._bspline_functions import (  # noqa: F401
    averaged_knots_function,
    bspline_basis_function,
    find_span_function,
)
from ._pia_functions import (  # noqa: F401
    pia_residuals_function,
    pia_step_function,
    pia_steps_function,
)
from ._natural_functions import (  # noqa: F401
    natural_c_function,
    natural_evaluate,
    natural_thomas,
)
from ._natural import (  # noqa: F401
    natural_c_values,
    natural_coefficients,
    natural_condition_count,
    natural_extrapolation,
    natural_tridiagonal_row,
)
from ._bspline import (  # noqa: F401
    averaged_knots,
    chord_parameters,
    collocation_row,
    control_points,
)
from ._pia import (  # noqa: F401
    pia_iterations,
    pia_optimal_weight,
    pia_rate,
    pia_step,
)
