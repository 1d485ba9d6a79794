"""A training config's changes to the robot itself, beside the motor law (linkforge.rl.motor): the
masses of its bodies and a clamp on its joint speeds. With the config's defaults both are off and the
robot is robot.xml's.

masses.<part> (kg, 0: keep): every body built from that part (`base`; `hip`, `link1`..`link4` of each
leg) gets that mass, and its inertia is scaled by the same factor about the same centre of mass (the
body's shape kept, its density changed). A part the model lacks (links 3 and 4 of a cut chain) is
refused, since the value would otherwise be silently ignored.

control.velocity_limit (rad/s, 0: none): after every physics step each leg joint's speed is clamped to
+-limit, the way a physics engine's joint velocity limit acts (the speed is cut, whatever the torque),
so a policy step runs its physics steps one at a time (VelocityClamp).
"""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from linkforge.rl.backends.base import Backend
from linkforge.rl.config import ConfigError

PARTS = ("base", "hip", "link1", "link2", "link3", "link4")


def part_bodies(m: mujoco.MjModel, part: str) -> list[int]:
    """Body ids of a part: `base`, or `<leg>_<part>` of every leg."""
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, i) or "" for i in range(m.nbody)]
    if part == "base":
        return [i for i, n in enumerate(names) if n == "base"]
    return [i for i, n in enumerate(names) if n.split("_", 1)[-1] == part and "_" in n]


def apply_masses(m: mujoco.MjModel, masses: dict | None) -> None:
    """Set the configured part masses on a compiled model, in place (see the module docstring)."""
    for part, kg in (masses or {}).items():
        if not kg:
            continue
        if part not in PARTS:
            raise ConfigError(f"masses.{part} is unknown: the parts are {', '.join(PARTS)}")
        ids = part_bodies(m, part)
        if not ids:
            raise ConfigError(f"masses.{part} = {kg!r} is invalid: the robot model has no {part} body")
        for i in ids:
            scale = float(kg) / float(m.body_mass[i])
            m.body_mass[i] = float(kg)
            m.body_inertia[i] = m.body_inertia[i] * scale
    d = mujoco.MjData(m)
    mujoco.mj_setConst(m, d)  # the quantities MuJoCo derives from the masses at compile time


class VelocityClamp(Backend):
    """A backend whose listed dofs never move faster than `limit` (rad/s) after a physics step: it runs the
    inner backend one physics step at a time and clamps their speeds in place between steps."""

    def __init__(self, inner: Backend, dofs, limit: float):
        self.inner, self.limit = inner, float(limit)
        self.dofs = np.asarray(dofs, dtype=int)
        self.nworld, self.device = inner.nworld, inner.device
        self._bad = None

    def __getattr__(self, name):  # qpos, qvel, sensordata, bdev-like attributes are the inner backend's
        return getattr(self.__dict__["inner"], name)

    def arrays(self):
        return self.inner.arrays()

    def _clamp(self) -> None:
        qv = self.inner.arrays()[1]
        if isinstance(qv, np.ndarray):
            qv[:, self.dofs] = np.clip(qv[:, self.dofs], -self.limit, self.limit)
        else:
            idx = torch.as_tensor(self.dofs, device=qv.device)
            qv[:, idx] = qv[:, idx].clamp(-self.limit, self.limit)

    def step(self, ctrl, nstep: int = 1) -> None:
        force, qvel, bad = [], [], None
        for _ in range(int(nstep)):
            self.inner.step(ctrl, 1)
            self._clamp()
            f, v = self.inner.step_force, self.inner.step_qvel
            force.append(f[:, 0].copy() if isinstance(f, np.ndarray) else f[:, 0].clone())
            v = v[:, 0].copy() if isinstance(v, np.ndarray) else v[:, 0].clone()
            v[:, self.dofs] = v[:, self.dofs].clip(-self.limit, self.limit)  # the speed after the clamp
            qvel.append(v)
            u = self.inner.unstable()
            bad = u if bad is None else bad | u
        stack = np.stack if isinstance(force[0], np.ndarray) else torch.stack
        self.step_force, self.step_qvel = stack(force, 1), stack(qvel, 1)
        self._bad = bad

    def unstable(self) -> torch.Tensor:
        return self._bad.clone() if self._bad is not None else self.inner.unstable()

    def set_state(self, ids, qpos, qvel) -> None:
        self.inner.set_state(ids, qpos, qvel)
        if self._bad is not None:
            self._bad[torch.as_tensor(ids, device=self._bad.device).long()] = False

    def set_variant(self, ids, variant) -> None:
        self.inner.set_variant(ids, variant)

    def forward(self) -> None:
        self.inner.forward()

    def close(self) -> None:
        self.inner.close()


def with_velocity_clamp(backend: Backend, control: dict, act_dof, is_wheel) -> Backend:
    """The backend, wrapped in a VelocityClamp of the leg joints when control.velocity_limit > 0."""
    limit = float(control.get("velocity_limit", 0.0))
    if limit <= 0:
        return backend
    dofs = np.asarray(act_dof)[~np.asarray(is_wheel, dtype=bool)]
    return VelocityClamp(backend, dofs, limit)
