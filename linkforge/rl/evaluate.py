"""Evaluate a policy at a fixed command: mean forward speed, falls, energy (the time-to-walk test)."""

from __future__ import annotations

import torch


def evaluate(policy_fn, env, seconds: float = 10.0, warmup_s: float = 2.0, frame_cb=None) -> dict:
    """Step `env` (an eval env: fixed command, no noise) for `seconds`.

    Speeds are world-frame base velocities projected on each robot's commanded heading (+x at
    heading 0), averaged over robots and over the time after `warmup_s`. A robot that terminates
    (falls) is counted once and restarts.
    """
    n = env.num_envs
    steps = int(round(seconds / env.dt))
    warm = int(round(warmup_s / env.dt))
    fell = torch.zeros(n, dtype=torch.bool)
    obs = env.get_observations()
    start = None
    t_meas = 0.0
    energy = torch.zeros(n)
    for k in range(steps):
        act = policy_fn(obs)
        prev = env.base_pos.clone()
        obs, _, dones, extras = env.step(act)
        term = (dones > 0) & ~extras["time_outs"]
        fell |= term.cpu()
        energy += env.energy_step.cpu() if hasattr(env, "energy_step") else 0.0
        if k == warm:
            start = env.base_pos.clone()
            alive = torch.ones(n, dtype=torch.bool)
        if start is not None and k > warm:
            alive &= ~term.cpu()
            # robots that were reset this step restart their displacement
            start[term] = env.base_pos[term]
            t_meas += env.dt
        if frame_cb is not None:
            frame_cb(k)
        del prev
    disp = (env.base_pos - start).cpu() if start is not None else torch.zeros(n, 3)
    T = max(t_meas, 1e-9)
    vx = disp[:, 0] / T
    vy = disp[:, 1] / T
    return {"robots": n, "seconds": seconds, "mean_forward_speed": float(vx.mean()),
            "mean_lateral_speed": float(vy.mean()), "fall_fraction": float(fell.float().mean()),
            "falls": int(fell.sum()), "energy_J": float(energy.mean()),
            "unstable": int(env.unstable_count)}
