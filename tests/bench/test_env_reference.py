"""benchmarks/env_reference.py: the reference run really imports the reference commit's code, both
children time a walking env, and the verdict line has its documented form."""

import importlib.util
import math
import subprocess

import pytest

from tests.conftest import ROOT


def _bench():
    spec = importlib.util.spec_from_file_location("env_reference", ROOT / "benchmarks" / "env_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _has_commit(ref: str) -> bool:
    return subprocess.run(["git", "-C", str(ROOT), "cat-file", "-e", f"{ref}^{{commit}}"],
                          capture_output=True).returncode == 0


@pytest.mark.slow
def test_end_to_end_prints_the_verdict_from_children_that_import_the_code_they_are_given(capsys):
    b = _bench()
    if not _has_commit("3eede9f"):
        pytest.fail("the reference commit 3eede9f is not in this clone's history (a shallow clone?)")
    runs, exported, inner_run, inner_export = [], [], b.run_child, b.export_ref

    def recorded(pythonpath, *args):
        r = inner_run(pythonpath, *args)
        runs.append((pythonpath, r))
        return r

    def export(ref, into):
        inner_export(ref, into)
        # the reference's code, from before the declared terms
        exported.append(((into / "linkforge" / "__init__.py").exists(), (into / "linkforge" / "rl" / "mdp").exists()))

    b.run_child, b.export_ref = recorded, export
    assert b.main(["--rounds", "1", "--seconds", "0.3", "--envs", "8", "--terrains", "flat"]) == 0
    (ref_path, ref), (today_path, today) = runs
    assert exported == [(True, False)]
    assert ref["source"].startswith(str(ref_path)) and today["source"].startswith(str(ROOT / "linkforge"))
    assert today_path == ROOT
    for r in (ref, today):
        assert r["steps"] > 0 and math.isfinite(r["step_us"]) and 0 < r["outside_us"] < r["step_us"]
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("env vs 3eede9f: the env's own code moves the env/raw ratio by at most flat ")
    assert "points (within the bound of 2)" in last or "points (outside the bound of 2)" in last
