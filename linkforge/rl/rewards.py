"""Every reward term of the paper's appendix table (legged_gym's definitions), as pure functions.

Each term reads a `RewardState` of torch tensors (one row per robot) and returns one value per robot,
unscaled. `compute(state, cfg)` multiplies the terms whose scale is non-zero by scale * dt (legged_gym
scales rewards by the policy dt), sums them, clips the sum at zero when only_positive_rewards is on,
and adds the termination term after the clip (as legged_gym does).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass
class RewardState:
    base_lin_vel: torch.Tensor  # (N, 3) body frame, m/s
    base_ang_vel: torch.Tensor  # (N, 3) body frame, rad/s
    projected_gravity: torch.Tensor  # (N, 3) gravity direction in the body frame
    base_height: torch.Tensor  # (N,) m above the ground under the base
    commands: torch.Tensor  # (N, 3) vx, vy (m/s), yaw rate (rad/s)
    dof_pos: torch.Tensor  # (N, J) rad
    dof_vel: torch.Tensor  # (N, J) rad/s
    last_dof_vel: torch.Tensor  # (N, J)
    torques: torch.Tensor  # (N, J) N m
    actions: torch.Tensor  # (N, A)
    last_actions: torch.Tensor  # (N, A)
    default_dof_pos: torch.Tensor  # (J,) rad
    foot_forces: torch.Tensor  # (N, F, 3) N, world frame
    feet_air_time: torch.Tensor  # (N, F) s in the air up to this step
    first_contact: torch.Tensor  # (N, F) bool: touchdown this step
    collisions: torch.Tensor  # (N,) number of penalized bodies touching something
    terminated: torch.Tensor  # (N,) bool, not counting time-outs
    dof_pos_limits: torch.Tensor  # (J, 2) rad
    dof_vel_limits: torch.Tensor  # (J,) rad/s
    torque_limits: torch.Tensor  # (N, J) N m at the current speed
    dt: float  # policy step, s


def tracking_lin_vel(s: RewardState, p: dict) -> torch.Tensor:
    err = torch.sum(torch.square(s.commands[:, :2] - s.base_lin_vel[:, :2]), dim=1)
    return torch.exp(-err / p["tracking_sigma"])


def tracking_ang_vel(s: RewardState, p: dict) -> torch.Tensor:
    err = torch.square(s.commands[:, 2] - s.base_ang_vel[:, 2])
    return torch.exp(-err / p["tracking_sigma"])


def lin_vel_z(s, p):
    return torch.square(s.base_lin_vel[:, 2])


def ang_vel_xy(s, p):
    return torch.sum(torch.square(s.base_ang_vel[:, :2]), dim=1)


def orientation(s, p):
    return torch.sum(torch.square(s.projected_gravity[:, :2]), dim=1)


def torques(s, p):
    return torch.sum(torch.square(s.torques), dim=1)


def dof_vel(s, p):
    return torch.sum(torch.square(s.dof_vel), dim=1)


def dof_acc(s, p):
    return torch.sum(torch.square((s.last_dof_vel - s.dof_vel) / s.dt), dim=1)


def base_height(s, p):
    return torch.square(s.base_height - p["base_height_target"])


def feet_air_time(s, p):
    rew = torch.sum((s.feet_air_time - p["feet_air_time_target"]) * s.first_contact.float(), dim=1)
    return rew * (torch.norm(s.commands[:, :2], dim=1) > 0.1).float()


def collision(s, p):
    return s.collisions.float()


def feet_stumble(s, p):
    horiz = torch.norm(s.foot_forces[:, :, :2], dim=2)
    return torch.any(horiz > 5 * torch.abs(s.foot_forces[:, :, 2]), dim=1).float()


def action_rate(s, p):
    return torch.sum(torch.square(s.last_actions - s.actions), dim=1)


def stand_still(s, p):
    moving = torch.sum(torch.abs(s.dof_pos - s.default_dof_pos), dim=1)
    return moving * (torch.norm(s.commands[:, :2], dim=1) < 0.1).float()


def termination(s, p):
    return s.terminated.float()


def dof_pos_limits(s, p):
    lo, hi = s.dof_pos_limits[:, 0], s.dof_pos_limits[:, 1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2 * p["soft_dof_pos_limit"]
    out = -(s.dof_pos - (mid - half)).clip(max=0.0) + (s.dof_pos - (mid + half)).clip(min=0.0)
    return torch.sum(out, dim=1)


def dof_vel_limits(s, p):
    over = torch.abs(s.dof_vel) - s.dof_vel_limits * p["soft_dof_vel_limit"]
    return torch.sum(over.clip(min=0.0, max=1.0), dim=1)


def torque_limits(s, p):
    over = torch.abs(s.torques) - s.torque_limits * p["soft_torque_limit"]
    return torch.sum(over.clip(min=0.0), dim=1)


def feet_contact_forces(s, p):
    return torch.sum((torch.norm(s.foot_forces, dim=2) - p["max_contact_force"]).clip(min=0.0), dim=1)


TERMS = {f.__name__: f for f in (
    tracking_lin_vel, tracking_ang_vel, lin_vel_z, ang_vel_xy, orientation, torques, dof_vel, dof_acc,
    base_height, feet_air_time, collision, feet_stumble, action_rate, stand_still, termination,
    dof_pos_limits, dof_vel_limits, torque_limits, feet_contact_forces,
)}


def compute(s: RewardState, p: dict) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
    """Total reward per robot and each term's scaled contribution (for episode logs)."""
    total = torch.zeros(s.base_lin_vel.shape[0], device=s.base_lin_vel.device)
    parts = {}
    for name, scale in p["scales"].items():
        if scale == 0 or name == "termination":
            continue
        r = TERMS[name](s, p) * (scale * s.dt)
        parts[name] = r
        total = total + r
    if p["only_positive_rewards"]:
        total = total.clip(min=0.0)
    scale = p["scales"].get("termination", 0.0)
    if scale != 0:
        r = termination(s, p) * (scale * s.dt)
        parts["termination"] = r
        total = total + r
    return total, parts
