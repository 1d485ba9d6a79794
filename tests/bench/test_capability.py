"""The capability test: the top-speed rule, the window's measures, its refusals, and one real run in which
every robot of one env walks at its own commanded speed."""

import numpy as np
import pytest

from linkforge.bench.capability import commands, measure, run_capability, top_speed, validate
from linkforge.bench.energy import G
from linkforge.bench.errors import BenchError

SPEEDS = [0.4, 0.6, 0.8, 1.0]


def _trials(means, fell_at=None, robots=3):
    v = np.tile(np.asarray(means, float), (robots, 1))
    fell = np.zeros_like(v, bool)
    if fell_at is not None:
        fell[0, fell_at] = True
    return v, fell


def test_top_speed_is_the_highest_speed_tracked():
    assert top_speed(*_trials([0.41, 0.58, 0.75, 0.95]), SPEEDS, 0.1) == 1.0
    assert top_speed(*_trials([0.41, 0.58, 0.75, 0.80]), SPEEDS, 0.1) == 0.8  # 0.80 is 20% short of 1.0
    assert top_speed(*_trials([0.41, 0.58, 0.75, 0.80], fell_at=2), SPEEDS, 0.1) == 0.6  # one robot fell at 0.8
    assert top_speed(*_trials([0.75, 0.80, 0.85, 0.95]), SPEEDS, 0.1) == 1.0  # overshooting 0.4 and 0.6 caps nothing
    assert top_speed(*_trials([0.10, 0.20, 0.30, 0.40]), SPEEDS, 0.1) == 0.0  # none is tracked
    assert top_speed(*_trials([0.44, 0.66, 0.88, 1.10]), SPEEDS, 0.1) == 1.0  # over by 10% is tracked too
    v, f = _trials([0.41, 0.58, 0.70, 0.95])
    batch = top_speed(np.stack([v, v * 0]), np.stack([f, f]), SPEEDS, 0.1)  # (B, R, S) -> (B,)
    assert batch.tolist() == [1.0, 0.0]  # 0.70 misses 0.8, 0.95 tracks 1.0


def test_the_window_measures_velocity_along_the_command_and_cot():
    dt, T, warm, mass = 0.02, 100, 20, 4.0
    t = np.arange(T + 1)[:, None] * dt
    pos = np.zeros((T + 1, 2, 3))
    pos[:, 0, 0] = 0.5 * t[:, 0]  # robot 0: 0.5 m/s along +x, commanded forward
    pos[:, 1, 1] = 1.0 * t[:, 0]  # robot 1: 1 m/s along +y, commanded sideways
    energy = np.full((T, 2), 0.3)
    term = np.zeros((T, 2), bool)
    axis = np.array([[1.0, 0.0], [0.0, 1.0]])
    m = measure(pos, energy, term, dt, mass, axis, warm)
    assert m["velocity"] == pytest.approx([0.5, 1.0])
    window = (T - warm) * dt
    assert m["cot"] == pytest.approx([0.3 * (T - warm) / (mass * G * 0.5 * window),
                                      0.3 * (T - warm) / (mass * G * 1.0 * window)])
    term[5, 1] = True  # a fall during the warm-up still counts
    m = measure(pos, energy, term, dt, mass, axis, warm)
    assert m["fell"].tolist() == [False, True] and np.isnan(m["velocity"][1]) and np.isnan(m["cot"][1])
    with pytest.raises(BenchError, match="leaves no window"):
        measure(pos, energy, term, dt, mass, axis, T)


def test_refusals_name_the_value():
    ok = {"robots": 2, "directions": ["forward"], "speeds": [0.4, 1.0], "matched_speeds": [0.4], "warmup": 0.0,
          "duration": 1.0, "tolerance": 0.1}
    validate(ok)
    for key, bad, match in (("speeds", [0.4, 2.5], "speeds"), ("speeds", [0.4, 0.4], "speeds"),
                            ("matched_speeds", [0.6], "matched_speeds"), ("robots", 0, "robots = 0"),
                            ("directions", ["up"], "direction = 'up'"), ("warmup", -1.0, "warmup = -1.0"),
                            ("tolerance", 0.0, "tolerance = 0.0")):
        with pytest.raises(BenchError, match=match):
            validate({**ok, key: bad})
    assert commands(["forward", "sideways"], [0.4, 1.0], 2).tolist() == [
        [0.4, 0.0], [0.4, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 0.4], [0.0, 0.4], [0.0, 1.0], [0.0, 1.0]]


def test_each_robot_of_the_env_walks_at_its_own_command(tiny_policy, bench_cache):
    doc = run_capability(tiny_policy, limb="bennett", robots=1, directions=["forward", "sideways"], speeds=[0.2, 0.8],
                         matched_speeds=[0.2], warmup=0.6, duration=0.6, tolerance=0.1, seed=0, heading_gain=2.0,
                         cache_dir=bench_cache)
    assert doc["meta"]["speeds"] == [0.2, 0.8] and doc["meta"]["linkforge_version"]
    for d in ("forward", "sideways"):
        t = doc["directions"][d]
        assert np.array(t["velocity"]).shape == (1, 2) and t["fell"] == [[False, False]]
        assert t["velocity"][0][1] > t["velocity"][0][0] + 0.2  # commanded 0.8 against 0.2 m/s
        assert len(t["tracked"]) == 2 and t["top_speed"] in (0.0, 0.2, 0.8)
