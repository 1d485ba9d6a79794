"""A corpus of corrupted files, one per file kind linkforge reads and way of breaking it (truncate,
delete, NaN, wrong type, extra key): each is handed to the command that reads it, which must exit
2 with exactly one `linkforge:` line naming the file, no traceback, and no file changed.

File kinds: a build's design.json, manifest.json, MJCF (robot.xml and a mesh asset it loads), URDF,
closures.json, mapping.json, USD; a training TOML; a study TOML; a run's config.json; a training
checkpoint; a TorchScript policy.pt; a warm-start weights.pt.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from tests.fuzz.cases import SHIPPED, snapshot
from tests.fuzz.conftest import invoke


def truncate(p: Path):
    b = p.read_bytes()
    p.write_bytes(b[: len(b) // 2])


def delete(p: Path):
    p.unlink()


def empty(p: Path):
    p.write_bytes(b"")


def garbage(p: Path):
    p.write_bytes(b"\x80\x04\x95garbage\xff\x00" * 64)


def xml_nan(p: Path):
    t = p.read_text()
    t2 = re.sub(r'(pos|xyz)="[^"]*"', r'\1="0 NaN 0"', t, count=1)
    assert t2 != t
    p.write_text(t2)


def json_nan(p: Path):
    t = p.read_text()
    t2 = re.sub(r":\s*-?\d+\.\d+", ": NaN", t, count=1)
    assert t2 != t
    p.write_text(t2)


def json_wrong_type(p: Path):
    """The first number in the document becomes a string."""
    t = p.read_text()
    t2 = re.sub(r":\s*(-?\d+\.\d+)", r': "\1 m"', t, count=1)
    assert t2 != t
    p.write_text(t2)


def json_list(p: Path):
    p.write_text("[1, 2, 3]\n")


def design_extra_key(p: Path):
    d = json.loads(p.read_text())
    d["design"]["limb"]["foot_lenght"] = 0.2
    p.write_text(json.dumps(d))


def design_missing_key(p: Path):
    d = json.loads(p.read_text())
    del d["design"]["limb"]["loop"]["a"]
    p.write_text(json.dumps(d))


def design_bad_value(p: Path):
    d = json.loads(p.read_text())
    d["design"]["limb"]["loop"]["alpha_deg"] = -40.0
    p.write_text(json.dumps(d))


def config_extra_key(p: Path):
    d = json.loads(p.read_text())
    d["sim"]["dtt"] = 0.01
    p.write_text(json.dumps(d))


def config_wrong_type(p: Path):
    d = json.loads(p.read_text())
    d["env"]["num_envs"] = "many"
    p.write_text(json.dumps(d))


def torch_wrong_types(p: Path):
    import torch

    d = torch.load(p, weights_only=False)
    d["num_actions"] = "twelve"
    d["actor_state_dict"] = {"mlp.0.weight": torch.zeros(2, 2)}
    torch.save(d, p)


def torch_not_a_dict(p: Path):
    import torch

    torch.save([1, 2, 3], p)


def torch_missing_key(p: Path):
    import torch

    d = torch.load(p, weights_only=False)
    d.pop("env_cfg")
    torch.save(d, p)


TOMLS = {
    "truncated": "[train.algorithm]\nlearning_rate = ",
    "nan": "[sim]\ndt = nan\n",
    "wrong type": "[env]\nnum_envs = \"many\"\n",
    "extra key": "[rewards.scales]\ntraking_lin_vel = 1.0\n",
    "extra section": "[simm]\ndt = 0.01\n",
    "binary": "\udcff",
}
STUDY_TOMLS = {
    "truncated": "[traverse\nrobots = 3",
    "nan": "[traverse]\ntime_limit = nan\n",
    "wrong type": "[train]\nenvs = \"8\"\n",
    "extra key": "[traverse]\nrobot = 3\n",
    "bad override": "[train.overrides.sim]\ndt = \"fast\"\n",
}

# (name, what to copy: "build" | "run" | "policy", the file under it, mutation, command (DIR = the copy))
BUILD = [
    ("design.json", "design.json", [truncate, delete, empty, json_nan, json_wrong_type, json_list,
                                    design_extra_key, design_missing_key, design_bad_value]),
    ("manifest.json", "manifest.json", [truncate, garbage, json_list]),
    ("mjcf", "mjcf/robot.xml", [truncate, empty, xml_nan, garbage]),
    ("mjcf mesh", "mjcf/assets/link1_visual0.stl", [delete, empty]),
    ("urdf", "urdf/bennett_a45.urdf", [truncate, empty, xml_nan]),
    ("closures.json", "urdf/bennett_a45.closures.json", [truncate, garbage, json_nan, json_list]),
    ("mapping.json", "open_chain/mapping.json", [truncate, garbage, json_nan, json_list]),
    ("usd", "usd/bennett_a45.usda", [truncate, garbage]),
]
RUN = [
    ("run config.json", "config.json", [truncate, json_nan, config_extra_key, config_wrong_type, json_list]),
    ("checkpoint", "checkpoints/model_2.pt", [truncate, empty, garbage, torch_wrong_types, torch_not_a_dict,
                                              torch_missing_key]),
]
POLICY = [
    ("policy.pt", "policy.pt", [truncate, empty, garbage]),
    ("policy config.json", "config.json", [truncate, delete, json_nan, config_extra_key, config_wrong_type]),
]
WEIGHTS = [("weights.pt", "weights.pt", [truncate, garbage, torch_not_a_dict])]


def _params(table, slow=False):
    for kind, rel, muts in table:
        for m in muts:
            yield pytest.param(rel, m, id=f"{kind}-{m.__name__}", marks=[pytest.mark.slow] if slow else [])


def _assert_one_line(rc, err, ws, before, needle=None):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2, (rc, err[-3000:])
    assert "Traceback" not in err, err[-3000:]
    assert len(lines) == 1 and lines[0].startswith("linkforge: "), err
    if needle:
        assert needle in lines[0], (needle, lines[0])
    assert snapshot(ws) == before


@pytest.mark.parametrize("rel,mutate", list(_params(BUILD, slow=True)))
def test_corrupted_build_file(rel, mutate, fixtures, tmp_path):
    b = tmp_path / "b"
    shutil.copytree(fixtures.build(), b)
    mutate(b / rel)
    before = snapshot(tmp_path)
    rc, out, err = invoke(["check", str(b)], tmp_path)
    # the line names the file (design.json refusals may name the build's design key instead)
    _assert_one_line(rc, err, tmp_path, before, needle=None)
    assert Path(rel).name in err or "manifest.json" in err or "design" in err, err
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


# which commands read each run file (play and export-policy take the config from the checkpoint)
READERS = {"config.json": ["resume"], "checkpoints/model_2.pt": ["resume", "play", "export"]}


@pytest.mark.parametrize("rel,mutate,command", [
    pytest.param(*p.values, c, id=f"{p.id}-{c}", marks=p.marks) for p in _params(RUN, slow=True)
    for c in READERS[p.values[0]]])
def test_corrupted_run_file(rel, mutate, command, fixtures, tmp_path):
    r = tmp_path / "r"
    shutil.copytree(fixtures.run(), r)
    mutate(r / rel)
    args = {"resume": ["train", "--resume", "--out", str(r)], "play": ["play", str(r), "--seconds", "0.1"],
            "export": ["export-policy", str(r)]}[command]
    before = snapshot(tmp_path)
    rc, out, err = invoke(args, tmp_path)
    _assert_one_line(rc, err, tmp_path, before, needle=Path(rel).name)


@pytest.mark.parametrize("rel,mutate", list(_params(POLICY)))
def test_corrupted_policy_folder(rel, mutate, tmp_path):
    p = tmp_path / "pol"
    shutil.copytree(SHIPPED / "bennett", p)
    mutate(p / rel)
    before = snapshot(tmp_path)
    rc, out, err = invoke(["play", str(p), "--seconds", "0.1"], tmp_path)
    _assert_one_line(rc, err, tmp_path, before, needle=Path(rel).name)


@pytest.mark.parametrize("rel,mutate", list(_params(WEIGHTS)))
def test_corrupted_warm_start_weights(rel, mutate, tmp_path):
    p = tmp_path / "pol"
    shutil.copytree(SHIPPED / "bennett", p)
    mutate(p / rel)
    before = snapshot(tmp_path)
    rc, out, err = invoke(["train", "--init-from", str(p), "--out", str(tmp_path / "r")], tmp_path)
    _assert_one_line(rc, err, tmp_path, before, needle=Path(rel).name)


@pytest.mark.parametrize("name", list(TOMLS))
def test_corrupted_training_toml(name, tmp_path):
    cfg = tmp_path / "cfg.toml"
    if name == "binary":
        cfg.write_bytes(b"\xff\xfe\x00[sim]")
    else:
        cfg.write_text(TOMLS[name])
    before = snapshot(tmp_path)
    rc, out, err = invoke(["train", "--config", str(cfg), "--out", str(tmp_path / "r")], tmp_path)
    _assert_one_line(rc, err, tmp_path, before, needle="cfg.toml")
    if name == "extra key":
        assert "did you mean 'tracking_lin_vel'?" in err
    if name == "extra section":
        assert "did you mean 'sim'?" in err


@pytest.mark.parametrize("name", list(STUDY_TOMLS))
def test_corrupted_study_toml(name, tmp_path):
    cfg = tmp_path / "study.toml"
    cfg.write_text(STUDY_TOMLS[name])
    before = snapshot(tmp_path)
    rc, out, err = invoke(["study", "--config", str(cfg), "--out", str(tmp_path / "s")], tmp_path)
    _assert_one_line(rc, err, tmp_path, before, needle="study.toml")
    if name == "extra key":
        assert "did you mean 'robots'?" in err
