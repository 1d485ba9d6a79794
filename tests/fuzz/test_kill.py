"""Kill tests: SIGKILL or SIGTERM a build and a tiny training run at random points, then assert that
nothing partial is left (no half-written output, no stray temporary file the next run keeps) and
that the next run succeeds. SIGTERM is caught (exit 143) and cleans up; SIGKILL cannot be, so the
next run removes what it left."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow


def _linkforge(*args, cwd=None):
    return [sys.executable, "-m", "linkforge.cli", *map(str, args)]


def _kill_after(cmd, delay: float, sig, env, cwd):
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=cwd)
    try:
        p.wait(timeout=delay)
    except subprocess.TimeoutExpired:
        p.send_signal(sig)
    out, err = p.communicate(timeout=300)
    return p.returncode, out, err


@pytest.fixture
def env(tmp_path):
    return dict(os.environ, LINKFORGE_CACHE=str(tmp_path / "cache"), MUJOCO_GL="osmesa")


def _build_ok(out: Path) -> None:
    man = json.loads((out / "manifest.json").read_text())
    for f in man["files"]:
        assert (out / f["path"]).is_file(), f["path"]


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_killed_build_leaves_nothing_partial(tmp_path, env, sig, seed):
    out = tmp_path / "robot"
    delay = random.Random(seed).uniform(0.5, 4.0)  # import, meshing, writing: a build takes ~3-5 s here
    rc, _, err = _kill_after(_linkforge("build", "--out", out), delay, sig, env, tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir() if p.name != "cache")
    if rc == 0:
        _build_ok(out)
    else:
        assert not out.exists(), names
        if sig == signal.SIGTERM:
            assert rc in (143, -15), (rc, err)
            assert names == [], names  # cleaned up on the way out
            assert err.strip() in ("", "linkforge: terminated"), err
        else:
            assert all(n.startswith(".robot.linkforge-staging-") for n in names), names
    # the next build succeeds and leaves exactly its output
    r = subprocess.run(_linkforge("build", "--out", out, *(["--force"] if out.exists() else [])),
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    _build_ok(out)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "cache") == ["robot"]


def _loadable_checkpoints(run: Path) -> list[int]:
    import torch

    its = []
    for ck in sorted((run / "checkpoints").glob("model_*.pt")):
        d = torch.load(ck, weights_only=False, map_location="cpu")
        its.append(int(d["iter"]))
    return its


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
@pytest.mark.parametrize("seed", [0, 1])
def test_killed_training_resumes(tmp_path, env, sig, seed):
    run = tmp_path / "run"
    args = ["train", "--envs", "4", "--iterations", "4", "--save-interval", "1", "--threads", "1", "--quiet",
            "--out", run]
    # warm the robot cache so that the kill lands in training, not in the first robot build
    subprocess.run(_linkforge("train", "--envs", "2", "--iterations", "1", "--threads", "1", "--quiet",
                              "--out", tmp_path / "warm"), env=env, cwd=tmp_path, capture_output=True, timeout=600)
    delay = random.Random(seed).uniform(2.0, 9.0)
    t0 = time.time()
    rc, _, err = _kill_after(_linkforge(*args), delay, sig, env, tmp_path)
    if rc != 0:
        if sig == signal.SIGTERM:
            assert rc in (143, -15), (rc, err)
        if run.exists():  # a run directory exists only once training started: it holds a valid config
            json.loads((run / "config.json").read_text())
            _loadable_checkpoints(run)  # every complete checkpoint loads
            if sig == signal.SIGTERM:
                assert not list(run.rglob("*.tmp*")), list(run.rglob("*.tmp*"))
    resume = (run / "checkpoints").is_dir() and any((run / "checkpoints").glob("model_*.pt"))
    r = subprocess.run(_linkforge(*args, *(["--resume"] if resume else [])), capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=600)
    assert r.returncode == 0, (time.time() - t0, r.stderr[-2000:])
    assert max(_loadable_checkpoints(run)) == 4
    assert not list(run.rglob("*.tmp*")), list(run.rglob("*.tmp*"))
