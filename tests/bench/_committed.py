"""Checks of a study folder committed to the repository (examples/study, examples/paper_setup/...)."""

import json

from linkforge.export.writer import sha256_file


def assert_stamped_stages_committed(study, kinds) -> None:
    """Every stage stamp but the builds' (not committed: a rerun rebuilds them in seconds) names files that are
    committed with the stamp's sha256, and the stamps cover the stage `kinds`."""
    stamps = [json.loads(p.read_text()) for p in sorted((study / ".stamps").glob("*.json"))]
    stamps = [s for s in stamps if not s["stage"].startswith("build/")]
    assert {s["stage"].split("/")[0] for s in stamps} >= set(kinds)
    for s in stamps:
        for rel, digest in s["files"].items():
            assert sha256_file(study / rel) == digest, rel


def assert_trainings_finished(study, cfg, runs_per_stage=None) -> None:
    """Each committed training holds its final checkpoint only (and there are `runs_per_stage` of them, if given)."""
    for stage, its in (("pretrain", cfg["train"]["pretrain"]["iterations"]), ("train", cfg["train"]["iterations"])):
        runs = sorted((study / stage).glob("*_seed*"))
        if runs_per_stage is not None:
            assert len(runs) == runs_per_stage
        for run in runs:
            assert sorted(p.name for p in (run / "checkpoints").glob("model_*.pt")) == [f"model_{its}.pt"], run
