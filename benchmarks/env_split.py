"""Where env.step's time goes between the physics: each part's wall time per policy step, measured in the
env's own loop (walking, the training config, the shipped Bennett policy acting, as benchmarks/env.py),
and the state read timed twice more: right after a rollout call and again at once, warm. The figure: the own
code's time per step, and its ratio to the time the env's target (95% of raw physics, benchmarks/env.py)
leaves it beside this loop's rollout call.

The parts: the rollout call itself, the backend's copies around it, the motors' read-out (torque, speed,
energy), the state read (`_refresh`, again after resets), rewards, observations, terminations, resets,
and the rest of env.step (actions, commands, buffers). The read after a rollout against the same read
repeated shows how much slower the env's Python runs once the rollout's threads had the cores: the env's
own code costs more inside its loop than the same code timed on its own.

    .venv/bin/python benchmarks/env_split.py [--envs 256] [--steps 400] [--terrains flat,rough] [--json out]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import torch

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv
from linkforge.rl.policy import load_policy

POLICY = Path(__file__).resolve().parents[1] / "examples" / "policies" / "bennett"
OBS = 48  # the shipped policy's observations (height samples follow them)
TARGET = 0.95  # benchmarks/env.py's target: env.step at this share of raw physics
# (label, owner attribute path on the env, method): the timed parts, outermost first
PARTS = (("motor read-out", "actuators", "advance"), ("backend copies", "backend", "step"),
         ("state read", "", "_refresh"), ("rewards", "", "_compute_reward"),
         ("observations", "", "_compute_observations"), ("terminations", "", "_check_termination"),
         ("resets", "", "reset_idx"))


class _Pool:
    """The backend's rollout pool, timing each call."""

    def __init__(self, pool, clock):
        self.pool, self.clock = pool, clock

    def rollout(self, *a, **k):
        w = time.perf_counter()
        try:
            return self.pool.rollout(*a, **k)
        finally:
            self.clock["rollout"] += time.perf_counter() - w

    def close(self):
        self.pool.close()


def _timed(obj, name, key, clock):
    inner = getattr(obj, name)

    def call(*a, **k):
        w = time.perf_counter()
        try:
            return inner(*a, **k)
        finally:
            clock[key] += time.perf_counter() - w

    setattr(obj, name, call)


def split(env: LinkforgeEnv, policy, steps: int) -> dict:
    """ms per env.step of each part (exclusive: a part less the parts inside it) and of env.step."""
    clock = dict.fromkeys(["rollout", "env.step"] + [p[0] for p in PARTS], 0.0)
    env.backend.pool = _Pool(env.backend.pool, clock)
    for label, owner, name in PARTS:
        _timed(getattr(env, owner) if owner else env, name, label, clock)
    obs = env.get_observations()
    with torch.inference_mode():
        for k in range(steps + 50):
            if k == 50:  # walking, not the spawn pose
                clock.update(dict.fromkeys(clock, 0.0))
            a = policy(obs["policy"][:, :OBS])
            w = time.perf_counter()
            obs, *_ = env.step(a)
            clock["env.step"] += time.perf_counter() - w
    ms = {k: 1e3 * v / steps for k, v in clock.items()}
    ms["motor read-out"] -= ms["backend copies"]  # exclusive times
    ms["backend copies"] -= ms["rollout"]
    inner = sum(ms[p[0]] for p in PARTS) + ms["rollout"]
    ms["rest of env.step"] = ms["env.step"] - inner
    ms["own code"] = ms["env.step"] - ms["rollout"]
    # what benchmarks/env.py's target (the env at >= 95% of raw physics) leaves the own code, were raw physics
    # this loop's rollout call: a lower bound on how far the own code is from the target
    ms["own code budget at 95%"] = ms["rollout"] * (1 / TARGET - 1)
    return ms


def read_cold_warm(env: LinkforgeEnv, steps: int) -> tuple[float, float]:
    """ms of one state read right after a rollout call, and of the same read repeated at once."""
    reader, ctrl = env._state_reader, env.actuators.inputs(env.actions)
    cold = warm = 0.0
    with torch.inference_mode():
        for _ in range(steps):
            env.backend.step(ctrl, env.nsub)
            a = time.perf_counter()
            reader.read(env.backend)
            b = time.perf_counter()
            reader.read(env.backend)
            cold, warm = cold + b - a, warm + time.perf_counter() - b
    return 1e3 * cold / steps, 1e3 * warm / steps


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--terrains", default="flat,rough")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    policy, _ = load_policy(POLICY)
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; {args.envs} robots, {args.threads} "
          f"threads; ms per policy step, means of {args.steps} steps")
    out = {}
    for terrain in args.terrains.split(","):
        over = {"env": {"num_envs": args.envs, "nthread": args.threads},
                "terrain": {"kind": terrain, "measure_heights": terrain != "flat"}}
        env = LinkforgeEnv(load_config("bennett", over))
        ms = split(env, policy, args.steps)
        ms["state read after a rollout"], ms["state read repeated"] = read_cold_warm(env, args.steps)
        env.close()
        out[terrain] = ms
        budget = ms["own code budget at 95%"]
        print(f"{terrain}: env.step {ms['env.step']:.3f} ms, the rollout call {ms['rollout']:.3f} ms, "
              f"own code {ms['own code']:.3f} ms ({100 * ms['own code'] / ms['env.step']:.1f}%), "
              f"{ms['own code'] / budget:.2f}x the {budget:.3f} ms that {100 * TARGET:.0f}% of raw physics leaves it")
        for k, v in ms.items():
            if k not in ("env.step", "rollout", "own code", "own code budget at 95%"):
                print(f"  {k:<28} {v:7.3f} ms")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    main()
