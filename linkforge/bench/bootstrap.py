"""Intervals across training runs: a two-level bootstrap over policies, then robots within each policy.

A limb is trained K times (K policies, one training seed each) and each policy is run with R robots.
The robots of one policy differ only by the simulator's noise, so an interval over robots measures that
noise, not the limb. The figure of a limb is the mean over its policies of each policy's figure (a mean
over its robots, or any statistic of them, such as a top speed); its 95% interval is the percentile
interval of that mean over `draws` resamples, each drawing K policies with replacement and then, for
every drawn policy, its R robots with replacement. A mixed model would need a distribution for each
figure (completion rates, top speeds on a ladder of commands); the bootstrap needs none.

The difference of two limbs is tested the same way: each draw resamples both limbs independently and
takes the difference of their means; an ordering holds when the interval of the difference excludes 0.
With one policy per limb (K = 1) only the robots are resampled: the interval is then over robots.

Every resample comes from numpy's generator seeded with (BOOTSTRAP_SEED, a hash of the figure's name),
so a report is the same on every rerun and one figure's draws do not depend on which others were made.
"""

from __future__ import annotations

import math
import warnings
import zlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from linkforge.bench.errors import BenchError

BOOTSTRAP_SEED = 0
DRAWS = 2000

# stat: (B, R, ...) resampled robots of one policy -> (B,) that policy's figure in each resample
Stat = Callable[[np.ndarray], np.ndarray]


def nanmean(x: np.ndarray, axis) -> np.ndarray:
    """np.nanmean without the warning for an all-NaN slice (it is NaN)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(x, axis=axis)


def robot_mean(x: np.ndarray) -> np.ndarray:
    """The default statistic: the mean over a policy's robots of a per-robot figure (NaN rows skipped)."""
    return nanmean(x, axis=1)


@dataclass(frozen=True)
class Interval:
    """A limb's figure (the mean over its policies), its 95% bootstrap interval, and each policy's figure."""

    mean: float
    lo: float
    hi: float
    per_policy: tuple[float, ...]

    @property
    def measured(self) -> bool:
        return math.isfinite(self.mean)

    @property
    def spread(self) -> tuple[float, float]:
        """min and max over the policies with a figure (NaN, NaN when none has one)."""
        v = [x for x in self.per_policy if math.isfinite(x)]
        return (min(v), max(v)) if v else (math.nan, math.nan)


def rng_for(key: str, seed: int = BOOTSTRAP_SEED) -> np.random.Generator:
    return np.random.default_rng([int(seed), zlib.crc32(key.encode())])


def _check(groups: list[np.ndarray]) -> list[np.ndarray]:
    out = [np.asarray(g, dtype=float) for g in groups]
    if not out or any(g.ndim < 1 or g.shape[0] < 1 for g in out):
        raise BenchError("bootstrap: every policy needs at least one robot (and there must be a policy)")
    return out


def policy_figures(groups: list[np.ndarray], stat: Stat = robot_mean) -> tuple[float, ...]:
    """Each policy's figure over all its robots."""
    return tuple(float(stat(g[None])[0]) for g in _check(groups))


def draws_of(groups: list[np.ndarray], rng: np.random.Generator, stat: Stat = robot_mean,
             draws: int = DRAWS) -> np.ndarray:
    """(draws,) limb means, each over K policies drawn with replacement, each of those over its robots
    drawn with replacement (a policy drawn twice in one draw gets two robot resamples)."""
    groups = _check(groups)
    k = len(groups)
    picks = rng.integers(k, size=(draws, k))  # which policy fills each of the K slots of each draw
    figs = np.empty((k, draws, k))  # figs[p, b, j]: policy p's figure in its resample for slot j of draw b
    for p, g in enumerate(groups):
        idx = rng.integers(g.shape[0], size=(draws * k, g.shape[0]))
        figs[p] = np.asarray(stat(g[idx]), dtype=float).reshape(draws, k)
    chosen = figs[picks, np.arange(draws)[:, None], np.arange(k)[None, :]]
    return nanmean(chosen, axis=1)


def _interval(mean: float, d: np.ndarray, per_policy: tuple[float, ...]) -> Interval:
    d = d[np.isfinite(d)]
    if not math.isfinite(mean) or d.size == 0:
        return Interval(mean, math.nan, math.nan, per_policy)
    lo, hi = np.percentile(d, [2.5, 97.5])
    return Interval(mean, float(lo), float(hi), per_policy)


def limb_interval(groups: list[np.ndarray], key: str, stat: Stat = robot_mean, draws: int = DRAWS,
                  seed: int = BOOTSTRAP_SEED) -> Interval:
    """A limb's figure over its policies with the two-level bootstrap interval (key names the figure)."""
    per = policy_figures(groups, stat)
    mean = float(nanmean(np.asarray(per), axis=0))
    return _interval(mean, draws_of(groups, rng_for(key, seed), stat, draws), per)


def difference(a: list[np.ndarray], b: list[np.ndarray], key: str, stat: Stat = robot_mean, draws: int = DRAWS,
               seed: int = BOOTSTRAP_SEED) -> Interval:
    """The limb mean of `a` minus that of `b`, with the interval of the difference of independent draws;
    per_policy holds each policy of `a` against the mean of `b`'s policies."""
    pa, pb = policy_figures(a, stat), policy_figures(b, stat)
    mb = float(nanmean(np.asarray(pb), axis=0))
    mean = float(nanmean(np.asarray(pa), axis=0)) - mb
    rng = rng_for(key, seed)
    d = draws_of(a, rng, stat, draws) - draws_of(b, rng, stat, draws)
    tie = 1e-12 * max(1.0, abs(mb))  # a policy equal to the other limb's mean up to rounding is no ordering
    return _interval(mean, d, tuple(0.0 if abs(x - mb) <= tie else x - mb for x in pa))
