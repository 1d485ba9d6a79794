"""Training commands are the paper's: vx, vy and heading each uniform in [-1, 1] (m/s, m/s, rad)
with the yaw rate from the heading error, so every limb practises walking forward and sideways
while holding its heading, as the course asks of it (forward: vx; sideways: vy, heading 0)."""

import math

import pytest
import torch

from linkforge.rl.config import LIMBS, load_config
from linkforge.rl.velocity import VelocityCommands


@pytest.mark.parametrize("limb", LIMBS)
def test_every_limb_trains_on_the_papers_command_ranges(limb):
    c = load_config(limb)["commands"]
    assert c["lin_vel_x"] == c["lin_vel_y"] == c["heading"] == [-1.0, 1.0]
    assert c["heading_command"] is True and c["fixed"] is None
    assert 0 < c["resampling_time"] < load_config(limb)["env"]["episode_length_s"]  # several per episode


def test_samples_cover_forward_sideways_and_headings():
    c = load_config("bennett")["commands"]
    n = 20000
    vc = VelocityCommands(n, c, "cpu", torch.Generator().manual_seed(0))
    vc.resample(torch.arange(n))
    vx, vy, h = vc.commands[:, 0], vc.commands[:, 1], vc.heading
    assert vx.min() < -0.95 and vx.max() > 0.95 and vy.min() < -0.95 and vy.max() > 0.95
    assert h.min() < -0.95 and h.max() > 0.95 and h.abs().max() <= 1.0
    moving = torch.hypot(vx, vy) >= c["zero_below"]
    assert 0.9 < moving.float().mean() < 1.0  # a few stand-still commands (legged_gym's 0.2 m/s cut)
    forward = (vx.abs() > 0.5) & (vy.abs() < 0.2)
    sideways = (vy.abs() > 0.5) & (vx.abs() < 0.2)
    # uniform on the square: each band holds 2 x 0.5 x 0.4 / 4 = 10% of the commands
    assert forward.float().mean() == pytest.approx(0.1, abs=0.01)
    assert sideways.float().mean() == pytest.approx(0.1, abs=0.01)
    # heading hold: the yaw rate turns toward the target heading and is 0 once it is reached
    vc.update_yaw_rate(torch.zeros(n))
    torch.testing.assert_close(vc.commands[:, 2], torch.clip(0.5 * h, -1.0, 1.0))
    vc.update_yaw_rate(h.clone())
    assert vc.commands[:, 2].abs().max() < 1e-6
    # the heading error wraps: a robot at yaw pi - 0.1 with target -pi + 0.1 turns the short way (+)
    one = VelocityCommands(1, c, "cpu", torch.Generator().manual_seed(0))
    one.heading[:] = -math.pi + 0.1
    one.update_yaw_rate(torch.tensor([math.pi - 0.1]))
    assert float(one.commands[0, 2]) == pytest.approx(0.1, abs=1e-5)


def test_the_benchmarks_sideways_command_holds_heading_zero():
    from linkforge.bench.rollout import bench_config

    cfg = bench_config(load_config("bennett"), robots=2, seed=0, duration=1.0, command=(0.0, 1.0, 0.0))
    vc = VelocityCommands(2, cfg["commands"], "cpu", torch.Generator().manual_seed(0))
    vc.resample(torch.arange(2))
    vc.update_yaw_rate(torch.tensor([0.0, 0.2]))
    assert vc.commands[:, :2].tolist() == [[0.0, 1.0], [0.0, 1.0]] and vc.heading.tolist() == [0.0, 0.0]
    assert float(vc.commands[0, 2]) == 0.0 and float(vc.commands[1, 2]) == pytest.approx(-0.1)


def test_the_traverse_benchmark_steers_with_its_own_heading_gain():
    from linkforge.bench.rollout import bench_config
    from linkforge.bench.steering import HEADING_GAIN

    base = load_config("bennett")
    assert base["commands"]["heading_gain"] == 0.5  # training: legged_gym's
    cfg = bench_config(base, robots=1, seed=0, duration=1.0, command=(0.0, 1.0, 0.0), heading_gain=HEADING_GAIN)
    assert base["commands"]["heading_gain"] == 0.5  # the policy's config is not changed
    vc = VelocityCommands(1, cfg["commands"], "cpu", torch.Generator().manual_seed(0))
    vc.resample(torch.arange(1))
    vc.update_yaw_rate(torch.tensor([0.2]))
    assert float(vc.commands[0, 2]) == pytest.approx(-0.2 * HEADING_GAIN)
    old = {k: v for k, v in base["commands"].items() if k != "heading_gain"}  # a config from before the key
    vo = VelocityCommands(1, old, "cpu", torch.Generator().manual_seed(0))
    vo.update_yaw_rate(torch.tensor([0.2]))
    assert float(vo.commands[0, 2]) == pytest.approx(-0.1)
