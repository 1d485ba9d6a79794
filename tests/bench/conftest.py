"""Fixtures for the benchmark tests: a policy from a real 1-iteration training run (until the
shipped policies exist the tests need one), and the model cache kept under tmp_path."""

import pytest

from tests.conftest import ROOT


@pytest.fixture(scope="session")
def bench_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("lf-cache")


@pytest.fixture(autouse=True)
def _cache_under_tmp(monkeypatch, bench_cache):
    # the RL scene builds robot models into LINKFORGE_CACHE; keep it out of the home directory
    monkeypatch.setenv("LINKFORGE_CACHE", str(bench_cache))


@pytest.fixture(scope="session")
def tiny_policy(tmp_path_factory, bench_cache):
    """A bennett policy: the shipped one when present, else one trained for 1 iteration here."""
    shipped = ROOT / "examples" / "policies" / "bennett"
    if shipped.exists():
        return shipped
    import os

    from linkforge.rl.runner import train

    old = os.environ.get("LINKFORGE_CACHE")
    os.environ["LINKFORGE_CACHE"] = str(bench_cache)
    try:
        out = tmp_path_factory.mktemp("run") / "bennett"
        train(limb="bennett", terrain="flat", envs=4, iterations=1, out=out)
    finally:
        if old is None:
            os.environ.pop("LINKFORGE_CACHE", None)
        else:
            os.environ["LINKFORGE_CACHE"] = old
    return out
