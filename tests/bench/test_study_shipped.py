"""The committed study (examples/study/, `linkforge study` at its CPU preset): its report is what its
results say, and its three policies are policies of today's robot that still walk the course."""

import json

import pytest

from linkforge.bench.report import render
from linkforge.terrain.course import CourseSpec
from tests.conftest import ROOT

STUDY = ROOT / "examples" / "study"
LIMBS = ("bennett", "planar", "spherical")


def test_the_committed_report_is_rendered_from_the_committed_results():
    results = json.loads((STUDY / "traverse" / "results.json").read_text())
    plots = ["trajectories.png", "speed.png", "cot.png"]
    assert (STUDY / "traverse" / "report.md").read_text() == render(results, plots)
    assert results["meta"]["robots"] == 30 and set(results["runs"]) == {f"{lb}/{d}" for lb in LIMBS
                                                                        for d in ("forward", "sideways")}
    study = json.loads((STUDY / "study.json").read_text())
    assert study["preset"] == "cpu" and study["train"]["terrain"] == "course-types"


@pytest.mark.slow
@pytest.mark.parametrize("limb", LIMBS)
def test_the_study_policies_are_todays_robot_and_walk_the_course(limb, bench_cache):
    from linkforge.bench.rollout import run_course

    out = run_course(STUDY / "policies" / limb, limb=limb, spec=CourseSpec(), direction="forward", robots=2,
                     seed=0, time_limit=4.0, cache_dir=bench_cache)
    assert out["model_matches_policy"] is True  # trained on the robot.xml today's build writes
    gained = out["pos"][-1, :, 0] - out["pos"][0, :, 0]
    assert (gained > 2.0).all(), gained  # 4 s at 1 m/s on the course's first flat block
