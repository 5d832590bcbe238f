"""The derivations' results, kept from one run to the next in ``derived.pickle``.

Every derivation here is a pure function of its arguments (and of this folder's source):
run once per process, it would cost each notebook, each kernel the grader starts and
each test process the same second or two of SymPy (06's Run All spent more time in
SymPy than a minimal notebook takes in all). :func:`derivation` is ``lru_cache`` with
one difference: a call with the registered arguments is first looked up in
``derived.pickle``, which holds every registered call's result and the key it was
derived under: a hash of every ``.py`` file in this folder and SymPy's version.

- A stale store (a derivation edited, another SymPy) is not used: everything is derived
  afresh, as before. ``make derivations`` (:func:`main`) writes it again;
  ``tests/test_symbolic_store.py`` fails while it is stale and checks every stored
  result against a fresh derivation (``sympy.srepr`` equal, so the printed form is the
  same too).
- The results are read back under ``sympy.evaluate(False)``: unpickling rebuilds each
  expression from its arguments, which would otherwise evaluate again (a factored
  ``Mul(1/2, Add(...))`` would be distributed); so they come back exactly as derived.
- ``LECTURE_SPLINES_DERIVE=1`` ignores the store (every derivation runs);
  ``f.derive(*args)`` is the derivation itself, never from the store.

The store is the package's own file, written by ``make derivations`` (never by the
package at run time); it is as trusted as the source beside it.
"""
from __future__ import annotations

import hashlib
import os
import pickle
from functools import lru_cache, update_wrapper
from pathlib import Path

import sympy as sp

HERE = Path(__file__).resolve().parent
STORE = HERE / "derived.pickle"

#: name -> (the derivation, the argument tuples stored)
REGISTRY: dict[str, tuple] = {}
_MISSING = object()
_loaded: dict | None = None


def sources_hash() -> str:
    """SHA-256 of every ``.py`` file of :mod:`lecture_splines.symbolic` (names and bytes)."""
    h = hashlib.sha256()
    for path in sorted(HERE.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def current_key() -> tuple[str, str]:
    return sources_hash(), sp.__version__


def read_store(path: Path | None = None) -> tuple[tuple, dict] | None:
    """(key, {(name, args): result}) from ``path`` (default :data:`STORE`), or None if it
    is missing or unreadable."""
    path = STORE if path is None else path
    try:
        with open(path, "rb") as fh, sp.evaluate(False):
            key, results = pickle.load(fh)
    except Exception:  # noqa: BLE001 - a store that cannot be read is not used
        return None
    return tuple(key), results


def _stored() -> dict:
    global _loaded
    if _loaded is None:
        _loaded = {}
        if os.environ.get("LECTURE_SPLINES_DERIVE") != "1":
            found = read_store()
            if found is not None and found[0] == current_key():
                _loaded = found[1]
    return _loaded


def derivation(func=None, *, calls=((),)):
    """Decorator: ``lru_cache(maxsize=None)`` whose first call with one of ``calls``
    (argument tuples; default: no arguments) takes the result from the store, when it
    is current. ``.derive`` is ``func`` itself."""
    if func is None:
        return lambda f: derivation(f, calls=calls)
    name = f"{func.__module__}.{func.__qualname__}"
    REGISTRY[name] = (func, tuple(tuple(c) for c in calls))

    def lookup(*args, **kwargs):
        if not kwargs:
            found = _stored().get((name, args), _MISSING)
            if found is not _MISSING:
                return found
        return func(*args, **kwargs)

    cached = lru_cache(maxsize=None)(update_wrapper(lookup, func))
    cached.derive = func
    return cached


def derive_all() -> dict:
    """Every registered call, derived afresh (the store not consulted)."""
    from . import bspline, catmull_rom, end_conditions, kochanek_bartels, natural  # noqa: F401 - they register

    global _loaded
    saved, _loaded = _loaded, {}
    try:
        results = {}
        for name, (func, calls) in sorted(REGISTRY.items()):
            for args in calls:
                results[(name, args)] = func(*args)
        return results
    finally:
        _loaded = saved


def write_store(path: Path | None = None) -> int:
    """Derive every registered call and write the store (default :data:`STORE`); return
    the number of results."""
    path = STORE if path is None else path
    results = derive_all()
    data = pickle.dumps((current_key(), results), protocol=4)
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(data)
    tmp.replace(path)
    return len(results)


def main() -> int:
    """``make derivations``: derive every registered call afresh and write the store."""
    os.environ["LECTURE_SPLINES_DERIVE"] = "1"  # (nothing read from the old store)
    global _loaded
    _loaded = {}
    count = write_store()
    print(f"{STORE.relative_to(HERE.parents[1])}: {count} derivations, SymPy {sp.__version__}")
    return 0
