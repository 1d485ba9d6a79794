"""`LinkforgeEnv`: many robots stepped as one batch, as an rsl_rl 5.x `VecEnv`.

Each robot is one physics world (no robot-robot contact). Per policy step (dt * decimation): the
action sets joint targets q* = q0 + 0.25 a (wheels: target speeds), and the backend advances every
world by all the policy step's physics steps in one call: the motors are MuJoCo actuators of the
scene (linkforge.rl.motor), which apply tau = kp (q* - q) - kd qdot within the motor's torque-speed
envelope every physics step (legged_gym's P control) with no Python between the steps; |tau qdot| dt
is summed per robot (`energy`). Observations come back as a TensorDict with groups "policy" (noisy)
and "critic" (clean).

The MDP is declared in linkforge/rl/mdp/: reward, observation, termination, event and curriculum
terms, each a function with its config keys beside it; the managers built here from the config
call the terms that are on. This module steps the physics; after each step it reads the robots' state out
of it once (`env.state`, an immutable linkforge.rl.mdp.state.RobotState whose fields are also the env's
read-only attributes of the same names), and the terms read that.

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

from linkforge.rl.config import ConfigError, load_config, with_observations
from linkforge.rl.mdp.actions import applied_actions
from linkforge.rl.mdp.actuators import JointActuators
from linkforge.rl.mdp.curriculum import CurriculumManager
from linkforge.rl.mdp.events import EventManager, ResetState
from linkforge.rl.mdp.frames import yaw_of
from linkforge.rl.mdp.observations import ObservationManager
from linkforge.rl.mdp.rewards import FOOT_MOTION_TERMS, RewardManager, RewardState
from linkforge.rl.mdp.state import FIELDS as STATE_FIELDS
from linkforge.rl.mdp.state import StateReader
from linkforge.rl.mdp.terminations import TerminationManager
from linkforge.rl.motor import MotorLaw, motor_envelope, motor_limits
from linkforge.rl.robot import design_of_env
from linkforge.rl.robot_setup import apply_masses, with_velocity_clamp
from linkforge.rl.scene import LEGS, apply_sim_options, load_scene, robot_xml_path
from linkforge.rl.velocity import VelocityCommands
from linkforge.terrain import Terrain, training_terrain

try:  # rsl_rl is the `train` extra; the env itself only needs torch
    from rsl_rl.env import VecEnv as _VecEnvBase
except ImportError:  # pragma: no cover
    _VecEnvBase = object

log = logging.getLogger(__name__)


def terrain_from_cfg(tc: dict) -> Terrain:
    """The training terrain the config's `terrain` section names (linkforge.terrain's registry):
    flat, rough or course-types; a benchmark terrain or an unknown name is a ConfigError."""
    from linkforge.terrain import TerrainError

    try:
        return training_terrain(tc)
    except TerrainError as exc:
        raise ConfigError(str(exc)) from exc


__all__ = ["LinkforgeEnv", "motor_envelope", "motor_limits", "terrain_from_cfg"]


class LinkforgeEnv(_VecEnvBase):
    def __init__(self, cfg: dict | None = None, terrain: Terrain | None = None, robot_xml=None,
                 cache_dir=None, visual: bool = False):
        self.cfg = cfg = with_observations(cfg if cfg is not None else load_config("bennett"))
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

        # the robot is the run's design (env.design; a config from before it names a preset's env.limb)
        xml = robot_xml if robot_xml is not None else robot_xml_path(design_of_env(e), e["model"], cache_dir)
        self.robot_xml = str(xml)
        self.physics_dt = float(s["dt"]) / int(s["substeps"])
        self.nsub = int(s["decimation"]) * int(s["substeps"])
        self.decimation = int(s["decimation"])
        self.dt = self.physics_dt * self.nsub
        self.max_episode_length = int(math.ceil(float(e["episode_length_s"]) / self.dt))
        self.track_feet = any(float(cfg["rewards"]["scales"].get(t, 0.0)) != 0.0 for t in FOOT_MOTION_TERMS)
        # The motors are the model's: each actuator's stall torque and no-load speed as robot.xml
        # carries them (its user data), never a preset's; torque_scale multiplies the stall torque.
        m, info, _ = load_scene(xml, self.terrain, visual=visual, dt=self.physics_dt,
                                friction=float(cfg["terrain"]["friction"]), motor=MotorLaw.from_control(c),
                                foot_motion=self.track_feet)
        apply_masses(m, cfg.get("masses"))  # the config's body masses, if any (linkforge.rl.robot_setup)
        stall, no_load = motor_limits(m)
        stall = stall * float(c["torque_scale"])
        apply_sim_options(m, s)  # the sim section's solver options ("" / 0: the model's)
        self.mj_model, self.info = m, info
        self.models = [m]
        self.event_manager = EventManager(self)
        self.event_manager.on_startup(self)  # model variants (domain randomization)
        self._start_backend()
        self._robot_tensors(info, stall, no_load)
        self._buffers()
        self._terrain_layout()
        self.reward_manager = RewardManager(cfg)
        # the episode sums are rows of one (terms, N) tensor, made here (not inside a caller's inference mode)
        self._episode_sums = torch.zeros(len(self.reward_manager.names), self.num_envs, device=self.device)
        self.episode_sums = dict(zip(self.reward_manager.names, self._episode_sums, strict=True))  # row views
        self.termination_manager = TerminationManager(self)
        self.curriculum_manager = CurriculumManager(self)
        self.observation_manager = ObservationManager(self)
        self._refresh()
        self.reset_idx(torch.arange(self.num_envs, device=self.device))
        self._refresh()
        self._compute_observations()

    def _start_backend(self):
        from linkforge.rl.backends import make_backend

        e = self.cfg["env"]
        if e["backend"] == "mujoco" and int(e.get("torch_threads", 1)) > 0:
            # The env's torch ops are small; torch's OpenMP workers spinning beside the rollout
            # threads halved the physics rate here (6.8K vs 13.7K steps/s, 256 robots, 2 cores).
            torch.set_num_threads(int(e.get("torch_threads", 1)))
        self.backend = with_velocity_clamp(make_backend(e["backend"], self.models, self.num_envs, e["device"],
                                                        int(e["nthread"])), self.cfg["control"], self.info.act_dof,
                                           self.info.is_wheel)
        self.bdev = self.backend.device
        self.fdtype = torch.float32

    def _robot_tensors(self, info, stall, no_load):
        """Index maps, home pose, gains and limits of the robot, as tensors."""
        c = self.cfg["control"]
        dev, bd = self.device, self.bdev
        self.num_actions = self.mj_model.nu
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
        self.foot_adr = torch.as_tensor(info.foot_sensor, device=bd)
        self.foot_motion_adr = torch.as_tensor(info.foot_motion_sensor, device=bd, dtype=torch.long)
        self.foot_site_height = torch.as_tensor(info.foot_site_height, device=dev, dtype=self.fdtype)
        self.col_adr = torch.as_tensor(info.collision_sensor, device=bd, dtype=torch.long)
        self._bind_motor_arrays()

    def _bind_motor_arrays(self):
        """The actuator term over the backend's own array type (Backend.arrays())."""
        home = self.home.to(self.bdev)[self.q_idx.long()]
        self.actuators = JointActuators(self.backend, self.cfg["control"], self.v_idx, home, self.wheel, self.stall,
                                        self.no_load)

    def _buffers(self):
        N, A, nfeet, dev = self.num_envs, self.num_actions, len(LEGS), self.device
        z = lambda *shape: torch.zeros(*shape, device=dev)  # noqa: E731
        self.episode_length_buf = torch.zeros(N, dtype=torch.long, device=dev)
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
        self.reward_terms: dict[str, torch.Tensor] = {}  # the last step's weighted reward terms
        self.unstable_count = 0
        self.fall_count = 0
        self.commands = VelocityCommands(N, self.cfg["commands"], dev, self.gen)
        self.common_step = 0
        self._obs = None
        self.extras: dict = {}

    def _terrain_layout(self):
        """Robots spread evenly over the terrain's columns (tile types), at random initial levels up
        to max_init_level; the height sample points when the config measures heights."""
        N, dev, tc, T = self.num_envs, self.device, self.cfg["terrain"], self.terrain
        self.terrain_spawn = torch.as_tensor(T.spawn, device=dev, dtype=self.fdtype)
        self.max_level = T.levels
        init = min(int(tc["max_init_level"]), T.levels - 1)
        self.levels = torch.randint(0, init + 1, (N,), device=dev, generator=self.gen)
        self.types = torch.div(torch.arange(N, device=dev) * T.types, N, rounding_mode="floor")
        self.env_origins = torch.zeros(N, 3, device=dev)
        self.spawn_xy = torch.zeros(N, 2, device=dev)
        if tc["measure_heights"] and not T.flat:
            px = torch.tensor(tc["measured_points_x"], device=dev)
            py = torch.tensor(tc["measured_points_y"], device=dev)
            gx, gy = torch.meshgrid(px, py, indexing="ij")
            self.height_points = torch.stack([gx.flatten(), gy.flatten()], dim=1)
        elif tc["measure_heights"]:
            self.height_points = torch.zeros(len(tc["measured_points_x"]) * len(tc["measured_points_y"]), 2,
                                             device=dev)
        else:
            self.height_points = None

    @property
    def curriculum(self) -> bool:
        """Whether a curriculum term is on (the terrain levels, on a terrain that has levels)."""
        return bool(self.curriculum_manager.terms)

    # ------------------------------------------------------------------ state
    def _refresh(self):
        """Read the robots' state out of the physics (env.state, linkforge.rl.mdp.state)."""
        if not hasattr(self, "_state_reader"):
            self._state_reader = StateReader(self, self.track_feet)
        self.state = self._state_reader.read(self.backend)

    # ------------------------------------------------------------------ rsl_rl API
    def get_observations(self) -> TensorDict:
        return self._obs

    def step(self, actions: torch.Tensor):
        clip = float(self.cfg["control"]["clip_actions"])
        self.actions = torch.clip(actions.to(self.device, self.fdtype), -clip, clip)
        # this step's actions, or the last one's with control.action_latency
        bad = self._advance(self._motor_inputs(applied_actions(self)))
        self.energy += self.energy_step
        self.episode_length_buf += 1
        self.common_step += 1
        self._refresh()
        s = self.cfg["sim"]
        # NaN fails every `<=`: a non-finite speed counts as too fast
        st = self.state
        bad |= ~torch.isfinite(st.base_pos).all(1) | ~(st.dof_vel.abs().amax(1) <= float(s["max_joint_vel"]))
        bad |= ~(st.base_lin_vel.norm(dim=1) <= float(s["max_base_vel"]))
        self.commands.update_yaw_rate(yaw_of(st.base_quat))
        self._check_termination(bad)
        self._compute_reward(bad)
        env_ids = self.reset_buf.nonzero(as_tuple=False).flatten()
        self.extras = {"log": {}}
        self.unstable_now = int(bad.sum())
        self.unstable_count += self.unstable_now
        if env_ids.numel():
            self.reset_idx(env_ids)
        self._resample_commands()
        self.event_manager.on_step(self, self.common_step)  # pushes
        self._refresh() if env_ids.numel() else None
        self.last_actions = self.actions.clone()
        self.last_dof_vel = self.state.dof_vel.clone()
        self._compute_observations()
        self.extras["time_outs"] = self.time_out_buf.clone()
        self.extras["log"]["/unstable_resets"] = float(self.unstable_count)
        return self._obs, self.rew_buf.clone(), self.reset_buf.clone().long(), self.extras

    def _motor_inputs(self, actions: torch.Tensor):
        """The motors' inputs for the actions (linkforge.rl.mdp.actuators)."""
        return self.actuators.inputs(actions)

    def _advance(self, ctrl) -> torch.Tensor:
        """All physics steps of one policy step in one backend call; the motor read-outs of the last physics
        step and the step's energy; returns the robots whose physics went wrong."""
        r = self.actuators.advance(self.backend, ctrl, self.nsub, self.physics_dt, self.device, self.fdtype)
        self.energy_step, self.motor_torque, self.motor_vel = r.energy, r.torque, r.vel
        self.limit_vel, self.torque_limit_now = r.limit_vel, r.limit
        return r.unstable

    # ------------------------------------------------------------------ MDP (the terms: linkforge/rl/mdp/)
    def _check_termination(self, bad):
        fallen, self.time_out_buf = self.termination_manager.compute(self)
        self.terminated = fallen & ~bad
        self.reset_buf = fallen | self.time_out_buf | bad
        self.fall_count += int((self.terminated & ~self.time_out_buf).sum())

    def _reward_state(self, first_contact) -> RewardState:
        st = self.state
        return RewardState(
            base_lin_vel=st.base_lin_vel, base_ang_vel=st.base_ang_vel, projected_gravity=st.projected_gravity,
            base_height=st.base_pos[:, 2] - st.ground_under_base, commands=self.commands.commands,
            dof_pos=st.dof_pos, dof_vel=st.dof_vel, last_dof_vel=self.last_dof_vel, torques=self.motor_torque,
            actions=self.actions, last_actions=self.last_actions, default_dof_pos=self.default_dof_pos,
            foot_forces=st.foot_forces, feet_air_time=self.feet_air_time, first_contact=first_contact,
            foot_clearance=st.foot_clearance, foot_vel_xy=st.foot_vel_xy,
            collisions=st.collisions, terminated=self.terminated & ~self.time_out_buf,
            dof_pos_limits=self.dof_pos_limits, dof_vel_limits=self.dof_vel_limits,
            torque_limits=self.torque_limit_now, dt=self.dt)

    def _compute_reward(self, bad):
        contact = self.state.foot_found & (self.state.foot_forces[:, :, 2].abs() > 1.0)
        contact_filt = contact | self.last_contacts
        self.last_contacts = contact
        first_contact = (self.feet_air_time > 0.0) & contact_filt
        self.feet_air_time += self.dt
        rew, parts = self.reward_manager.compute(self._reward_state(first_contact))
        self.feet_air_time *= ~contact_filt
        rew = torch.where(bad, torch.zeros_like(rew), torch.nan_to_num(rew, nan=0.0, posinf=0.0, neginf=0.0))
        self.rew_buf = rew
        self.reward_terms = parts
        if parts:  # one update of all terms' episode sums
            step = torch.nan_to_num(torch.stack(list(parts.values())), nan=0.0, posinf=0.0, neginf=0.0)
            self._episode_sums += step * (~bad)

    def _resample_commands(self):
        every = int(round(float(self.cfg["commands"]["resampling_time"]) / self.dt))
        if every <= 0:
            return
        ids = (self.episode_length_buf % every == 0).nonzero(as_tuple=False).flatten()
        self.commands.resample(ids)

    def reset_idx(self, ids: torch.Tensor, judged: bool = True):
        """New episodes for robots `ids`. judged: their episodes ended in the env, so the curriculum
        moves their levels and the episode logs take them in (off for `respawn`)."""
        if ids.numel() == 0:
            return
        n = ids.numel()
        dev = self.device
        if judged:
            self.curriculum_manager.on_reset(self, ids)
            self._log_episodes(ids)
        self._episode_sums[:, ids] = 0.0
        state = ResetState(qpos=self.home.unsqueeze(0).repeat(n, 1),
                           qvel=torch.zeros(n, self.mj_model.nv, dtype=torch.float64, device=dev),
                           yaw=torch.zeros(n, device=dev))
        self.event_manager.on_reset(self, ids, state)  # spawn pose, yaw, joint noise, model variant
        self.backend.set_state(ids.to(self.bdev), state.qpos.to(self.bdev), state.qvel.to(self.bdev))
        self.actions[ids] = 0.0
        self.last_actions[ids] = 0.0
        self.last_dof_vel[ids] = 0.0
        self.feet_air_time[ids] = 0.0
        self.last_contacts[ids] = False
        self.energy[ids] = 0.0
        self.episode_length_buf[ids] = 0
        self.commands.resample(ids)
        self.commands.update_yaw_rate(state.yaw, ids)

    def _log_episodes(self, ids: torch.Tensor):
        """Episode logs of the robots being reset (legged_gym: sums divided by the episode's max length in s)."""
        ep = self.extras.setdefault("episode", {}) if isinstance(self.extras, dict) else {}
        for k, v in self.episode_sums.items():
            ep[f"rew_{k}"] = torch.mean(v[ids]) / (self.max_episode_length * self.dt)
        if self.terrain.levels > 1:
            ep["terrain_level"] = torch.mean(self.levels.float())
        ep["energy_J"] = torch.mean(self.energy[ids])
        if "log" in self.extras:
            self.extras["log"].update({f"/{k}" if not k.startswith("/") else k: v for k, v in ep.items()})
            self.extras.pop("episode", None)

    def _compute_observations(self):
        noisy, clean = self.observation_manager.compute(self)
        self._obs = TensorDict({"policy": noisy, "critic": clean}, batch_size=[self.num_envs], device=self.device)

    # ------------------------------------------------------------------ helpers
    def reset(self):
        self.reset_idx(torch.arange(self.num_envs, device=self.device))
        self._refresh()
        self._compute_observations()
        return self._obs

    def respawn(self):
        """Every robot starts a new episode on a tile of its current level, and the curriculum does not
        judge the episodes this cuts short (a resumed run's robots, after their levels were restored)."""
        self.reset_idx(torch.arange(self.num_envs, device=self.device), judged=False)
        self._refresh()
        self._compute_observations()
        return self._obs

    def close(self):
        self.backend.close()

    @property
    def num_obs(self) -> int:
        return int(self._obs["policy"].shape[1])


def _state_view(name: str) -> property:
    return property(lambda env: getattr(env.state, name), doc=f"env.state.{name} (read-only)")


for _name in STATE_FIELDS:  # the terms and the benchmarks read the state as the env's attributes
    setattr(LinkforgeEnv, _name, _state_view(_name))
