"""Bad arguments to train / play / export-policy: one stderr line and exit code 2, never a traceback."""

import os
import subprocess
import sys

import pytest
from click.testing import CliRunner

from linkforge.cli import cli
from tests.conftest import ROOT

CASES = [
    (["train", "--limb", "hexapod", "--out", "{tmp}/r"], "hexapod"),
    (["train", "--envs", "0", "--out", "{tmp}/r"], "envs"),
    (["train", "--iterations", "0", "--out", "{tmp}/r"], "iterations"),
    (["train", "--resume", "--out", "{tmp}/missing"], "missing"),
    (["play", "{tmp}/missing"], "missing"),
    (["export-policy", "{tmp}/missing"], "missing"),
    (["train", "--device", "cuda", "--envs", "2", "--iterations", "1", "--out", "{tmp}/r2"], "device"),
]


@pytest.mark.parametrize("args,needle", CASES)
def test_bad_arguments_exit_2_with_one_line(args, needle, tmp_path, monkeypatch):
    monkeypatch.setenv("LINKFORGE_CACHE", str(tmp_path / "cache"))
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    res = CliRunner().invoke(cli, argv)
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("linkforge: error:") and needle in lines[0]
    assert not (tmp_path / "r2").exists()  # refused before anything is written


def test_real_process_exit_code(tmp_path):
    p = subprocess.run([sys.executable, "-m", "linkforge.cli", "train", "--envs", "0", "--out", str(tmp_path / "r")],
                       capture_output=True, text=True, cwd=ROOT, timeout=120,
                       env={**os.environ, "LINKFORGE_CACHE": str(tmp_path / "cache")})
    assert p.returncode == 2
    assert p.stderr.strip().count("\n") == 0 and "envs" in p.stderr and "Traceback" not in p.stderr
