"""The study pipeline end to end with tiny budgets: it runs, skips what is up to date, reruns what
changed, and resumes after an interruption."""

import json

import pytest

from linkforge.bench.errors import BenchError
from linkforge.bench.stages import stamp_path
from linkforge.bench.study import load_study_config, run_study

TINY = """
[traverse]
directions = ["forward"]
time_limit = 1.0
"""


def _status(done):
    return {d["stage"]: d["status"] for d in done}


@pytest.mark.slow
def test_study_runs_skips_and_resumes(tmp_path):
    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text(TINY)
    out = tmp_path / "study"

    def cfg(**kw):
        base = dict(preset="cpu", path=cfg_file, limbs="bennett", iterations=1, envs=4, robots=2)
        base.update(kw)
        c = load_study_config(**base)
        c["train"]["terrain"] = "flat"  # the tiny run needs no height scan
        return c

    s = _status(run_study(cfg(), out))
    assert s == {"build/bennett": "ran", "train/bennett": "ran", "traverse": "ran", "report": "ran"}
    assert (out / "build/bennett/mjcf/robot.xml").exists()
    assert (out / "train/bennett/checkpoints/model_1.pt").exists()
    # the CPU preset fine-tunes the shipped flat-terrain policy instead of starting from scratch
    run_cfg = json.loads((out / "train/bennett/config.json").read_text())
    assert run_cfg["env"]["init_from"].endswith("examples/policies/bennett")
    report = (out / "report.md").read_text()
    assert "## Traverse benchmark" in report and "(traverse/trajectories.png)" in report

    assert set(_status(run_study(cfg(), out)).values()) == {"skipped"}

    # a benchmark setting changes: only the benchmark and the report rerun
    s = _status(run_study(cfg(robots=3), out))
    assert s == {"build/bennett": "skipped", "train/bennett": "skipped", "traverse": "ran", "report": "ran"}
    assert len(json.loads((out / "traverse/results.json").read_text())["runs"]["bennett/forward"]["robots"]) == 3

    # interrupted after training wrote its checkpoint but before its stamp: it resumes (nothing left
    # to train), its checkpoint is unchanged, so the benchmark stays up to date
    ck = (out / "train/bennett/checkpoints/model_1.pt").read_bytes()
    stamp_path(out, "train/bennett").unlink()
    s = _status(run_study(cfg(robots=3), out))
    assert s["train/bennett"] == "ran" and s["traverse"] == "skipped"
    assert (out / "train/bennett/checkpoints/model_1.pt").read_bytes() == ck

    # a deleted output reruns its stage
    (out / "report.md").unlink()
    assert _status(run_study(cfg(robots=3), out))["report"] == "ran"

    # the training budget changes: training starts over, everything downstream reruns
    s = _status(run_study(cfg(robots=3, iterations=2), out))
    assert s == {"build/bennett": "skipped", "train/bennett": "ran", "traverse": "ran", "report": "ran"}
    assert sorted(p.name for p in (out / "train/bennett/checkpoints").iterdir()) == ["model_2.pt"]


def test_config_refusals(tmp_path):
    with pytest.raises(BenchError, match="preset"):
        load_study_config(preset="tpu")
    bad = tmp_path / "bad.toml"
    bad.write_text("[trian]\nenvs = 3\n")
    with pytest.raises(BenchError, match="'trian' is unknown"):
        load_study_config(path=bad)
    with pytest.raises(BenchError, match="iterations = 0"):
        load_study_config(iterations=0)
    with pytest.raises(BenchError, match="does not exist"):
        load_study_config(path=tmp_path / "none.toml")
    nowhere = tmp_path / "nowhere.toml"
    nowhere.write_text(f'[train]\ninit_from = "{tmp_path}/{{limb}}-missing"\n')
    with pytest.raises(BenchError, match="bennett-missing' does not exist for bennett"):
        load_study_config(path=nowhere)
    g = load_study_config(preset="gpu")
    assert g["train"]["init_from"] == ""  # the paper's scale trains from scratch
    assert g["train"]["envs"] == 2048 and g["train"]["terrain"] == "rough"
    assert g["train"]["overrides"]["terrain"]["proportions"] == [0.1, 0.1, 0.35, 0.25, 0.2]
    c = load_study_config()
    assert c["train"]["terrain"] == "course-types" and c["train"]["device"] == "cpu"
