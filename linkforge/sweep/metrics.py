"""What a trial measures of its trained policy, on flat ground.

**Walking** (the stop criterion of training): benchmarks/train.py's test, run the same way (linkforge.rl.evaluate on
an eval env: fixed command, no noise, no randomization): the mean forward speed at `walk.speed` after `walk.warmup`
over `walk.seconds` reaches `walk.target` with a fall fraction below `walk.max_falls`.

**Tracking speed and Cost-of-Transport** at each commanded speed, forward and sideways, with a 95% interval over
robots: the benchmarks' rollout (linkforge.bench.rollout: the policy's training env, one spawn point, no
randomization, the sensor noise it was trained with on and seeded, so the robots do not walk in lockstep and the
interval means something). Per robot, over the time after the warm-up: speed = displacement along the command /
time; COT = mechanical energy sum |tau qdot| dt / (m g displacement). A robot that fell at any time is counted in
`falls` and left out of speed and COT (it was reset to the spawn point, its displacement means nothing).
"""

from __future__ import annotations

import math

import numpy as np

COMMANDS = {"forward": (1.0, 0.0), "sideways": (0.0, 1.0)}


def command_key(direction: str, speed: float) -> str:
    """The metric prefix of one command: `forward_0.8`, `sideways_0.5`."""
    return f"{direction}_{speed:g}"


def per_robot(raw: dict, direction: str, warmup: float) -> dict:
    """Speed along the command, COT and fell per robot, from a bench.rollout result."""
    from linkforge.bench.energy import cost_of_transport

    pos, energy, term, dt = raw["pos"], raw["energy_steps"], raw["terminated"], float(raw["dt"])
    T = energy.shape[0]
    w = min(int(round(warmup / dt)), max(T - 1, 0))
    u = np.array([*COMMANDS[direction], 0.0])
    fell = term.any(axis=0)
    disp = (pos[T] - pos[w]) @ u
    time = (T - w) * dt
    speed = np.where(fell, np.nan, disp / max(time, 1e-9))
    e = energy[w:].sum(axis=0)
    cot = np.where(fell, np.nan, cost_of_transport(e, raw["mass"], disp))
    return {"speed": speed, "cot": cot, "fell": fell, "energy": e, "time": time}


def evaluate_policy(policy, ecfg: dict, device: str = "cpu", cache_dir=None) -> dict:
    """{command_key: {speed, cot (mean/lo/hi/n/std), falls (fraction), robots, seconds}} for every commanded speed
    and direction of the evaluate section; on flat ground whatever the policy trained on."""
    from linkforge.bench.aggregate import mean_ci, nan_to_none
    from linkforge.bench.rollout import rollout
    from linkforge.terrain import build

    out = {}
    for direction in ecfg["directions"]:
        for v in ecfg["speeds"]:
            cx, cy = COMMANDS[direction]
            raw = rollout(policy, build("flat"), (cx * v, cy * v, 0.0), int(ecfg["robots"]), float(ecfg["seconds"]),
                          seed=int(ecfg["seed"]), device=device, cache_dir=cache_dir)
            r = per_robot(raw, direction, float(ecfg["warmup"]))
            out[command_key(direction, v)] = nan_to_none({
                "command": float(v), "direction": direction, "robots": int(len(r["fell"])),
                "falls": float(r["fell"].mean()), "speed": mean_ci(r["speed"]).to_dict(),
                "cot": mean_ci(r["cot"]).to_dict(), "mass": float(raw["mass"]), "unstable": int(raw["unstable"]),
                "seconds": float(ecfg["seconds"]), "warmup": float(ecfg["warmup"])})
    return out


class WalkCheck:
    """benchmarks/train.py's walking test of checkpoints, one eval env reused (build it once per trial)."""

    def __init__(self, wcfg: dict):
        self.cfg = wcfg
        self.env = None

    def __call__(self, checkpoint) -> dict:
        import torch

        from linkforge.rl.evaluate import evaluate
        from linkforge.rl.policy import actor_from_checkpoint, make_eval_env

        w = self.cfg
        d = torch.load(checkpoint, map_location="cpu", weights_only=False)
        if self.env is None:
            self.env = make_eval_env(d["env_cfg"], num_envs=int(w["robots"]), command=(float(w["speed"]), 0.0, 0.0))
        net = actor_from_checkpoint(d).as_jit()
        self.env.reset()
        self.env.unstable_count = 0

        def policy(obs):
            with torch.inference_mode():
                return net(obs["policy"])

        r = evaluate(policy, self.env, seconds=float(w["seconds"]), warmup_s=float(w["warmup"]))
        speed, falls = float(r["mean_forward_speed"]), float(r["fall_fraction"])
        walks = math.isfinite(speed) and speed >= float(w["target"]) and falls < float(w["max_falls"])
        return {"iteration": int(d["iter"]), "forward_speed": speed, "fall_fraction": falls,
                "wall_s": float(d.get("wall", 0.0)), "walks": bool(walks)}

    def close(self):
        if self.env is not None:
            self.env.close()
            self.env = None


def traverse_metrics(results: dict, limb: str) -> dict:
    """Completion rate, COT and speed per direction of a bench.traverse results document."""
    out = {}
    for key, run in results["runs"].items():
        if not key.startswith(f"{limb}/"):
            continue
        s = run["summary"]
        out[run["direction"]] = {"completion": s["completion_rate"], "cot": s["cot"], "speed": s["speed"],
                                 "robots": s["robots"]}
    return out
