"""Side-by-side timing: ours and the peer in one process, reported as a ratio.

Both callables are timed alternately (so drift in machine load hits both), in
turns that alternate which one goes first, each repeat being the mean of ``number``
calls; the ratio is min(ours) / min(peer).
A ratio below 1 means we are faster.
"""
from __future__ import annotations

import time
from dataclasses import dataclass


@dataclass
class Row:
    case: str
    ours: float  # seconds per call
    peer: float
    peer_name: str
    target: float | None = None  # the ratio we aim to stay under

    @property
    def ratio(self) -> float:
        return self.ours / self.peer

    def line(self) -> str:
        goal = ""
        if self.target is not None:
            verdict = "ok" if self.ratio <= self.target else "MISSED"
            if self.target < 0.1:  # a speed-up target: "N x faster" reads better than 0.004x
                goal = f"  {1 / self.ratio:.0f}x faster, target >= {1 / self.target:g}x  {verdict}"
            else:
                goal = f"  target <= {self.target:g}x  {verdict}"
        return (
            f"{self.case:<55s} ours {self.ours * 1e3:9.3f} ms  {self.peer_name} "
            f"{self.peer * 1e3:9.3f} ms  ratio {self.ratio:7.3f}x{goal}"
        )


def _best(fn, number):
    t0 = time.perf_counter()
    for _ in range(number):
        fn()
    return (time.perf_counter() - t0) / number


def compare(case, ours, peer, peer_name, target=None, repeat=7, number=None) -> Row:
    """Time ``ours()`` against ``peer()`` side by side."""
    ours(), peer()  # warm caches, derive SymPy formulas once
    if number is None:  # aim for ~20 ms per repeat for the slower one
        one = max(_best(ours, 1), _best(peer, 1), 1e-7)
        number = max(1, min(10000, int(0.02 / one)))
    t_ours, t_peer = [], []
    for i in range(repeat):
        # alternate who goes first: a call right after the other's is measurably slower
        # (caches, allocator), and always going second would bias the ratio
        if i % 2:
            t_peer.append(_best(peer, number))
            t_ours.append(_best(ours, number))
        else:
            t_ours.append(_best(ours, number))
            t_peer.append(_best(peer, number))
    return Row(case, min(t_ours), min(t_peer), peer_name, target)


def single(case, fn, repeat=7, number=None, target_ms=None) -> str:
    """Absolute time of one callable (for UI callbacks with no peer)."""
    fn()
    if number is None:
        number = max(1, min(10000, int(0.02 / max(_best(fn, 1), 1e-7))))
    t = min(_best(fn, number) for _ in range(repeat))
    goal = "" if target_ms is None else f"  target <= {target_ms:g} ms  {'ok' if t * 1e3 <= target_ms else 'MISSED'}"
    return f"{case:<55s} {t * 1e3:9.3f} ms{goal}"
