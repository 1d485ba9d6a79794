"""The paper's repository's set-up as study configurations: each loads over the controlled study's
presets, the full one is exactly its single choices together, the robots it trains have what it says
(cut chain, masses, hard-clipped motors, speed clamp, commands), and the study runs under it end to end."""

import copy
import json

import mujoco
import numpy as np
import pytest
from click.testing import CliRunner

from linkforge.bench.errors import BenchError
from linkforge.bench.paper_setup import CHOICES, LIMBS, config_path
from linkforge.bench.presets import PRESETS, load_study_config
from linkforge.bench.training_stages import finetune_run, policies_of, pretrain_run, run_overrides
from linkforge.dicts import deep_merge
from linkforge.rl.config import DEFAULTS, load_config
from tests.bench.test_study import TINY

# the repository's URDFs as loaded (facts: Bennett 18.4 kg, planar 3.44 kg) and their joint limits
TOTAL = {"bennett": 18.379, "planar": 3.4433}
LIMITS = {"bennett": (20.0, 50.0), "planar": (5.0, 3.25)}


def _set_up(cfg):
    """What a config changes in the controlled study: its limbs and its train section."""
    return {"limbs": cfg["limbs"], "train": cfg["train"]}


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_each_configuration_is_the_controlled_study_plus_its_choices(preset):
    base = load_study_config(preset, limbs="bennett,planar")
    full = load_study_config(preset, config_path())
    merged = copy.deepcopy(base)
    for choice in CHOICES:
        one = load_study_config(preset, config_path(choice))
        assert one["limbs"] == list(LIMBS)
        assert {k: v for k, v in one.items() if k != "train"} == {k: v for k, v in base.items() if k != "train"}
        assert one["train"] != base["train"]
        merged["train"] = deep_merge(merged["train"], _diff(one["train"], base["train"]))
    assert _set_up(full) == _set_up(merged)  # the full set-up is its choices, nothing more
    assert {k: v for k, v in full.items() if k != "train"} == {k: v for k, v in base.items() if k != "train"}


def _diff(a: dict, b: dict) -> dict:
    out = {}
    for k, v in a.items():
        if isinstance(v, dict) and isinstance(b.get(k), dict):
            d = _diff(v, b[k])
            if d:
                out[k] = d
        elif b.get(k) != v:
            out[k] = v
    return out


def test_the_numbers_are_the_repositorys():
    cfg = load_study_config("cpu", config_path())
    for limb in LIMBS:
        ms = cfg["train"]["limb"][limb]["masses"]
        assert ms["base"] + 4 * (ms["hip"] + ms["link1"] + ms["link2"]) == pytest.approx(TOTAL[limb], abs=2e-3)
        c = cfg["train"]["limb"][limb]["control"]
        assert (c["effort_limit"], c["velocity_limit"]) == LIMITS[limb]
    scales = cfg["train"]["overrides"]["rewards"]["scales"]
    assert set(scales) == set(DEFAULTS["rewards"]["scales"])  # every term set: none of the legged base's tuning left
    assert (scales["termination"], scales["dof_pos_limits"], scales["stand_still"]) == (-1.05, -1.0, -0.1)
    for stage in (cfg["train"]["overrides"], cfg["train"]["pretrain"]["overrides"]):
        assert stage["commands"]["lin_vel_x"] == stage["commands"]["lin_vel_y"] == [-0.8, 0.8]


def test_a_typo_in_a_set_up_fails_at_load_in_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(config_path().read_text().replace("link1 = 0.28122", "lnk1 = 0.28122"))
    with pytest.raises(BenchError, match=r"train \(pretrain, bennett\): key 'masses.lnk1' is unknown"):
        load_study_config("cpu", bad)
    from linkforge.cli import cli

    res = CliRunner().invoke(cli, ["study", "--config", str(bad), "--out", str(tmp_path / "s")])
    assert res.exit_code == 2 and len(res.stderr.splitlines()) == 1 and res.stderr.startswith("linkforge:")
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize("limb", LIMBS)
def test_the_robot_trained_is_the_one_the_configuration_says(bench_cache, limb):
    from linkforge.rl.env import LinkforgeEnv
    from linkforge.rl.robot_setup import VelocityClamp

    cfg = load_study_config("cpu", config_path())
    pol = policies_of(cfg, limb)[0]
    for run in (pretrain_run(cfg, pol), finetune_run(cfg, pol)):
        over = deep_merge(run_overrides(cfg["train"], run), {"env": {"model": cfg["train"]["model"], "num_envs": 4,
                                                                     "nthread": 1}})
        env = LinkforgeEnv(load_config(limb, over), cache_dir=bench_cache)
        m = env.mj_model
        bodies = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(m.nbody)]
        assert "cut_chain" in env.robot_xml and not any(b.endswith(("_link3", "_link4")) for b in bodies)
        acts = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu)]
        assert m.nu == 12 and all(f"{leg}_knee" in acts for leg in ("FL", "FR", "RL", "RR"))
        assert m.body_mass[1:].sum() == pytest.approx(TOTAL[limb], abs=2e-3)
        effort, vel = LIMITS[limb]
        assert np.allclose(m.actuator_forcerange, [-effort, effort])
        # no torque-speed envelope: PD servos (fixed gain, affine bias), not dcmotors
        assert (m.actuator_gaintype == mujoco.mjtGain.mjGAIN_FIXED).all()
        assert (m.actuator_biastype == mujoco.mjtBias.mjBIAS_AFFINE).all()
        assert isinstance(env.backend, VelocityClamp) and env.backend.limit == vel
        assert env.cfg["commands"]["lin_vel_x"] == [-0.8, 0.8]
        env.step(__import__("torch").zeros(4, m.nu))


# the study tests' tiny budget, its top-level keys before the configuration's tables and its tables after them
TINY_TOP, TINY_TABLES = TINY[:TINY.index("[capability]")], TINY[TINY.index("[capability]"):]


@pytest.mark.slow
def test_the_study_runs_under_the_repository_set_up(tmp_path):
    """`linkforge study --config` with the full set-up at tiny size: K = 2 policies of Bennett and planar,
    one iteration per stage, every test, the report; each policy's saved config is the set-up's."""
    from linkforge.cli import cli

    tiny = tmp_path / "paper-tiny.toml"
    tiny.write_text(TINY_TOP + config_path().read_text() + TINY_TABLES.replace("[traverse]\n", "[traverse]\nplots = false\n"))
    out = tmp_path / "study"
    res = CliRunner().invoke(cli, ["study", "--config", str(tiny), "--iterations", "1", "--envs", "4",
                                   "--robots", "2", "--out", str(out)])
    assert res.exit_code == 0, res.stderr + res.stdout
    for limb in LIMBS:
        for seed in (0, 1):
            fine = json.loads((out / f"train/{limb}_seed{seed}/config.json").read_text())
            assert fine["env"]["model"] == "cut-chain"
            assert fine["control"]["effort_limit"] == LIMITS[limb][0]
            assert fine["masses"]["hip"] > 0 and fine["commands"]["lin_vel_x"] == [-0.8, 0.8]
            cap = json.loads((out / f"capability/{limb}_seed{seed}/results.json").read_text())
            assert cap["meta"]["mass"] == pytest.approx(TOTAL[limb], abs=2e-3)  # COT with the model's own mass
    assert not (out / "train" / "spherical_seed0").exists()
    report = (out / "report.md").read_text()
    assert "## The paper's claims" in report and "bennett 2, planar 2" in report
    # the comparison report reads the folder as a study of Bennett and planar: the seven claims, the set-up's column
    from linkforge.bench.paper_compare import CONTROLLED, render

    cmp = render({CONTROLLED: out, "paper-repository": out}, tmp_path / "cmp")
    assert cmp.split("## Which policies walk")[0].count("\n| ") == 1 + 7 and "`paper-repository` (`../study/report.md`)" in cmp
    assert "No claim appears under `paper-repository`" in cmp  # the same folder twice: nothing appears
    # a claim the Bennett-and-planar folder cannot judge says what it lacks, in both columns
    row = next(line for line in cmp.splitlines() if line.startswith("| Forward completion time"))
    assert row.count("**not measured**: needs forward runs of all three limbs") == 2, row


def test_a_claim_appears_when_the_set_up_shows_it_and_the_controlled_study_does_not(tmp_path):
    from linkforge.bench.claims import DIRECTION, NOT, REPRODUCED, UNMEASURED, Verdict
    from linkforge.bench.paper_compare import appearing, render

    def vs(*verdicts):
        return [Verdict(k, k, "", verdict=v) for k, v in zip("abcde", verdicts, strict=True)]

    ctrl = vs(NOT, DIRECTION, REPRODUCED, UNMEASURED, NOT)
    setup = vs(REPRODUCED, REPRODUCED, REPRODUCED, DIRECTION, NOT)
    assert appearing(ctrl, setup) == ["a", "b", "d"]  # stronger and shown; equal (c) and not shown (e) do not
    assert appearing(setup, ctrl) == []
    with pytest.raises(BenchError, match="needs the 'controlled' and 'paper-repository' studies"):
        render({"paper-repository": tmp_path}, tmp_path)
    with pytest.raises(BenchError, match="is not a study folder: it has no study.json"):
        render({"controlled": tmp_path, "paper-repository": tmp_path}, tmp_path)
