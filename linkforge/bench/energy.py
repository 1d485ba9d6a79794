"""Mechanical energy and Cost-of-Transport, per block of the course.

Energy is `sum |tau * qdot| dt` over all motors and time (the paper's repository defines COT the
same way); COT is `E / (m g d)`, with m the robot's total mass and d the distance covered along the
course inside the block. Arrays are time-major: (T, N) per robot, (T, N, M) per motor.
"""

from __future__ import annotations

import numpy as np

from linkforge.bench.errors import BenchError

G = 9.81  # m/s^2


def step_energy(tau: np.ndarray, qdot: np.ndarray, dt: float) -> np.ndarray:
    """Mechanical energy of each step, summed over the last axis (motors): |tau * qdot| * dt."""
    tau = np.asarray(tau, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    if tau.shape != qdot.shape:
        raise BenchError(f"torque shape {tau.shape} != joint velocity shape {qdot.shape}")
    if not (dt > 0):
        raise BenchError(f"dt = {dt!r} s is invalid: it must be > 0 s")
    return np.abs(tau * qdot).sum(axis=-1) * dt


def mechanical_energy(tau: np.ndarray, qdot: np.ndarray, dt: float) -> np.ndarray:
    """Total energy per robot over time (axis 0) and motors (last axis)."""
    return step_energy(tau, qdot, dt).sum(axis=0)


def cost_of_transport(energy, mass: float, distance) -> np.ndarray:
    """E / (m g d); NaN where the distance is not positive."""
    if not (mass > 0):
        raise BenchError(f"mass = {mass!r} kg is invalid: it must be > 0 kg")
    energy = np.asarray(energy, dtype=float)
    distance = np.asarray(distance, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(distance > 0, energy / (mass * G * np.where(distance > 0, distance, 1.0)), np.nan)


def per_block(progress: np.ndarray, energy_steps: np.ndarray, edges: np.ndarray, dt: float,
              alive: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Split each robot's run into the course's blocks by its progress along the course.

    progress (T, N): the base's course coordinate after each step (0 = start line);
    energy_steps (T, N): the energy of each step; edges (B + 1,): block boundaries;
    alive (T, N): steps that count (False once a robot has finished or fallen).
    A step belongs to the block its robot is in at the end of the step (before the start line:
    block 0; the step that crosses the finish: the last block), so the blocks' energies and times
    add up to the run's. Returns per-robot (N, B) arrays:
    energy, time, distance (progress gained inside the block, clipped to the block),
    speed (distance / time) and cot.
    """
    progress = np.asarray(progress, dtype=float)
    energy_steps = np.asarray(energy_steps, dtype=float)
    if progress.shape != energy_steps.shape or progress.ndim != 2:
        raise BenchError(f"progress {progress.shape} and energy {energy_steps.shape} must both be (T, N)")
    edges = np.asarray(edges, dtype=float)
    T, N = progress.shape
    B = len(edges) - 1
    alive = np.ones_like(progress, dtype=bool) if alive is None else np.asarray(alive, dtype=bool)
    block = np.searchsorted(edges, progress, side="right") - 1
    block = np.where(progress < edges[0], 0, block)
    block = np.where(progress >= edges[-1], B - 1, block)
    energy = np.zeros((N, B))
    time = np.zeros((N, B))
    for b in range(B):
        m = (block == b) & alive
        energy[:, b] = np.where(m, energy_steps, 0.0).sum(axis=0)
        time[:, b] = m.sum(axis=0) * dt
    # Distance covered inside each block: the furthest progress reached, clipped to the block.
    reach = np.where(alive, progress, -np.inf).max(axis=0) if T else np.full(N, edges[0])
    distance = np.clip(reach[:, None] - edges[None, :-1], 0.0, np.diff(edges)[None, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(time > 0, distance / np.where(time > 0, time, 1.0), np.nan)
    return {"energy": energy, "time": time, "distance": distance, "speed": speed}


def binned(progress: np.ndarray, values: np.ndarray, bin_edges: np.ndarray, alive: np.ndarray | None = None,
           reduce: str = "mean") -> np.ndarray:
    """Per robot and distance bin, the mean (or sum) of `values` over the steps it spent in the bin.

    Returns (N, n_bins); NaN where a robot never was in the bin (for "mean") or did not cross it
    to its far edge (for "sum", so a partly walked bin does not bias a per-metre figure; a robot
    that crossed a bin without a step inside it gets 0).
    """
    progress = np.asarray(progress, dtype=float)
    values = np.asarray(values, dtype=float)
    alive = np.ones_like(progress, dtype=bool) if alive is None else np.asarray(alive, dtype=bool)
    nb = len(bin_edges) - 1
    idx = np.searchsorted(bin_edges, progress, side="right") - 1
    ok = alive & (idx >= 0) & (idx < nb) & np.isfinite(values)
    N = progress.shape[1]
    out_sum = np.zeros((N, nb))
    out_n = np.zeros((N, nb))
    robot = np.broadcast_to(np.arange(N)[None, :], progress.shape)
    np.add.at(out_sum, (robot[ok], idx[ok]), values[ok])
    np.add.at(out_n, (robot[ok], idx[ok]), 1)
    if reduce == "mean":
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(out_n > 0, out_sum / np.where(out_n > 0, out_n, 1), np.nan)
    if reduce == "sum":
        reach = np.where(alive, progress, -np.inf).max(axis=0)
        reached = reach[:, None] >= np.asarray(bin_edges)[None, 1:]
        return np.where(reached, out_sum, np.nan)
    raise BenchError(f"reduce = {reduce!r} is unknown: choose mean or sum")
