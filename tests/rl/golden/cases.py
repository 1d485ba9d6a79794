"""The golden env runs: a few robots, terrains and configs stepped with a fixed action sequence.

`record(case, robot_cache)` builds the case's env, steps it and returns what it saw, step by step:
both observation groups, the total and per-term rewards, dones, time-outs, terminations, commands,
base positions and terrain levels. `make_golden.py` saved main's figures (before the MDP became
declared terms) into golden.npz; tests/rl/test_golden.py replays each case against them.

The cases are small, but each switches on a different part of the MDP: observation noise, pushes,
model variants, reset noise (joints, yaw), short episodes (time-outs), falls under large actions
(terminations and the termination penalty), every reward term at a non-zero weight, height samples
on a heightfield and on a plane, the terrain curriculum, and the wheel-leg robot's 16 actions.
"""

from __future__ import annotations

import numpy as np
import torch

# every reward term that the limb configs leave at 0, switched on to put each into the golden figures
ALL_TERMS_ON = {"termination": -1.0, "torques": -1e-4, "dof_vel": -1e-4, "base_height": -1.0,
                "feet_stumble": -0.1, "stand_still": -0.1, "dof_pos_limits": -1.0, "dof_vel_limits": -0.1,
                "torque_limits": -0.1, "feet_contact_forces": -0.01}

CASES: dict[str, dict] = {
    # noise, pushes, 4 model variants, reset noise, time-outs and command resampling on a plane
    "bennett_flat_noise": dict(limb="bennett", steps=60, action_std=1.0, over={
        "env": {"num_envs": 4, "episode_length_s": 0.6},
        "init": {"joint_noise": 0.05, "yaw_range": 0.5},
        "termination": {"max_tilt_cos": 0.97},  # about 14 deg of tilt ends an episode: some do
        "randomization": {"push_interval_s": 0.2, "model_variants": 4},
        "commands": {"resampling_time": 0.3}}),
    # heightfield: height samples, the curriculum (robots start up to level 2), spawn offsets
    "bennett_course_types": dict(limb="bennett", steps=40, action_std=0.5, over={
        "env": {"num_envs": 3, "episode_length_s": 0.4},
        "terrain": {"kind": "course-types", "levels": 3, "columns": 3, "tile_size": 4.0, "border": 1.0,
                    "measure_heights": True, "max_init_level": 2, "seed": 3},
        "termination": {"min_base_height": 0.28, "base_contact": False},
        "randomization": {"model_variants": 2}}),
    # no noise, no randomization, yaw-rate commands, large actions (falls), every reward term weighted,
    # and the termination penalty after the positive-reward clip
    "planar_flat_clean_all_terms": dict(limb="planar", steps=50, action_std=3.0, over={
        "env": {"num_envs": 3, "episode_length_s": 0.8},
        "noise": {"enabled": False}, "randomization": {"enabled": False},
        "commands": {"heading_command": False, "resampling_time": 0.4},
        "rewards": {"scales": ALL_TERMS_ON}}),
    # the wheel-leg robot: 16 actions, wheel velocity control, height samples on a plane, noise level 0.5
    "wheel_flat_heights": dict(limb="bennett-wheel", steps=40, action_std=0.7, over={
        "env": {"num_envs": 3, "episode_length_s": 0.5},
        "terrain": {"measure_heights": True},
        "noise": {"level": 0.5},
        "randomization": {"push_interval_s": 0.3, "model_variants": 2}}),
}

FIELDS = ("policy", "critic", "reward", "terms", "dones", "time_outs", "terminated", "commands", "base_pos",
          "levels")


def _reward_terms(env) -> dict[str, torch.Tensor]:
    """The last step's scaled reward terms (name -> (N,)), as the env computed them."""
    return dict(env.reward_terms)


def make_env(case: str, robot_cache):
    from linkforge.rl.config import load_config, merge
    from linkforge.rl.env import LinkforgeEnv

    c = CASES[case]
    cfg = load_config(c["limb"], merge({"env": {"nthread": 1, "seed": 7}}, c["over"]))
    return LinkforgeEnv(cfg, cache_dir=robot_cache)


def record(case: str, robot_cache) -> dict[str, np.ndarray]:
    """The case's run: arrays keyed by FIELDS, step-major; `term_names` lists the terms' order."""
    c = CASES[case]
    env = make_env(case, robot_cache)
    try:
        g = torch.Generator().manual_seed(11)
        actions = torch.randn(c["steps"], env.num_envs, env.num_actions, generator=g) * c["action_std"]
        rows: dict[str, list] = {k: [] for k in FIELDS}
        obs = env.get_observations()
        rows["policy"].append(obs["policy"].numpy().copy())
        rows["critic"].append(obs["critic"].numpy().copy())
        names = None
        for a in actions:
            obs, rew, dones, extras = env.step(a)
            terms = _reward_terms(env)
            names = sorted(terms) if names is None else names
            assert sorted(terms) == names, (sorted(terms), names)
            rows["policy"].append(obs["policy"].numpy().copy())
            rows["critic"].append(obs["critic"].numpy().copy())
            rows["reward"].append(rew.numpy().copy())
            rows["terms"].append(np.stack([terms[k].numpy() for k in names]))
            rows["dones"].append(dones.numpy().copy())
            rows["time_outs"].append(extras["time_outs"].numpy().copy())
            rows["terminated"].append(env.terminated.numpy().copy())
            rows["commands"].append(env.commands.commands.numpy().copy())
            rows["base_pos"].append(env.base_pos.numpy().copy())
            rows["levels"].append(env.levels.numpy().copy())
        out = {k: np.stack(v) for k, v in rows.items()}
        out["term_names"] = np.array(names)
        return out
    finally:
        env.close()
