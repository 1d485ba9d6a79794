"""Every reward term on hand-made states, against the value worked out by hand."""

import math

import pytest
import torch

from linkforge.rl.config import DEFAULTS, load_config
from linkforge.rl.mdp import rewards as R

P = {**DEFAULTS["rewards"]}


def state(**kw):
    N, J, F = 2, 3, 4
    z = lambda *s: torch.zeros(*s)  # noqa: E731
    base = dict(
        base_lin_vel=z(N, 3), base_ang_vel=z(N, 3), projected_gravity=torch.tensor([[0.0, 0.0, -1.0]] * N),
        base_height=torch.full((N,), P["base_height_target"]), commands=z(N, 3), dof_pos=z(N, J), dof_vel=z(N, J),
        last_dof_vel=z(N, J), torques=z(N, J), actions=z(N, J), last_actions=z(N, J), default_dof_pos=z(J),
        foot_forces=z(N, F, 3), feet_air_time=z(N, F), first_contact=torch.zeros(N, F, dtype=torch.bool),
        foot_clearance=z(N, F), foot_vel_xy=z(N, F, 2),
        collisions=z(N), terminated=torch.zeros(N, dtype=torch.bool),
        dof_pos_limits=torch.tensor([[-1.0, 1.0]] * J), dof_vel_limits=torch.full((J,), 8.0),
        torque_limits=torch.full((N, J), 3.0), dt=0.02)
    base.update(kw)
    return R.RewardState(**base)


def test_every_appendix_term_exists():
    appendix = ["tracking_lin_vel", "tracking_ang_vel", "lin_vel_z", "ang_vel_xy", "orientation", "torques",
                "dof_vel", "dof_acc", "base_height", "feet_air_time", "collision", "feet_stumble", "action_rate",
                "stand_still", "termination"]
    soft = ["dof_pos_limits", "dof_vel_limits", "torque_limits", "feet_contact_forces"]
    for name in appendix + soft:
        assert name in R.REWARDS and name in DEFAULTS["rewards"]["scales"]
    for key in ("only_positive_rewards", "tracking_sigma", "soft_dof_pos_limit", "soft_dof_vel_limit",
                "soft_torque_limit", "base_height_target", "max_contact_force"):
        assert key in DEFAULTS["rewards"]
    assert DEFAULTS["rewards"]["scales"]["torques"] == 0.0  # the paper drops the torque penalty
    for limb in ("bennett", "planar", "spherical", "bennett-wheel"):
        assert load_config(limb)["rewards"]["scales"]["torques"] == 0.0


def test_tracking():
    s = state(commands=torch.tensor([[0.5, 0.0, 0.3], [0.0, 0.0, 0.0]]),
              base_lin_vel=torch.tensor([[0.3, 0.1, 0.0], [0.0, 0.0, 0.0]]),
              base_ang_vel=torch.tensor([[0.0, 0.0, 0.1], [0.0, 0.0, 0.0]]))
    lin = R.tracking_lin_vel(s, P)
    assert lin[0] == pytest.approx(math.exp(-(0.04 + 0.01) / 0.25))
    assert lin[1] == pytest.approx(1.0)
    assert R.tracking_ang_vel(s, P)[0] == pytest.approx(math.exp(-0.04 / 0.25))


def test_base_motion_terms():
    s = state(base_lin_vel=torch.tensor([[0.0, 0.0, 0.5], [0.0, 0.0, -2.0]]),
              base_ang_vel=torch.tensor([[1.0, 2.0, 9.0], [0.0, 0.0, 0.0]]),
              projected_gravity=torch.tensor([[0.6, 0.0, -0.8], [0.0, 0.0, -1.0]]),
              base_height=torch.tensor([P["base_height_target"] - 0.1, P["base_height_target"]]))
    assert R.lin_vel_z(s, P).tolist() == pytest.approx([0.25, 4.0])
    assert R.ang_vel_xy(s, P).tolist() == pytest.approx([5.0, 0.0])
    assert R.orientation(s, P).tolist() == pytest.approx([0.36, 0.0])
    assert R.base_height(s, P).tolist() == pytest.approx([0.01, 0.0])


def test_joint_terms():
    s = state(torques=torch.tensor([[1.0, 2.0, 0.0], [3.0, 0.0, 0.0]]),
              dof_vel=torch.tensor([[1.0, 0.0, 0.0], [7.5, -9.0, 0.0]]),
              last_dof_vel=torch.tensor([[0.0, 0.0, 0.0], [7.5, -9.0, 0.0]]),
              actions=torch.tensor([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]),
              last_actions=torch.tensor([[0.0, 0.0, 0.0], [0.0, 0.0, 0.5]]),
              dof_pos=torch.tensor([[0.95, -0.95, 0.0], [0.0, 0.0, 0.0]]))
    assert R.torques(s, P).tolist() == pytest.approx([5.0, 9.0])
    assert R.dof_vel(s, P).tolist() == pytest.approx([1.0, 56.25 + 81.0])
    assert R.dof_acc(s, P).tolist() == pytest.approx([(1 / 0.02) ** 2, 0.0])
    assert R.action_rate(s, P).tolist() == pytest.approx([1.0, 0.25])
    # soft position limit at 0.9 of +-1 rad: 0.05 rad beyond on each of two joints
    assert R.dof_pos_limits(s, P).tolist() == pytest.approx([0.1, 0.0])
    # soft velocity limit 0.9 * 8 = 7.2 rad/s, each excess clipped at 1
    assert R.dof_vel_limits(s, P).tolist() == pytest.approx([0.0, 0.3 + 1.0])
    # soft torque limit 0.9 * 3 = 2.7 N m
    assert R.torque_limits(s, P).tolist() == pytest.approx([0.0, 0.3])


def test_feet_and_contacts():
    ff = torch.zeros(2, 4, 3)
    ff[0, 0] = torch.tensor([10.0, 0.0, 1.0])  # stumbling: horizontal > 5 x vertical
    ff[1, 1] = torch.tensor([0.0, 0.0, 150.0])  # 50 N above max_contact_force
    air = torch.tensor([[0.7, 0.2, 0.0, 0.0], [0.7, 0.0, 0.0, 0.0]])
    first = torch.tensor([[True, True, False, False], [True, False, False, False]])
    cmd = torch.tensor([[0.5, 0.0, 0.0], [0.05, 0.0, 0.0]])
    s = state(foot_forces=ff, feet_air_time=air, first_contact=first, commands=cmd,
              collisions=torch.tensor([2.0, 0.0]), terminated=torch.tensor([False, True]),
              dof_pos=torch.tensor([[0.0, 0.0, 0.0], [0.1, -0.2, 0.0]]))
    t = P["feet_air_time_target"]
    assert R.feet_air_time(s, P).tolist() == pytest.approx([(0.7 - t) + (0.2 - t), 0.0])  # no reward at ~0 command
    assert R.feet_stumble(s, P).tolist() == [1.0, 0.0]
    assert R.feet_contact_forces(s, P).tolist() == pytest.approx([0.0, 50.0])
    assert R.collision(s, P).tolist() == [2.0, 0.0]
    assert R.termination(s, P).tolist() == [0.0, 1.0]
    assert R.stand_still(s, P).tolist() == pytest.approx([0.0, 0.3])


def test_feet_clearance():
    p = {"feet_clearance_target": 0.06}
    cmd = torch.tensor([[1.0, 0.0, 0.0]] * 2)
    assert torch.all(R.feet_clearance(state(commands=cmd), p) == 0)  # planted feet cost nothing
    vel = torch.zeros(2, 4, 2)
    vel[:, 0] = torch.tensor([1.2, 1.6])  # one foot swinging at 2 m/s
    low = torch.zeros(2, 4)
    low[:, 0] = 0.02  # 2 cm above the ground: 4 cm under the target
    assert torch.allclose(R.feet_clearance(state(commands=cmd, foot_vel_xy=vel, foot_clearance=low), p),
                          torch.full((2,), 0.04 ** 2 * 2.0))
    low[:, 0] = 0.06
    assert torch.all(R.feet_clearance(state(commands=cmd, foot_vel_xy=vel, foot_clearance=low), p) == 0)
    low[:, 0] = 0.0  # standing still is not asked to lift its feet
    assert torch.all(R.feet_clearance(state(foot_vel_xy=vel, foot_clearance=low), p) == 0)


def test_compute_scales_by_dt_clips_and_adds_termination_after():
    p = {**P, "scales": {"tracking_lin_vel": 1.0, "lin_vel_z": -10.0, "termination": -5.0}}
    s = state(base_lin_vel=torch.tensor([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]), terminated=torch.tensor([True, False]))
    total, parts = R.RewardManager({"rewards": p}).compute(s)
    dt = 0.02
    # robot 0: 1 - 10 < 0, clipped to 0, then the termination penalty; robot 1: tracking only
    assert total.tolist() == pytest.approx([0.0 - 5.0 * dt, 1.0 * dt])
    assert set(parts) == {"tracking_lin_vel", "lin_vel_z", "termination"}
    total2, _ = R.RewardManager({"rewards": {**p, "only_positive_rewards": False}}).compute(s)
    assert total2[0] == pytest.approx((1.0 - 10.0 - 5.0) * dt)
