"""Fixtures for the fuzz, corpus and kill suites: one build and one tiny training run per session,
the robot cache under pytest's temporary directory, and an in-process CLI runner."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from tests.fuzz.cases import Fixtures


def invoke(args, cwd: Path | None = None):
    """Run the CLI in this process: (exit code, stdout, stderr)."""
    from linkforge.cli import cli

    with contextlib.chdir(cwd or os.getcwd()):
        res = CliRunner().invoke(cli, [str(a) for a in args])
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        import traceback

        tb = "".join(traceback.format_exception(res.exception))
        return 1, res.stdout, res.stderr + "\nTraceback (in-process):\n" + tb
    return res.exit_code, res.stdout, res.stderr


@pytest.fixture(scope="session")
def fuzz_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz-cache")


@pytest.fixture(autouse=True)
def _cache_under_tmp(monkeypatch, fuzz_cache):
    monkeypatch.setenv("LINKFORGE_CACHE", str(fuzz_cache))
    monkeypatch.setenv("MUJOCO_GL", "osmesa")


@pytest.fixture(scope="session")
def fixtures(tmp_path_factory, fuzz_cache):
    os.environ["LINKFORGE_CACHE"] = str(fuzz_cache)
    return Fixtures(tmp_path_factory.mktemp("fuzz-fixtures"), invoke)
