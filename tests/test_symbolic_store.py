"""lecture_splines/symbolic/derived.pickle: the derivations' stored results (see _store.py).

The store must be current (rebuilt after any change in lecture_splines/symbolic: `make
derivations`), hold every registered call, and equal a fresh derivation result by result,
in SymPy's exact form (srepr), so that loading it changes nothing a reader sees.
"""
from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys

import pytest
import sympy as sp

from lecture_splines.symbolic import _store

FRESH = r"""
import json, sympy as sp
from lecture_splines.symbolic import _store
results = _store.derive_all()
print(json.dumps([[name, repr(args), sp.srepr(value)] for (name, args), value in sorted(results.items(), key=repr)]))
"""


def _stored():
    found = _store.read_store()
    assert found is not None, f"{_store.STORE} is missing or unreadable: run make derivations"
    return found


def test_the_store_is_current():
    (sources, version), _ = _stored()
    assert sources == _store.sources_hash(), (
        "lecture_splines/symbolic changed since derived.pickle was written: run make derivations")
    if version != sp.__version__:
        pytest.skip(f"the store was derived with SymPy {version}, this is {sp.__version__}: "
                    "it is not used here (run make derivations to use it)")


def test_the_store_holds_every_registered_call():
    import lecture_splines.symbolic  # noqa: F401 - every module registers its derivations

    _, results = _stored()
    wanted = {(name, args) for name, (_, calls) in _store.REGISTRY.items() for args in calls}
    assert wanted == set(results)


def test_every_stored_result_is_what_a_fresh_derivation_gives():
    env = dict(os.environ, LECTURE_SPLINES_DERIVE="1")
    out = subprocess.run([sys.executable, "-c", FRESH], capture_output=True, text=True, env=env,
                         timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    fresh = {(name, args): srepr for name, args, srepr in json.loads(out.stdout)}
    _, results = _stored()
    stored = {(name, repr(args)): sp.srepr(value) for (name, args), value in results.items()}
    assert stored.keys() == fresh.keys()
    differ = [key for key in stored if stored[key] != fresh[key]]
    assert not differ, f"stored results unlike a fresh derivation (run make derivations): {differ}"


def test_a_current_store_is_used_and_a_stale_one_is_not(tmp_path, monkeypatch):
    """In a fresh process a registered derivation returns the stored object; a store
    with another key is ignored (derived afresh), as is the store under
    LECTURE_SPLINES_DERIVE=1."""
    probe = ("from lecture_splines.symbolic import _store, natural as nat\n"
             "name = 'lecture_splines.symbolic.natural.coefficient_formulas'\n"
             "print(nat.coefficient_formulas() is _store._stored().get((name, ())))")
    used = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert used.stdout.split() == ["True"], used.stderr[-2000:]
    ignored = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120,
                             env=dict(os.environ, LECTURE_SPLINES_DERIVE="1"))
    assert ignored.stdout.split() == ["False"], ignored.stderr[-2000:]
    # a stale key: not read back
    (_, version), results = _stored()
    stale = tmp_path / "derived.pickle"
    stale.write_bytes(pickle.dumps((("not the sources", version), results)))
    monkeypatch.setattr(_store, "STORE", stale)
    monkeypatch.setattr(_store, "_loaded", None)
    monkeypatch.delenv("LECTURE_SPLINES_DERIVE", raising=False)
    assert _store._stored() == {}
    stale.write_bytes(b"not a pickle")
    monkeypatch.setattr(_store, "_loaded", None)
    assert _store._stored() == {}


def test_derive_is_the_derivation_itself():
    from lecture_splines.symbolic import natural as nat

    assert sp.srepr(nat.tridiagonal_row.derive()) == sp.srepr(nat.tridiagonal_row())
    assert nat.tridiagonal_row.derive() is not nat.tridiagonal_row()
