"""Velocity commands (vx, vy, heading) sampled per robot and resampled during episodes (legged_gym).

(`linkforge/rl/commands.py` is the click CLI; this module is the MDP's command generator.)
"""

from __future__ import annotations

import math

import torch


class VelocityCommands:
    """commands[:, 0:2] = vx, vy (m/s, body frame); commands[:, 2] = yaw rate (rad/s);
    heading[:] = target heading (rad) when heading_command is on."""

    def __init__(self, num_envs: int, cfg: dict, device, generator: torch.Generator):
        self.cfg = cfg
        self.n = num_envs
        self.device = device
        self.gen = generator
        self.commands = torch.zeros(num_envs, 3, device=device)
        self.heading = torch.zeros(num_envs, device=device)

    def _uniform(self, lo_hi, k):
        lo, hi = float(lo_hi[0]), float(lo_hi[1])
        return lo + (hi - lo) * torch.rand(k, device=self.device, generator=self.gen)

    def resample(self, ids: torch.Tensor) -> None:
        if ids.numel() == 0:
            return
        c = self.cfg
        fixed = c.get("fixed")
        if fixed is not None:
            self.commands[ids, 0] = float(fixed[0])
            self.commands[ids, 1] = float(fixed[1])
            if c["heading_command"]:
                self.heading[ids] = float(fixed[2])
            else:
                self.commands[ids, 2] = float(fixed[2])
            return
        k = ids.numel()
        self.commands[ids, 0] = self._uniform(c["lin_vel_x"], k)
        self.commands[ids, 1] = self._uniform(c["lin_vel_y"], k)
        if c["heading_command"]:
            self.heading[ids] = self._uniform(c["heading"], k)
        else:
            self.commands[ids, 2] = self._uniform(c["ang_vel_yaw"], k)
        small = torch.norm(self.commands[ids, :2], dim=1) < c["zero_below"]
        self.commands[ids, :2] *= (~small).float().unsqueeze(1)

    def update_yaw_rate(self, yaw: torch.Tensor, ids: torch.Tensor | None = None) -> None:
        """Heading mode: yaw rate = clip(heading_gain * wrapped heading error, -1, 1) (legged_gym: gain 0.5),
        for all robots or, with ids, those robots (yaw then holds theirs)."""
        if not self.cfg["heading_command"]:
            return
        target = self.heading if ids is None else self.heading[ids]
        err = torch.remainder(target - yaw + math.pi, 2 * math.pi) - math.pi
        rate = torch.clip(float(self.cfg.get("heading_gain", 0.5)) * err, -1.0, 1.0)
        if ids is None:
            self.commands[:, 2] = rate
        else:
            self.commands[ids, 2] = rate
