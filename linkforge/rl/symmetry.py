"""The quadruped's left-right mirror, for rsl_rl's symmetry augmentation (Mittal et al., ICRA 2024).

Every PPO mini-batch gets its mirror image appended: each observation and action as the robot
reflected through its sagittal plane (the base's x-z plane) would see and do it, with the same
advantage and return. A gait learned turning left is then also learned turning right.

The mirror is read from the compiled robot, never assumed: at the home pose each motor's joint
(its anchor, its axis and its child body's centre of mass, in the base frame) is reflected through
y = 0 and matched to the motor whose joint lies there. A joint's angle maps to +angle on the mirror
joint when the mirror joint's axis is the reflected axis negated (an axis is a pseudo-vector: a
reflection turns the sense of rotation), to -angle when it is the reflected axis itself. A robot
that is not its own mirror (within 1e-6 m, masses within 1e-9 kg) is refused with a ConfigError, as
is an observation term this module has no mirror for.

Turned on in a config by `[train.algorithm.symmetry_cfg]` (rsl_rl's keys): `use_data_augmentation =
true` and `data_augmentation_func = "linkforge.rl.symmetry:augment"`.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
import torch

from linkforge.rl.config import ConfigError

AUGMENT = "linkforge.rl.symmetry:augment"
TOL_M, TOL_KG = 1e-6, 1e-9
_REFLECT = np.diag([1.0, -1.0, 1.0])
# per-column signs of the base-frame vector terms under y -> -y: velocities are vectors, the angular
# velocity a pseudo-vector; the command is (vx, vy, yaw rate)
VECTOR_SIGNS = {
    "base_lin_vel": (1.0, -1.0, 1.0),
    "base_ang_vel": (-1.0, 1.0, -1.0),
    "projected_gravity": (1.0, -1.0, 1.0),
    "velocity_commands": (1.0, -1.0, -1.0),
}
MOTOR_TERMS = ("joint_pos", "joint_vel", "actions")


@dataclass(frozen=True)
class Mirror:
    """Index and sign maps: mirrored[..., i] = sign[i] * x[..., index[i]]."""

    action_index: torch.Tensor  # (A,) long
    action_sign: torch.Tensor  # (A,)
    obs_index: torch.Tensor  # (D,) long
    obs_sign: torch.Tensor  # (D,)

    def actions(self, a: torch.Tensor) -> torch.Tensor:
        return a[..., self.action_index] * self.action_sign.to(a.dtype)

    def observations(self, o: torch.Tensor) -> torch.Tensor:
        return o[..., self.obs_index] * self.obs_sign.to(o.dtype)


def motor_mirror(model, home_qpos) -> tuple[np.ndarray, np.ndarray]:
    """(index, sign) over the model's actuators: actuator i's mirror is index[i], angle x sign[i]."""
    import mujoco

    d = mujoco.MjData(model)
    d.qpos[:] = home_qpos
    mujoco.mj_kinematics(model, d)
    base = int(model.jnt_bodyid[0])
    rot, origin = d.xmat[base].reshape(3, 3), d.xpos[base]
    joints = model.actuator_trnid[:, 0]
    where, axis = [], []
    for j in joints:
        body = int(model.jnt_bodyid[j])
        where.append(np.concatenate([rot.T @ (d.xanchor[j] - origin), rot.T @ (d.xipos[body] - origin)]))
        axis.append(rot.T @ d.xaxis[j])
    where, axis = np.array(where), np.array(axis)
    flip = np.kron(np.eye(2), _REFLECT)
    index, sign = np.zeros(len(joints), dtype=np.int64), np.zeros(len(joints))
    for i, j in enumerate(joints):
        dist = np.linalg.norm(where - flip @ where[i], axis=1)
        k = int(np.argmin(dist))
        cos = float(axis[k] @ (_REFLECT @ axis[i]))
        mass_i, mass_k = model.body_mass[model.jnt_bodyid[j]], model.body_mass[model.jnt_bodyid[joints[k]]]
        if dist[k] > TOL_M or abs(abs(cos) - 1.0) > TOL_M or abs(mass_i - mass_k) > TOL_KG:
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, int(j))
            raise ConfigError(f"symmetry is on but the robot is not its own left-right mirror (motor joint {name!r} "
                              "has no mirror joint): turn train.algorithm.symmetry_cfg off for this design")
        index[i], sign[i] = k, -cos
    if sorted(index) != list(range(len(joints))):
        raise ConfigError("symmetry is on but the robot's motors do not pair up under its left-right mirror: "
                          "turn train.algorithm.symmetry_cfg off for this design")
    return index, np.round(sign)


def height_mirror(points: torch.Tensor) -> np.ndarray:
    """Index of each height sample's mirror point (x, -y) in the env's sample grid."""
    p = points.detach().cpu().numpy()
    index = np.zeros(len(p), dtype=np.int64)
    for i, (x, y) in enumerate(p):
        dist = np.hypot(p[:, 0] - x, p[:, 1] + y)
        k = int(np.argmin(dist))
        if dist[k] > 1e-6:
            raise ConfigError("symmetry is on but terrain.measured_points_y is not symmetric about 0: "
                              "the height scan has no mirror")
        index[i] = k
    return index


def build_mirror(env) -> Mirror:
    m_index, m_sign = motor_mirror(env.mj_model, env.info.home_qpos)
    slices = env.observation_manager.slices
    width = max(s.stop for s in slices.values())
    index, sign = np.arange(width), np.ones(width)
    for name, s in slices.items():
        if name in VECTOR_SIGNS:
            sign[s] = VECTOR_SIGNS[name]
        elif name in MOTOR_TERMS:
            index[s] = s.start + m_index
            sign[s] = m_sign
        elif name == "height_scan":
            index[s] = s.start + height_mirror(env.height_points)
        else:
            raise ConfigError(f"symmetry is on but observation term {name!r} has no mirror in linkforge.rl.symmetry: "
                              "add it there, or turn train.algorithm.symmetry_cfg off")
    t = lambda a, dt: torch.as_tensor(a, dtype=dt, device=env.device)  # noqa: E731
    return Mirror(t(m_index, torch.long), t(m_sign, torch.float32), t(index, torch.long), t(sign, torch.float32))


_MIRRORS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def mirror_of(env) -> Mirror:
    """The env's mirror, built once per env."""
    if env not in _MIRRORS:
        _MIRRORS[env] = build_mirror(env)
    return _MIRRORS[env]


def augment(env, obs=None, actions=None):
    """rsl_rl's data_augmentation_func: the batch followed by its mirror image (obs a TensorDict of groups)."""
    mirror = mirror_of(env)
    if obs is not None:
        mirrored = obs.clone()
        for key in obs.keys():
            mirrored[key] = mirror.observations(obs[key])
        obs = torch.cat([obs, mirrored], dim=0)
    if actions is not None:
        actions = torch.cat([actions, mirror.actions(actions)], dim=0)
    return obs, actions
