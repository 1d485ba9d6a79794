"""The sweep's config and command line: everything bad is one line and exit 2 before Ray starts or a file is
written; the walking criterion is benchmarks/train.py's."""

from __future__ import annotations

import importlib.util
import os
import socket

import pytest
from click.testing import CliRunner

from linkforge.sweep.config import DEFAULTS, load_sweep_config, plan
from linkforge.sweep.errors import SweepError
from tests.conftest import ROOT


def _cli(args, cwd):
    from linkforge.cli import cli

    os.chdir(cwd)
    res = CliRunner().invoke(cli, [str(a) for a in args])
    return res.exit_code, res.stdout, res.stderr


@pytest.fixture
def in_tmp(tmp_path):
    old = os.getcwd()
    yield tmp_path
    os.chdir(old)


def test_the_walking_criterion_is_benchmarks_train_py():
    spec = importlib.util.spec_from_file_location("lf_bench_train", ROOT / "benchmarks" / "train.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    w = DEFAULTS["walk"]
    assert (w["speed"], w["target"], w["max_falls"]) == (mod.SPEED, mod.TARGET, mod.MAX_FALLS)
    assert (w["seconds"], w["warmup"]) == (8.0, 2.0)  # measure(): evaluate(seconds=8 by default, warmup_s=2.0)


def test_flags_override_the_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[grid]\ntype = "planar"\na = [0.12, 0.134]\n[train]\nenvs = 64\n[evaluate]\nspeeds = [0.3]\n')
    cfg = load_sweep_config(f, types="bennett,planar,spherical", alpha="20:40:10", a=None, envs=8, iterations=3,
                            robots=2)
    assert cfg["grid"]["type"] == "bennett" and cfg["grid"]["anchors"] == ["planar", "spherical"]
    assert cfg["grid"]["alpha_deg"] == "20:40:10" and cfg["grid"]["a"] == [0.12, 0.134]
    assert cfg["train"]["envs"] == 8 and cfg["train"]["max_iterations"] == 3
    assert cfg["walk"]["robots"] == cfg["evaluate"]["robots"] == 2 and cfg["evaluate"]["speeds"] == [0.3]
    pts = plan(cfg)
    assert [p.slug for p in pts] == ["bennett-alpha20-a0.12", "bennett-alpha20-a0.134", "bennett-alpha30-a0.12",
                                     "bennett-alpha30-a0.134", "bennett-alpha40-a0.12", "bennett-alpha40-a0.134",
                                     "planar-preset", "spherical-preset"]


@pytest.mark.parametrize("toml,says", [
    ("[grid]\ngama = [1]\n", "'grid.gama' is unknown"),
    ("[trian]\nenvs = 4\n", "'trian' is unknown"),
    ("[train]\nenvs = 'many'\n", "train.envs"),
    ("[grid]\nalpha_deg = '50:10:10'\n", "below start"),
    ("[evaluate]\nspeeds = []\n", "empty"),
    ("[evaluate]\nwarmup = 9.0\n", "shorter than"),
    ("[train]\nterrain = 'course'\n", "train terrain"),
    ("[train]\noverrides = {rewards = {scales = {flying = 1.0}}}\n", "train overrides for bennett"),
    ("[train]\ninit_from = '/nonexistent/{type}'\n", "does not exist for the bennett designs"),
    ("[train]\ndevice = 'cuda'\n", "gpus-per-trial"),
    ("[grid]\nanchors = ['wheel']\n", "anchor = 'wheel' is unknown"),
])
def test_bad_config_file(tmp_path, toml, says):
    f = tmp_path / "s.toml"
    f.write_text(toml)
    with pytest.raises(SweepError) as e:
        plan(load_sweep_config(f))
    assert says in str(e.value)


def _userdir(ws):
    d = ws / "mine"
    d.mkdir()
    (d / "notes.txt").write_text("user data")
    return d


@pytest.mark.parametrize("args,says", [
    (["--alpha", ""], "none empty"),
    (["--alpha", "20,40", "--type", "planar"], "not a parameter of a planar loop"),
    (["--a", "0.01"], "grid point bennett a=0.01"),
    (["--type", "bennett,lava"], "type = 'lava' is unknown"),
    (["--motor", "V8"], "motor = 'V8' is unknown"),
    (["--address", "lava"], "address = 'lava' is invalid"),
    (["--address", "@freeport"], "cannot reach the Ray cluster"),
    (["--cpus-per-trial", "0"], "cpus-per-trial"),
    (["--robots", "0"], "robots"),
    (["--init-from", "@missing"], "does not exist"),
    (["--config", "@toml"], "is not valid TOML"),
    (["--out", "@userdir"], "linkforge did not write"),
    (["--out", "@file"], "is a file"),
])
def test_refusals_are_one_line_before_ray(in_tmp, args, says):
    import ray

    ws = in_tmp
    (ws / "a-file").write_text("mine")
    (ws / "t.toml").write_text("[grid\nx = ")
    with socket.socket() as sk:  # a port nothing listens on
        sk.bind(("127.0.0.1", 0))
        free = f"127.0.0.1:{sk.getsockname()[1]}"
    subs = {"@freeport": free, "@missing": str(ws / "nope"), "@toml": str(ws / "t.toml"), "@userdir": None, "@file": str(ws / "a-file")}
    argv = ["sweep", "--out", str(ws / "new"), "--envs", "4", "--iterations", "1"]
    for a in args:
        if a == "@userdir":
            a = str(_userdir(ws))
        argv.append(subs.get(a) or a)
    before = sorted(p.relative_to(ws) for p in ws.rglob("*"))
    rc, out, err = _cli(argv, ws)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2, (argv, rc, out, err)
    assert len(lines) == 1 and lines[0].startswith("linkforge: "), err
    assert says in lines[0], lines[0]
    assert sorted(p.relative_to(ws) for p in ws.rglob("*")) == before  # nothing written, no half a sweep
    assert not ray.is_initialized()


def test_help_names_the_engine(in_tmp):
    rc, out, _ = _cli(["sweep", "--help"], in_tmp)
    assert rc == 0 and "--address" in out and "--cpus-per-trial" in out and "Ray" in out


def test_trial_specs_device_and_ids(tmp_path):
    from linkforge.sweep.pipeline import trial_specs

    cfg = load_sweep_config(None, alpha="20,40")
    cpu = trial_specs(cfg, plan(cfg))
    assert [s["train"]["device"] for s in cpu] == ["cpu", "cpu"] and cpu[0]["train"]["backend"] == "mujoco"
    assert cpu[0]["init_from"].endswith("examples/policies/bennett") and cpu[0]["threads"] == 1
    gpu_cfg = load_sweep_config(None, alpha="20,40", gpus_per_trial=0.5, cpus_per_trial=2)
    gpu = trial_specs(gpu_cfg, plan(gpu_cfg))
    assert gpu[0]["train"]["device"] == "cuda" and gpu[0]["train"]["backend"] == "warp" and gpu[0]["threads"] == 2
    # an id is the design and what decides its result: a new device is a new trial, the Ray sizing is not
    assert cpu[0]["id"] != gpu[0]["id"] and cpu[0]["id"].startswith("bennett-alpha20-")
    again = trial_specs(load_sweep_config(None, alpha="20,40", cpus=1, retries=0), plan(cfg))
    assert [s["id"] for s in again] == [s["id"] for s in cpu]


def test_progress_state_counts_and_eta():
    import time

    from linkforge.sweep.engine import _state

    specs = [{"id": f"t{i}"} for i in range(5)]
    now = time.time()
    inflight = {"r1": ("t1", 1), "r2": ("t2", 2), "r3": ("t3", 1)}
    snap = {"t1": {"attempt": 1, "since": now - 30, "iteration": 4, "end": 10, "node_id": "n"},
            "t2": {"attempt": 1, "since": now - 50, "iteration": 9, "end": 10, "node_id": "n"}}  # an older attempt
    st = _state(specs, inflight, snap, done=1, failed=1, walls=[100.0], n_slots=2)
    assert (st["done"], st["failed"], st["running"], st["queued"]) == (1, 1, 1, 2)
    # two queued trials of 100 s and one running for 30 s of its 100, two at a time
    assert st["eta_s"] == pytest.approx((2 * 100 + 70) / 2, abs=1.0)
    assert st["trials"] == {"t1": {"iteration": 4, "end": 10, "node_id": "n"}}


def test_the_documented_toml_is_the_defaults(tmp_path):
    import tomllib

    text = (ROOT / "docs" / "sweep.md").read_text()
    block = text.split("## The sweep TOML", 1)[1].split("```toml\n", 1)[1].split("```", 1)[0]
    assert tomllib.loads(block) == DEFAULTS
    f = tmp_path / "documented.toml"
    f.write_text(block)
    assert load_sweep_config(f) == load_sweep_config(None)
