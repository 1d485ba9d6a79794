"""A 2-iteration PPO run on the CPU writes a checkpoint and tensorboard logs; --resume continues from it;
the checkpoint loads as a policy and exports to TorchScript and ONNX that agree with it."""

import json
import os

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


def test_the_update_runs_on_its_own_threads_and_trains_the_same_weights(tmp_path, robot_cache):
    """env.update_threads: PPO's update on 2 torch threads while the env steps on its 1 (env.torch_threads),
    and the weights equal those of a run whose update had one thread."""
    from linkforge.rl.runner import train, update_threads

    seen, weights = {}, {}
    for n in (1, 2):
        def on_start(env, trainer, total, n=n):
            inner = trainer.alg.update

            def update(*a, **k):
                seen.setdefault(n, set()).add(torch.get_num_threads())
                return inner(*a, **k)

            trainer.alg.update = update

        over = {"env": {"nthread": 1, "update_threads": n},
                "train": {"num_steps_per_env": 8, "algorithm": {"num_mini_batches": 1, "num_learning_epochs": 1}}}
        train(limb="bennett", terrain="flat", envs=64, iterations=1, out=tmp_path / f"u{n}", seed=0, overrides=over,
              on_start=on_start, cache_dir=robot_cache)
        assert torch.get_num_threads() == 1  # the env's, again after the update
        weights[n] = torch.load(tmp_path / f"u{n}" / "checkpoints" / "model_1.pt", weights_only=False)
    assert seen == {1: {1}, 2: {2}}
    for part in ("actor_state_dict", "critic_state_dict"):
        a, b = weights[1][part], weights[2][part]
        assert all(torch.equal(a[k], b[k]) for k in a), part
    cfg = load_config("bennett")
    assert update_threads(cfg) == (os.cpu_count() or 1)  # 0: the run's physics threads, every core by default
    assert update_threads(load_config("bennett", {"env": {"nthread": 1}})) == 1
    assert update_threads(load_config("bennett", {"env": {"torch_threads": 0}})) == 0  # torch's default throughout
    from linkforge.rl.config import ConfigError

    with pytest.raises(ConfigError, match="update_threads"):
        load_config("bennett", {"env": {"update_threads": -1}})
