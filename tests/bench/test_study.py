"""The study pipeline end to end with tiny budgets: it runs, skips what is up to date, reruns what
changed, and resumes after an interruption."""

import json

import pytest

from linkforge.bench.errors import BenchError
from linkforge.bench.stages import stamp_path
from linkforge.bench.study import load_study_config, run_study
from linkforge.terrain.course import COURSE_SEED

TINY = """
[traverse]
directions = ["forward"]
time_limit = 1.0
heldout_seeds = [1]

[select]
candidates = 1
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
    assert s == {"build/bennett": "ran", "train/bennett": "ran", "traverse": "ran", "traverse/seed1": "ran", "report": "ran"}
    held = json.loads((out / "traverse_seed1/results.json").read_text())
    assert held["course"]["seed"] == 1 and held["course"]["heights_sha256"] != json.loads(
        (out / "traverse/results.json").read_text())["course"]["heights_sha256"]
    assert (out / "build/bennett/mjcf/robot.xml").exists()
    assert (out / "train/bennett/checkpoints/model_1.pt").exists()
    # the CPU preset fine-tunes the shipped flat-terrain policy instead of starting from scratch
    run_cfg = json.loads((out / "train/bennett/config.json").read_text())
    assert run_cfg["env"]["init_from"].endswith("examples/policies/bennett")
    report = (out / "report.md").read_text()
    assert "## Traverse benchmark" in report and "(traverse/trajectories.png)" in report
    assert "## Held-out course seeds" in report and "| bennett | forward |" in report.split("## Held-out")[1]
    held = next(line for line in report.split("## Held-out")[1].splitlines() if line.startswith("| bennett | forward |"))
    assert len(held.strip("|").split("|")) == 7  # limb, direction, two course seeds, difference, within, p
    status = json.loads((out / "train/bennett/status.json").read_text())
    row = next(line for line in report.splitlines() if line.startswith("| bennett | 1 | 4 |"))  # the training table
    assert f"{status['wall_s']:.0f}" in row

    assert set(_status(run_study(cfg(), out)).values()) == {"skipped"}

    # a benchmark setting changes: only the benchmark and the report rerun
    s = _status(run_study(cfg(robots=3), out))
    assert s == {"build/bennett": "skipped", "train/bennett": "skipped", "traverse": "ran", "traverse/seed1": "ran",
                 "report": "ran"}
    assert len(json.loads((out / "traverse/results.json").read_text())["runs"]["bennett/forward"]["robots"]) == 3

    # interrupted after training wrote its checkpoint but before its stamp: it resumes (nothing left
    # to train), its checkpoint is unchanged, so the benchmark stays up to date
    ck = (out / "train/bennett/checkpoints/model_1.pt").read_bytes()
    stamp_path(out, "train/bennett").unlink()
    s = _status(run_study(cfg(robots=3), out))
    assert s["train/bennett"] == "ran" and s["traverse"] == s["traverse/seed1"] == "skipped"
    assert (out / "train/bennett/checkpoints/model_1.pt").read_bytes() == ck

    # a deleted output reruns its stage
    (out / "report.md").unlink()
    assert _status(run_study(cfg(robots=3), out))["report"] == "ran"

    # the training budget changes: training starts over, everything downstream reruns
    s = _status(run_study(cfg(robots=3, iterations=2), out))
    assert s == {"build/bennett": "skipped", "train/bennett": "ran", "traverse": "ran", "traverse/seed1": "ran",
                 "report": "ran"}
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
    assert c["train"]["terrain"] == "rough" and c["train"]["device"] == "cpu"
    assert c["traverse"]["course_seed"] == g["traverse"]["course_seed"] == COURSE_SEED
    assert load_study_config(preset="gpu", device="cpu")["train"]["backend"] == "mujoco"
    assert load_study_config(device="cuda")["train"]["backend"] == "warp"
    for key, toml in (("train terrain", "[train]\nterrain = \"traverse\"\n"), ("train terrain", "[train]\nterrain = \"course\"\n"),
                      ("wheel terrain", "[wheel]\nterrain = \"wheel-tile\"\n"), ("course_seed", "[traverse]\ncourse_seed = -2\n"),
                      ("heldout_seeds", "[traverse]\nheldout_seeds = [0]\n"), ("heldout_seeds", "[traverse]\nheldout_seeds = [1, 1]\n"),
                      ("heading_gain", "[traverse]\nheading_gain = 0\n"), ("heading_gain", "[traverse]\nheading_gain = true\n")):
        bad.write_text(toml)
        with pytest.raises(BenchError, match=key):
            load_study_config(path=bad)


GPU_TINY = """
[traverse]
directions = ["forward"]
time_limit = 0.5

[wheel]
duration = 0.2
"""


@pytest.mark.slow
def test_gpu_preset_runs_end_to_end_on_a_cpu(tmp_path, bench_cache):
    """`linkforge study --preset gpu --device cpu` with tiny budgets: the paper-scale preset (rough
    curriculum of 10 levels, from scratch, the wheel-leg stages) stays runnable where no GPU is lent."""
    import os
    import subprocess
    import sys

    from linkforge.terrain.course import COURSE_SEED
    from tests.conftest import ROOT

    (tmp_path / "tiny.toml").write_text(GPU_TINY)
    out = tmp_path / "study"
    p = subprocess.run([sys.executable, "-m", "linkforge.cli", "study", "--preset", "gpu", "--device", "cpu",
                        "--config", str(tmp_path / "tiny.toml"), "--limbs", "bennett", "--iterations", "1",
                        "--envs", "2", "--robots", "1", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=900,
                       env={**os.environ, "LINKFORGE_CACHE": str(bench_cache)})
    assert p.returncode == 0, p.stderr[-3000:]
    ran = dict(line.split(": ", 1) for line in p.stdout.splitlines() if ": ran" in line)
    assert set(ran) == {"build/bennett", "train/bennett", "traverse", "traverse/seed1", "traverse/seed2",
                        "build/bennett-wheel", "train/bennett-wheel", "wheel", "report"}, p.stdout
    study = json.loads((out / "study.json").read_text())
    assert study["preset"] == "gpu" and study["train"]["backend"] == "mujoco" and study["train"]["device"] == "cpu"
    for limb in ("bennett", "bennett-wheel"):
        run = json.loads((out / f"train/{limb}/config.json").read_text())
        t = run["terrain"]
        assert (t["kind"], t["levels"], t["columns"]) == ("rough", 10, 20) and t["measure_heights"]
        assert t["proportions"] == [0.1, 0.1, 0.35, 0.25, 0.2] and "init_from" not in run["env"]
        assert (out / f"train/{limb}/checkpoints/model_1.pt").exists()
    trav = json.loads((out / "traverse/results.json").read_text())
    assert trav["course"]["seed"] == COURSE_SEED and list(trav["runs"]) == ["bennett/forward"]
    wheel = json.loads((out / "wheel/results.json").read_text())
    assert len(wheel["cells"]) == 24 and wheel["meta"]["duration"] == 0.2
    report = (out / "report.md").read_text()
    assert "Preset `gpu`" in report and "terrain `rough` (legged_gym's curriculum" in report
    assert "## Wheel-leg benchmark" in report and "## Traverse benchmark" in report


@pytest.mark.slow
def test_two_trainings_at_once_train_what_one_at_a_time_trains(tmp_path):
    """jobs = 2 (the cpu preset's): the limbs train side by side, each in its own process on one thread,
    and each run's weights are the ones the same run trains alone on the machine's threads."""
    import torch

    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text(TINY.replace("heldout_seeds = [1]", "heldout_seeds = []"))
    weights = {}
    for jobs in (1, 2):
        c = load_study_config(preset="cpu", path=cfg_file, limbs="bennett,planar", iterations=1, envs=4, robots=1,
                              jobs=jobs)
        c["train"]["terrain"] = "flat"
        out = tmp_path / f"jobs{jobs}"
        s = _status(run_study(c, out))
        assert s["train/bennett"] == s["train/planar"] == "ran"
        nthread = {limb: json.loads((out / f"train/{limb}/config.json").read_text())["env"]["nthread"]
                   for limb in ("bennett", "planar")}
        assert set(nthread.values()) == ({1} if jobs == 2 else {0})  # 0: the config's one thread per core
        weights[jobs] = {limb: torch.load(out / f"train/{limb}/checkpoints/model_1.pt", weights_only=False)
                         for limb in ("bennett", "planar")}
        report = (out / "report.md").read_text()
        assert ("Up to 2 trainings ran at once" in report) == (jobs == 2)
        assert ("ran one after another" in report) == (jobs == 1)
    for limb in ("bennett", "planar"):
        for part in ("actor_state_dict", "critic_state_dict"):
            a, b = weights[1][limb][part], weights[2][limb][part]
            assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a), (limb, part)
    with pytest.raises(BenchError, match="jobs = 0"):
        load_study_config(jobs=0)


SELECT_TINY = """
[traverse]
directions = ["forward"]
time_limit = 1.0
heldout_seeds = []

[select]
candidates = 2
course_seeds = [7]
"""


@pytest.mark.slow
def test_the_study_trains_candidates_and_benchmarks_the_one_chosen_on_validation_courses(tmp_path):
    """select.candidates = 2: each limb trains on two seeds, both are scored on the validation course
    (never the benchmark's), and the traverse benchmark runs the chosen checkpoint."""
    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text(SELECT_TINY)
    c = load_study_config(preset="cpu", path=cfg_file, limbs="bennett", iterations=1, envs=4, robots=2)
    c["train"]["terrain"] = "flat"
    out = tmp_path / "study"
    s = _status(run_study(c, out))
    assert s == {"build/bennett": "ran", "train/bennett": "ran", "train/bennett_seed1": "ran", "select/bennett": "ran",
                 "traverse": "ran", "report": "ran"}
    assert json.loads((out / "train/bennett_seed1/config.json").read_text())["env"]["seed"] == 1
    sel = json.loads((out / "select/bennett/selection.json").read_text())
    assert [x["run"] for x in sel["candidates"]] == ["train/bennett", "train/bennett_seed1"]
    for x in sel["candidates"]:
        res = json.loads((out / f"select/bennett/{x['run'].split('/')[1]}_course7/results.json").read_text())
        assert res["course"]["seed"] == 7
        assert x["completed"] == {"7": {"forward": res["runs"]["bennett/forward"]["summary"]["completed"]}}
    best = max(sel["candidates"], key=lambda x: x["total"])  # the first of a tie: max keeps the first
    assert sel["chosen"] == best["checkpoint"]
    trav = json.loads((out / "traverse/results.json").read_text())
    assert trav["course"]["seed"] == COURSE_SEED
    assert trav["runs"]["bennett/forward"]["policy"].endswith(best["checkpoint"])
    report = (out / "report.md").read_text()
    assert "## Training-run selection" in report and "| bennett | `train/bennett_seed1` | 1 |" in report
    assert set(_status(run_study(c, out)).values()) == {"skipped"}


def test_the_choice_and_the_validation_courses(tmp_path):
    from linkforge.bench.selection import choose

    assert choose([3, 5, 5]) == 1 and choose([0, 0]) == 0 and choose([7]) == 0
    bad = tmp_path / "bad.toml"
    for toml, key in (("[select]\ncandidates = 0\n", "candidates = 0"),
                      ("[select]\ncandidates = 2\ncourse_seeds = []\n", "course_seeds"),
                      ("[select]\ncourse_seeds = [7, 7]\n", "course_seeds"),
                      ("[select]\ncandidates = 2\ncourse_seeds = [0, 7]\n", "course seed 0 is one the benchmark"),
                      ("[select]\ncourse_seeds = [2]\n", "course seed 2 is one the benchmark")):
        bad.write_text(toml)
        with pytest.raises(BenchError, match=key):
            load_study_config(path=bad)
