"""The committed study under the paper's repository's set-up (examples/paper_setup/): it ran today's
configuration over today's cpu preset, every stage it stamps has the committed files the stamp names (so
`linkforge study --config <the configuration> --out examples/paper_setup/paper-repository` resumes it), and the
comparison report is what the committed folders give, beside the controlled study (examples/study)."""

import json

from linkforge.bench.paper_compare import CONTROLLED, render
from linkforge.bench.paper_setup import LIMBS, NAME, config_path
from tests.bench._committed import assert_stamped_stages_committed, assert_trainings_finished
from tests.conftest import ROOT

OUT = ROOT / "examples" / "paper_setup"
STUDY = OUT / NAME


def test_the_committed_study_ran_todays_configuration():
    from linkforge.bench.presets import load_study_config

    cfg = json.loads((STUDY / "study.json").read_text())
    assert cfg == load_study_config("cpu", config_path()) and cfg["limbs"] == list(LIMBS) and cfg["policies"] >= 2


def test_every_stamped_stage_is_committed_and_every_training_finished():
    assert_stamped_stages_committed(STUDY, ("pretrain", "train", "capability", "traverse", "report"))
    cfg = json.loads((STUDY / "study.json").read_text())
    assert_trainings_finished(STUDY, cfg, runs_per_stage=len(LIMBS) * cfg["policies"])


def test_the_comparison_report_is_what_the_committed_folders_give():
    text = render({CONTROLLED: ROOT / "examples" / "study", NAME: STUDY}, OUT)
    assert (OUT / "report.md").read_text() == text
