"""The env on the registry's training curricula: robots spread over the columns start at level 0 on
their tile's platform, observe the height samples, and move up a level after walking half a tile
and down after walking less than half the commanded distance (legged_gym's curriculum)."""

import pytest
import torch

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv


@pytest.mark.parametrize("kind,types", [("course-types", ("flat", "smooth_slope", "rough_slope")),
                                        ("rough", ("smooth_slope", "stairs_up", "stairs_down"))])
def test_env_on_a_held_out_curriculum(kind, types, robot_cache):
    cfg = load_config("bennett", {"env": {"num_envs": 6, "nthread": 1},
                                  "terrain": {"kind": kind, "levels": 3, "columns": 3, "measure_heights": True}})
    env = LinkforgeEnv(cfg, cache_dir=robot_cache)
    try:
        t = env.terrain
        assert (t.name, t.tile_types, t.levels) == (kind, types, 3) and env.curriculum
        assert env.types.tolist() == [0, 0, 1, 1, 2, 2] and env.levels.tolist() == [0] * 6
        # on their own tile (level 0 = the first 8 m along x, column = 8 m along y), near its centre
        xy = env.base_pos[:, :2]
        assert torch.all(torch.floor(xy[:, 0] / 8.0) == 0)
        assert torch.equal(torch.floor(xy[:, 1] / 8.0).long(), env.types)
        assert torch.all((xy - env.env_origins[:, :2]).abs() <= cfg["terrain"]["spawn_radius"] + 1e-6)
        for _ in range(3):
            obs, *_ = env.step(torch.zeros(6, 12))
        n_h = len(cfg["terrain"]["measured_points_x"]) * len(cfg["terrain"]["measured_points_y"])
        assert env.num_obs == 48 + n_h and torch.isfinite(obs["policy"]).all()
        # the curriculum at reset: robot 0 walked 5 m (> half a tile), robot 1 stood at a 1 m/s command
        env.commands.commands[:2, :2] = torch.tensor([[1.0, 0.0], [1.0, 0.0]])
        env.spawn_xy[0] = env.base_pos[0, :2] - torch.tensor([5.0, 0.0])
        env.spawn_xy[1] = env.base_pos[1, :2]
        env.levels[1] = 2
        env.curriculum_manager.on_reset(env, torch.tensor([0, 1]))
        assert env.levels[:2].tolist() == [1, 1]
    finally:
        env.close()


def test_a_policy_plays_on_another_training_terrain():
    """proportions weight the run's own terrain's tile types: playing a rough-terrain run on
    course-types (or back) takes the other terrain's own mix."""
    from linkforge.rl.env import terrain_from_cfg
    from linkforge.rl.policy import eval_config

    rough = load_config("bennett", {"terrain": {"kind": "rough", "proportions": [0.1, 0.1, 0.35, 0.25, 0.2]}})
    t = terrain_from_cfg(eval_config(rough, terrain="course-types")["terrain"])
    assert t.name == "course-types" and set(t.tile_types) == {"flat", "smooth_slope", "rough_slope"}
    same = eval_config(rough, terrain="rough")["terrain"]
    assert same["proportions"] == [0.1, 0.1, 0.35, 0.25, 0.2]  # the run's own terrain keeps its mix


def test_a_resumed_run_respawns_its_robots_at_their_restored_levels(tmp_path, robot_cache):
    """A checkpoint holds the curriculum levels; loading it puts every robot on a tile of its level
    (the env was built with all of them at level 0), and the first iteration after it spreads the
    episodes' ends again, as a new run's first iteration does."""
    from linkforge.rl.runner import Trainer

    cfg = load_config("bennett", {"env": {"num_envs": 4, "nthread": 1},
                                  "terrain": {"kind": "course-types", "levels": 3, "columns": 3,
                                              "measure_heights": True},
                                  "train": {"num_steps_per_env": 2,
                                            "algorithm": {"num_mini_batches": 1, "num_learning_epochs": 1}}})
    env = LinkforgeEnv(cfg, cache_dir=robot_cache)
    try:
        trainer = Trainer(env, cfg, tmp_path / "run")
        env.levels[:] = torch.tensor([2, 1, 2, 1])
        path = trainer.save()
    finally:
        env.close()
    env = LinkforgeEnv(cfg, cache_dir=robot_cache)
    try:
        assert env.levels.tolist() == [0] * 4 and torch.all(torch.floor(env.base_pos[:, 0] / 8.0) == 0)
        trainer = Trainer(env, cfg, tmp_path / "run")
        trainer.load(path)
        # level = the tile's row along x, column = its row along y, near the tile's centre
        assert env.levels.tolist() == [2, 1, 2, 1]
        xy = env.base_pos[:, :2]
        assert torch.equal(torch.floor(xy[:, 0] / 8.0).long(), env.levels)
        assert torch.equal(torch.floor(xy[:, 1] / 8.0).long(), env.types)
        assert torch.all((xy - env.env_origins[:, :2]).abs() <= cfg["terrain"]["spawn_radius"] + 1e-6)
        trainer.learn(1)
        assert len(set(env.episode_length_buf.tolist())) > 1  # not all four episodes end together
    finally:
        env.close()
