"""Time left on long work: an estimate from the pace so far, for progress lines (train, study, sweep)."""

from __future__ import annotations

import math


def time_left(first: int, done: int, end: int, elapsed: float) -> float | None:
    """Seconds left to reach iteration `end`, at the pace of iterations first+1..done in `elapsed` seconds
    (this process's own: a resumed run's earlier part ran elsewhere); None before one iteration is done."""
    ran = done - first
    if ran <= 0 or not (math.isfinite(elapsed) and elapsed > 0):
        return None
    return max(end - done, 0) * elapsed / ran


def duration(seconds: float | None) -> str:
    """'45 s', '12 min', '1 h 05 min'; '?' for None."""
    if seconds is None or not math.isfinite(seconds):
        return "?"
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    m = int(round(s / 60))
    return f"{m} min" if m < 60 else f"{m // 60} h {m % 60:02d} min"
