"""The shipped flat-terrain policies load with load_policy, were trained on the robot that today's
build writes (its fingerprint: the bytes of robot.xml differ between CPUs), and walk it: at a 0.8 m/s
command, at least 0.6 m/s (the time-to-walk bar) with no falls."""

import json

import pytest
import torch

from linkforge.export.fingerprint import fingerprint_differences, model_fingerprint
from linkforge.rl.evaluate import evaluate
from linkforge.rl.policy import load_policy, make_eval_env
from tests.conftest import ROOT

POLICIES = ROOT / "examples" / "policies"


@pytest.mark.parametrize("limb", ["bennett", "planar", "spherical"])
def test_shipped_policy_plays(limb, robot_cache):
    folder = POLICIES / limb
    assert (folder / "policy.pt").exists() and (folder / "config.json").exists()
    policy, cfg = load_policy(folder)
    assert cfg["env"]["limb"] == limb and cfg["terrain"]["kind"] == "flat"
    meta = json.loads((folder / "policy.json").read_text())
    env = make_eval_env(cfg, num_envs=4, command=(0.8, 0.0, 0.0), cache_dir=robot_cache)
    try:
        assert env.num_obs == meta["obs_dim"] and env.num_actions == meta["num_actions"]
        obs = env.get_observations()
        for _ in range(50):
            obs, rew, dones, _ = env.step(policy(obs))
        assert torch.isfinite(obs["policy"]).all() and torch.isfinite(env.base_pos).all()
        assert env.unstable_count == 0
        # a change to the builder that changes the robot must come with retrained policies
        assert fingerprint_differences(cfg["env"]["robot_fingerprint"], model_fingerprint(env.robot_xml)) == []
        assert (folder / "robot.sha256").read_text().strip() == cfg["env"]["robot_sha256"]
        env.reset()
        r = evaluate(policy, env, seconds=5.0, warmup_s=2.0)
        assert r["mean_forward_speed"] >= 0.6 and r["falls"] == 0, r
    finally:
        env.close()


def test_shipped_wheel_leg_policy_rolls(robot_cache):
    """examples/policies/bennett-wheel (16 actions, height samples): trained on today's wheel-leg
    robot, and it drives forward on flat ground at a 0.6 m/s command (the wheel benchmark's)."""
    folder = POLICIES / "bennett-wheel"
    policy, cfg = load_policy(folder)
    assert cfg["env"]["limb"] == "bennett-wheel" and cfg["terrain"]["measure_heights"]
    env = make_eval_env(cfg, num_envs=4, command=(0.6, 0.0, 0.0), terrain="flat", cache_dir=robot_cache)
    try:
        assert env.num_actions == 16
        assert fingerprint_differences(cfg["env"]["robot_fingerprint"], model_fingerprint(env.robot_xml)) == []
        assert (folder / "robot.sha256").read_text().strip() == cfg["env"]["robot_sha256"]
        r = evaluate(policy, env, seconds=4.0, warmup_s=1.0)
        assert r["mean_forward_speed"] >= 0.3 and r["falls"] == 0, r
    finally:
        env.close()
