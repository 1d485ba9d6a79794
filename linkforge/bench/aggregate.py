"""Figures over robots: mean with a t-based 95% confidence interval, per block and along distance.

An interval over robots treats the robots of one run as independent samples of the policy's
behaviour on the course (they differ by the simulator's randomness and the rough block's contacts,
not by their start pose, which is the same for all as in the paper).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from linkforge.bench.errors import BenchError


@dataclass(frozen=True)
class Estimate:
    """Mean of n finite samples with a two-sided t interval; lo = hi = NaN when n < 2."""

    mean: float
    lo: float
    hi: float
    n: int
    std: float

    @property
    def half_width(self) -> float:
        return (self.hi - self.lo) / 2.0

    def to_dict(self) -> dict:
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()}


def mean_ci(values, confidence: float = 0.95) -> Estimate:
    """Mean and the t-based interval mean +- t_{(1+c)/2, n-1} s / sqrt(n) over the finite values."""
    from scipy.special import stdtrit

    if not (0.0 < confidence < 1.0):
        raise BenchError(f"confidence = {confidence!r} is invalid: it must lie in (0, 1)")
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    n = int(v.size)
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0, math.nan)
    m = float(v.mean())
    if n == 1:
        return Estimate(m, math.nan, math.nan, 1, math.nan)
    s = float(v.std(ddof=1))
    h = float(stdtrit(n - 1, 0.5 + confidence / 2.0)) * s / math.sqrt(n)
    return Estimate(m, m - h, m + h, n, s)


def mean_ci_columns(values: np.ndarray, confidence: float = 0.95) -> dict[str, np.ndarray]:
    """mean_ci of each column of an (N, K) array: arrays mean, lo, hi, n of length K."""
    values = np.asarray(values, dtype=float)
    if values.ndim != 2:
        raise BenchError(f"values shape {values.shape} is invalid: expected (robots, columns)")
    ests = [mean_ci(values[:, k], confidence) for k in range(values.shape[1])]
    return {
        "mean": np.array([e.mean for e in ests]),
        "lo": np.array([e.lo for e in ests]),
        "hi": np.array([e.hi for e in ests]),
        "n": np.array([e.n for e in ests]),
    }


def completion_p(a: int, b: int, n: int) -> float:
    """Two-sided Fisher exact p of a robots of n completing against b of n: how often two runs of n
    robots at one completion rate differ at least this much."""
    from scipy.stats import fisher_exact

    for name, v in (("a", a), ("b", b)):
        if not (isinstance(v, (int, np.integer)) and 0 <= v <= n):
            raise BenchError(f"completed {name} = {v!r} is invalid: it must be an integer in [0, {n}]")
    return float(fisher_exact([[a, n - a], [b, n - b]])[1])


def saving(reference: Estimate, candidate: Estimate) -> float:
    """Relative saving of candidate over reference, 1 - candidate/reference (NaN if undefined)."""
    if not (math.isfinite(reference.mean) and math.isfinite(candidate.mean)) or reference.mean == 0:
        return math.nan
    return 1.0 - candidate.mean / reference.mean


def summarize_run(robots: list[dict], block_names: list[str], confidence: float = 0.95) -> dict:
    """Aggregate the per-robot records of one (limb, direction) run.

    Each robot dict holds: completed (bool), time (s or None), energy (J, to the finish or to its
    end), blocks: {name: {energy, time, distance, speed, cot}}. Completion time and total energy
    are averaged over the robots that completed, progress (distance reached) over all; per-block figures over the robots that crossed
    the block (distance equal to the block's length).
    """
    n = len(robots)
    done = [r for r in robots if r["completed"]]
    out = {
        "robots": n,
        "completed": len(done),
        "completion_rate": (len(done) / n) if n else math.nan,
        "time": mean_ci([r["time"] for r in done], confidence).to_dict(),
        "energy": mean_ci([r["energy"] for r in done], confidence).to_dict(),
        "cot": mean_ci([r["cot"] for r in done], confidence).to_dict(),
        "speed": mean_ci([r["speed"] for r in done], confidence).to_dict(),
        "progress": mean_ci([r.get("progress") for r in robots], confidence).to_dict(),
        "blocks": {},
    }
    for name in block_names:
        crossed = [r["blocks"][name] for r in robots if r["blocks"][name]["crossed"]]
        out["blocks"][name] = {
            "crossed": len(crossed),
            **{k: mean_ci([c[k] for c in crossed], confidence).to_dict()
               for k in ("energy", "time", "speed", "cot")},
        }
    return out


def nan_to_none(x):
    """JSON-safe copy: NaN and inf become None, numpy scalars and arrays become Python types."""
    if isinstance(x, dict):
        return {k: nan_to_none(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [nan_to_none(v) for v in x]
    if isinstance(x, np.ndarray):
        return nan_to_none(x.tolist())
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x
