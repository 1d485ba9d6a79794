"""Per-robot records and curves from hand-made rollouts."""

import numpy as np
import pytest

from linkforge.bench.energy import G
from linkforge.bench.records import course_frame, csv_rows, measure_run

from ._synthetic import straight_walk


@pytest.mark.parametrize("direction", ["forward", "sideways"])
def test_straight_walk_figures(direction):
    spec, raw = straight_walk(0.8, 40.0, n=2, dt=0.02, direction=direction)
    run = measure_run(limb="bennett", direction=direction, policy="p", mass=4.0, **raw)
    r = run["robots"][1]
    assert r["completed"] and not r["fell"]
    assert r["time"] == pytest.approx(24.0 / 0.8, abs=0.02 + 1e-9)
    assert r["energy"] == pytest.approx(40.0 * r["time"])
    assert r["cot"] == pytest.approx(40.0 / (4.0 * G * 0.8), rel=2e-3)
    assert sum(b["energy"] for b in r["blocks"].values()) == pytest.approx(r["energy"])
    assert sum(b["time"] for b in r["blocks"].values()) == pytest.approx(r["time"])
    for name in spec.block_names:
        b = r["blocks"][name]
        assert b["crossed"]
        assert b["time"] == pytest.approx(6.0 / 0.8, abs=0.021)
        assert b["speed"] == pytest.approx(0.8, rel=3e-3)
        assert b["cot"] == pytest.approx(40.0 / (4.0 * G * 0.8), rel=3e-3)
    s = run["summary"]
    assert s["completed"] == 2 and s["time"]["mean"] == pytest.approx(r["time"])
    sp = np.array(run["curves"]["speed"]["mean"], dtype=float)
    assert np.nanmax(np.abs(sp - 0.8)) < 0.01  # |v_xy| is 0.8 with a tiny lateral wiggle
    traj = np.array(r["trajectory"])
    assert traj[0, 0] == pytest.approx(0.0) and traj[-1, 0] >= 24.0
    assert np.abs(traj[:, 1]).max() < 0.02


def test_fallen_robot_is_cut_at_its_fall():
    spec, raw = straight_walk(1.0, 30.0, n=2, dt=0.02, fall_at=700, direction="sideways")  # 14 s: inside the slope block
    run = measure_run(limb="spherical", direction="sideways", policy="p", mass=4.0, **raw)
    r = run["robots"][0]
    assert not r["completed"] and r["fell"] and r["time"] is None
    assert r["progress"] == pytest.approx(14.0, abs=0.03)
    assert r["energy"] == pytest.approx(30.0 * 14.0, rel=1e-3)
    assert r["blocks"]["flat_2"]["crossed"] and not r["blocks"]["slope"]["crossed"]
    assert r["blocks"]["rough_slope"]["time"] == 0.0
    s = run["summary"]
    assert s["completed"] == 1 and s["blocks"]["slope"]["crossed"] == 1 and s["blocks"]["flat_1"]["crossed"] == 2
    # the reset (jump back to the start) never shows as speed
    assert np.nanmax(np.array(run["curves"]["speed"]["mean"], dtype=float)) < 1.01


def test_timeout_is_not_completion():
    spec, raw = straight_walk(0.5, 10.0, n=1, dt=0.05, T=200)  # 10 s at 0.5 m/s: 5 m
    run = measure_run(limb="planar", direction="forward", policy="p", mass=4.0, **raw)
    r = run["robots"][0]
    assert not r["completed"] and not r["fell"] and r["progress"] == pytest.approx(5.0)
    assert run["summary"]["completion_rate"] == 0.0


def test_course_frame_and_csv():
    s, lat = course_frame(np.array([[1.0, 2.0]]), "sideways")
    assert s[0] == 2.0 and lat[0] == -1.0
    spec, raw = straight_walk(1.0, 30.0, n=2)
    run = measure_run(limb="bennett", direction="forward", policy="p", mass=4.0, **raw)
    rows = csv_rows({"runs": {"bennett/forward": run}})
    agg = [r for r in rows if r["level"] == "aggregate" and r["block"] == "total" and r["metric"] == "time"]
    assert len(agg) == 1 and float(agg[0]["value"]) == pytest.approx(24.0, abs=0.03) and agg[0]["n"] == 2
    assert {r["block"] for r in rows} == {"total", *spec.block_names}
