"""`linkforge build` writes atomically: a killed or refused build leaves no directory behind and an
existing directory is replaced only with --force."""

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import sigint_default

# mjcf first, then the slower formats: the kill at "writing mjcf" lands while the build still writes
ARGS = ["--type", "bennett", "--formats", "mjcf,open-chain,stl"]


def _cmd(out, *extra):
    return [sys.executable, "-m", "linkforge.cli", "build", *ARGS, "--out", str(out), *extra]


def _leftovers(parent, name):
    return sorted(p.name for p in parent.iterdir() if name in p.name)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL])
def test_killed_midway_leaves_no_directory(tmp_path, sig):
    out = tmp_path / "robot"
    killed = False
    for _ in range(3):  # the build may win the race; try again
        proc = subprocess.Popen(_cmd(out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                preexec_fn=sigint_default)
        for line in proc.stdout:  # progress lines go to stdout, so a refusal stays one stderr line
            if "writing" in line:  # inside the temporary directory now
                proc.send_signal(sig)
                killed = True
                break
        rc = proc.wait(timeout=120)
        if killed and rc != 0:
            break
        killed = False
        import shutil

        shutil.rmtree(out, ignore_errors=True)
    assert killed, "the build finished before it could be interrupted"
    assert not out.exists()
    left = _leftovers(tmp_path, "robot")
    if sig == signal.SIGINT:
        assert rc == 130
        assert left == [], left  # KeyboardInterrupt cleans the temporary directory up
    else:
        # SIGKILL cannot be caught: only hidden temporary siblings may remain, never `out`
        assert all(n.startswith(".robot.linkforge-staging-") for n in left), left
        # and the next build removes them
        r = subprocess.run(_cmd(out), capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        assert _leftovers(tmp_path, "robot") == ["robot"]


def test_refused_build_leaves_nothing(tmp_path):
    out = tmp_path / "robot"
    r = subprocess.run([sys.executable, "-m", "linkforge.cli", "build", "--type", "bennett", "--a", "0.02",
                        "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.startswith("linkforge: error:") and len(r.stderr.strip().splitlines()) == 1
    assert _leftovers(tmp_path, "robot") == []


def test_existing_directory_needs_force(tmp_path):
    out = tmp_path / "robot"
    r = subprocess.run(_cmd(out), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    (out / "extra.txt").write_text("inside a build: replaced with it")
    r = subprocess.run(_cmd(out), capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "--force" in r.stderr
    assert (out / "extra.txt").exists()
    t0 = time.time()
    r = subprocess.run(_cmd(out, "--force"), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert not (out / "extra.txt").exists()
    assert (out / "mjcf" / "robot.xml").is_file() and (out / "open_chain" / "mapping.json").is_file()
    assert (out / "manifest.json").stat().st_mtime >= t0 - 1
    assert _leftovers(tmp_path, "robot") == ["robot"]


def test_force_never_replaces_a_users_directory(tmp_path):
    """--force replaces only a linkforge output: a folder of the user's is refused, even the cwd."""
    user = tmp_path / "mine"
    user.mkdir()
    (user / "keep.txt").write_text("user data")
    for cwd, out in ((tmp_path, user), (user, ".")):
        r = subprocess.run(_cmd(out, "--force"), capture_output=True, text=True, timeout=120, cwd=cwd)
        assert r.returncode == 2, r.stderr
        assert len(r.stderr.splitlines()) == 1 and "did not write" in r.stderr
        assert sorted(os.listdir(user)) == ["keep.txt"] and (user / "keep.txt").read_text() == "user data"
    assert sorted(os.listdir(tmp_path)) == ["mine"]
