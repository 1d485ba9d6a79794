"""Fixtures for the fuzz, corpus and kill suites: one build and one tiny training run per session,
and an in-process CLI runner (the robot cache is the session's own, set by tests/conftest.py)."""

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
def fixtures(tmp_path_factory):
    # the robot cache is the session's own (tests/conftest.py sets LINKFORGE_CACHE before any test runs)
    return Fixtures(tmp_path_factory.mktemp("fuzz-fixtures"), invoke)
