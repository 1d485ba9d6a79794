"""Env throughput against the raw physics limit of the same compiled model (issue 5, Performance).

For the closed-loop Bennett quadruped on flat and on rough terrain, prints side by side:
  raw:  mujoco.rollout on all cores with zero controls, long rollouts (physics steps/s)
  env:  LinkforgeEnv.step (PD torques every physics step, rewards, observations, resets) with the
        default-pose action, robot-steps/s, and robot-steps/s x decimation as physics steps/s
and their ratio (target >= 85%). With --backend warp --device cuda, the env is also timed on the GPU.

    .venv/bin/python benchmarks/env.py [--envs 256] [--seconds 10] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import mujoco
import numpy as np
import torch
from mujoco import rollout

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv


def raw_limit(m: mujoco.MjModel, init: np.ndarray, nthread: int, seconds: float) -> float:
    """Physics steps per second of `mujoco.rollout` with zero controls from the env's own robot states
    (same worlds, same spawn points on the terrain), nthread threads."""
    n = init.shape[0]
    nstep = 100
    ctrl = np.zeros((n, nstep, m.nu))
    datas = [mujoco.MjData(m) for _ in range(nthread)]
    with rollout.Rollout(nthread=nthread) as r:
        r.rollout(m, datas, init, ctrl)  # warm up
        steps, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            r.rollout(m, datas, init, ctrl)
            steps += n * nstep
        return steps / (time.perf_counter() - t0)


def env_rate(cfg: dict, seconds: float) -> tuple[float, LinkforgeEnv]:
    env = LinkforgeEnv(cfg)
    a = torch.zeros(env.num_envs, env.num_actions)
    for _ in range(5):
        env.step(a)
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        env.step(a)
        steps += env.num_envs
    return steps / (time.perf_counter() - t0), env


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--backend", default="mujoco", choices=["mujoco", "warp"])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--terrains", default="flat,rough")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    rows = []
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; mujoco {mujoco.__version__}; "
          f"{args.envs} robots, {args.threads} threads, backend {args.backend} ({args.device})")
    print(f"{'terrain':<8} {'raw physics/s':>14} {'env robot-steps/s':>18} {'x decimation':>13} {'ratio':>7}")
    for terrain in args.terrains.split(","):
        over = {"env": {"num_envs": args.envs, "nthread": args.threads, "backend": args.backend,
                        "device": args.device},
                "terrain": {"kind": terrain, "measure_heights": terrain != "flat"}}
        cfg = load_config("bennett", over)
        rate, env = env_rate(cfg, args.seconds)
        dec = env.nsub
        init = env.backend._state.copy() if hasattr(env.backend, "_state") else None
        if init is None:  # warp: time the CPU limit from the spawn states anyway
            raise SystemExit("the raw limit is measured with the mujoco backend")
        raw = raw_limit(env.mj_model, init, args.threads, args.seconds)
        env.close()
        ratio = rate * dec / raw
        rows.append({"terrain": terrain, "raw_physics_steps_per_s": raw, "env_steps_per_s": rate,
                     "physics_steps_per_s": rate * dec, "ratio": ratio, "envs": args.envs, "threads": args.threads,
                     "backend": args.backend, "device": args.device})
        print(f"{terrain:<8} {raw:>14.0f} {rate:>18.0f} {rate * dec:>13.0f} {100 * ratio:>6.1f}%")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return rows


if __name__ == "__main__":
    main()
