"""The left-right mirror the symmetry augmentation trains with (linkforge.rl.symmetry) is the robot's own:
a robot driven by the mirrored actions, with the mirrored command, observes the mirror of what the first
robot observes, step after step, in MuJoCo."""

import pytest
import torch

from linkforge.rl.config import ConfigError, load_config
from linkforge.rl.env import LinkforgeEnv
from linkforge.rl.symmetry import AUGMENT, augment, mirror_of


def _twin_env(limb, robot_cache, terrain="flat"):
    over = {"env": {"num_envs": 2}, "noise": {"enabled": False}, "randomization": {"enabled": False},
            "commands": {"heading_command": False}, "terrain": {"kind": terrain}}
    if terrain != "flat":
        over["terrain"].update({"measure_heights": True})
    return LinkforgeEnv(load_config(limb, over), cache_dir=robot_cache)


@pytest.mark.parametrize("limb", ["bennett", "planar", "spherical", "bennett-wheel"])
def test_the_mirrored_robot_observes_the_mirror_image(limb, robot_cache):
    env = _twin_env(limb, robot_cache)
    mirror = mirror_of(env)
    assert sorted(mirror.action_index.tolist()) == list(range(env.num_actions))
    assert not torch.equal(mirror.action_index, torch.arange(env.num_actions))  # left and right swap
    gen = torch.Generator().manual_seed(0)
    env.commands.commands[:] = torch.tensor([[0.5, 0.3, 0.4], [0.5, -0.3, -0.4]])
    obs = env.get_observations()["critic"]  # both robots start at home, at rest
    worst = 0.0
    for _ in range(25):  # half a second of random motor targets
        a = 0.5 * torch.randn(1, env.num_actions, generator=gen)
        out, _, dones, _ = env.step(torch.cat([a, mirror.actions(a)]))
        env.commands.commands[:] = torch.tensor([[0.5, 0.3, 0.4], [0.5, -0.3, -0.4]])
        assert not dones.any()
        o = out["critic"]
        worst = max(worst, float((o[1] - mirror.observations(o[0])).abs().max()))
        moved = float((o[0] - obs[0]).abs().max())
    env.close()
    assert moved > 0.5  # the robots did move
    assert worst < 2e-3, worst


def test_the_height_scan_mirrors_on_rough_ground(robot_cache):
    env = _twin_env("bennett", robot_cache, terrain="rough")
    mirror = mirror_of(env)
    s = env.observation_manager.slices["height_scan"]
    idx = mirror.obs_index[s] - s.start
    pts = env.height_points
    torch.testing.assert_close(pts[idx], pts * torch.tensor([1.0, -1.0]))
    env.close()


def test_augment_appends_the_mirror_to_a_batch(robot_cache):
    env = _twin_env("bennett", robot_cache)
    obs = env.get_observations()
    a = torch.randn(2, env.num_actions)
    o2, a2 = augment(env, obs, a)
    assert o2.batch_size[0] == 4 and a2.shape == (4, env.num_actions)
    torch.testing.assert_close(a2[2:], mirror_of(env).actions(a))
    torch.testing.assert_close(mirror_of(env).actions(a2[2:]), a)  # the mirror of the mirror is the batch
    env.close()


def test_an_observation_without_a_mirror_is_refused(robot_cache):
    from linkforge.rl.symmetry import build_mirror

    env = _twin_env("bennett", robot_cache)
    env.observation_manager.slices["phase"] = slice(48, 50)
    with pytest.raises(ConfigError, match="'phase' has no mirror"):
        build_mirror(env)
    env.close()


def test_symmetry_trains_through_rsl_rl(robot_cache, tmp_path):
    from linkforge.rl.runner import train

    over = {"train": {"algorithm": {"symmetry_cfg": {"use_data_augmentation": True,
                                                     "data_augmentation_func": AUGMENT}},
                      "num_steps_per_env": 4}}
    stats = train(limb="bennett", envs=8, iterations=2, out=tmp_path / "run", overrides=over, cache_dir=robot_cache)
    assert stats["iteration"] == 2 and "loss_symmetry" in stats


def test_symmetry_is_off_unless_switched_on():
    from linkforge.rl.runner import rsl_train_cfg

    assert rsl_train_cfg(load_config("bennett"))["algorithm"]["symmetry_cfg"] is None
    on = load_config("bennett", {"train": {"algorithm": {"symmetry_cfg": {"use_mirror_loss": True}}}})
    assert rsl_train_cfg(on)["algorithm"]["symmetry_cfg"]["data_augmentation_func"] == AUGMENT
