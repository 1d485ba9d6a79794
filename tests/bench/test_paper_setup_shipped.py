"""The committed study under the paper's repository's set-up (examples/paper_setup/): it ran today's
configuration over today's cpu preset, every stage it stamps has the committed files the stamp names (so
`linkforge study --config <the configuration> --out examples/paper_setup/paper-repository` resumes it), and the
comparison report is what the committed folders give, beside the controlled study (examples/study)."""

import json

from linkforge.bench.paper_compare import CONTROLLED, render
from linkforge.bench.paper_setup import LIMBS, NAME, config_path
from linkforge.export.writer import sha256_file
from tests.conftest import ROOT

OUT = ROOT / "examples" / "paper_setup"
STUDY = OUT / NAME


def test_the_committed_study_ran_todays_configuration():
    from linkforge.bench.presets import load_study_config

    cfg = json.loads((STUDY / "study.json").read_text())
    assert cfg == load_study_config("cpu", config_path()) and cfg["limbs"] == list(LIMBS) and cfg["policies"] >= 2


def test_every_stamped_stage_is_committed_and_every_training_finished():
    stamps = [json.loads(p.read_text()) for p in sorted((STUDY / ".stamps").glob("*.json"))]
    stamps = [s for s in stamps if not s["stage"].startswith("build/")]
    assert {s["stage"].split("/")[0] for s in stamps} >= {"pretrain", "train", "capability", "traverse", "report"}
    for s in stamps:
        for rel, digest in s["files"].items():
            assert sha256_file(STUDY / rel) == digest, rel
    cfg = json.loads((STUDY / "study.json").read_text())
    for stage, its in (("pretrain", cfg["train"]["pretrain"]["iterations"]), ("train", cfg["train"]["iterations"])):
        runs = sorted((STUDY / stage).glob("*_seed*"))
        assert len(runs) == len(LIMBS) * cfg["policies"]
        for run in runs:
            assert [p.name for p in (run / "checkpoints").glob("model_*.pt")] == [f"model_{its}.pt"], run


def test_the_comparison_report_is_what_the_committed_folders_give():
    text = render({CONTROLLED: ROOT / "examples" / "study", NAME: STUDY}, OUT)
    assert (OUT / "report.md").read_text() == text
