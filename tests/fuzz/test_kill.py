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


def _kill_at(cmd, marker: str, nth: int, extra: float, sig, env, cwd, stream="stdout"):
    """Start cmd, wait for the nth line holding `marker` on `stream`, sleep `extra` s, send sig."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=cwd)
    seen = 0
    for line in getattr(p, stream):
        if marker in line:
            seen += 1
            if seen == nth:
                time.sleep(extra)
                p.send_signal(sig)
                break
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
@pytest.mark.parametrize("seed", [0, 1])
def test_killed_build_leaves_nothing_partial(tmp_path, env, sig, seed):
    out = tmp_path / "robot"
    rng = random.Random(seed)
    # a random progress line of the build (meshing, assembling, writing each format), then a random wait
    nth, extra = rng.randint(1, 3), rng.uniform(0.0, 0.2)
    args = ["build", "--formats", "mjcf,open-chain,urdf", "--out", out]
    rc, _, err = _kill_at(_linkforge(*args), "  ", nth, extra, sig, env, tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir() if p.name != "cache")
    assert rc != 0, "the build finished before the kill"
    assert not out.exists(), names
    if sig == signal.SIGTERM:
        assert rc == 143, (rc, err)
        assert names == [], names  # cleaned up on the way out
        assert err.strip() == "linkforge: terminated", err
    else:
        assert all(n.startswith(".robot.linkforge-staging-") for n in names), names
    # the next build succeeds and leaves exactly its output
    r = subprocess.run(_linkforge(*args),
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


@pytest.fixture(scope="module")
def warm_cache(tmp_path_factory):
    """The robot model cache, built once by a 1-iteration run (so kills land in training)."""
    cache = tmp_path_factory.mktemp("kill-cache")
    env = dict(os.environ, LINKFORGE_CACHE=str(cache), MUJOCO_GL="osmesa")
    r = subprocess.run(_linkforge("train", "--envs", "2", "--iterations", "1", "--threads", "1", "--quiet",
                                  "--out", cache / "warm"), env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return cache


@pytest.mark.parametrize("sig,seed", [(signal.SIGKILL, 0), (signal.SIGTERM, 1)])
def test_killed_training_resumes(tmp_path, warm_cache, sig, seed):
    env = dict(os.environ, LINKFORGE_CACHE=str(warm_cache), MUJOCO_GL="osmesa")
    run = tmp_path / "run"
    args = ["train", "--envs", "4", "--iterations", "6", "--save-interval", "1", "--threads", "1", "--quiet",
            "--out", run]
    # after the start line (robots, actions, observations), at a random moment of the 6 iterations
    rc, _, err = _kill_at(_linkforge(*args), "robots,", 1, random.Random(seed).uniform(0.0, 2.0), sig, env,
                          tmp_path, stream="stderr")
    if rc != 0:
        if sig == signal.SIGTERM:
            assert rc == 143, (rc, err)
        # the run directory appears only once the robot is built: it holds a valid config
        json.loads((run / "config.json").read_text())
        _loadable_checkpoints(run)  # every complete checkpoint loads
        if sig == signal.SIGTERM:
            assert not list(run.rglob("*.tmp*")), list(run.rglob("*.tmp*"))
    resume = (run / "checkpoints").is_dir() and any((run / "checkpoints").glob("model_*.pt"))
    r = subprocess.run(_linkforge(*args, *(["--resume"] if resume else [])), capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    assert max(_loadable_checkpoints(run)) == 6
    assert not list(run.rglob("*.tmp*")), list(run.rglob("*.tmp*"))


@pytest.mark.parametrize("sig,seed", [(signal.SIGKILL, 2), (signal.SIGTERM, 3)])
def test_killed_benchmark_leaves_nothing_partial(tmp_path, warm_cache, sig, seed):
    """A traverse benchmark killed at a random moment after it started leaves no output directory (only, after
    SIGKILL, a staging folder the next run removes), and the rerun writes the whole result."""
    env = dict(os.environ, LINKFORGE_CACHE=str(warm_cache), MUJOCO_GL="osmesa")
    out = tmp_path / "bench"
    args = ["bench", "traverse", "--limbs", "bennett", "--policy", f"bennett={warm_cache / 'warm'}", "--robots", "2",
            "--direction", "forward", "--time-limit", "2", "--out", out]
    # after its first progress line (the benchmark has started), a random moment later
    rc, _, err = _kill_at(_linkforge(*args), "  ", 1, random.Random(seed).uniform(0.0, 1.5), sig, env, tmp_path,
                          stream="stderr")
    names = sorted(n.name for n in tmp_path.iterdir())
    # all or nothing: either the output is not there, or it is whole (the kill came after it was moved into place)
    if rc != 0 and not out.exists():
        if sig == signal.SIGTERM:
            assert rc == 143 and "linkforge: terminated" in err, (rc, err[-2000:])
            assert names == [], names
        else:
            assert all(n.startswith(".bench.linkforge-staging-") for n in names), names
        r = subprocess.run(_linkforge(*args), capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600)
        assert r.returncode == 0, r.stderr[-2000:]
    assert sorted(n.name for n in tmp_path.iterdir()) == ["bench"]
    assert {n.name for n in out.iterdir()} == {"results.json", "results.csv", "trajectories.png", "speed.png",
                                               "cot.png", "report.md"}
    json.loads((out / "results.json").read_text())


# one policy per limb, pre-trained and fine-tuned, a one-speed capability test and no held-out seeds: the
# study's stages are build, pretrain, train, capability, traverse and report, the kinds the kill below picks
# among (the cpu preset's other policies and held-out courses are stages of the same kinds, and cost more)
STUDY_TOML = """
policies = 1
[capability]
speeds = [0.4]
matched_speeds = [0.4]
warmup = 0.2
duration = 0.4
[train]
terrain = "flat"
[traverse]
plots = false
directions = ["forward"]
time_limit = 1.0
heldout_seeds = []
"""


@pytest.mark.parametrize("sig,seed", [(signal.SIGKILL, 4), (signal.SIGTERM, 5)])
def test_killed_study_resumes_to_the_end(tmp_path, warm_cache, sig, seed):
    """A study killed at a random moment resumes: the rerun finishes every stage, and every stage it keeps
    is one that had completed (its outputs load)."""
    env = dict(os.environ, LINKFORGE_CACHE=str(warm_cache), MUJOCO_GL="osmesa")
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(STUDY_TOML)
    out = tmp_path / "study"
    args = ["study", "--config", cfg, "--limbs", "bennett", "--iterations", "1", "--envs", "4", "--robots", "2",
            "--out", out]
    # at a random stage (build, pretrain, train, capability, traverse), a random moment after it started
    rng = random.Random(seed)
    rc, _, err = _kill_at(_linkforge(*args), ": running", rng.randint(1, 5), rng.uniform(0.0, 1.0), sig, env,
                          tmp_path, stream="stderr")
    if sig == signal.SIGTERM and rc != 0 and "study finished" not in err:
        assert rc == 143, (rc, err)
    r = subprocess.run(_linkforge(*args), capture_output=True, text=True, env=env, cwd=tmp_path, timeout=900)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (out / "report.md").is_file() and (out / "traverse" / "bennett_seed0" / "results.json").is_file()
    json.loads((out / "traverse" / "bennett_seed0" / "results.json").read_text())
    for stage in ("pretrain", "train"):
        assert (out / stage / "bennett_seed0" / "checkpoints" / "model_1.pt").is_file()
    assert not [q for q in out.rglob("*") if ".linkforge-staging-" in q.name or q.name.endswith(".part")]
