"""A 2-robot, few-second traverse run through the real RL env that writes every output, and the CLI."""

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from linkforge.bench.errors import BenchError
from linkforge.bench.traverse import run_traverse
from linkforge.paths import shown
from linkforge.terrain.course import COURSE_SEED, CourseSpec, build_course, heights_sha256
from tests.conftest import ROOT


@pytest.mark.slow
def test_two_robot_run_writes_all_outputs(tmp_path, tiny_policy, bench_cache):
    out = tmp_path / "t"
    res = run_traverse(limbs=["bennett"], policies={"bennett": tiny_policy}, robots=2,
                       directions=["forward", "sideways"], seed=3, out=out, time_limit=2.0,
                       cache_dir=bench_cache)
    names = {p.name for p in out.iterdir()}
    assert names == {"results.json", "results.csv", "trajectories.png", "speed.png", "cot.png", "report.md"}
    doc = json.loads((out / "results.json").read_text())
    assert doc == json.loads(json.dumps(res))
    for d in ("forward", "sideways"):
        run = doc["runs"][f"bennett/{d}"]
        assert 3.0 < run["mass"] < 5.0  # the model's mass, a 3.8 kg-class robot
        assert run["dt"] == pytest.approx(0.02)
        assert len(run["robots"]) == 2
        # a shipped policy by its repository path, any other relative to the results' folder
        assert run["policy"] == shown(tiny_policy, out) and not os.path.isabs(run["policy"])
        for r in run["robots"]:
            assert r["energy"] > 0 and np.isfinite(r["energy"])  # the motors work even standing
            assert len(r["trajectory"]) >= 2 and r["trajectory"][0] == [0.0, 0.0]
            assert sum(b["energy"] for b in r["blocks"].values()) == pytest.approx(r["energy"], rel=1e-9)
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert {r["direction"] for r in rows} == {"forward", "sideways"}
    assert "| claim | paper | this run | holds for | verdict |" in (out / "report.md").read_text()
    # the course is the committed one, whatever the simulation seed (3 here)
    assert doc["meta"]["course_seed"] == doc["course"]["seed"] == COURSE_SEED
    assert doc["course"]["heights_sha256"] == heights_sha256(build_course())
    assert f"simulation seed 3, course seed {COURSE_SEED} " in (out / "report.md").read_text()
    with pytest.raises(BenchError, match="already exists"):
        run_traverse(limbs=["bennett"], policies={"bennett": tiny_policy}, robots=1, out=out, time_limit=0.1)


@pytest.mark.parametrize("args,msg", [
    (["--limbs", "hexapod"], "limb = 'hexapod' is unknown"),
    (["--robots", "0"], "robots = 0 is invalid"),
    (["--policy", "bennett"], "write LIMB=PATH"),
    (["--policy", "bennett=/nonexistent/policy", "--limbs", "bennett"], "does not exist"),
    (["--policy", "planar=/x", "--limbs", "bennett"], "not in --limbs"),
    (["--course-seed", "-1"], "course-seed = -1 is invalid"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, args, msg):
    p = subprocess.run([sys.executable, "-m", "linkforge.cli", "bench", "traverse", *args, "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and msg in lines[0], p.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_course_seed_option_builds_another_surface_and_says_so(tmp_path, tiny_policy, bench_cache):
    out = tmp_path / "s7"
    p = subprocess.run([sys.executable, "-m", "linkforge.cli", "bench", "traverse", "--limbs", "bennett", "--policy",
                        f"bennett={tiny_policy}", "--robots", "1", "--direction", "forward", "--time-limit", "0.2",
                        "--course-seed", "7", "--no-plots", "--out", str(out)], capture_output=True, text=True, cwd=ROOT,
                       timeout=300, env={**os.environ, "LINKFORGE_CACHE": str(bench_cache)})
    assert p.returncode == 0, p.stderr
    doc = json.loads((out / "results.json").read_text())
    assert doc["meta"]["course_seed"] == doc["course"]["seed"] == 7 and doc["meta"]["seed"] == 0
    assert doc["course"]["heights_sha256"] == heights_sha256(build_course(CourseSpec(seed=7)))
    assert doc["course"]["heights_sha256"] != heights_sha256(build_course())
    assert "simulation seed 0, course seed 7 " in (out / "report.md").read_text()
    # --no-plots: the same results and report, no figures
    assert {f.name for f in out.iterdir()} == {"results.json", "results.csv", "report.md"}
