"""The motor law before it moved into MuJoCo, kept as the reference the engine's motor is measured against
(benchmarks/motor_fidelity.py, and the "python motor" setting of benchmarks/physics.py): torque inputs, the
law tau = motor_envelope(kp (q* - q) - kd qdot) (the wheels: kd_w (w* - qdot)) computed in Python every physics
step, one rollout call per physics step (CPU backend)."""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from linkforge.rl.env import LinkforgeEnv
from linkforge.rl.motor import motor_envelope, motor_limits, plain_force_actuators


def python_law(control: dict, wheel: np.ndarray, stall: np.ndarray, no_load: np.ndarray):
    """The former motor law as a function (ctrl, q, qd) -> (torque, limit), numpy: the PD law (wheels: the
    velocity law) of a training config's `control` section through motor_envelope."""
    kp, kd, wkd = float(control["stiffness"]), float(control["damping"]), float(control["wheel_damping"])

    def law(ctrl, q, qd):
        tau = kp * (ctrl - q) - kd * qd
        if wheel.any():
            tau = np.where(wheel, wkd * (ctrl - qd), tau)
        return motor_envelope(tau, qd, stall, no_load)

    return law


def python_torque(env: LinkforgeEnv, ctrl: np.ndarray, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(torque, limit) of the former motor law with the env's gains and motors."""
    return python_law(env.cfg["control"], env.wheel.numpy(), env.stall.numpy(), env.no_load.numpy())(ctrl, q, qd)


def torque_inputs(m: mujoco.MjModel, stall: np.ndarray) -> None:
    """A compiled scene's dcmotors turned back into plain torque inputs limited to the stall torque, in place."""
    plain_force_actuators(m)
    m.actuator_dynprm[:] = 0.0
    m.actuator_ctrlspec[:] = 0
    m.actuator_ctrllimited[:] = 1
    m.actuator_forcelimited[:] = 1
    m.actuator_ctrlrange[:] = np.stack([-stall, stall], axis=1)
    m.actuator_forcerange[:] = np.stack([-stall, stall], axis=1)


class PythonMotorEnv(LinkforgeEnv):
    """The env with the former motor: torque inputs, the law computed in Python every physics step, one
    rollout call per physics step (CPU backend)."""

    def _start_backend(self):
        stall = motor_limits(self.models[0])[0] * float(self.cfg["control"]["torque_scale"])
        for m in self.models:  # the nominal model and every domain-randomization variant the backend steps
            torque_inputs(m, stall)
        super()._start_backend()

    def _advance(self, ctrl) -> torch.Tensor:
        b = self.backend
        qi, vi = self.q_idx.numpy(), self.v_idx.numpy()
        c = ctrl if isinstance(ctrl, np.ndarray) else ctrl.numpy()
        energy, bad = 0.0, np.zeros(self.num_envs, dtype=bool)
        for _ in range(self.nsub):
            qpos, qvel = b.arrays()
            q, qd = qpos[:, qi], qvel[:, vi]
            tau, lim = python_torque(self, c, q, qd)
            b.step(tau, 1)
            qd_new = b.arrays()[1][:, vi]
            energy = energy + np.abs(tau * qd_new).sum(1) * self.physics_dt
            bad |= b.unstable().numpy()
        f = self.fdtype
        self.motor_torque, self.motor_vel = torch.from_numpy(tau).to(f), torch.from_numpy(qd_new).to(f)
        self.torque_limit_now, self.limit_vel = torch.from_numpy(lim).to(f), torch.from_numpy(qd).to(f)
        self.energy_step = torch.from_numpy(np.asarray(energy)).to(f)
        return torch.from_numpy(bad)
