"""`LinkforgeEnv`: many robots stepped as one batch, as an rsl_rl 5.x `VecEnv`.

Each robot is one physics world (no robot-robot contact); a backend steps all worlds per physics
step. Per policy step (dt * decimation): the action sets joint targets q* = q0 + 0.25 a; every
physics step the torque tau = kp (q* - q) - kd qdot is clipped to the motor's torque-speed envelope
and applied (legged_gym's P control); |tau qdot| dt is summed per robot (`energy`). Observations
come back as a TensorDict with groups "policy" (noisy) and "critic" (clean).

Attributes the benchmarks read: `energy` (J, per robot since its last reset), `base_pos` (N, 3),
`motor_torque` and `motor_vel` (N, A, last physics step), `dt` (policy step, s), `physics_dt`,
`unstable_count`, `terrain`.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import torch
from tensordict import TensorDict

from linkforge.rl import rewards as R
from linkforge.rl.config import ConfigError, load_config
from linkforge.rl.scene import LEGS, apply_sim_options, load_scene, robot_xml_path, variants
from linkforge.rl.velocity import VelocityCommands
from linkforge.terrain import Terrain, training_terrain
from linkforge.terrain.grid import update_levels

try:  # rsl_rl is the `train` extra; the env itself only needs torch
    from rsl_rl.env import VecEnv as _VecEnvBase
except ImportError:  # pragma: no cover
    _VecEnvBase = object

log = logging.getLogger(__name__)


def quat_rotate_inverse(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate world vectors v into the frame of unit quaternions q (w, x, y, z)."""
    w = q[:, 0:1]
    u = q[:, 1:4]
    a = v * (2.0 * w * w - 1.0)
    b = torch.cross(u, v, dim=1) * w * 2.0
    c = u * torch.sum(u * v, dim=1, keepdim=True) * 2.0
    return a - b + c


def yaw_of(q: torch.Tensor) -> torch.Tensor:
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return torch.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def terrain_from_cfg(tc: dict) -> Terrain:
    """The training terrain the config's `terrain` section names (linkforge.terrain's registry):
    flat, rough or course-types; a benchmark terrain or an unknown name is a ConfigError."""
    from linkforge.terrain import TerrainError

    try:
        return training_terrain(tc)
    except TerrainError as exc:
        raise ConfigError(str(exc)) from exc


def motor_limits(m) -> tuple[np.ndarray, np.ndarray]:
    """(stall torque N m, no-load speed rad/s) per actuator of a compiled robot model: the motor
    envelope the MJCF exporter writes into each actuator's user data."""
    if m.nuser_actuator < 2:
        raise ConfigError("the robot model carries no motor data (actuator user = stall torque, no-load speed): "
                          "rebuild it with this linkforge (`linkforge build`)")
    stall, no_load = m.actuator_user[:, 0].copy(), m.actuator_user[:, 1].copy()
    if not (np.all(stall > 0) and np.all(no_load > 0)):
        raise ConfigError(f"the robot model's motor data is invalid: stall {stall.tolist()} N m, no-load "
                          f"{no_load.tolist()} rad/s must all be > 0")
    return stall, no_load


class LinkforgeEnv(_VecEnvBase):
    def __init__(self, cfg: dict | None = None, terrain: Terrain | None = None, robot_xml=None,
                 cache_dir=None, visual: bool = False):
        self.cfg = cfg = cfg if cfg is not None else load_config("bennett")
        e, s, c = cfg["env"], cfg["sim"], cfg["control"]
        self.num_envs = int(e["num_envs"])
        if self.num_envs < 1:
            raise ConfigError(f"envs = {self.num_envs!r} is invalid: must be >= 1")
        self.device = torch.device(e["device"] if e["backend"] == "warp" else "cpu")
        self.gen = torch.Generator(device=self.device)
        self.gen.manual_seed(int(e["seed"]))
        self.np_rng = np.random.default_rng(int(e["seed"]))
        self.terrain = terrain if terrain is not None else terrain_from_cfg(cfg["terrain"])
        if terrain is not None:
            cfg["terrain"]["kind"] = "custom"

        xml = robot_xml if robot_xml is not None else robot_xml_path(e["limb"], e["model"], cache_dir)
        self.robot_xml = str(xml)
        self.physics_dt = float(s["dt"]) / int(s["substeps"])
        self.nsub = int(s["decimation"]) * int(s["substeps"])
        self.decimation = int(s["decimation"])
        m, info, _ = load_scene(xml, self.terrain, visual=visual, dt=self.physics_dt,
                                friction=float(cfg["terrain"]["friction"]), torque_limits=None)
        # The motors are the model's: each actuator's stall torque and no-load speed as robot.xml
        # carries them (its user data), never a preset's; torque_scale multiplies the stall torque.
        stall, no_load = motor_limits(m)
        stall = stall * float(c["torque_scale"])
        m.actuator_ctrlrange[:] = np.stack([-stall, stall], axis=1)
        m.actuator_forcerange[:] = np.stack([-stall, stall], axis=1)
        apply_sim_options(m, s)  # the sim section's solver options ("" / 0: the model's)
        self.mj_model, self.info = m, info
        rz = cfg["randomization"]
        nvar = int(rz["model_variants"]) if rz["enabled"] else 1
        self.models = variants(m, nvar, rz["friction"], rz["added_mass"], info.base_body, int(e["seed"]))

        from linkforge.rl.backends import make_backend

        if e["backend"] == "mujoco" and int(e.get("torch_threads", 1)) > 0:
            # The env's torch ops are small; torch's OpenMP workers spinning beside the rollout
            # threads halved the physics rate here (6.8K vs 13.7K steps/s, 256 robots, 2 cores).
            torch.set_num_threads(int(e.get("torch_threads", 1)))

        self.backend = make_backend(e["backend"], self.models, self.num_envs, e["device"], int(e["nthread"]))
        self.bdev = self.backend.device
        self.fdtype = torch.float32
        dev = self.device
        N, A = self.num_envs, m.nu
        self.num_actions = A
        self.dt = self.physics_dt * self.nsub
        self.max_episode_length = int(math.ceil(float(e["episode_length_s"]) / self.dt))
        self.episode_length_buf = torch.zeros(N, dtype=torch.long, device=dev)

        bd = self.bdev
        self.q_idx = torch.as_tensor(info.act_qpos, device=bd)
        self.v_idx = torch.as_tensor(info.act_dof, device=bd)
        self.wheel = torch.as_tensor(info.is_wheel, device=bd)
        self.leg_mask = ~self.wheel
        self.home = torch.as_tensor(info.home_qpos, device=dev, dtype=torch.float64)
        self.default_dof_pos = self.home[self.q_idx.to(dev)].to(self.fdtype)
        self.kp, self.kd = float(c["stiffness"]), float(c["damping"])
        self.action_scale = float(c["action_scale"])
        self.stall = torch.as_tensor(stall, device=bd, dtype=torch.float64)  # (A,) N m, scaled
        self.no_load = torch.as_tensor(no_load, device=bd, dtype=torch.float64)  # (A,) rad/s
        self.dof_pos_limits = torch.as_tensor(np.clip(info.act_range, -10, 10), device=dev, dtype=self.fdtype)
        self.dof_vel_limits = torch.as_tensor(no_load, device=dev, dtype=self.fdtype)
        nfeet = len(LEGS)
        self.foot_adr = torch.as_tensor(info.foot_sensor, device=bd)
        self.col_adr = torch.as_tensor(info.collision_sensor, device=bd, dtype=torch.long)

        # buffers
        z = lambda *shape: torch.zeros(*shape, device=dev)  # noqa: E731
        self.actions = z(N, A)
        self.last_actions = z(N, A)
        self.last_dof_vel = z(N, A)
        self.motor_torque = z(N, A)
        self.motor_vel = z(N, A)
        self.energy = z(N)
        self.energy_step = z(N)
        self.feet_air_time = z(N, nfeet)
        self.last_contacts = torch.zeros(N, nfeet, dtype=torch.bool, device=dev)
        self.rew_buf = z(N)
        self.reset_buf = torch.zeros(N, dtype=torch.bool, device=dev)
        self.time_out_buf = torch.zeros(N, dtype=torch.bool, device=dev)
        self.unstable_count = 0
        self.fall_count = 0
        self.episode_sums: dict[str, torch.Tensor] = {}
        self.commands = VelocityCommands(N, cfg["commands"], dev, self.gen)
        # terrain assignment
        tc = cfg["terrain"]
        T = self.terrain
        self.terrain_spawn = torch.as_tensor(T.spawn, device=dev, dtype=self.fdtype)
        self.max_level = T.levels
        init = min(int(tc["max_init_level"]), T.levels - 1)
        self.levels = torch.randint(0, init + 1, (N,), device=dev, generator=self.gen)
        self.types = torch.div(torch.arange(N, device=dev) * T.types, N, rounding_mode="floor")
        self.curriculum = bool(tc["curriculum"]) and not T.flat and T.levels > 1
        self.env_origins = z(N, 3)
        self.spawn_xy = z(N, 2)
        if tc["measure_heights"] and not T.flat:
            px = torch.tensor(tc["measured_points_x"], device=dev)
            py = torch.tensor(tc["measured_points_y"], device=dev)
            gx, gy = torch.meshgrid(px, py, indexing="ij")
            self.height_points = torch.stack([gx.flatten(), gy.flatten()], dim=1)
        elif tc["measure_heights"]:
            self.height_points = z(len(tc["measured_points_x"]) * len(tc["measured_points_y"]), 2)
        else:
            self.height_points = None
        self.push_interval = int(math.ceil(float(rz["push_interval_s"]) / self.dt)) if rz["enabled"] else 0
        self.common_step = 0
        self._obs = None
        self.extras: dict = {}
        self._refresh()
        self.reset_idx(torch.arange(N, device=dev))
        self._refresh()
        self._compute_observations()

    # ------------------------------------------------------------------ state
    def _refresh(self):
        b = self.backend
        dev, f = self.device, self.fdtype
        qpos = b.qpos.to(dev)
        qvel = b.qvel.to(dev)
        self.base_pos = qpos[:, 0:3].to(f)
        self.base_quat = qpos[:, 3:7].to(f)
        self.base_quat = self.base_quat / self.base_quat.norm(dim=1, keepdim=True).clamp(min=1e-9)
        self.base_lin_vel = quat_rotate_inverse(self.base_quat, qvel[:, 0:3].to(f))
        self.base_ang_vel = qvel[:, 3:6].to(f)  # free joint angular velocity is in the body frame
        g = torch.tensor([[0.0, 0.0, -1.0]], device=dev).expand(self.num_envs, 3)
        self.projected_gravity = quat_rotate_inverse(self.base_quat, g)
        self.dof_pos = qpos[:, self.q_idx.to(dev)].to(f)
        self.dof_vel = qvel[:, self.v_idx.to(dev)].to(f)
        sd = b.sensordata.to(dev).to(f)
        fa = self.foot_adr.to(dev)
        self.foot_found = sd[:, fa] > 0
        self.foot_forces = torch.stack([sd[:, fa + 1], sd[:, fa + 2], sd[:, fa + 3]], dim=2)
        self.collisions = (sd[:, self.col_adr.to(dev)] > 0).sum(dim=1) if self.col_adr.numel() else \
            torch.zeros(self.num_envs, device=dev)
        self.base_contact = sd[:, self.info.base_sensor] > 0
        self.ground_under_base = self.terrain.height_at(self.base_pos[:, 0], self.base_pos[:, 1])

    # ------------------------------------------------------------------ rsl_rl API
    def get_observations(self) -> TensorDict:
        return self._obs

    def step(self, actions: torch.Tensor):
        clip = float(self.cfg["control"]["clip_actions"])
        self.actions = torch.clip(actions.to(self.device, self.fdtype), -clip, clip)
        b = self.backend
        bd, dt = self.bdev, self.physics_dt
        act = self.actions.to(bd, b.qpos.dtype)
        target = self.home[self.q_idx.to(self.device)].to(bd, b.qpos.dtype) + self.action_scale * act
        wheel_target = act * float(self.cfg["control"]["wheel_action_scale"])
        wkd = float(self.cfg["control"]["wheel_damping"])
        bad = torch.zeros(self.num_envs, dtype=torch.bool, device=bd)
        energy = torch.zeros(self.num_envs, dtype=b.qpos.dtype, device=bd)
        for _ in range(self.nsub):
            q = b.qpos[:, self.q_idx]
            qd = b.qvel[:, self.v_idx]
            tau = self.kp * (target - q) - self.kd * qd
            if bool(self.wheel.any()):
                tau = torch.where(self.wheel, wkd * (wheel_target - qd), tau)
            # torque-speed envelope: motoring (tau, qdot same sign) is limited to stall (1 - |w|/w0);
            # braking gets the full stall torque
            stall = self.stall.to(qd.dtype)
            env_lim = stall * torch.clip(1.0 - qd.abs() / self.no_load.to(qd.dtype), 0.0, 1.0)
            lim = torch.where(tau * qd > 0, env_lim, stall.expand_as(env_lim))
            tau = torch.clip(tau, -lim, lim)
            b.step(tau)
            qd_new = b.qvel[:, self.v_idx]
            energy += torch.sum(torch.abs(tau * qd_new), dim=1) * dt
            bad |= b.unstable()
        self.motor_torque = tau.to(self.device, self.fdtype)
        self.motor_vel = qd_new.to(self.device, self.fdtype)
        self.torque_limit_now = lim.to(self.device, self.fdtype)
        self.limit_vel = qd.to(self.device, self.fdtype)  # the joint speed the last envelope was taken at
        self.energy_step = energy.to(self.device, self.fdtype)
        self.energy += self.energy_step
        self.episode_length_buf += 1
        self.common_step += 1
        self._refresh()
        s = self.cfg["sim"]
        bad = bad.to(self.device)
        bad |= ~torch.isfinite(self.base_pos).all(1) | ~torch.isfinite(self.dof_vel).all(1)
        bad |= torch.nan_to_num(self.dof_vel, nan=1e9).abs().max(1).values > float(s["max_joint_vel"])
        bad |= torch.nan_to_num(self.base_lin_vel, nan=1e9).norm(dim=1) > float(s["max_base_vel"])
        self.commands.update_yaw_rate(yaw_of(self.base_quat))
        self._check_termination(bad)
        self._compute_reward(bad)
        env_ids = self.reset_buf.nonzero(as_tuple=False).flatten()
        self.extras = {"log": {}}
        self.unstable_now = int(bad.sum())
        self.unstable_count += self.unstable_now
        if env_ids.numel():
            self.reset_idx(env_ids)
        self._resample_commands()
        if self.push_interval and self.common_step % self.push_interval == 0:
            self._push()
        self._refresh() if env_ids.numel() else None
        self.last_actions = self.actions.clone()
        self.last_dof_vel = self.dof_vel.clone()
        self._compute_observations()
        self.extras["time_outs"] = self.time_out_buf.clone()
        self.extras["log"]["/unstable_resets"] = float(self.unstable_count)
        return self._obs, self.rew_buf.clone(), self.reset_buf.clone().long(), self.extras

    # ------------------------------------------------------------------ MDP pieces
    def _check_termination(self, bad):
        t = self.cfg["termination"]
        term = torch.zeros_like(self.reset_buf)
        if t["base_contact"]:
            term |= self.base_contact
        term |= self.projected_gravity[:, 2] > -float(t["max_tilt_cos"])
        term |= (self.base_pos[:, 2] - self.ground_under_base) < float(t["min_base_height"])
        self.terminated = term & ~bad
        self.time_out_buf = self.episode_length_buf >= self.max_episode_length
        self.reset_buf = term | self.time_out_buf | bad
        self.fall_count += int((self.terminated & ~self.time_out_buf).sum())

    def _compute_reward(self, bad):
        contact = self.foot_found & (self.foot_forces[:, :, 2].abs() > 1.0)
        contact_filt = contact | self.last_contacts
        self.last_contacts = contact
        first_contact = (self.feet_air_time > 0.0) & contact_filt
        self.feet_air_time += self.dt
        st = R.RewardState(
            base_lin_vel=self.base_lin_vel, base_ang_vel=self.base_ang_vel, projected_gravity=self.projected_gravity,
            base_height=self.base_pos[:, 2] - self.ground_under_base, commands=self.commands.commands,
            dof_pos=self.dof_pos, dof_vel=self.dof_vel, last_dof_vel=self.last_dof_vel, torques=self.motor_torque,
            actions=self.actions, last_actions=self.last_actions, default_dof_pos=self.default_dof_pos,
            foot_forces=self.foot_forces, feet_air_time=self.feet_air_time, first_contact=first_contact,
            collisions=self.collisions, terminated=self.terminated & ~self.time_out_buf,
            dof_pos_limits=self.dof_pos_limits, dof_vel_limits=self.dof_vel_limits,
            torque_limits=self.torque_limit_now, dt=self.dt)
        rew, parts = R.compute(st, self.cfg["rewards"])
        self.feet_air_time *= ~contact_filt
        rew = torch.where(bad, torch.zeros_like(rew), torch.nan_to_num(rew, nan=0.0, posinf=0.0, neginf=0.0))
        self.rew_buf = rew
        for k, v in parts.items():
            v = torch.nan_to_num(v, nan=0.0, posinf=0.0, neginf=0.0) * (~bad)
            self.episode_sums[k] = self.episode_sums.get(k, torch.zeros_like(v)) + v

    def _resample_commands(self):
        every = int(round(float(self.cfg["commands"]["resampling_time"]) / self.dt))
        if every <= 0:
            return
        ids = (self.episode_length_buf % every == 0).nonzero(as_tuple=False).flatten()
        self.commands.resample(ids)

    def _push(self):
        vmax = float(self.cfg["randomization"]["max_push_vel_xy"])
        qvel = self.backend.qvel.clone()
        qpos = self.backend.qpos.clone()
        dv = (torch.rand(self.num_envs, 2, generator=self.gen, device=self.device) * 2 - 1) * vmax
        qvel[:, 0:2] += dv.to(qvel.device, qvel.dtype)
        ids = torch.arange(self.num_envs, device=self.bdev)
        self.backend.set_state(ids, qpos, qvel)

    def _update_curriculum(self, ids):
        if not self.curriculum:
            return
        dist = torch.norm(self.base_pos[ids, :2] - self.spawn_xy[ids], dim=1)
        cmd_dist = torch.norm(self.commands.commands[ids, :2], dim=1) * self.max_episode_length * self.dt
        self.levels[ids] = update_levels(self.levels[ids], dist, cmd_dist, self.terrain.tile_size,
                                         self.max_level, self.gen)

    def reset_idx(self, ids: torch.Tensor):
        if ids.numel() == 0:
            return
        n = ids.numel()
        dev = self.device
        self._update_curriculum(ids)
        # episode logs (legged_gym: sums divided by the episode's max length in seconds)
        ep = self.extras.setdefault("episode", {}) if isinstance(self.extras, dict) else {}
        for k, v in self.episode_sums.items():
            ep[f"rew_{k}"] = torch.mean(v[ids]) / (self.max_episode_length * self.dt)
            v[ids] = 0.0
        if self.terrain.levels > 1:
            ep["terrain_level"] = torch.mean(self.levels.float())
        ep["energy_J"] = torch.mean(self.energy[ids])
        if "log" in self.extras:
            self.extras["log"].update({f"/{k}" if not k.startswith("/") else k: v for k, v in ep.items()})
            self.extras.pop("episode", None)
        origin = self.terrain_spawn[self.levels[ids], self.types[ids]]
        r = float(self.cfg["terrain"]["spawn_radius"]) if not self.terrain.flat else 0.0
        xy = origin[:, :2] + (torch.rand(n, 2, generator=self.gen, device=dev) * 2 - 1) * r
        ground = self.terrain.height_at(xy[:, 0], xy[:, 1]) if not self.terrain.flat else torch.zeros(n, device=dev)
        # highest ground under the robot's footprint, so it never spawns inside a step
        if not self.terrain.flat:
            for dx, dy in ((0.25, 0.2), (0.25, -0.2), (-0.25, 0.2), (-0.25, -0.2)):
                ground = torch.maximum(ground, self.terrain.height_at(xy[:, 0] + dx, xy[:, 1] + dy))
        qpos = self.home.unsqueeze(0).repeat(n, 1)
        qpos[:, 0:2] = xy.double()
        qpos[:, 2] += ground.double() + float(self.cfg["init"]["base_height_margin"])
        yr = float(self.cfg["init"]["yaw_range"])
        if yr > 0:
            yaw = (torch.rand(n, generator=self.gen, device=dev) * 2 - 1) * yr
            qpos[:, 3] = torch.cos(yaw / 2).double()
            qpos[:, 6] = torch.sin(yaw / 2).double()
        jn = float(self.cfg["init"]["joint_noise"])
        if jn > 0:
            qi = torch.as_tensor(self.info.act_qpos, device=dev)[torch.as_tensor(~self.info.is_wheel, device=dev)]
            qpos[:, qi] += ((torch.rand(n, qi.numel(), generator=self.gen, device=dev) * 2 - 1) * jn).double()
        qvel = torch.zeros(n, self.mj_model.nv, dtype=torch.float64, device=dev)
        self.backend.set_state(ids.to(self.bdev), qpos.to(self.bdev), qvel.to(self.bdev))
        if len(self.models) > 1:
            var = torch.randint(0, len(self.models), (n,), generator=self.gen, device=dev)
            self.backend.set_variant(ids.to(self.bdev), var)
        self.env_origins[ids] = origin
        self.spawn_xy[ids] = xy
        self.actions[ids] = 0.0
        self.last_actions[ids] = 0.0
        self.last_dof_vel[ids] = 0.0
        self.feet_air_time[ids] = 0.0
        self.last_contacts[ids] = False
        self.energy[ids] = 0.0
        self.episode_length_buf[ids] = 0
        self.commands.resample(ids)
        yaw = torch.zeros(n, device=dev) if yr <= 0 else yaw
        if self.cfg["commands"]["heading_command"]:
            err = torch.remainder(self.commands.heading[ids] - yaw + math.pi, 2 * math.pi) - math.pi
            self.commands.commands[ids, 2] = torch.clip(0.5 * err, -1.0, 1.0)

    def _heights(self):
        if self.height_points is None:
            return None
        N = self.num_envs
        yaw = yaw_of(self.base_quat)
        c, s = torch.cos(yaw).unsqueeze(1), torch.sin(yaw).unsqueeze(1)
        px, py = self.height_points[:, 0].unsqueeze(0), self.height_points[:, 1].unsqueeze(0)
        wx = self.base_pos[:, 0:1] + c * px - s * py
        wy = self.base_pos[:, 1:2] + s * px + c * py
        h = self.terrain.height_at(wx.reshape(-1), wy.reshape(-1)).reshape(N, -1)
        target = float(self.cfg["rewards"]["base_height_target"])
        return torch.clip(self.base_pos[:, 2:3] - target - h, -1.0, 1.0)

    def _compute_observations(self):
        sc = self.cfg["obs_scales"]
        cmd_scale = torch.tensor([sc["lin_vel"], sc["lin_vel"], sc["ang_vel"]], device=self.device)
        dpos = (self.dof_pos - self.default_dof_pos) * self.leg_mask.to(self.device)
        parts = [self.base_lin_vel * sc["lin_vel"], self.base_ang_vel * sc["ang_vel"], self.projected_gravity,
                 self.commands.commands * cmd_scale, dpos * sc["dof_pos"], self.dof_vel * sc["dof_vel"],
                 self.actions]
        h = self._heights()
        if h is not None:
            parts.append(h * sc["height"])
        clean = torch.cat(parts, dim=1)
        noisy = clean
        nz = self.cfg["noise"]
        if nz["enabled"]:
            lvl = float(nz["level"])
            A = self.num_actions
            vec = [torch.full((3,), nz["lin_vel"] * sc["lin_vel"]), torch.full((3,), nz["ang_vel"] * sc["ang_vel"]),
                   torch.full((3,), nz["gravity"]), torch.zeros(3), torch.full((A,), nz["dof_pos"] * sc["dof_pos"]),
                   torch.full((A,), nz["dof_vel"] * sc["dof_vel"]), torch.zeros(A)]
            if h is not None:
                vec.append(torch.full((h.shape[1],), nz["height"] * sc["height"]))
            scale = torch.cat(vec).to(self.device) * lvl
            noisy = clean + (torch.rand(clean.shape, generator=self.gen, device=self.device) * 2 - 1) * scale
        clip = float(sc["clip"])
        clean = torch.nan_to_num(torch.clip(clean, -clip, clip))
        noisy = torch.nan_to_num(torch.clip(noisy, -clip, clip))
        self._obs = TensorDict({"policy": noisy, "critic": clean}, batch_size=[self.num_envs], device=self.device)

    # ------------------------------------------------------------------ helpers
    def reset(self):
        self.reset_idx(torch.arange(self.num_envs, device=self.device))
        self._refresh()
        self._compute_observations()
        return self._obs

    def close(self):
        self.backend.close()

    @property
    def num_obs(self) -> int:
        return int(self._obs["policy"].shape[1])
