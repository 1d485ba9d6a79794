"""The wheel-leg benchmark's terrains and its success/speed measure on hand-made trials."""

import numpy as np
import pytest

from linkforge.bench.wheel import TERRAINS, measure_trial, render_wheel
from linkforge.terrain import TerrainError, build


def wheel_terrain(kind, difficulty=0.4, **kw):
    """The benchmark builds its tiles through the terrain registry; so do these tests."""
    return build("wheel-tile", kind=kind, difficulty=difficulty, **kw)


def _h(t, x, y):
    return float(t.height_at(np.array(x), np.array(y)))


def test_terrains_shape_the_way_out_of_the_centre():
    flat = wheel_terrain("flat")
    assert np.all(flat.heights == 0)
    slope = wheel_terrain("slope", 0.5)
    # a pit: the ground rises from the platform outward at 0.4 * difficulty
    assert _h(slope, 0, 0) < _h(slope, 2.5, 0) < _h(slope, 3.5, 0)
    assert (_h(slope, 3.5, 0) - _h(slope, 2.5, 0)) == pytest.approx(0.2, abs=0.02)
    up, down = wheel_terrain("stairs_up", 0.5), wheel_terrain("stairs_down", 0.5)
    step = 0.05 + 0.18 * 0.5
    assert _h(up, 3.0, 0) - _h(up, 0, 0) > 2 * step - 1e-6  # climbing out of the pit
    assert _h(down, 0, 0) - _h(down, 3.0, 0) > 2 * step - 1e-6  # descending the pyramid
    disc = wheel_terrain("discrete", 0.5, seed=1)
    assert np.ptp([_h(disc, x, y) for x in (-1, 0, 1) for y in (-1, 0, 1)]) == 0  # the flat start platform
    assert np.ptp(disc.heights) > 0.1
    rough = wheel_terrain("rough_slope", 0.5)
    assert np.abs(rough.heights - slope.heights).max() <= 0.05 + 0.005
    for k in TERRAINS:
        t = wheel_terrain(k, 0.3)
        assert t.spawn[0, 0, 2] == pytest.approx(_h(t, 0, 0))
    with pytest.raises(TerrainError, match="'lava' is unknown"):
        wheel_terrain("lava")
    with pytest.raises(TerrainError, match="difficulty"):
        wheel_terrain("flat", 1.5)


def test_measure_trial_success_and_speed():
    dt, T = 0.02, 500  # 10 s
    t = np.arange(T + 1) * dt
    pos = np.zeros((T + 1, 3, 3))
    pos[:, 0, 0] = -0.6 * t  # robot 0: backward at 0.6 m/s
    pos[:, 1, 0] = -0.2 * t  # robot 1: too slow
    pos[:, 2, 0] = -0.6 * t  # robot 2: falls at 5 s
    term = np.zeros((T, 3), dtype=bool)
    term[250, 2] = True
    pos[251:, 2] = 0.0  # the row after the terminating step is the reset pose
    m = measure_trial(pos, term, dt, (-1.0, 0.0), commanded=6.0, success_fraction=0.5)
    np.testing.assert_array_equal(m["success"], [True, False, False])
    np.testing.assert_array_equal(m["fell"], [False, False, True])
    np.testing.assert_allclose(m["speed"], [0.6, 0.2, 0.6], rtol=1e-9)
    np.testing.assert_allclose(m["distance"][:2], [6.0, 2.0])


def test_render_verdicts():
    cells = {}
    for ter in ("flat", "stairs_up"):
        for c in ("forward", "left"):
            rate = 1.0 if ter == "flat" else 0.0
            cells[f"{ter}/{c}"] = {"success_rate": rate, "speed": {"mean": 0.5}}
    res = {"terrains": ["flat", "stairs_up"], "commands": ["forward", "left"], "cells": cells,
           "meta": {"policy": "p", "robots": 2, "command_speed": 0.6, "duration": 10, "difficulty": 0.4,
                    "seed": 0, "success_fraction": 0.5, "command": "x", "wall_time_s": 1.0}}
    md = render_wheel(res)
    assert md.count("**reproduced**") == 2


@pytest.mark.slow
def test_wheel_bench_writes_outputs(tmp_path, bench_cache):
    """The wheel bench through the real env, with a wheel-leg policy from a 1-iteration training."""
    import json

    from linkforge.bench.wheel import run_wheel
    from linkforge.rl.runner import train
    from tests.conftest import ROOT

    shipped = ROOT / "examples" / "policies" / "bennett-wheel"
    pol = shipped if shipped.exists() else tmp_path / "wheel"
    if not shipped.exists():
        train(limb="bennett-wheel", terrain="flat", envs=2, iterations=1, out=pol, cache_dir=bench_cache)
    out = tmp_path / "w"
    res = run_wheel(policy=pol, terrains="stairs_up", commands="forward,right", robots=1, duration=0.5,
                    out=out, cache_dir=bench_cache)
    assert {p.name for p in out.iterdir()} == {"results.json", "results.csv", "report.md"}
    assert set(res["cells"]) == {"stairs_up/forward", "stairs_up/right"}
    doc = json.loads((out / "results.json").read_text())
    assert 0.0 <= doc["cells"]["stairs_up/right"]["success_rate"] <= 1.0
    assert "| stairs_up |" in (out / "report.md").read_text()
