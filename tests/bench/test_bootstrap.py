"""The two-level bootstrap (policies, then robots) on data whose answer is known."""

import math

import numpy as np
import pytest

from linkforge.bench.bootstrap import difference, limb_interval
from linkforge.bench.errors import BenchError


def _limb(means, robots=30, noise=0.05, seed=0):
    rng = np.random.default_rng(seed)
    return [m + noise * rng.standard_normal(robots) for m in means]


def test_identical_limbs_give_an_interval_holding_zero():
    a = _limb([1.0, 1.2, 0.9], seed=1)
    d = difference(a, a[::-1], "same")  # the same policies in another order
    assert d.lo < 0 < d.hi and abs(d.mean) < 1e-12


def test_clearly_separated_limbs_give_an_interval_excluding_zero():
    d = difference(_limb([1.0, 1.1, 0.95], seed=1), _limb([2.0, 2.1, 1.9], seed=2), "apart")
    assert d.hi < 0 and -1.2 < d.lo < d.mean < d.hi < -0.8
    assert len(d.per_policy) == 3 and all(x < -0.8 for x in d.per_policy)  # each policy against the other's mean


def test_the_spread_of_policies_widens_the_interval_beyond_the_robots():
    """Tight robots, policies far apart: an interval over robots alone would call 0.5 a difference; over
    policies it is not one. With one policy per limb only the robots are resampled."""
    a, b = _limb([0.0, 1.0, 2.0], noise=0.01, seed=3), _limb([0.5, 1.5, 2.5], noise=0.01, seed=4)
    d = difference(a, b, "spread")
    assert d.lo < 0 < d.hi and d.hi - d.lo > 1.0
    one = difference(a[:1], b[:1], "one policy")
    assert one.hi < 0 and one.hi - one.lo < 0.05
    iv = limb_interval(a, "limb")
    assert iv.mean == pytest.approx(1.0, abs=0.01) and iv.spread == pytest.approx((0.0, 2.0), abs=0.02)
    assert 0.0 <= iv.lo < 0.6 and 1.4 < iv.hi <= 2.0


def test_fixed_seed_and_figures_without_data():
    a = _limb([1.0, 2.0], seed=5)
    assert limb_interval(a, "k") == limb_interval(a, "k")
    assert limb_interval(a, "k") != limb_interval(a, "other key")  # each figure its own stream
    b = [a[0], np.full(30, np.nan)]  # a policy none of whose robots counts (all fell, say)
    iv = limb_interval(b, "nan")
    assert math.isnan(iv.per_policy[1]) and iv.mean == pytest.approx(float(np.mean(a[0])))
    assert not limb_interval([np.full(4, np.nan)], "none").measured
    with pytest.raises(BenchError, match="at least one robot"):
        limb_interval([np.zeros(0)], "empty")


def test_a_statistic_of_the_robots_other_than_their_mean():
    """The bootstrap resamples whole robots and hands each resample to the statistic: the share above 1."""
    a = [np.array([0.0, 2.0, 2.0, 2.0])] * 3
    iv = limb_interval(a, "share", stat=lambda x: (x > 1).mean(axis=1))
    assert iv.mean == 0.75 and 0.25 <= iv.lo < 0.75 < iv.hi <= 1.0
