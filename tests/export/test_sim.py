"""`linkforge sim pybullet DIR` without a display runs DIRECT and says so in one line."""

import os
import subprocess
import sys


def test_sim_pybullet_headless(builds):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run([sys.executable, "-m", "linkforge.cli", "sim", "pybullet", str(builds("bennett"))],
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if "no display" in ln]
    assert len(lines) == 1 and "DIRECT" in lines[0] and "4 loops closed" in lines[0], r.stderr


def test_sim_pybullet_refuses_a_directory_without_urdf(tmp_path):
    import json

    from linkforge.design import design

    (tmp_path / "design.json").write_text(json.dumps({"design": design().to_dict()}))
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run([sys.executable, "-m", "linkforge.cli", "sim", "pybullet", str(tmp_path)],
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert len(r.stderr.splitlines()) == 1 and "no simulator model" in r.stderr, r.stderr
