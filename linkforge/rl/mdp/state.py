"""The robots' state as the physics leaves it after a step, read once: what every term reads.

`RobotState` is immutable: a step's `StateReader.read` makes a new one from the backend's arrays (the env keeps
it as `env.state`; its fields are also the env's attributes of the same names, read-only). Nothing but a read
of the physics writes it, so no event, curriculum or term can leave it out of step with the simulation."""

from __future__ import annotations

from dataclasses import dataclass, fields

import torch

from linkforge.rl.mdp.frames import quat_rotate_inverse


@dataclass(frozen=True)
class RobotState:
    base_pos: torch.Tensor  # (N, 3) world, m
    base_quat: torch.Tensor  # (N, 4) wxyz, normalised
    base_lin_vel: torch.Tensor  # (N, 3) body frame, m/s
    projected_gravity: torch.Tensor  # (N, 3) gravity direction in the body frame
    base_ang_vel: torch.Tensor  # (N, 3) body frame, rad/s
    dof_pos: torch.Tensor  # (N, A) rad
    dof_vel: torch.Tensor  # (N, A) rad/s
    foot_found: torch.Tensor  # (N, F) bool: the foot's contact sensor sees a contact
    foot_forces: torch.Tensor  # (N, F, 3) N, world frame
    foot_vel_xy: torch.Tensor | None  # (N, F, 2) m/s, world frame (None: no term reads it)
    foot_clearance: torch.Tensor | None  # (N, F) m above the ground under the foot (None: no term reads it)
    collisions: torch.Tensor  # (N,) penalized bodies touching something
    base_contact: torch.Tensor  # (N,) bool: the base touches something
    ground_under_base: torch.Tensor  # (N,) m, the terrain's height under the base


FIELDS = tuple(f.name for f in fields(RobotState))


class StateReader:
    """Reads a RobotState out of a backend's qpos, qvel and sensordata with the index tensors of one robot model,
    made once on the env's device (it runs every step). track_feet: also the feet's clearance and speed (a
    terrain lookup per foot: only when a term reads them)."""

    def __init__(self, env, track_feet: bool):
        dev = self.device = env.device
        self.dtype, self.terrain, self.n = env.fdtype, env.terrain, env.num_envs
        self.track_feet = track_feet
        self.q_idx, self.v_idx = env.q_idx.to(dev).long(), env.v_idx.to(dev).long()
        self.gravity = torch.tensor([[0.0, 0.0, -1.0]], device=dev).expand(self.n, 3)
        fa = env.foot_adr.to(dev).long()
        self.foot_found_idx = fa
        self.foot_force_idx = fa.unsqueeze(1) + torch.arange(1, 4, device=dev)  # (F, 3): fx, fy, fz
        ma = env.foot_motion_adr.to(dev)
        self.foot_xyz_idx = ma.unsqueeze(1) + torch.arange(0, 3, device=dev)
        self.foot_vxy_idx = ma.unsqueeze(1) + torch.arange(3, 5, device=dev)
        self.col_idx = env.col_adr.to(dev)
        self.base_sensor = env.info.base_sensor
        self.foot_site_height = env.foot_site_height

    def read(self, backend) -> RobotState:
        dev, f = self.device, self.dtype
        qpos = backend.qpos.to(dev)
        qvel = backend.qvel.to(dev)
        base = qpos[:, 0:7].to(f)
        base_pos = base[:, 0:3]
        quat = base[:, 3:7]
        base_quat = quat / quat.norm(dim=1, keepdim=True).clamp(min=1e-9)
        vel = qvel[:, 0:6].to(f)
        # the base velocity and gravity into the base frame, in one rotation
        body = quat_rotate_inverse(base_quat, torch.stack([vel[:, 0:3], self.gravity], dim=1))
        sd = backend.sensordata.to(dev, f)
        foot_vel_xy = foot_clearance = None
        if self.track_feet:
            foot_xyz = sd[:, self.foot_xyz_idx]  # (N, F, 3) world
            foot_vel_xy = sd[:, self.foot_vxy_idx]
            ground = self.terrain.height_at(foot_xyz[..., 0].flatten(), foot_xyz[..., 1].flatten())
            foot_clearance = foot_xyz[..., 2] - ground.view(self.n, -1) - self.foot_site_height
        collisions = (sd[:, self.col_idx] > 0).sum(dim=1) if self.col_idx.numel() else torch.zeros(self.n, device=dev)
        return RobotState(
            base_pos=base_pos, base_quat=base_quat, base_lin_vel=body[:, 0], projected_gravity=body[:, 1],
            base_ang_vel=vel[:, 3:6],  # the free joint's angular velocity is in the body frame
            dof_pos=qpos[:, self.q_idx].to(f), dof_vel=qvel[:, self.v_idx].to(f),
            foot_found=sd[:, self.foot_found_idx] > 0, foot_forces=sd[:, self.foot_force_idx],
            foot_vel_xy=foot_vel_xy, foot_clearance=foot_clearance, collisions=collisions,
            base_contact=sd[:, self.base_sensor] > 0,
            ground_under_base=self.terrain.height_at(base_pos[:, 0], base_pos[:, 1]))
