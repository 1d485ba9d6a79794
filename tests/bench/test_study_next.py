"""The K-policy study in progress (examples/study-next/, `linkforge study --config examples/study-next/recipe.toml`):
the folder is a run of its recipe, every stage it holds a stamp for has the committed files that stamp names (so
the documented command resumes it, skipping them), every training it holds is a finished one, and its pre-trained
policies walk on flat ground."""

import json

import pytest

from linkforge.export.writer import sha256_file
from tests.conftest import ROOT

STUDY = ROOT / "examples" / "study-next"


def _cfg():
    return json.loads((STUDY / "study.json").read_text())


def test_the_folder_is_a_run_of_its_recipe():
    from linkforge.bench.study import load_study_config

    assert _cfg() == load_study_config("cpu", path=STUDY / "recipe.toml")


def _training_stamps():
    stamps = [json.loads(p.read_text()) for p in sorted((STUDY / ".stamps").glob("*.json"))]
    return [s for s in stamps if s["stage"].split("/")[0] in ("pretrain", "train")]


def test_every_stamped_training_is_committed_as_its_stamp_says():
    stamps = _training_stamps()
    assert stamps, "the folder holds at least its pre-trainings"
    for s in stamps:
        for rel, digest in s["files"].items():
            assert sha256_file(STUDY / rel) == digest, rel


def test_every_committed_training_is_finished_and_trained_on_its_own_seed():
    cfg = _cfg()
    for stage, its in (("pretrain", cfg["train"]["pretrain"]["iterations"]), ("train", cfg["train"]["iterations"])):
        for run in sorted((STUDY / stage).glob("*_seed*")):
            ckpts = sorted(p.name for p in (run / "checkpoints").glob("model_*.pt"))
            assert ckpts == [f"model_{its}.pt"], run
            env = json.loads((run / "config.json").read_text())["env"]
            assert f"{env['limb']}_seed{env['seed']}" == run.name


@pytest.mark.parametrize("policy", ["bennett_seed0", "spherical_seed0"])
def test_the_pre_trained_policies_walk_on_flat_ground(policy):
    """benchmarks/train.py's walking criterion (the seed-0 policies walk from iteration 120 and 150 of 250)."""
    import torch

    from linkforge.rl.evaluate import evaluate
    from linkforge.rl.policy import actor_from_checkpoint, make_eval_env

    its = _cfg()["train"]["pretrain"]["iterations"]
    d = torch.load(STUDY / "pretrain" / policy / "checkpoints" / f"model_{its}.pt", map_location="cpu",
                   weights_only=False)
    env = make_eval_env(d["env_cfg"], num_envs=4, command=(0.8, 0.0, 0.0))
    net = actor_from_checkpoint(d).as_jit()

    def act(obs):
        with torch.inference_mode():
            return net(obs["policy"])

    r = evaluate(act, env, seconds=3.0, warmup_s=1.0)
    assert r["fall_fraction"] == 0.0 and r["mean_forward_speed"] >= 0.6, r
