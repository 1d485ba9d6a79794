"""benchmarks/env_split.py: the parts it times are disjoint pieces of env.step (none negative, together no
more than env.step), the rollout call is timed inside the backend, and the state read is timed both ways."""

import importlib.util
import json

from tests.conftest import ROOT


def _bench():
    spec = importlib.util.spec_from_file_location("env_split", ROOT / "benchmarks" / "env_split.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_parts_split_env_step_and_the_state_read_is_timed_cold_and_warm(tmp_path, capsys):
    b = _bench()
    out = b.main(["--envs", "8", "--steps", "20", "--terrains", "flat", "--json", str(tmp_path / "s.json")])
    ms = out["flat"]
    assert json.loads((tmp_path / "s.json").read_text()) == out
    assert 0 < ms["rollout"] < ms["env.step"]
    parts = [p[0] for p in b.PARTS] + ["rest of env.step"]
    assert all(ms[p] >= 0 for p in parts), ms
    assert abs(sum(ms[p] for p in parts) + ms["rollout"] - ms["env.step"]) < 1e-9
    assert ms["state read"] > 0 and ms["rewards"] > 0 and ms["observations"] > 0
    assert ms["state read after a rollout"] > 0 and ms["state read repeated"] > 0
    assert abs(ms["own code budget at 95%"] - ms["rollout"] * (1 / 0.95 - 1)) < 1e-9
    assert "of raw physics leaves it" in capsys.readouterr().out
