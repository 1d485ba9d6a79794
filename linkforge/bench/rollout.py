"""Run N robots of a trained policy on a terrain with a fixed command, through the RL env.

The env is the one the policy was trained in (its saved config), changed only where a benchmark
must differ from training: the given terrain, one spawn point with no random offset or yaw, a fixed
command, an episode longer than the trial, and no pushes or model randomization. The env's
observation noise (the sensor model the policy was trained with) stays on and is seeded, so the
robots start from the same pose but do not walk in lockstep (the paper's 30 robots differ too).
"""

from __future__ import annotations

import copy
import logging
import math
import time
from pathlib import Path

import numpy as np

from linkforge.bench.errors import BenchError, PolicyNotFoundError

log = logging.getLogger(__name__)


def bench_config(cfg: dict, robots: int, seed: int, duration: float, command, device: str = "cpu",
                 heading_gain: float | None = None) -> dict:
    """The policy's training config adapted to a benchmark trial (see the module docstring).
    heading_gain: the heading controller's gain (yaw rate per rad of heading error); None keeps the
    training config's."""
    c = copy.deepcopy(cfg)
    c["env"]["num_envs"] = int(robots)
    c["env"]["seed"] = int(seed)
    c["env"]["episode_length_s"] = float(duration) + 10.0  # never time out inside a trial
    c["env"]["nthread"] = 0  # all cores (a training run may have been limited to share a machine)
    # native MuJoCo on the CPU, MuJoCo Warp on a GPU, whatever the policy was trained on
    c["env"]["backend"] = "mujoco" if device == "cpu" else "warp"
    c["env"]["device"] = device
    c["terrain"]["spawn_radius"] = 0.0
    c["terrain"]["curriculum"] = False
    c["init"]["yaw_range"] = 0.0
    c["init"]["joint_noise"] = 0.0
    c["randomization"]["enabled"] = False
    c["commands"]["fixed"] = [float(command[0]), float(command[1]), float(command[2])]
    c["commands"]["heading_command"] = True
    c["commands"]["resampling_time"] = 1.0e9
    if heading_gain is not None:
        c["commands"]["heading_gain"] = float(heading_gain)
    return c


def load(path: Path, device: str = "cpu"):
    """(policy_fn, env_cfg) of a run directory, checkpoint or policy folder, via the RL package."""
    path = Path(path)
    if not path.exists():
        raise PolicyNotFoundError(f"policy = {str(path)!r} does not exist")
    from linkforge.rl.policy import load_policy

    return load_policy(path, device=device)


def model_mass(env) -> float:
    """Total mass of the robot in the compiled scene (every body but the world), kg."""
    return float(np.asarray(env.mj_model.body_mass)[1:].sum())


def rollout(policy_path: Path, terrain, command, robots: int, duration: float, seed: int = 0,
            limb: str | None = None, device: str = "cpu", stop=None, cache_dir=None, on_env=None,
            heading_gain: float | None = None) -> dict:
    """Step `robots` robots for `duration` seconds, or until every robot was terminated or marked
    done by `stop(pos)` (called after each step with the (N, 3) base positions).

    Returns pos (T + 1, N, 3), energy_steps (T, N) (J, from the env's per-physics-step sum of
    |tau qdot| dt over all motors), terminated (T, N), dt, mass, limb, wall_s, unstable.
    """
    import torch

    from linkforge.rl.env import LinkforgeEnv
    from linkforge.rl.policy import model_matches_policy
    from linkforge.rl.robot import policy_limb

    policy, cfg = load(policy_path, device)
    if limb is not None and policy_limb(cfg, f"policy {str(policy_path)!r}") != limb:
        raise BenchError(f"policy {str(policy_path)!r} was trained for limb {policy_limb(cfg)!r}, not {limb!r}")
    cfg = bench_config(cfg, robots, seed, duration, command, device, heading_gain)
    t0 = time.time()
    env = LinkforgeEnv(cfg, terrain=terrain, cache_dir=cache_dir)
    if on_env is not None:
        on_env(env)
    try:
        T = int(math.ceil(duration / env.dt))
        N = env.num_envs
        pos = np.zeros((T + 1, N, 3))
        energy = np.zeros((T, N))
        term = np.zeros((T, N), dtype=bool)
        obs = env.get_observations()
        pos[0] = env.base_pos.cpu().numpy()
        done = np.zeros(N, dtype=bool)
        steps = T
        for t in range(T):
            before = env.energy.detach().cpu().numpy().astype(float).copy()
            with torch.inference_mode():
                act = policy(obs)
            obs, _, dones, _ = env.step(act)
            d = dones.cpu().numpy().astype(bool)
            if hasattr(env, "energy_step"):  # this step's sum of |tau qdot| dt over motors and physics steps
                energy[t] = env.energy_step.detach().cpu().numpy().astype(float)
            else:  # the running sum since reset (zeroed for a robot reset inside the step)
                energy[t] = np.where(d, 0.0, env.energy.detach().cpu().numpy().astype(float) - before)
            term[t] = d
            pos[t + 1] = env.base_pos.cpu().numpy()
            done |= d
            if stop is not None:
                done |= stop(pos[t + 1])
            if done.all():
                steps = t + 1
                break
        mass = model_mass(env)
        out = {"pos": pos[: steps + 1], "energy_steps": energy[:steps], "terminated": term[:steps],
               "dt": float(env.dt), "mass": mass, "limb": cfg["env"]["limb"], "unstable": int(env.unstable_count),
               "wall_s": time.time() - t0, "model_matches_policy": model_matches_policy(env, cfg)}
    finally:
        env.close()
    return out


def run_course(policy_path: Path, *, limb: str, spec, direction: str, robots: int, seed: int, time_limit: float,
               command_speed: float = 1.0, device: str = "cpu", cache_dir=None, stall_time: float = 20.0,
               heading_gain: float | None = None) -> dict:
    """One (limb, direction) trial on the traverse course.

    The trial ends once every robot finished, fell, or stalled: a robot that gained less than 0.25 m
    along the course in the last `stall_time` seconds is stuck (it cannot finish in the time limit
    at any useful speed) and stops counting; it is a failure like a timeout.
    """
    from linkforge.bench.records import course_frame
    from linkforge.terrain import build

    terrain = build("course", spec=spec, direction=direction)
    command = (command_speed, 0.0, 0.0) if direction == "forward" else (0.0, command_speed, 0.0)
    state = {"step": 0, "best": np.zeros(robots), "since": np.zeros(robots, dtype=int)}

    def finished_or_stalled(p):
        s, _ = course_frame(p[:, :2], direction)
        state["step"] += 1
        gained = s > state["best"] + 0.25
        state["best"] = np.where(gained, s, state["best"])
        state["since"] = np.where(gained, state["step"], state["since"])
        stalled = (state["step"] - state["since"]) * dt_holder[0] > stall_time if stall_time > 0 else False
        return (s >= spec.length) | stalled

    dt_holder = [0.02]
    out = rollout(policy_path, terrain, command, robots, time_limit, seed=seed, limb=limb, device=device,
                  stop=finished_or_stalled, cache_dir=cache_dir, on_env=lambda env: dt_holder.__setitem__(0, env.dt),
                  heading_gain=heading_gain)
    out["start_xy"] = (0.0, 0.0)
    log.info("%s %s: %d steps in %.1f s", limb, direction, len(out["energy_steps"]), out["wall_s"])
    return out
