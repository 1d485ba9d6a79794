"""Env throughput against the raw physics limit of the same compiled model, both on WALKING: how much of the
engine's own stepping rate the env keeps once rewards, observations and resets are added.

For the closed-loop Bennett quadruped on flat and on rough terrain, with the training config (noise, domain
randomization, sampled commands; rough: the height scan too) and the shipped Bennett policy acting (on the
first 48 observations: it is blind, the height samples come after them), prints side by side:
  env:  LinkforgeEnv.step (one rollout call per policy step: the motors are the scene's dcmotors; rewards,
        observations, resets) under torch.inference_mode as rsl_rl's runner calls it, robot-steps/s and
        x decimation as physics steps/s; only env.step is timed (the policy's forward pass is not, and is
        printed beside it)
  raw:  `mujoco.rollout` of the same compiled model replaying the motor inputs the env gave: every physics
        step's state and input of the same walk is recorded, then rolled out open loop from those states
        the way the env's backend calls it: one call per policy step (--chunk physics steps, the decimation)
        for as many robots as the env has, on the same threads (linkforge.rl.replay)
and their ratio (target >= 95%), as medians over --repeats interleaved rounds: per wall second, and per
CPU second of this process (all its threads; on a machine shared with other jobs the wall figures move
from round to round, CPU time does not count the time the other jobs get). "in backend.step" is the
share of env.step's wall time inside the backend's step (the rollout call and its copies; the rest is
the env's own code: rewards, observations, terminations, resets).

    .venv/bin/python benchmarks/env.py [--envs 256] [--seconds 3] [--repeats 9] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import mujoco
import torch

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv
from linkforge.rl.policy import load_policy
from linkforge.rl.replay import Replay, chunks, record

POLICY = Path(__file__).resolve().parents[1] / "examples" / "policies" / "bennett"

OBS = 48  # the shipped policy's observations (the proprioceptive terms; height samples follow them)


def env_rate(env: LinkforgeEnv, policy, seconds: float) -> tuple[float, float, float, float]:
    """(robot-steps per wall second of env.step alone, per CPU second of this process (all threads), the
    policy forward passes' share of the loop's wall time, the share of env.step's wall time spent inside
    the backend's step: the rollout call and its state copies)."""
    obs = env.get_observations()
    b = env.backend
    inner, t_b = b.step, [0.0]

    def step(ctrl, nstep=1):
        w = time.perf_counter()
        inner(ctrl, nstep)
        t_b[0] += time.perf_counter() - w

    b.step = step
    steps, t_env, c_env, t_pol, t0 = 0, 0.0, 0.0, 0.0, time.perf_counter()
    with torch.inference_mode():  # as rsl_rl's runner steps the env while it collects
        while time.perf_counter() - t0 < seconds:
            a0 = time.perf_counter()
            a = policy(obs["policy"][:, :OBS])
            a1, c1 = time.perf_counter(), time.process_time()
            obs, *_ = env.step(a)
            t_env += time.perf_counter() - a1
            c_env += time.process_time() - c1
            t_pol += a1 - a0
            steps += env.num_envs
    b.step = inner
    return steps / t_env, steps / c_env, t_pol / max(t_env + t_pol, 1e-9), t_b[0] / t_env


def raw_rate(replay: Replay, seconds: float) -> tuple[float, float]:
    """(physics steps per wall second, per CPU second) of the replay, whole passes over its chunks."""
    steps, cpu, wall = 0, 0.0, 0.0
    while steps == 0 or wall < seconds:
        n, c, w = replay.time_rows(0, len(replay.init))
        steps, cpu, wall = steps + n, cpu + c, wall + w
    return steps / wall, steps / cpu


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--seconds", type=float, default=3.0, help="per timing, per round")
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--chunk", type=int, default=0, help="physics steps per replayed call (0: the env's decimation)")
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
          f"{'CPU ratio':>11} {'in backend.step':>15} {'policy share':>13}")
    for terrain in args.terrains.split(","):
        over = {"env": {"num_envs": args.envs, "nthread": args.threads},
                "terrain": {"kind": terrain, "measure_heights": terrain != "flat"}}
        env = LinkforgeEnv(load_config("bennett", over))
        env_rate(env, policy, 1.0)  # walking, not the spawn pose
        rec = record(env, policy_48(policy), 0.0, args.record_seconds)
        chunk = args.chunk or env.nsub  # one call per policy step, as the env's backend calls mujoco.rollout
        init, ctrl, _, variant = chunks(rec, chunk)
        replay = Replay(env.mj_model, init, ctrl, rec["dt"], env.mj_model, env.models, variant, nthread=args.threads,
                        batch=args.envs)
        envs, raws, ratios, shares, cpu_ratios, in_backend = [], [], [], [], [], []
        for _ in range(args.repeats):
            rate, rate_cpu, share, backend_share = env_rate(env, policy, args.seconds)
            in_backend.append(backend_share)
            raw, raw_cpu = raw_rate(replay, args.seconds)
            envs.append(rate)
            raws.append(raw)
            shares.append(share)
            ratios.append(rate * env.nsub / raw)
            cpu_ratios.append(rate_cpu * env.nsub / raw_cpu)
        replay.close()
        dec = env.nsub
        env.close()
        rate, raw, ratio = statistics.median(envs), statistics.median(raws), statistics.median(ratios)
        cpu_ratio = statistics.median(cpu_ratios)
        rows.append({"terrain": terrain, "raw_physics_steps_per_s": raw, "env_steps_per_s": rate,
                     "physics_steps_per_s": rate * dec, "ratio": ratio, "ratios": ratios, "env_rates": envs,
                     "cpu_ratio": cpu_ratio, "cpu_ratios": cpu_ratios,
                     "backend_share": statistics.median(in_backend),
                     "raw_rates": raws, "policy_share": statistics.median(shares), "envs": args.envs,
                     "threads": args.threads, "replay_chunks": len(init), "chunk": chunk})
        print(f"{terrain:<8} {raw:>14.0f} {rate:>18.0f} {rate * dec:>13.0f} {100 * ratio:>6.1f}% "
              f"{100 * cpu_ratio:>10.1f}% {100 * statistics.median(in_backend):>14.1f}% "
              f"{100 * statistics.median(shares):>12.1f}%", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
    return rows


def policy_48(policy):
    """The shipped policy on an env whose observations may carry height samples after its 48."""
    return lambda obs: policy(obs["policy"][:, :OBS])


if __name__ == "__main__":
    main()
