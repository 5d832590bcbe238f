"""Turn SymPy derivations into numeric numpy code, once per process.

The numeric path never retypes a formula: it asks this module for a function made
from the derived expression. Polynomials are put in Horner form before
``lambdify`` (plain ``u**3`` evaluates about ten times slower in numpy), and every
generated function is cached, so the SymPy work happens on first use only.

Add a new formula by writing its derivation in :mod:`lecture_splines.symbolic`
and a small builder here (or in its module), decorated :func:`builder`, that makes
its functions with :func:`lambdify`, :func:`lambdify_horner` or :func:`matrix_function`.

The generated code is kept. Printing an expression as Python and finding its common
subexpressions is most of the first use of a formula (up to 50 ms each; 06's Run All
made 16 of them, 0.19 s). So the source ``lambdify`` printed for each expression is kept
in ``generated_code.json`` beside this file, under a SHA-256 of the expression itself
(``sympy.srepr`` of the arguments and the expressions, and how they are printed): a
function whose expression is there is compiled from that source (under 1 ms) instead of
printed again. Anything else (another expression, another SymPy version) misses and is
printed as before: the key is the expression, so a stored source serves only the formula
it was printed from. ``make derivations`` writes the file (:func:`main`, after the
derivations), and ``tests/test_codegen_store.py`` fails while a builder's source is
missing or differs from a fresh ``lambdify``. The file is readable: it is the numeric
code of every formula.

``LECTURE_SPLINES_DERIVE=1`` ignores it (and the derivations' store);
``LECTURE_SPLINES_GENERATE=1`` ignores it only.
"""
from __future__ import annotations

import hashlib
import inspect
import json
import linecache
import os
from functools import lru_cache
from pathlib import Path

import numpy as np
import sympy as sp

__all__ = [
    "builder",
    "lambdify",
    "lambdify_horner",
    "matrix_function",
    "catmull_rom_matrix",
    "catmull_rom_basis",
]

STORE = Path(__file__).with_name("generated_code.json")
#: name -> builder (every function decorated :func:`builder`)
BUILDERS: dict = {}
#: key -> source of every function printed afresh in this process (what :func:`main` writes)
GENERATED: dict[str, str] = {}
#: the modules whose builders :func:`build_all` runs
MODULES = ("lecture_splines.codegen", "lecture_splines.catmull_rom",
           "lecture_splines.kochanek_bartels", "lecture_splines.cubic_spline")
_stored: dict | None = None


def builder(func):
    """Decorator of a function that makes generated functions (no arguments):
    ``lru_cache`` (built once per process) and registered, so that :func:`main` keeps
    their sources."""
    BUILDERS[f"{func.__module__}.{func.__qualname__}"] = func
    return lru_cache(maxsize=None)(func)


def _stored_sources() -> dict:
    global _stored
    if _stored is None:
        _stored = {}
        if os.environ.get("LECTURE_SPLINES_DERIVE") != "1" and os.environ.get("LECTURE_SPLINES_GENERATE") != "1":
            try:
                data = json.loads(STORE.read_text(encoding="utf-8"))
                if data.get("sympy") == sp.__version__:
                    _stored = dict(data["functions"])
            except Exception:  # noqa: BLE001 - a file that cannot be read is not used
                _stored = {}
    return _stored


def _key(kind: str, args, expr, options: dict) -> str:
    text = "\0".join([kind, sp.srepr(tuple(args)), sp.srepr(expr), repr(sorted(options.items()))])
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@lru_cache(maxsize=None)
def _numpy_namespace() -> dict:
    """The globals ``lambdify(..., modules="numpy")`` gives its functions."""
    return dict(sp.lambdify((), 0, modules="numpy").__globals__)


def _compile(source: str, key: str):
    filename = f"<lambdifygenerated-stored-{key[:12]}>"
    namespace = dict(_numpy_namespace())
    exec(compile(source, filename, "exec"), namespace)  # noqa: S102 - the package's own generated code
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)  # (inspect, tracebacks)
    return namespace["_lambdifygenerated"]


def _generated(kind: str, args, expr, make, **options):
    """The function ``make()`` prints for ``expr``: compiled from its kept source when
    ``generated_code.json`` has it, else made (and its source noted in GENERATED)."""
    key = _key(kind, args, expr, options)
    source = _stored_sources().get(key)
    if source is not None:
        return _compile(source, key)
    f = make()
    GENERATED[key] = inspect.getsource(f)
    return f


def lambdify(args, expr, *, cse=True):
    """``sympy.lambdify(args, expr, modules="numpy", cse=cse)``, its source kept
    (``generated_code.json``)."""
    return _generated("lambdify", args, expr,
                      lambda: sp.lambdify(args, expr, modules="numpy", cse=cse), cse=cse)


def lambdify_horner(args, expr, wrt=None):
    """``lambdify(args, expr)`` after rewriting polynomials in ``wrt`` by Horner's rule.

    ``expr`` may be a single expression or a sequence of them.
    """
    def to_horner(e):
        e = sp.sympify(e)
        if wrt is None:
            return e
        # Only the polynomial in ``wrt`` is nested; its coefficients stay as derived.
        poly = sp.Poly(sp.expand(e), wrt)
        return sp.horner(poly.as_expr(), wrt=wrt) if poly.degree() > 0 else e

    def make():
        if isinstance(expr, (list, tuple, sp.MatrixBase)):
            exprs = [to_horner(e) for e in expr]
        else:
            exprs = to_horner(expr)
        return sp.lambdify(args, exprs, modules="numpy", cse=True)

    return _generated("horner", args, expr, make, wrt=None if wrt is None else sp.srepr(wrt))


def matrix_function(args, matrix: sp.MatrixBase):
    """A numeric function of ``args`` returning ``matrix`` as a float ndarray."""
    matrix = sp.Matrix(matrix)
    f = _generated("matrix", args, matrix, lambda: sp.lambdify(args, matrix, modules="numpy"))

    def numeric(*values):
        return np.asarray(f(*values), dtype=float)

    numeric.__doc__ = f"Numeric form of the derived matrix\n\n{sp.sstr(matrix)}"
    numeric.__signature__ = inspect.signature(f)
    return numeric


@builder
def _catmull_rom_matrix_function():
    from .symbolic import catmull_rom as cr

    return matrix_function((cr.tau,), cr.catmull_rom_matrix())


def catmull_rom_matrix(tau: float) -> np.ndarray:
    """M(tau) as a 4x4 float array, from :func:`symbolic.catmull_rom_matrix`."""
    return _catmull_rom_matrix_function()(float(tau))


@builder
def _catmull_rom_basis_function():
    from .symbolic import catmull_rom as cr

    return lambdify_horner((cr.u, cr.tau), cr.catmull_rom_basis_functions(), wrt=cr.u)


def catmull_rom_basis(u, tau: float) -> np.ndarray:
    """b1..b4(u) for this tau, shape u.shape + (4,), from the derived basis functions."""
    u = np.asarray(u, dtype=float)
    values = _catmull_rom_basis_function()(u, float(tau))
    return np.stack([np.broadcast_to(v, u.shape) for v in values], axis=-1)


# --- natural cubic spline (derivations in lecture_splines.symbolic.natural) --------


@builder
def natural_row_function():
    """(h_{i-1}, h_i, delta_{i-1}, delta_i) -> (lower, diag, upper, rhs) of row i.

    From :func:`symbolic.natural.tridiagonal_row`, its right-hand side in the
    divided differences delta_i = (y_{i+1} - y_i)/h_i (:func:`symbolic.natural.slope_form`);
    vectorized over the rows.
    """
    from .symbolic import natural as nat

    row = nat.tridiagonal_row()
    rhs = nat.slope_form()["rhs"]
    args = (nat.h_im1, nat.h_i, nat.delta_im1, nat.delta_i)
    return lambdify(args, [row.lower, row.diag, row.upper, rhs])


@builder
def natural_coefficient_function():
    """(h_i, y_i, delta_i, c_i, c_{i+1}) -> (a_i, b_i, d_i).

    From :func:`symbolic.natural.coefficient_formulas` (b_i in the divided difference
    delta_i, :func:`symbolic.natural.slope_form`); vectorized over the pieces.
    """
    from .symbolic import natural as nat

    a = nat.coefficient_formulas()[nat.a_i]
    f = nat.slope_form()
    args = (nat.h_i, nat.y_i, nat.delta_i, nat.c_i, nat.c_ip1)
    return lambdify(args, [a, f[nat.b_i], f[nat.d_i]])


@builder
def natural_tangent_functions():
    """Property 4: ``(left, right)``; ``left(a_0, b_0, c_0, d_0)`` and
    ``right(a, b, c, d, h)`` of the last piece give the four coefficients (powers of
    x - a, x - b) of the tangent line, from :func:`symbolic.natural.tangent_continuation`.
    """
    from .symbolic import natural as nat

    tc = nat.tangent_continuation()
    n = sp.Symbol("n")
    first = tuple(nat.symbol(c, 0) for c in "abcd")
    last = tuple(nat.symbol(c, n - 1) for c in "abcd") + (nat.symbol("h", n - 1),)
    left = lambdify(first, list(tc.left_row))
    right = lambdify(last, list(tc.right_row))
    return left, right


# --- generated_code.json (make derivations) ------------------------------------------


def build_all() -> dict[str, str]:
    """Run every builder afresh (the kept sources not used); {key: source} of all they print."""
    import importlib

    global _stored
    for name in MODULES:
        importlib.import_module(name)
    saved, _stored = _stored, {}
    GENERATED.clear()
    try:
        for func in BUILDERS.values():
            func()  # (the undecorated builder: not the per-process cache)
        return dict(GENERATED)
    finally:
        _stored = saved


def main() -> int:
    """``make derivations`` (after the derivations' store): write ``generated_code.json``."""
    sources = build_all()
    data = {"sympy": sp.__version__,
            "note": "written by make derivations (lecture_splines/codegen.py): the numpy source "
                    "lambdify prints for each derived expression, under a hash of the expression",
            "functions": dict(sorted(sources.items()))}
    tmp = STORE.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    tmp.replace(STORE)
    print(f"{STORE.relative_to(STORE.parents[1])}: {len(sources)} generated functions, SymPy {sp.__version__}")
    return 0
