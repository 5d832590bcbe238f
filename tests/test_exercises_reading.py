"""Issue 21: time bound from any thread, numbers as people write them, stated precision,
feedback in the course's words, per-student data (tests that fail on the old code)."""
from __future__ import annotations

import signal
import threading
import time

import pytest

from lecture_splines.exercises import _core


def _slow_checkers():
    @_core.checker("slow")
    def slow(answer):
        while True:
            time.sleep(0.01)

    @_core.checker("busy")
    def busy(answer):  # pure Python work that swallows every Exception
        x = 0
        while True:
            try:
                x += 1
            except Exception:
                pass

    return slow, busy


def test_time_bound_holds_in_a_worker_thread():
    out = []

    def work():
        for fn in _slow_checkers():
            t0 = time.perf_counter()
            res = fn(1)
            out.append((time.perf_counter() - t0, res.status, res.message))

    worker = threading.Thread(target=work, daemon=True)
    worker.start()
    worker.join(10)
    assert not worker.is_alive()
    assert len(out) == 2
    for seconds, status, message in out:
        assert seconds < 2.0 and status == "unreadable" and "longer than" in message


def test_time_bound_holds_beside_another_timer():
    old = signal.signal(signal.SIGALRM, lambda *a: None)
    signal.setitimer(signal.ITIMER_REAL, 100)
    try:
        for fn in _slow_checkers():
            t0 = time.perf_counter()
            res = fn(1)
            assert time.perf_counter() - t0 < 2.0 and "longer than" in res.message
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 90  # the other timer is untouched
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def test_time_bound_leaves_no_watchdog_and_no_pending_exception():
    slow, _ = _slow_checkers()
    slow(1)
    time.sleep(0.3)  # a stray exception would be raised here
    assert not [t for t in threading.enumerate() if "watchdog" in t.name]
    from lecture_splines.exercises import check
    assert check.natural_condition_count([20, 18], n=5).ok
