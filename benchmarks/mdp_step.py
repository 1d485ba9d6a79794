"""CPU time of the MDP's share of an env step (terminations, rewards, observations), without physics.

benchmarks/env.py times whole steps against the physics limit; on a shared machine its ratio moves
with the load. This times only the torch work the MDP terms do per policy step, on one thread and in
process CPU time (what the load changes least), on a fixed state of the Bennett quadruped: flat
with noise, and rough with height samples.

    .venv/bin/python benchmarks/mdp_step.py [--envs 256] [--reps 2000]
"""

from __future__ import annotations

import argparse
import time

import torch

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv


def mdp_us(env, reps: int) -> float:
    """Median over 5 blocks of the CPU microseconds per call of the three MDP steps."""
    bad = torch.zeros(env.num_envs, dtype=torch.bool)
    out = []
    for _ in range(5):
        t0 = time.process_time()
        for _ in range(reps // 5):
            env._check_termination(bad)
            env._compute_reward(bad)
            env._compute_observations()
        out.append((time.process_time() - t0) / (reps // 5) * 1e6)
    return sorted(out)[2]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--reps", type=int, default=2000)
    args = ap.parse_args(argv)
    for terrain in ("flat", "rough"):
        cfg = load_config("bennett", {"env": {"num_envs": args.envs, "nthread": 1},
                                      "terrain": {"kind": terrain, "measure_heights": terrain != "flat"}})
        env = LinkforgeEnv(cfg)
        try:
            for _ in range(5):
                env.step(torch.zeros(env.num_envs, env.num_actions))
            print(f"{terrain:<6} {args.envs} robots: MDP {mdp_us(env, args.reps):.0f} us CPU per policy step")
        finally:
            env.close()


if __name__ == "__main__":
    main()
