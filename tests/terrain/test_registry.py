"""One terrain registry for rl and bench: names and roles, building by name, the rl layer refusing
benchmark terrains and removed names with a clear error, and the layering (terrain below rl and
bench, rl never importing bench)."""

import ast
import subprocess
import sys

import numpy as np
import pytest

from linkforge.terrain import TerrainError, build, get, names, require_training, training_terrain
from tests.conftest import ROOT


def test_names_and_roles():
    assert names("train") == ("flat", "rough", "course-types")
    assert names("test") == ("course", "wheel-tile")
    assert set(names()) == set(names("train")) | set(names("test"))
    for n in names():
        assert get(n).summary and get(n).role in ("train", "test")


def test_build_by_name_and_bad_names():
    assert build("flat").flat
    assert build("course", direction="sideways").name == "course_sideways"
    assert build("wheel-tile", kind="stairs_up", difficulty=0.2).name == "wheel_stairs_up"
    with pytest.raises(TerrainError, match=r"'traverse' is unknown: choose one of flat, rough, course-types, course"):
        build("traverse")
    with pytest.raises(TerrainError, match=r"parameter = 'slope' is unknown: valid are levels, columns"):
        build("course-types", slope=0.3)


def test_training_refuses_benchmark_terrains():
    for n in names("train"):
        assert require_training(n).role == "train"
    with pytest.raises(TerrainError, match=r"'course' is a benchmark terrain, held out from training: "
                                           r"choose one of flat, rough, course-types"):
        require_training("course")
    with pytest.raises(TerrainError, match=r"'traverse' is unknown: choose one of flat, rough, course-types$"):
        require_training("traverse")


def test_rl_config_reads_the_registry():
    from linkforge.rl.config import ConfigError, load_config
    from linkforge.rl.env import terrain_from_cfg

    for kind in ("traverse", "course", "wheel-tile"):
        with pytest.raises(ConfigError, match=rf"terrain = '{kind}' .*choose one of flat, rough, course-types"):
            load_config("bennett", {"terrain": {"kind": kind}})
    cfg = load_config("bennett", {"terrain": {"kind": "course-types", "levels": 3, "columns": 5, "seed": 4}})
    t = terrain_from_cfg(cfg["terrain"])
    assert (t.name, t.levels, t.types) == ("course-types", 3, 5)
    np.testing.assert_array_equal(t.heights, build("course-types", levels=3, columns=5, seed=4).heights)
    # the rest of the section (curriculum, height samples, friction) configures the env, not the terrain
    assert training_terrain(cfg["terrain"]).heights.shape == t.heights.shape
    assert terrain_from_cfg(load_config("bennett")["terrain"]).flat
    cfg["terrain"]["kind"] = "course"  # a config edited after validation still cannot train on the course
    with pytest.raises(ConfigError, match="held out"):
        terrain_from_cfg(cfg["terrain"])


def test_cli_refuses_a_removed_terrain_in_one_line(tmp_path):
    p = subprocess.run([sys.executable, "-m", "linkforge.cli", "train", "--terrain", "traverse", "--out",
                        str(tmp_path / "run")], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "'traverse' is not one of 'flat', 'rough', 'course-types'" in lines[0], p.stderr
    assert not (tmp_path / "run").exists()


def _imports(pkg: str) -> dict[str, set[str]]:
    """{module file: the linkforge modules it imports} for every module under linkforge/<pkg>."""
    out = {}
    for f in sorted((ROOT / "linkforge" / pkg).rglob("*.py")):
        mods = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                mods.add(node.module)
            elif isinstance(node, ast.Import):
                mods |= {a.name for a in node.names}
        out[str(f.relative_to(ROOT))] = {m for m in mods if m.split(".")[0] == "linkforge"}
    return out


def test_layering_terrain_below_rl_and_bench():
    for f, mods in _imports("rl").items():
        assert not {m for m in mods if m.startswith("linkforge.bench")}, f"{f} imports {mods}"
    for f, mods in _imports("terrain").items():
        above = {m for m in mods if not (m.startswith("linkforge.terrain") or m == "linkforge.errors")}
        assert not above, f"{f} imports {above}"
    # and the old homes are gone: one place for each terrain
    assert not (ROOT / "linkforge" / "rl" / "terrain.py").exists()
    assert not (ROOT / "linkforge" / "bench" / "course.py").exists()
