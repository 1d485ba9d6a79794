"""The study pipeline end to end with tiny budgets: it runs, skips what is up to date, reruns what
changed, and resumes after an interruption."""

import json
import shutil

import pytest

from linkforge.bench.errors import BenchError
from linkforge.bench.stages import stamp_path
from linkforge.bench.study import load_study_config, run_study
from linkforge.terrain.course import COURSE_SEED

# K = 2 policies per limb, each pre-trained and fine-tuned for one iteration (--iterations 1), a two-speed
# capability ladder, a 1 s course and one held-out course seed
TINY = """
policies = 2
jobs = 1
[capability]
speeds = [0.4, 1.0]
matched_speeds = [0.4]
warmup = 0.2
duration = 0.4
[traverse]
time_limit = 1.0
heldout_seeds = [1]
"""


def _status(done):
    return {d["stage"]: d["status"] for d in done}


POLICIES = [f"{lb}_seed{s}" for lb in ("bennett", "planar") for s in (0, 1)]
STAGES = (["build/bennett", "build/planar"] + [f"pretrain/{p}" for p in POLICIES] + [f"train/{p}" for p in POLICIES]
          + [f"capability/{p}" for p in POLICIES] + [f"traverse/{p}" for p in POLICIES]
          + [f"traverse/seed1/{p}" for p in POLICIES] + ["report"])


@pytest.mark.slow
def test_the_study_trains_k_policies_tests_each_and_resumes_from_a_copied_folder(tmp_path):
    """Two limbs x K = 2 policies, each through flat pre-training and the rough fine-tune on its own seed,
    then its capability test and its course runs; the report judges across policies; a rerun skips
    everything, also in a copy of the folder elsewhere; a stage done is never rerun."""
    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text(TINY)
    out = tmp_path / "study"

    def cfg(**kw):
        return load_study_config(**{"preset": "cpu", "path": cfg_file, "limbs": "bennett,planar", "iterations": 1,
                                    "envs": 4, "robots": 2, **kw})

    s = _status(run_study(cfg(), out))
    assert list(s) == STAGES and set(s.values()) == {"ran"}
    for p in POLICIES:
        seed = int(p.rsplit("seed", 1)[1])
        pre = json.loads((out / f"pretrain/{p}/config.json").read_text())
        fine = json.loads((out / f"train/{p}/config.json").read_text())
        assert pre["terrain"]["kind"] == "flat" and "init_from" not in pre["env"] and pre["env"]["seed"] == seed
        # each fine-tune starts from its own policy's pre-training, on its own seed, with commands to 2 m/s
        assert fine["env"]["init_from"] == f"../../pretrain/{p}/checkpoints/model_1.pt" and fine["env"]["seed"] == seed
        assert fine["terrain"]["kind"] == "rough" and fine["commands"]["lin_vel_x"] == [-2.0, 2.0]
        cap = json.loads((out / f"capability/{p}/results.json").read_text())
        assert cap["meta"]["speeds"] == [0.4, 1.0] and set(cap["directions"]) == {"forward", "sideways"}
        assert len(cap["directions"]["forward"]["velocity"]) == 2  # robots x speeds
        trav = json.loads((out / f"traverse/{p}/results.json").read_text())
        assert set(trav["runs"]) == {f"{p.split('_')[0]}/forward", f"{p.split('_')[0]}/sideways"}
        assert {f.name for f in (out / f"traverse/{p}").glob("*.png")} == {"trajectories.png", "speed.png", "cot.png"}
    report = (out / "report.md").read_text()
    for part in ("## The paper's claims", "## Completion across policies", "## Figures across policies",
                 "## COT at matched speeds", "## Per policy", "## Held-out course seeds", "## Training"):
        assert part in report, part
    assert "| `planar_seed1` | 1 | sideways |" in report and "bennett 2, planar 2" in report

    assert set(_status(run_study(cfg(), out)).values()) == {"skipped"}
    # a folder copied (or committed and cloned) elsewhere resumes: every stamp names files relative to it
    moved = tmp_path / "elsewhere" / "study"
    shutil.copytree(out, moved, ignore=shutil.ignore_patterns("cache", "tb"))
    assert set(_status(run_study(cfg(), moved)).values()) == {"skipped"}
    # a benchmark setting changes: the tests and the report rerun, no training does
    s = _status(run_study(cfg(robots=1), moved))
    assert {k for k, v in s.items() if v == "ran"} == {k for k in STAGES if k.split("/")[0] in
                                                      ("capability", "traverse", "report")}
    # a stage done is not rerun: one held-out benchmark interrupted before its stamp reruns, and the report
    # that reads it (its results record their own wall time); every other stage is skipped
    stamp_path(moved, "traverse/seed1/planar_seed0").unlink()
    s = _status(run_study(cfg(robots=1), moved))
    assert {k for k, v in s.items() if v == "ran"} == {"traverse/seed1/planar_seed0", "report"}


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
    load_study_config(path=nowhere)  # with a pre-training stage the fine-tune never starts from init_from
    nowhere.write_text(nowhere.read_text() + "[train.pretrain]\niterations = 0\n")
    with pytest.raises(BenchError, match="bennett-missing' does not exist for bennett"):
        load_study_config(path=nowhere)
    g = load_study_config(preset="gpu")
    assert g["train"]["init_from"] == "" and g["train"]["pretrain"]["iterations"] == 0  # from scratch, as the paper
    assert g["train"]["envs"] == 2048 and g["train"]["iterations"] == 1500 and g["train"]["terrain"] == "rough"
    assert g["train"]["overrides"]["terrain"]["proportions"] == [0.1, 0.1, 0.35, 0.25, 0.2]
    assert g["policies"] >= 5 and g["select"]["enabled"]
    c = load_study_config()
    assert c["train"]["terrain"] == "rough" and c["train"]["device"] == "cpu"
    assert c["policies"] == 3 and c["train"]["pretrain"]["terrain"] == "flat" and not c["select"]["enabled"]
    # the capability test's range (2 m/s forward and sideways) is trained, at both presets
    for x in (c, g):
        assert x["train"]["overrides"]["commands"] == {"lin_vel_x": [-2.0, 2.0], "lin_vel_y": [-2.0, 2.0]}
        assert max(x["capability"]["speeds"]) == 2.0 and x["capability"]["matched_speeds"] == [0.4, 0.6, 0.8, 1.0]
    tiny = load_study_config(iterations=3, robots=4)  # one number sets every stage's budget and robots
    assert tiny["train"]["pretrain"]["iterations"] == tiny["train"]["iterations"] == 3
    assert tiny["capability"]["robots"] == tiny["traverse"]["robots"] == 4
    assert c["traverse"]["course_seed"] == g["traverse"]["course_seed"] == COURSE_SEED
    assert load_study_config(preset="gpu", device="cpu")["train"]["backend"] == "mujoco"
    assert load_study_config(device="cuda")["train"]["backend"] == "warp"
    for key, toml in (("train terrain", "[train]\nterrain = \"traverse\"\n"), ("train terrain", "[train]\nterrain = \"course\"\n"),
                      ("wheel terrain", "[wheel]\nterrain = \"wheel-tile\"\n"), ("course_seed", "[traverse]\ncourse_seed = -2\n"),
                      ("heldout_seeds", "[traverse]\nheldout_seeds = [0]\n"), ("heldout_seeds", "[traverse]\nheldout_seeds = [1, 1]\n"),
                      ("heading_gain", "[traverse]\nheading_gain = 0\n"), ("heading_gain", "[traverse]\nheading_gain = true\n"),
                      ("traverse plots = 1", "[traverse]\nplots = 1\n"),
                      ("policies = 0", "policies = 0\n"), ("pretrain iterations = -1", "[train.pretrain]\niterations = -1\n"),
                      ("pretrain terrain", "[train.pretrain]\nterrain = \"course\"\n"),
                      ("capability speeds", "[capability]\nspeeds = [0.4, 2.5]\n"),
                      ("capability speeds", "[capability]\nspeeds = [1.0, 0.4]\n"),
                      ("matched_speeds", "[capability]\nmatched_speeds = [0.5]\n"),
                      ("capability duration", "[capability]\nduration = 0\n"),
                      ("capability direction", "[capability]\ndirections = [\"up\"]\n"),
                      ("bootstrap draws", "[bootstrap]\ndraws = 5\n")):
        bad.write_text(toml)
        with pytest.raises(BenchError, match=key):
            load_study_config(path=bad)


# the cheapest capability test: one speed, no warm-up, 0.2 s
QUICK_CAPABILITY = """
[capability]
speeds = [0.4]
matched_speeds = [0.4]
warmup = 0.0
duration = 0.2
"""

# the tests below read no figure, so their benchmarks draw none (the K-policy study above draws and checks them)
GPU_TINY = QUICK_CAPABILITY + """
[traverse]
plots = false
directions = ["forward"]
time_limit = 0.5
[select]
course_seeds = [7]
[wheel]
duration = 0.2
"""


@pytest.mark.slow
def test_gpu_preset_runs_end_to_end_on_a_cpu(tmp_path, bench_cache):
    """`linkforge study --preset gpu --device cpu` with tiny budgets: the paper-scale preset (K = 5 policies
    from scratch on the rough curriculum of 10 levels, the best-of-K export, the wheel-leg stages) stays
    runnable where no GPU is lent."""
    import os
    import subprocess
    import sys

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
    pols = [f"bennett_seed{k}" for k in range(5)]
    assert set(ran) == ({"build/bennett", "select/bennett", "build/bennett-wheel", "train/bennett-wheel", "wheel",
                         "report"} | {f"{st}/{p}" for st in ("train", "capability", "traverse", "traverse/seed1",
                                                              "traverse/seed2") for p in pols}), p.stdout
    study = json.loads((out / "study.json").read_text())
    assert study["preset"] == "gpu" and study["train"]["backend"] == "mujoco" and study["train"]["device"] == "cpu"
    for run in [f"train/{p}" for p in pols] + ["train/bennett-wheel"]:
        rc = json.loads((out / f"{run}/config.json").read_text())
        t = rc["terrain"]
        assert (t["kind"], t["levels"], t["columns"]) == ("rough", 10, 20) and t["measure_heights"]
        assert t["proportions"] == [0.1, 0.1, 0.35, 0.25, 0.2] and "init_from" not in rc["env"]
        assert (out / f"{run}/checkpoints/model_1.pt").exists()
    assert [json.loads((out / f"train/{p}/config.json").read_text())["env"]["seed"] for p in pols] == [0, 1, 2, 3, 4]
    trav = json.loads((out / "traverse/bennett_seed3/results.json").read_text())
    assert trav["course"]["seed"] == COURSE_SEED and list(trav["runs"]) == ["bennett/forward"]
    assert (out / "select/bennett/policy/policy.pt").exists()
    wheel = json.loads((out / "wheel/results.json").read_text())
    assert len(wheel["cells"]) == 24 and wheel["meta"]["duration"] == 0.2
    report = (out / "report.md").read_text()
    assert "Preset `gpu`" in report and "5 policies per limb" in report and "policies per limb: bennett 5" in report
    assert "## Wheel-leg benchmark" in report and "## Best-of-K deployable policy" in report


ONE_EACH = """
policies = 1
[train.pretrain]
iterations = 0
""" + QUICK_CAPABILITY + """
[traverse]
plots = false
directions = ["forward"]
time_limit = 1.0
heldout_seeds = []
"""


@pytest.mark.slow
def test_two_trainings_at_once_train_what_one_at_a_time_trains(tmp_path):
    """jobs = 2 (the cpu preset's): the limbs train side by side, each in its own process on one thread,
    and each run's weights are the ones the same run trains alone on the machine's threads."""
    import torch

    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text(ONE_EACH)
    weights = {}
    runs = ("bennett_seed0", "planar_seed0")
    for jobs in (1, 2):
        c = load_study_config(preset="cpu", path=cfg_file, limbs="bennett,planar", iterations=1, envs=4, robots=1,
                              jobs=jobs)
        c["train"]["terrain"] = "flat"
        out = tmp_path / f"jobs{jobs}"
        s = _status(run_study(c, out))
        assert s["train/bennett_seed0"] == s["train/planar_seed0"] == "ran"
        nthread = {r: json.loads((out / f"train/{r}/config.json").read_text())["env"]["nthread"] for r in runs}
        assert set(nthread.values()) == ({1} if jobs == 2 else {0})  # 0: the config's one thread per core
        weights[jobs] = {r: torch.load(out / f"train/{r}/checkpoints/model_1.pt", weights_only=False) for r in runs}
        report = (out / "report.md").read_text()
        assert ("Up to 2 trainings ran at once" in report) == (jobs == 2)
        assert ("ran one after another" in report) == (jobs == 1)
        assert "one starting policy shared by all 1" in report  # no pre-training: the report says whose start
    for r in runs:
        for part in ("actor_state_dict", "critic_state_dict"):
            a, b = weights[1][r][part], weights[2][r][part]
            assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a), (r, part)
    with pytest.raises(BenchError, match="jobs = 0"):
        load_study_config(jobs=0)


SELECT_TINY = ONE_EACH.replace("policies = 1", "policies = 2") + """
[select]
enabled = true
course_seeds = [7]
"""


@pytest.mark.slow
def test_the_best_of_k_is_chosen_on_validation_courses_and_exported_apart_from_the_verdicts(tmp_path):
    """select.enabled with K = 2: both policies are scored on the validation course (never the benchmark's),
    the better is exported for deployment, and the benchmark still runs both (none is chosen for a verdict)."""
    cfg_file = tmp_path / "tiny.toml"
    cfg_file.write_text(SELECT_TINY)
    c = load_study_config(preset="cpu", path=cfg_file, limbs="bennett", iterations=1, envs=4, robots=2)
    c["train"]["terrain"] = "flat"
    out = tmp_path / "study"
    s = _status(run_study(c, out))
    pols = ["bennett_seed0", "bennett_seed1"]
    assert s == {"build/bennett": "ran", **{f"{st}/{p}": "ran" for st in ("train", "capability", "traverse") for p in pols},
                 "select/bennett": "ran", "report": "ran"}
    sel = json.loads((out / "select/bennett/selection.json").read_text())
    assert [x["policy"] for x in sel["candidates"]] == pols
    for x in sel["candidates"]:
        res = json.loads((out / f"select/bennett/{x['policy']}_course7/results.json").read_text())
        assert res["course"]["seed"] == 7
        assert x["completed"] == {"7": {"forward": res["runs"]["bennett/forward"]["summary"]["completed"]}}
    best = max(sel["candidates"], key=lambda x: x["total"])  # the first of a tie: max keeps the first
    assert sel["chosen"] == best["checkpoint"] and sel["exported"] == "select/bennett/policy"
    assert json.loads((out / "select/bennett/policy/config.json").read_text())["env"]["seed"] == best["training_seed"]
    for p in pols:  # the benchmark runs every policy
        trav = json.loads((out / f"traverse/{p}/results.json").read_text())
        assert trav["course"]["seed"] == COURSE_SEED and trav["runs"]["bennett/forward"]["policy"].endswith(
            f"train/{p}/checkpoints/model_1.pt")
    report = (out / "report.md").read_text()
    assert "## Best-of-K deployable policy (not used for any verdict)" in report
    assert "| bennett | `bennett_seed1` | 1 |" in report
    assert set(_status(run_study(c, out)).values()) == {"skipped"}


def test_the_choice_and_the_validation_courses(tmp_path):
    from linkforge.bench.selection import choose

    assert choose([3, 5, 5]) == 1 and choose([0, 0]) == 0 and choose([7]) == 0
    bad = tmp_path / "bad.toml"
    for toml, key in (("[select]\nenabled = 1\n", "enabled = 1"),
                      ("[select]\nenabled = true\ncourse_seeds = []\n", "course_seeds"),
                      ("[select]\ncourse_seeds = [7, 7]\n", "course_seeds"),
                      ("[select]\nenabled = true\ncourse_seeds = [0, 7]\n", "course seed 0 is one the benchmark"),
                      ("[select]\ncourse_seeds = [2]\n", "course seed 2 is one the benchmark")):
        bad.write_text(toml)
        with pytest.raises(BenchError, match=key):
            load_study_config(path=bad)
