"""Fixtures for the sweep tests: one small local Ray per module that needs it (2 CPUs, no dashboard, an 80 MB object
store), and tiny sweep configs (4 robots, 1-3 PPO iterations, 1-2 robots measured for 2-3 s).

The robot models are built into the session's cache (tests/conftest.py sets LINKFORGE_CACHE before Ray starts, so the
Ray workers inherit it)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

TINY = """
[grid]
type = "bennett"
alpha_deg = {alphas}

[train]
envs = 4
max_iterations = {iterations}
eval_every = {every}

[walk]
robots = 1
seconds = 2.0
warmup = 1.0
target = {target}

[evaluate]
robots = {robots}
seconds = 3.0
warmup = 1.0
speeds = [0.8]

[ray]
cpus_per_trial = 1
retries = {retries}
"""


def tiny_config(tmp_path: Path, alphas=(30,), iterations=1, every=20, target=0.6, robots=2, retries=1) -> Path:
    p = tmp_path / "sweep.toml"
    p.write_text(TINY.format(alphas=list(alphas), iterations=iterations, every=every, target=target, robots=robots,
                             retries=retries))
    return p


@pytest.fixture(scope="module")
def local_ray():
    """A 2-CPU Ray on this machine for the module's sweeps (the engine joins it and leaves it running)."""
    import ray

    assert os.environ.get("LINKFORGE_CACHE"), "tests/conftest.py sets the session's robot cache"
    ray.init(num_cpus=2, include_dashboard=False, object_store_memory=80 << 20, log_to_driver=False,
             logging_level="WARNING")
    yield ray
    ray.shutdown()
