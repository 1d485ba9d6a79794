"""The swing-clearance reward's measurement: each foot's height above the ground under it, from
the scene's foot-site sensors and the terrain's height map. Standing at home on flat ground it is 0;
on a heightfield it follows the ground (the term itself: tests/rl/test_rewards.py)."""

import numpy as np
import torch

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv


def _env(robot_cache, n=2, **terrain):
    cfg = load_config("bennett", {"env": {"num_envs": n, "nthread": 1},
                                  "terrain": terrain or {"kind": "flat"},
                                  "rewards": {"scales": {"feet_clearance": -1.0}}})
    return LinkforgeEnv(cfg, cache_dir=robot_cache)


def test_standing_feet_are_on_the_ground(robot_cache):
    env = _env(robot_cache)
    try:
        env.reset()
        zero = torch.zeros(env.num_envs, env.num_actions)
        for _ in range(10):
            env.step(zero)
        c = env.foot_clearance
        assert c.shape == (env.num_envs, 4)
        assert float(c.abs().max()) < 0.01, c  # standing: every foot within 1 cm of the ground
        # the sensors move with the robot: lift the whole robot 5 cm and every foot reads 5 cm more
        b = env.backend
        qpos, qvel = b.qpos.clone(), b.qvel.clone() * 0
        qpos[:, 2] += 0.05
        b.set_state(torch.arange(env.num_envs), qpos, qvel)
        b.step(torch.zeros(env.num_envs, b.m.nu, dtype=torch.float64))
        env._refresh()
        np.testing.assert_allclose(env.foot_clearance.numpy(), c.numpy() + 0.05, atol=3e-3)
    finally:
        env.close()


def test_clearance_is_measured_from_the_ground_under_the_foot(robot_cache):
    # six robots on the three tile types (flat, smooth slope, rough slope) at level 0
    env = _env(robot_cache, n=6, kind="course-types", levels=2, columns=3, tile_size=4.0, border=1.0)
    try:
        env.reset()
        zero = torch.zeros(env.num_envs, env.num_actions)
        for _ in range(25):
            env.step(zero)
        # standing still on sloped / rough tiles: feet rest on the ground there, not at z = 0
        assert float(env.foot_clearance.abs().max()) < 0.01, env.foot_clearance
        # ... and that ground is not z = 0 under every foot (else this test would not tell)
        ground = env.terrain.height_at(env.base_pos[:, 0], env.base_pos[:, 1])
        assert float(ground.abs().max()) > 0.02, ground
    finally:
        env.close()


def test_the_sensors_are_only_there_when_a_term_reads_them(robot_cache):
    on = _env(robot_cache)
    off = LinkforgeEnv(load_config("bennett", {"env": {"num_envs": 2, "nthread": 1}, "terrain": {"kind": "flat"}}),
                       cache_dir=robot_cache)
    try:
        assert off.mj_model.nsensor == on.mj_model.nsensor - 8  # framepos + framelinvel per foot
        assert len(off.info.foot_motion_sensor) == 0 and len(on.info.foot_motion_sensor) == 4
        off.reset()
        off.step(torch.zeros(2, off.num_actions))
        assert off.foot_clearance is None
    finally:
        on.close()
        off.close()
