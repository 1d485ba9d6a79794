"""Means and t-based 95% confidence intervals over robots, against scipy.stats."""

import math

import numpy as np
import pytest
from scipy import stats

from linkforge.bench.aggregate import completion_p, mean_ci, mean_ci_columns, saving, summarize_run
from linkforge.bench.errors import BenchError


@pytest.mark.parametrize("n", [2, 3, 5, 30])
@pytest.mark.parametrize("conf", [0.9, 0.95, 0.99])
def test_interval_matches_scipy(n, conf):
    rng = np.random.default_rng(n)
    x = rng.normal(0.8, 0.1, n)
    e = mean_ci(x, conf)
    lo, hi = stats.t.interval(conf, n - 1, loc=x.mean(), scale=stats.sem(x))
    assert e.mean == pytest.approx(x.mean())
    assert e.lo == pytest.approx(lo, rel=1e-10)
    assert e.hi == pytest.approx(hi, rel=1e-10)
    assert e.n == n


def test_interval_ignores_nan_and_degenerate_cases():
    e = mean_ci([1.0, np.nan, 3.0])
    assert e.n == 2 and e.mean == 2.0
    assert e.hi - e.lo == pytest.approx(2 * stats.t.ppf(0.975, 1) * 1.0 / 1.0)
    one = mean_ci([4.0])
    assert one.mean == 4.0 and math.isnan(one.lo) and one.to_dict()["lo"] is None
    assert mean_ci([]).n == 0
    with pytest.raises(BenchError):
        mean_ci([1, 2], confidence=1.5)


def test_columns_and_saving():
    x = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, np.nan]])
    c = mean_ci_columns(x)
    np.testing.assert_allclose(c["mean"], [3.0, 3.0])
    np.testing.assert_array_equal(c["n"], [3, 2])
    assert saving(mean_ci([10.0, 10.0]), mean_ci([7.76, 7.76])) == pytest.approx(0.224)


def test_summarize_run_counts_only_completed_and_crossed():
    def robot(done, t, e, crossed):
        blocks = {"a": {"crossed": True, "energy": e / 2, "time": t / 2, "speed": 1.0, "cot": 0.5},
                  "b": {"crossed": crossed, "energy": e / 2, "time": t / 2, "speed": 2.0, "cot": 0.7}}
        return {"completed": done, "time": t if done else None, "energy": e, "cot": 0.6, "speed": 1.5,
                "blocks": blocks}

    s = summarize_run([robot(True, 10.0, 100.0, True), robot(True, 12.0, 120.0, True),
                       robot(False, 30.0, 999.0, False)], ["a", "b"])
    assert s["completed"] == 2 and s["completion_rate"] == pytest.approx(2 / 3)
    assert s["time"]["mean"] == pytest.approx(11.0)
    assert s["energy"]["mean"] == pytest.approx(110.0)
    assert s["blocks"]["a"]["crossed"] == 3 and s["blocks"]["b"]["crossed"] == 2


def test_completion_p_is_fishers_exact_test_of_two_runs_of_robots():
    # the committed study's spherical sideways: 8 of 30 on its course, 1 of 30 on a held-out seed
    assert completion_p(8, 1, 30) == pytest.approx(0.0257, abs=5e-4)
    assert completion_p(26, 22, 30) == pytest.approx(stats.fisher_exact([[26, 4], [22, 8]])[1])
    assert completion_p(30, 30, 30) == 1.0 and completion_p(0, 30, 30) < 1e-15
    with pytest.raises(BenchError, match="completed b = 31"):
        completion_p(3, 31, 30)
