"""The actuator term: a policy step's actions as the motors' inputs, and what the motors then did.

The motor law itself is MuJoCo's (linkforge.rl.motor: dcmotors with the PD law inside the motor's torque-speed
envelope, every physics step, no Python between the steps). This term maps actions to the motors' inputs, joint
targets q0 + action_scale a (wheels: target speeds wheel_action_scale a), and after the backend has advanced all
the policy step's physics steps reads the motors out: the last physics step's torque and speed, the envelope's
limit at the speed that torque met, and the step's mechanical energy sum |tau qdot| dt.

It computes in the backend's own array type (Backend.arrays()): numpy on the CPU backend (small numpy ops cost a
fraction of torch's there), torch on the others (MuJoCo Warp)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from linkforge.rl.motor import motor_envelope


def as_tensor(a, device, dtype) -> torch.Tensor:
    """A backend array (numpy on the CPU backend, torch on the others) as an env tensor."""
    return (torch.from_numpy(a) if isinstance(a, np.ndarray) else a).to(device, dtype)


@dataclass(frozen=True)
class MotorReadout:
    """The motors over one policy step, as env tensors (N robots, A motors)."""

    torque: torch.Tensor  # (N, A) N m, the last physics step's
    vel: torch.Tensor  # (N, A) rad/s after it
    limit: torch.Tensor  # (N, A) N m, the envelope's torque limit at limit_vel
    limit_vel: torch.Tensor  # (N, A) rad/s, the speed the last torque met
    energy: torch.Tensor  # (N,) J, sum of |tau qdot| dt over the motors and the physics steps
    unstable: torch.Tensor  # (N,) bool, the robots whose physics went wrong


class JointActuators:
    """action_scale, wheel_action_scale: the control section's; home (A,) float64 joint targets at a = 0;
    wheel (A,) bool; stall, no_load (A,): the motors' envelope; v_idx: the motors' dof addresses."""

    def __init__(self, backend, control: dict, v_idx: torch.Tensor, home: torch.Tensor, wheel: torch.Tensor,
                 stall: torch.Tensor, no_load: torch.Tensor):
        self.numpy = numpy = isinstance(backend.arrays()[0], np.ndarray)
        bd = backend.device
        conv = (lambda t: t.detach().cpu().numpy()) if numpy else (lambda t: t.to(bd))  # noqa: E731
        self.xp = np if numpy else torch
        self.action_scale = float(control["action_scale"])
        self.v_idx = conv(v_idx.long())
        self.home = conv(home)  # float64: the joint targets are home + scale a
        self.wheel = conv(wheel) if bool(wheel.any()) else None
        self.wheel_scale = float(control["wheel_action_scale"]) if self.wheel is not None else None
        self.stall, self.no_load = conv(stall), conv(no_load)

    def inputs(self, actions: torch.Tensor):
        """The motors' inputs (float64) for the actions, in the backend's array type."""
        a = actions.numpy().astype(np.float64) if self.numpy else actions.to(self.home.device, torch.float64)
        target = self.home + self.action_scale * a
        if self.wheel is not None:
            target = self.xp.where(self.wheel, a * self.wheel_scale, target)
        return target

    def advance(self, backend, ctrl, nsub: int, physics_dt: float, device, dtype) -> MotorReadout:
        """All physics steps of one policy step in one backend call, and the motors' read-out."""
        qd0 = backend.arrays()[1][:, self.v_idx] if nsub == 1 else None
        backend.step(ctrl, nsub)
        # (N, nsub, A): each physics step's torque, and the speed after it
        force, qvel = backend.step_force, backend.step_qvel[:, :, self.v_idx]
        qd = qd0 if qd0 is not None else qvel[:, -2]  # the speed the last torque met
        lim = motor_envelope(force[:, -1], qd, self.stall, self.no_load)[1]
        return MotorReadout(
            torque=as_tensor(force[:, -1], device, dtype), vel=as_tensor(qvel[:, -1], device, dtype),
            limit=as_tensor(lim, device, dtype), limit_vel=as_tensor(qd, device, dtype),
            energy=as_tensor(abs(force * qvel).sum((1, 2)) * physics_dt, device, dtype),
            unstable=as_tensor(backend.unstable(), device, torch.bool))
