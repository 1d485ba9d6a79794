"""model_matches_policy: today's build against the robot a policy records, by fingerprint (a build on
another CPU is the same robot), by the file's sha256 for a policy that records only that, warned when not."""

import copy
import hashlib
import json
import logging
from pathlib import Path

import pytest

from linkforge.rl.policy import make_eval_env, model_matches_policy
from tests.conftest import ROOT


@pytest.fixture(scope="module")
def env_and_cfg(robot_cache):
    cfg = json.loads((ROOT / "examples/policies/planar/config.json").read_text())
    env = make_eval_env(cfg, num_envs=1, command=(0.0, 0.0, 0.0), cache_dir=robot_cache)
    yield env, cfg
    env.close()


def test_by_fingerprint(env_and_cfg, caplog):
    env, cfg = env_and_cfg
    assert model_matches_policy(env, cfg) is True
    heavier = copy.deepcopy(cfg)
    fp = heavier["env"]["robot_fingerprint"]
    fp["body_mass"] = [m * 1.01 for m in fp["body_mass"]]
    with caplog.at_level(logging.WARNING):
        assert model_matches_policy(env, heavier) is False
    assert "differs from the one this policy was trained on: body_mass" in caplog.text


def test_by_sha256_when_no_fingerprint_is_recorded(env_and_cfg, caplog):
    env, cfg = env_and_cfg
    legacy = copy.deepcopy(cfg)
    del legacy["env"]["robot_fingerprint"]
    legacy["env"]["robot_sha256"] = hashlib.sha256(Path(env.robot_xml).read_bytes()).hexdigest()
    assert model_matches_policy(env, legacy) is True
    legacy["env"]["robot_sha256"] = "0" * 64
    with caplog.at_level(logging.WARNING):
        assert model_matches_policy(env, legacy) is False
    assert "(sha256 000000000000...)" in caplog.text
    legacy["env"]["robot_sha256"] = ""
    assert model_matches_policy(env, legacy) is None
