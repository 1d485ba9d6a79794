"""Robot models for the rl tests are built once per session under pytest's temporary directory."""

import pytest


@pytest.fixture(scope="session")
def robot_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("rl_robots")
