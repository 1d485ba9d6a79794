"""Env throughput against the raw physics limit of the same compiled model, both on WALKING (issues 5, 17).

For the closed-loop Bennett quadruped on flat and on rough terrain, with the training config (noise, domain
randomization, sampled commands; rough: the height scan too) and the shipped Bennett policy acting (on the
first 48 observations: it is blind, the height samples come after them), prints side by side:
  env:  LinkforgeEnv.step (PD torques every physics step, rewards, observations, resets), robot-steps/s and
        x decimation as physics steps/s; only env.step is timed (the policy's forward pass is not, and is
        printed beside it)
  raw:  `mujoco.rollout` of the same compiled model replaying the torques the env applied: every physics
        step's state and torque of the same walk is recorded, then rolled out open loop from those states in
        chunks of --chunk steps on all threads (benchmarks/physics.py's replay)
and their ratio (target >= 95%, issue 17), as medians over --repeats interleaved rounds. Until issue 17 the
raw limit rolled out zero torque: a limp robot collapsing onto its links, another contact load than walking.

    .venv/bin/python benchmarks/env.py [--envs 256] [--seconds 4] [--repeats 5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import mujoco
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))

from physics import POLICY, Replay, Setting, chunks, record  # noqa: E402

from linkforge.rl.config import load_config  # noqa: E402
from linkforge.rl.env import LinkforgeEnv  # noqa: E402
from linkforge.rl.policy import load_policy  # noqa: E402

OBS = 48  # the shipped policy's observations (the proprioceptive terms; height samples follow them)


def env_rate(env: LinkforgeEnv, policy, seconds: float) -> tuple[float, float]:
    """(robot-steps/s of env.step alone, policy forward passes' share of the loop's time)."""
    obs = env.get_observations()
    steps, t_env, t_pol, t0 = 0, 0.0, 0.0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        a0 = time.perf_counter()
        a = policy(obs["policy"][:, :OBS])
        a1 = time.perf_counter()
        obs, *_ = env.step(a)
        t_env += time.perf_counter() - a1
        t_pol += a1 - a0
        steps += env.num_envs
    return steps / t_env, t_pol / max(t_env + t_pol, 1e-9)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--seconds", type=float, default=4.0, help="per timing, per round")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--chunk", type=int, default=40, help="physics steps per replayed chunk")
    ap.add_argument("--record-seconds", type=float, default=1.0)
    ap.add_argument("--terrains", default="flat,rough")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    policy, _ = load_policy(POLICY)
    rows = []
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; mujoco {mujoco.__version__}; {args.envs} robots, {args.threads} threads; "
          f"medians of {args.repeats} rounds")
    print(f"{'terrain':<8} {'raw physics/s':>14} {'env robot-steps/s':>18} {'x decimation':>13} {'ratio':>7} "
          f"{'policy share':>13}")
    for terrain in args.terrains.split(","):
        over = {"env": {"num_envs": args.envs, "nthread": args.threads},
                "terrain": {"kind": terrain, "measure_heights": terrain != "flat"}}
        env = LinkforgeEnv(load_config("bennett", over))
        env_rate(env, policy, 1.0)  # walking, not the spawn pose
        rec = record(env, policy_48(policy), 0.0, args.record_seconds)
        init, ctrl, _, variant = chunks(rec, args.chunk)
        replay = Replay(env.mj_model, init, ctrl, rec["dt"], Setting("today", nthread=args.threads), env.mj_model,
                        env.models, variant)
        envs, raws, ratios, shares = [], [], [], []
        for _ in range(args.repeats):
            rate, share = env_rate(env, policy, args.seconds)
            raw = replay.rate(args.seconds)
            envs.append(rate)
            raws.append(raw)
            shares.append(share)
            ratios.append(rate * env.nsub / raw)
        replay.close()
        dec = env.nsub
        env.close()
        rate, raw, ratio = statistics.median(envs), statistics.median(raws), statistics.median(ratios)
        rows.append({"terrain": terrain, "raw_physics_steps_per_s": raw, "env_steps_per_s": rate,
                     "physics_steps_per_s": rate * dec, "ratio": ratio, "ratios": ratios, "env_rates": envs,
                     "raw_rates": raws, "policy_share": statistics.median(shares), "envs": args.envs,
                     "threads": args.threads, "replay_chunks": len(init), "chunk": args.chunk})
        print(f"{terrain:<8} {raw:>14.0f} {rate:>18.0f} {rate * dec:>13.0f} {100 * ratio:>6.1f}% "
              f"{100 * statistics.median(shares):>12.1f}%", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
    return rows


def policy_48(policy):
    """The shipped policy on an env whose observations may carry height samples after its 48."""
    return lambda obs: policy(obs["policy"][:, :OBS])


if __name__ == "__main__":
    main()
