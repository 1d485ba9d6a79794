"""A 2-iteration PPO run on the CPU writes a checkpoint and tensorboard logs; --resume continues from it;
the checkpoint loads as a policy and exports to TorchScript and ONNX that agree with it."""

import json

import pytest
import torch
from click.testing import CliRunner

from linkforge.cli import cli
from linkforge.rl.config import load_config
from linkforge.rl.policy import load_policy, make_eval_env


@pytest.mark.slow
def test_train_checkpoint_resume_export(tmp_path, monkeypatch, robot_cache):
    monkeypatch.setenv("LINKFORGE_CACHE", str(robot_cache.parent / "cli_cache"))
    run = tmp_path / "run"
    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text("[train]\nnum_steps_per_env = 4\nsave_interval = 1\n"
                        "[train.algorithm]\nnum_mini_batches = 1\nnum_learning_epochs = 1\n")
    args = ["train", "--limb", "bennett", "--envs", "4", "--iterations", "2", "--threads", "1", "--quiet",
            "--config", str(cfg_file), "--out", str(run)]
    res = CliRunner().invoke(cli, args)
    assert res.exit_code == 0, res.output + res.stderr
    assert (run / "checkpoints" / "model_2.pt").exists() and (run / "checkpoints" / "model_1.pt").exists()
    assert list((run / "tb").glob("events.out.tfevents.*"))
    assert not list((run / "checkpoints").glob("*.tmp*"))  # atomic: no half-written files left
    ck = torch.load(run / "checkpoints" / "model_2.pt", weights_only=False)
    assert ck["iter"] == 2 and ck["total_steps"] == 2 * 4 * 4
    cfg = json.loads((run / "config.json").read_text())
    assert cfg["env"]["num_envs"] == 4 and cfg["train"]["num_steps_per_env"] == 4

    # starting again into the same directory without --resume is refused
    res = CliRunner().invoke(cli, args)
    assert res.exit_code == 2 and "resume" in res.stderr

    res = CliRunner().invoke(cli, ["train", "--out", str(run), "--resume", "--iterations", "3", "--quiet",
                                   "--threads", "1"])
    assert res.exit_code == 0, res.output + res.stderr
    ck3 = torch.load(run / "checkpoints" / "model_3.pt", weights_only=False)
    assert ck3["iter"] == 3 and ck3["total_steps"] == 3 * 4 * 4
    # the resumed run started from the checkpoint's optimizer state, not from scratch
    # one epoch x one minibatch: one Adam step per iteration (from scratch it would be 1)
    assert ck3["optimizer_state_dict"]["state"][0]["step"] == ck["optimizer_state_dict"]["state"][0]["step"] + 1

    # load_policy on the run, and the exported TorchScript / ONNX give the same actions
    policy, env_cfg = load_policy(run)
    env = make_eval_env(env_cfg, num_envs=2, cache_dir=None)
    try:
        obs = env.get_observations()
        a = policy(obs)
        assert a.shape == (2, 12) and torch.isfinite(a).all()
        res = CliRunner().invoke(cli, ["export-policy", str(run), "--onnx"])
        assert res.exit_code == 0, res.output + res.stderr
        jit_policy, cfg2 = load_policy(run / "exported")
        assert torch.allclose(jit_policy(obs), a, atol=1e-5)
        import onnx
        from onnx.reference import ReferenceEvaluator

        onnx_file = run / "exported" / "policy.onnx"
        onnx.checker.check_model(str(onnx_file))
        obs_np = obs["policy"].cpu().numpy().astype("float32")
        (onnx_actions,) = ReferenceEvaluator(str(onnx_file)).run(None, {"obs": obs_np})
        assert onnx_actions.shape == (2, 12)
        assert torch.allclose(torch.from_numpy(onnx_actions), a.cpu(), atol=1e-5)
        assert cfg2["rewards"] == env_cfg["rewards"] and cfg2["env"]["limb"] == env_cfg["env"]["limb"]
    finally:
        env.close()


def test_config_files_load_for_every_limb():
    for limb in ("bennett", "planar", "spherical", "bennett-wheel"):
        cfg = load_config(limb)
        assert cfg["control"]["stiffness"] == 20.0 and cfg["control"]["damping"] == 0.5
        assert cfg["control"]["action_scale"] == 0.25 and cfg["sim"]["decimation"] == 4 and cfg["sim"]["dt"] == 0.005
    assert load_config("bennett-wheel")["control"]["torque_scale"] == 1.5
