"""The motor inside MuJoCo against the motor law it replaced, on walking states.

The env's motors are MuJoCo dcmotors (linkforge.rl.motor): one rollout call advances a policy step. Before,
the env computed every physics step's torque in Python, tau = motor_envelope(kp (q* - q) - kd qdot) (the
wheels: kd_w (w* - qdot)), and called `mujoco.rollout` once per physics step; linkforge.rl.former_motor's
`PythonMotorEnv` is that env, kept as the reference the engine's motor is measured against
(benchmarks/physics.py's "python motor" setting steps it too). Two measurements:

1. torque per physics step: the shipped Bennett policy walks in the env with the training config (commands,
   noise, domain randomization; flat and rough) and every physics step's state, motor input and applied torque
   (the scene's actuator-force sensors) is recorded; the former law is evaluated at the same states and inputs.
   Printed: the joint-steps below the no-load speed and the worst |difference| there, the joint-steps above it
   (where the dcmotor brakes with its back-EMF and the former law gave 0) and the worst difference there, and
   the torque error over all joint-steps as a share of the stall torque: its RMS and the share of joint-steps
   off by more than 1% of stall (the target: every physics step's torque within 1%).
2. speed: robot-steps per second of env.step both ways on the same walk, medians of --repeats interleaved rounds
   (the policy's forward pass is not timed).

Gait figures (closure, foot errors, falls, contacts) come from benchmarks/physics.py's equal-fidelity rule:
    .venv/bin/python benchmarks/physics.py --settings "today,python motor" --repeats 3

    .venv/bin/python benchmarks/motor_fidelity.py [--envs 256] [--seconds 2] [--repeats 5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import mujoco
import numpy as np
import torch

from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv
from linkforge.rl.former_motor import PythonMotorEnv, python_torque
from linkforge.rl.policy import load_policy

ROOT = Path(__file__).resolve().parents[1]
POLICY = ROOT / "examples" / "policies" / "bennett"
OBS = 48  # the shipped policy's observations (height samples follow them on rough)


def make(terrain: str, envs: int, threads: int, cls=LinkforgeEnv) -> LinkforgeEnv:
    over = {"env": {"num_envs": envs, "nthread": threads},
            "terrain": {"kind": terrain, "measure_heights": terrain != "flat"}}
    return cls(load_config("bennett", over))


def record_torques(env: LinkforgeEnv, policy, seconds: float) -> dict:
    """Every physics step of a walk: the state's joint positions and speeds before it, the motor input, the
    engine's torque; arrays (steps, robots, actuators) over robots that did not reset in that policy step."""
    b = env.backend
    qi, vi = env.q_idx.numpy(), env.v_idx.numpy()
    lay = b.lay
    rows: dict[str, list] = {"q": [], "qd": [], "ctrl": [], "tau": []}
    inner = b.step

    def step(ctrl, nstep=1):
        c = ctrl.numpy() if isinstance(ctrl, torch.Tensor) else np.asarray(ctrl)
        before = b._state.copy()
        inner(ctrl, nstep)
        states = np.concatenate([before[:, None], b._out[:, :-1]], axis=1)  # the state each physics step starts from
        ok = ~b._bad
        for k in range(nstep):
            rows["q"].append(states[ok, k][:, lay["qpos"]][:, qi])
            rows["qd"].append(states[ok, k][:, lay["qvel"]][:, vi])
            rows["ctrl"].append(c[ok])
            rows["tau"].append(b.step_force[ok, k])

    obs = env.get_observations()
    with torch.inference_mode():
        for _ in range(25):  # walking, not the spawn pose
            obs, *_ = env.step(policy(obs["policy"][:, :OBS]))
        b.step = step
        try:
            for _ in range(int(round(seconds / env.dt))):
                obs, *_ = env.step(policy(obs["policy"][:, :OBS]))
        finally:
            b.step = inner
    return {k: np.concatenate(v) for k, v in rows.items()}


def torque_figures(env: LinkforgeEnv, rec: dict) -> dict:
    want, _ = python_torque(env, rec["ctrl"], rec["q"], rec["qd"])
    diff = np.abs(rec["tau"] - want)
    stall, no_load = env.stall.numpy(), env.no_load.numpy()
    above = np.abs(rec["qd"]) >= no_load
    rel = diff / stall
    return {"joint_steps": int(diff.size), "physics_steps": int(diff.shape[0]),
            "below_no_load_worst_Nm": float(diff[~above].max()) if (~above).any() else 0.0,
            "above_no_load_share": float(above.mean()), "above_no_load_worst_Nm": float(diff[above].max()) if above.any() else 0.0,
            "rms_error_of_stall": float(np.sqrt((rel ** 2).mean())),
            "share_off_by_1pct": float((rel > 0.01).mean()),
            "steps_with_a_joint_off_by_1pct": float((rel > 0.01).any(1).mean())}


def step_rate(env: LinkforgeEnv, policy, seconds: float) -> float:
    """Robot-steps per second of env.step alone."""
    obs = env.get_observations()
    n, t = 0, 0.0
    with torch.inference_mode():
        while t < seconds:
            a = policy(obs["policy"][:, :OBS])
            t0 = time.perf_counter()
            obs, *_ = env.step(a)
            t += time.perf_counter() - t0
            n += env.num_envs
    return n / t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--seconds", type=float, default=2.0, help="walk recorded per terrain")
    ap.add_argument("--timing-seconds", type=float, default=2.0)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--terrains", default="flat,rough")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    torch.set_num_threads(1)
    policy, _ = load_policy(POLICY)
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; mujoco {mujoco.__version__}; policy "
          f"{POLICY.relative_to(ROOT)}, {a.envs} robots, {a.threads} threads")
    print("| terrain | joint-steps | worst below no-load N m | above no-load | worst above N m | RMS error / stall | "
          "joint-steps off > 1% stall | engine robot-steps/s | python robot-steps/s | x |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    out = []
    for terrain in a.terrains.split(","):
        env = make(terrain, a.envs, a.threads)
        fig = torque_figures(env, record_torques(env, policy, a.seconds))
        old = make(terrain, a.envs, a.threads, PythonMotorEnv)
        rates: dict[str, list] = {"engine": [], "python": []}
        for _ in range(a.repeats):
            rates["engine"].append(step_rate(env, policy, a.timing_seconds))
            rates["python"].append(step_rate(old, policy, a.timing_seconds))
        env.close()
        old.close()
        fig.update({"terrain": terrain, "engine_rates": rates["engine"], "python_rates": rates["python"],
                    "engine_rate": statistics.median(rates["engine"]), "python_rate": statistics.median(rates["python"])})
        out.append(fig)
        print(f"| {terrain} | {fig['joint_steps']:,} | {fig['below_no_load_worst_Nm']:.1e} | "
              f"{100 * fig['above_no_load_share']:.3f}% | {fig['above_no_load_worst_Nm']:.3f} | "
              f"{100 * fig['rms_error_of_stall']:.4f}% | {100 * fig['share_off_by_1pct']:.3f}% | "
              f"{fig['engine_rate']:,.0f} | {fig['python_rate']:,.0f} | {fig['engine_rate'] / fig['python_rate']:.2f} |",
              flush=True)
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    main()
