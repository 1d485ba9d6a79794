"""Capability tests of one policy on flat ground: its top speed and its COT at matched speeds.

One env holds every trial: for each direction (forward: +x, sideways: +y, the robot facing +x) and each
commanded speed of the ladder, `robots` robots, each with its own command (the env's observation noise,
seeded, makes them differ; the heading is held at 0 as on the course). After `warmup` seconds each
robot is measured for `duration` seconds:

- velocity: its base's world displacement along the command over the window, divided by the window;
- fell: the env terminated it at any time (warm-up or window); its figures are then not counted;
- COT: the mechanical energy over the window (linkforge.bench.energy's |tau qdot| dt) / (m g distance).

A commanded speed is **tracked** when no robot fell and the mean velocity over the robots is within
`tolerance` (10%) of it. The **top speed** is the highest commanded speed of the ladder that is tracked
(0 when none is). A policy that overshoots a low command (walks faster than asked) does not track it,
and that does not cap its top speed. The matched speeds (0.4 to 1.0 m/s) are part of the
same ladder, so their COT comes from the same robots.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from linkforge.bench.bootstrap import nanmean
from linkforge.bench.energy import cost_of_transport
from linkforge.bench.errors import BenchError

DIRECTION_AXIS = {"forward": (1.0, 0.0), "sideways": (0.0, 1.0)}
SPEEDS = [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]
MATCHED = [0.4, 0.6, 0.8, 1.0]
DEFAULT = {"robots": 10, "directions": ["forward", "sideways"], "speeds": SPEEDS, "matched_speeds": MATCHED,
           "warmup": 2.0, "duration": 10.0, "tolerance": 0.1}


def validate(c: dict) -> None:
    """The capability section of a study config: one `linkforge:` line on the first bad value."""
    if not (isinstance(c.get("robots"), int) and not isinstance(c["robots"], bool) and c["robots"] >= 1):
        raise BenchError(f"capability robots = {c.get('robots')!r} is invalid: it must be an integer >= 1")
    for d in c.get("directions", []) or [None]:
        if d not in DIRECTION_AXIS:
            raise BenchError(f"capability direction = {d!r} is invalid: choose forward or sideways")
    sp = c.get("speeds")
    if not (isinstance(sp, list) and sp and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                and 0 < v <= 2.0 for v in sp) and sp == sorted(set(sp))):
        raise BenchError(f"capability speeds = {sp!r} is invalid: list ascending distinct speeds in (0, 2] m/s")
    if not (isinstance(c.get("matched_speeds"), list) and set(c["matched_speeds"]) <= set(sp)):
        raise BenchError(f"capability matched_speeds = {c.get('matched_speeds')!r} is invalid: each must be one "
                         "of the speeds")
    for k, lo, hi in (("warmup", -1e-9, 60.0), ("duration", 0.0, 600.0), ("tolerance", 0.0, 1.0)):
        v = c.get(k)
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and lo < v <= hi):
            raise BenchError(f"capability {k} = {v!r} is invalid: it must lie in "
                             + ("[0, 60] s" if k == "warmup" else f"({lo:g}, {hi:g}]"))


def commands(directions: list[str], speeds: list[float], robots: int) -> np.ndarray:
    """(D * S * robots, 2) xy commands: direction-major, then speed, then robot."""
    return np.array([[v * a for a in DIRECTION_AXIS[d]] for d in directions for v in speeds for _ in range(robots)])


def _tracked(velocity: np.ndarray, fell: np.ndarray, speeds, tolerance: float) -> np.ndarray:
    """(..., R, S) trials -> (..., S): no robot fell and the robots' mean velocity is within tolerance."""
    sp = np.asarray(speeds, dtype=float)
    v = nanmean(np.asarray(velocity, dtype=float), axis=-2)
    # within the tolerance up to rounding (0.66 is within 10% of 0.6)
    return ~np.asarray(fell, dtype=bool).any(axis=-2) & (np.abs(v - sp) <= tolerance * sp * (1 + 1e-9))


def top_speed(velocity: np.ndarray, fell: np.ndarray, speeds, tolerance: float) -> np.ndarray:
    """The top speed of (..., R, S) trials (module docstring): (...)."""
    ok = np.asarray(_tracked(velocity, fell, speeds, tolerance), dtype=bool)
    return np.where(ok, np.asarray(speeds, dtype=float), 0.0).max(axis=-1)


def tracked(velocity: np.ndarray, fell: np.ndarray, speeds, tolerance: float) -> list[bool]:
    return [bool(x) for x in _tracked(velocity, fell, speeds, tolerance)]


def measure(pos: np.ndarray, energy_steps: np.ndarray, terminated: np.ndarray, dt: float, mass: float,
            axis_xy: np.ndarray, warm_steps: int) -> dict[str, np.ndarray]:
    """Per robot (N,): velocity along its command over the window, fell, COT over the window.
    pos (T + 1, N, 3), energy_steps and terminated (T, N), axis_xy (N, 2) unit command directions."""
    T = terminated.shape[0]
    if warm_steps >= T:
        raise BenchError(f"warm-up of {warm_steps} steps leaves no window in a trial of {T} steps")
    fell = np.asarray(terminated, dtype=bool).any(axis=0)
    dist = ((pos[T, :, :2] - pos[warm_steps, :, :2]) * axis_xy).sum(axis=1)
    window = (T - warm_steps) * dt
    energy = np.asarray(energy_steps, dtype=float)[warm_steps:].sum(axis=0)
    vel = np.where(fell, np.nan, dist / window)
    cot = np.where(fell | (dist <= 0), np.nan, cost_of_transport(energy, mass, np.maximum(dist, 1e-9)))
    return {"velocity": vel, "fell": fell, "cot": cot, "energy": np.where(fell, np.nan, energy)}


def run_capability(policy: Path, *, limb: str, robots: int, directions: list[str], speeds: list[float],
                   matched_speeds: list[float], warmup: float, duration: float, tolerance: float, seed: int,
                   heading_gain: float, cache_dir=None) -> dict:
    """Every trial of one policy in one env on flat ground; returns the results document."""
    import torch

    from linkforge.bench.rollout import rollout
    from linkforge.terrain import build

    validate({"robots": robots, "directions": directions, "speeds": speeds, "matched_speeds": matched_speeds,
              "warmup": warmup, "duration": duration, "tolerance": tolerance})
    cmd = commands(directions, speeds, robots)

    def per_robot_commands(env):  # each robot its own command (a robot the env resets gets the fixed one)
        env.commands.commands[:, 0:2] = torch.as_tensor(cmd, dtype=env.commands.commands.dtype,
                                                        device=env.commands.commands.device)

    t0 = time.time()
    raw = rollout(policy, build("flat"), (float(speeds[0]), 0.0, 0.0), len(cmd), warmup + duration, seed=seed,
                  limb=limb, on_env=per_robot_commands, cache_dir=cache_dir, heading_gain=heading_gain)
    axis = cmd / np.linalg.norm(cmd, axis=1, keepdims=True)
    m = measure(raw["pos"], raw["energy_steps"], raw["terminated"], raw["dt"], raw["mass"], axis,
                int(round(warmup / raw["dt"])))
    shape = (len(directions), len(speeds), robots)
    out = {}
    for i, d in enumerate(directions):
        cols = {k: np.moveaxis(v.reshape(shape)[i], 0, 1) for k, v in m.items()}  # (R, S)
        out[d] = {"velocity": cols["velocity"].tolist(), "fell": cols["fell"].tolist(), "cot": cols["cot"].tolist(),
                  "tracked": tracked(cols["velocity"], cols["fell"], speeds, tolerance),
                  "top_speed": float(top_speed(cols["velocity"], cols["fell"], speeds, tolerance))}
    from linkforge import __version__
    from linkforge.bench.aggregate import nan_to_none

    meta = {"limb": limb, "robots": robots, "speeds": list(speeds), "matched_speeds": list(matched_speeds),
            "tolerance": tolerance, "warmup": warmup, "duration": duration, "seed": seed, "heading_gain": heading_gain,
            "mass": raw["mass"], "dt": raw["dt"], "model_matches_policy": raw.get("model_matches_policy"),
            "linkforge_version": __version__, "wall_time_s": time.time() - t0}
    return nan_to_none({"meta": meta, "directions": out})


def render(doc: dict, policy: str) -> str:
    """The test's report: per direction and speed, mean velocity, falls, tracked, COT."""
    m = doc["meta"]
    lines = [f"# Capability test of `{policy}`", "",
             f"Flat ground, {m['robots']} robots per direction and commanded speed, {m['warmup']:g} s warm-up, "
             f"then {m['duration']:g} s measured; tracked: no robot fell and the mean velocity along the command "
             f"is within {m['tolerance']:.0%} of it; top speed: the highest speed tracked."
             f" Simulation seed {m['seed']}, heading gain {m['heading_gain']:g} /s.", ""]
    for d, t in doc["directions"].items():
        lines += [f"## {d}: top speed {t['top_speed']:.1f} m/s", "",
                  "| command (m/s) | mean velocity (m/s) | fell | tracked | COT |", "|---|---|---|---|---|"]
        for j, v in enumerate(m["speeds"]):
            vel = [r[j] for r in t["velocity"] if r[j] is not None]
            cot = [r[j] for r in t["cot"] if r[j] is not None]
            lines.append(f"| {v:g} | " + (f"{np.mean(vel):.2f}" if vel else "n/a") + f" | "
                         f"{sum(r[j] for r in t['fell'])}/{m['robots']} | {'yes' if t['tracked'][j] else 'no'} | "
                         + (f"{np.mean(cot):.3f}" if cot else "n/a") + " |")
        lines.append("")
    return "\n".join(lines)


def write_capability(doc: dict, out: Path, policy: str) -> None:
    """results.json and report.md into `out`, atomically."""
    from linkforge.export.writer import atomic_output_dir

    with atomic_output_dir(Path(out), force=True) as tmp:
        (tmp / "results.json").write_text(json.dumps(doc, separators=(",", ":")) + "\n")
        (tmp / "report.md").write_text(render(doc, policy))
