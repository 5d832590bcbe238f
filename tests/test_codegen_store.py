"""lecture_splines/generated_code.json: the numpy source of every generated function (see codegen.py).

The file must hold, for every builder, exactly the source a fresh ``lambdify`` prints
(so that using it changes nothing), under keys that do not depend on the process (hash
seed); a builder must find all its functions there; the functions compiled from it must
compute what the freshly printed ones compute, bit for bit; and an expression that is
not there, or a file of another SymPy version, must be printed afresh.
"""
from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from lecture_splines import codegen

FRESH = r"""
import json
from lecture_splines import codegen
print(json.dumps(codegen.build_all()))
"""

USED = r"""
import importlib, json, sys
from lecture_splines import codegen
for name in codegen.MODULES:
    importlib.import_module(name)
files = []
for name in codegen.BUILDERS:
    module, _, qualname = name.rpartition(".")
    getattr(sys.modules[module], qualname)()
from lecture_splines import catmull_rom
print(json.dumps([len(codegen.GENERATED), catmull_rom._nonuniform_functions()[0].__code__.co_filename]))
"""


def _stored():
    assert codegen.STORE.exists(), f"{codegen.STORE} is missing: run make derivations"
    return json.loads(codegen.STORE.read_text(encoding="utf-8"))


def _run(code, **env):
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                         env=dict(os.environ, **env))
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout)


def test_the_file_is_what_a_fresh_lambdify_prints():
    """Every builder afresh, in a process of another hash seed: the same keys and sources."""
    data = _stored()
    if data["sympy"] != sp.__version__:
        pytest.skip(f"generated with SymPy {data['sympy']}, this is {sp.__version__}: not used here "
                    "(run make derivations to use it)")
    fresh = _run(FRESH, PYTHONHASHSEED="1234", LECTURE_SPLINES_GENERATE="1")
    assert set(fresh) == set(data["functions"]), "run make derivations"
    differ = [key for key in fresh if fresh[key] != data["functions"][key]]
    assert not differ, f"sources unlike a fresh lambdify (run make derivations): {differ}"


def test_every_builder_takes_its_functions_from_the_file():
    printed, filename = _run(USED)
    assert printed == 0, "a builder printed a function afresh: run make derivations"
    assert filename.startswith("<lambdifygenerated-stored-")
    printed, filename = _run(USED, LECTURE_SPLINES_DERIVE="1")
    assert printed > 0 and not filename.startswith("<lambdifygenerated-stored-")


def _functions(value):
    if callable(value):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from _functions(v)
    elif isinstance(value, (list, tuple)):
        for v in value:
            yield from _functions(v)


def test_stored_functions_compute_what_fresh_ones_do(monkeypatch):
    """Each builder's functions, compiled from the file and printed afresh, at random
    arguments (scalars and arrays): equal bit for bit."""
    import importlib

    for name in codegen.MODULES:
        importlib.import_module(name)
    rng = np.random.default_rng(23)
    compared = 0
    for name, build in codegen.BUILDERS.items():
        monkeypatch.setattr(codegen, "_stored", None)
        stored = list(_functions(build()))
        monkeypatch.setattr(codegen, "_stored", {})
        fresh = list(_functions(build()))
        assert len(stored) == len(fresh) > 0, name
        for f, g in zip(stored, fresh):
            count = len(inspect.signature(g).parameters)
            assert len(inspect.signature(f).parameters) == count, name
            for shape in ((), (5,)):
                args = [rng.uniform(0.2, 2.0, size=shape) for _ in range(count)]
                try:
                    b = np.asarray(g(*args), dtype=object)
                except ValueError as exc:  # (M(tau) is for one tau at a time)
                    with pytest.raises(type(exc)):
                        f(*args)
                    continue
                a = np.asarray(f(*args), dtype=object)
                assert a.shape == b.shape, name
                for x, y in zip(a.ravel(), b.ravel()):
                    assert np.array_equal(np.asarray(x, dtype=float), np.asarray(y, dtype=float)), name
                compared += 1
    assert compared >= 18


def test_an_expression_not_in_the_file_is_printed_afresh():
    x, y = sp.symbols("x y")
    f = codegen.lambdify((x, y), [x**2 + 7 * y, sp.Integer(3)])
    assert f(2.0, 1.0) == [11.0, 3]
    key = codegen._key("lambdify", (x, y), [x**2 + 7 * y, sp.Integer(3)], {"cse": True})
    assert key in codegen.GENERATED and key not in codegen._stored_sources()
    assert "x**2" in codegen.GENERATED[key]


def test_a_file_of_another_sympy_or_unreadable_is_not_used(tmp_path, monkeypatch):
    data = _stored()
    other = tmp_path / "generated_code.json"
    other.write_text(json.dumps(dict(data, sympy="0.0")), encoding="utf-8")
    monkeypatch.setattr(codegen, "STORE", other)
    monkeypatch.setattr(codegen, "_stored", None)
    monkeypatch.delenv("LECTURE_SPLINES_DERIVE", raising=False)
    monkeypatch.delenv("LECTURE_SPLINES_GENERATE", raising=False)
    assert codegen._stored_sources() == {}
    other.write_text("not json", encoding="utf-8")
    monkeypatch.setattr(codegen, "_stored", None)
    assert codegen._stored_sources() == {}
    other.write_text(json.dumps(data), encoding="utf-8")
    monkeypatch.setattr(codegen, "_stored", None)
    assert codegen._stored_sources() == data["functions"]
    monkeypatch.setenv("LECTURE_SPLINES_GENERATE", "1")
    monkeypatch.setattr(codegen, "_stored", None)
    assert codegen._stored_sources() == {}


def test_a_compiled_function_shows_its_source():
    from lecture_splines import kochanek_bartels

    matrix = kochanek_bartels._functions()[0]
    assert inspect.getsource(matrix).startswith("def _lambdifygenerated(")


def test_every_module_with_a_builder_is_in_modules():
    """build_all (make derivations) imports codegen.MODULES: a builder elsewhere would
    never be kept in the file (every first use of it printed afresh, and no test failing)."""
    from pathlib import Path

    package = Path(codegen.__file__).parent
    using = {"lecture_splines." + ".".join(p.relative_to(package).with_suffix("").parts)
             for p in package.rglob("*.py")
             if "@builder" in p.read_text(encoding="utf-8")
             or "@codegen.builder" in p.read_text(encoding="utf-8")}
    assert using and using <= set(codegen.MODULES), sorted(using - set(codegen.MODULES))
