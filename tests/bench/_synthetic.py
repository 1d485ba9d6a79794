"""Hand-made rollouts (straight walks with known speed and power) for the measuring code."""

import zlib

import numpy as np

from linkforge.bench.records import measure_run
from linkforge.terrain.course import CourseSpec


def straight_walk(speed, power, n=3, dt=0.02, T=None, fall_at=None, direction="forward", jitter=0.0, seed=0):
    """n robots walking the course at `speed` m/s with `power` W; robot 0 falls at step fall_at."""
    spec = CourseSpec()
    L = spec.length
    T = T or int(np.ceil(L / (speed * (1 - jitter)) / dt)) + 5
    rng = np.random.default_rng(seed)
    v = speed * (1 + jitter * rng.uniform(-1, 1, n))
    s = np.arange(T + 1)[:, None] * dt * v[None, :]
    lat = 0.01 * np.sin(0.01 * np.arange(T + 1))[:, None] * np.ones(n)
    if direction == "forward":
        pos = np.stack([s, lat, np.zeros_like(s)], axis=-1)
    else:
        pos = np.stack([-lat, s, np.zeros_like(s)], axis=-1)
    p = power * (1 + jitter * rng.uniform(-1, 1, n))
    e = np.ones((T, n)) * p[None, :] * dt
    term = np.zeros((T, n), dtype=bool)
    if fall_at is not None:
        term[fall_at, 0] = True
        pos[fall_at + 1:, 0] = 0.0  # the env resets it to the spawn point
    return spec, dict(pos=pos, energy_steps=e, terminated=term, dt=dt, edges=spec.edges,
                      block_names=spec.block_names)


def synthetic_results(spec_runs):
    """A results document from {(limb, direction): (speed, power, fall_at)}."""
    from linkforge.bench.traverse import course_doc

    spec = CourseSpec()
    runs = {}
    for (limb, direction), (speed, power, fall_at) in spec_runs.items():
        _, raw = straight_walk(speed, power, n=4, fall_at=fall_at, direction=direction, jitter=0.05,
                               seed=zlib.crc32(f"{limb}/{direction}".encode()) % 1000)  # hash() varies per process
        runs[f"{limb}/{direction}"] = measure_run(limb=limb, direction=direction, policy=f"{limb}.pt", mass=3.8,
                                                  **raw)
    return {"course": course_doc(spec),
            "meta": {"command_speed": 1.0, "robots": 4, "time_limit": 60.0, "seed": 0, "command": "synthetic",
                     "linkforge_version": "test", "wall_time_s": 0.0, "machine": "test"},
            "runs": runs}
