"""What a PPO iteration costs beside the physics: `linkforge train`'s own loop
(linkforge.rl.runner.train, the limb's config: 512 robots x 24 steps, 5 epochs x 4 minibatches) for a few
iterations, with each iteration's collect_s (env steps + policy acting) and learn_s (returns + the PPO update),
the figures the runner writes to status.json. Variants, run one after another, interleaved --repeats times:

  today      the env pins torch to env.torch_threads = 1 thread while it collects; the update on
             env.update_threads = 0: the run's physics threads (--threads; 0: every core)
  learn N    env.update_threads = N: the update on N torch threads, collecting on 1 (learn 1: the update
             on one thread, as before that setting)
  torch 0    env.torch_threads = 0: torch's default thread count for collect and update alike

    .venv/bin/python benchmarks/ppo_cost.py [--iterations 6] [--repeats 2] [--envs 512] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import torch

from linkforge.rl.runner import TrainRequest, train


def one(limb: str, envs: int, iterations: int, variant: str, threads: int) -> list[dict]:
    stats: list[dict] = []
    torch.set_num_threads(os.cpu_count() or 1)  # torch's own default; an earlier run in this process set 1
    over: dict = {"env": {"nthread": threads}}
    if variant == "torch 0":
        over["env"]["torch_threads"] = 0
    if variant.startswith("learn "):
        over["env"]["update_threads"] = int(variant.split()[1])
    with tempfile.TemporaryDirectory(prefix="linkforge-ppo-") as tmp:
        train(TrainRequest(limb=limb, terrain="flat", envs=envs, iterations=iterations, out=Path(tmp) / "run",
                           overrides=over | {"train": {"save_interval": 10**6}}),
              callback=stats.append)
    return stats[1:]  # the first iteration warms up (allocations, the first resets)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--limb", default="bennett")
    ap.add_argument("--envs", type=int, default=512)
    ap.add_argument("--iterations", type=int, default=6)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--threads", type=int, default=0, help="physics threads (0: all cores)")
    ap.add_argument("--variants", default="today,learn 1,torch 0")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    variants = a.variants.split(",")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; torch {torch.__version__}; {a.limb}, {a.envs} robots, flat")
    res: dict = {v: [] for v in variants}
    t0 = time.time()
    for _ in range(a.repeats):
        for v in variants:
            res[v] += one(a.limb, a.envs, a.iterations, v, a.threads)
    print(f"{'variant':<10} {'collect s':>10} {'learn s':>9} {'learn share':>12} {'robot-steps/s':>14}   (medians of {len(res[variants[0]])} iterations)")
    out = {}
    for v in variants:
        c = statistics.median(s["collect_s"] for s in res[v])
        lrn = statistics.median(s["learn_s"] for s in res[v])
        tot = statistics.median(s["total_steps_per_s"] for s in res[v])
        out[v] = {"collect_s": c, "learn_s": lrn, "learn_share": lrn / (c + lrn), "total_steps_per_s": tot,
                  "iterations": [{k: s[k] for k in ("collect_s", "learn_s", "total_steps_per_s")} for s in res[v]]}
        print(f"{v:<10} {c:>10.2f} {lrn:>9.2f} {100 * lrn / (c + lrn):>11.1f}% {tot:>14.0f}")
    print(f"({time.time() - t0:.0f} s, load average at the end {os.getloadavg()[0]:.1f})")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    main()
