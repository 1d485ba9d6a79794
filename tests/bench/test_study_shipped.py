"""The committed study (examples/study/, `linkforge study` at its CPU preset on today's robot): its report is
what its committed results say, it ran today's preset with nothing overridden, each of its K policies per limb
trained on its own seed through the whole recipe, none was chosen for the verdicts, every stage it holds a stamp
for has the committed files that stamp names (so `linkforge study --out examples/study` resumes it, skipping
them), and its policies walk today's robot."""

import json

import numpy as np
import pytest

from linkforge.terrain.course import CourseSpec
from tests.bench._committed import assert_stamped_stages_committed, assert_trainings_finished
from tests.conftest import ROOT

STUDY = ROOT / "examples" / "study"
LIMBS = ("bennett", "planar", "spherical")


def _cfg():
    return json.loads((STUDY / "study.json").read_text())


def test_the_committed_report_is_rendered_from_the_committed_results():
    from linkforge.bench.study_render import render_study

    assert (STUDY / "report.md").read_text() == render_study(STUDY, _cfg())


def test_the_committed_study_ran_todays_cpu_preset_with_nothing_overridden():
    """A change to the preset (its recipe, budget or tests) leaves examples/study a run of another recipe:
    rerun the study and commit it with the change."""
    from linkforge.bench.study import load_study_config

    assert _cfg() == load_study_config("cpu")


def test_each_policy_trained_on_its_own_seed_through_the_whole_recipe():
    cfg = _cfg()
    k, pre_it, it = cfg["policies"], cfg["train"]["pretrain"]["iterations"], cfg["train"]["iterations"]
    assert k >= 3 and pre_it > 0
    for limb in LIMBS:
        for s in range(cfg["seed"], cfg["seed"] + k):
            name = f"{limb}_seed{s}"
            pre = json.loads((STUDY / "pretrain" / name / "config.json").read_text())["env"]
            fine = json.loads((STUDY / "train" / name / "config.json").read_text())["env"]
            assert pre["seed"] == fine["seed"] == s and "init_from" not in pre  # from scratch
            assert fine["init_from"] == f"../../pretrain/{name}/checkpoints/model_{pre_it}.pt"
            assert (STUDY / "train" / name / "checkpoints" / f"model_{it}.pt").is_file()
            assert (STUDY / "capability" / name / "results.json").is_file()
            runs = json.loads((STUDY / "traverse" / name / "results.json").read_text())["runs"]
            assert {r["summary"]["robots"] for r in runs.values()} == {cfg["traverse"]["robots"]}


def test_every_stamped_stage_is_committed_as_its_stamp_says():
    """The robots' builds are not committed (a rerun rebuilds them in seconds); every other stage's files are."""
    assert_stamped_stages_committed(STUDY, ("pretrain", "train", "capability", "traverse"))


def test_every_committed_training_is_finished():
    assert_trainings_finished(STUDY, _cfg())


@pytest.mark.parametrize("policy", ["bennett_seed0", "spherical_seed0"])
def test_the_pre_trained_policies_walk_on_flat_ground(policy):
    """benchmarks/train.py's walking criterion (the seed-0 policies walk from iteration 120 and 150 of 250)."""
    from linkforge.sweep.metrics import WalkCheck

    its = _cfg()["train"]["pretrain"]["iterations"]
    check = WalkCheck({"robots": 4, "speed": 0.8, "seconds": 3.0, "warmup": 1.0, "target": 0.6, "max_falls": 0.05})
    try:
        r = check(STUDY / "pretrain" / policy / "checkpoints" / f"model_{its}.pt")
    finally:
        check.close()
    assert r["fall_fraction"] == 0.0 and r["forward_speed"] >= 0.6, r


@pytest.mark.parametrize("limb", LIMBS)
def test_the_study_policies_run_on_todays_robot(limb, bench_cache):
    """Each limb's first policy is rebuilt from its run on today's robot and runs on it (the spherical
    policies do not cross the course: the report says so); Bennett's and planar's first, which complete
    90% and 100% of it forward, walk its first metres."""
    from linkforge.bench.rollout import run_course

    raw = run_course(STUDY / "train" / f"{limb}_seed0", limb=limb, spec=CourseSpec(), direction="forward", robots=2,
                     seed=0, time_limit=4.0, cache_dir=bench_cache)
    assert raw["model_matches_policy"] is not False
    gained = np.asarray(raw["pos"])[-1, :, 0] - float(raw["start_xy"][0])
    assert np.isfinite(gained).all()
    if limb in ("bennett", "planar"):
        assert (gained > 1.5).all(), gained  # 1 m/s for 4 s, the first 2 s accelerating
