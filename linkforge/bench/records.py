"""From the raw arrays of one rollout (base positions, per-step energy, terminations) to the
per-robot records, the aggregated summary and the curves against distance of results.json.

Pure numpy: the rollout produces the arrays, this module only measures them.
"""

from __future__ import annotations

import math

import numpy as np

from linkforge.bench.aggregate import mean_ci_columns, nan_to_none, summarize_run
from linkforge.bench.energy import G, binned, cost_of_transport, per_block
from linkforge.bench.errors import BenchError

DIRECTIONS = ("forward", "sideways")


def course_frame(pos_xy: np.ndarray, direction: str, start_xy=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """World xy -> (progress along the course, lateral offset).

    Forward, the course runs along world +x (the robot faces +x); sideways it runs along world +y
    (the robot still faces +x and walks to its left). Lateral is to the left of the walking
    direction in both cases.
    """
    p = np.asarray(pos_xy, dtype=float)
    dx, dy = p[..., 0] - start_xy[0], p[..., 1] - start_xy[1]
    if direction == "forward":
        return dx, dy
    if direction == "sideways":
        return dy, -dx
    raise BenchError(f"direction = {direction!r} is unknown: choose forward or sideways")


def measure_run(*, limb: str, direction: str, policy: str, mass: float, dt: float, edges: np.ndarray,
                block_names: list[str], pos: np.ndarray, energy_steps: np.ndarray, terminated: np.ndarray,
                start_xy=(0.0, 0.0), bin_width: float = 0.5, traj_every: int = 10) -> dict:
    """One (limb, direction) run of N robots over T control steps.

    pos (T + 1, N, 3): base positions, row 0 the start; energy_steps (T, N): mechanical energy of
    each step; terminated (T, N): the env ended the robot's episode at that step (fall, body
    contact, instability) - its later rows belong to a reset robot and are ignored.
    """
    pos = np.asarray(pos, dtype=float)
    energy_steps = np.asarray(energy_steps, dtype=float)
    terminated = np.asarray(terminated, dtype=bool)
    T, N = energy_steps.shape
    if pos.shape[:2] != (T + 1, N) or terminated.shape != (T, N):
        raise BenchError(f"rollout arrays disagree: pos {pos.shape}, energy {energy_steps.shape}, "
                         f"terminated {terminated.shape}")
    edges = np.asarray(edges, dtype=float)
    L = float(edges[-1])
    s, lat = course_frame(pos[..., :2], direction, start_xy)  # (T + 1, N)
    prog = s[1:]
    vel = np.linalg.norm(np.diff(pos[..., :2], axis=0), axis=-1) / dt  # horizontal speed of each step
    # A robot's run ends at the step it first reaches the finish, or the step it was terminated.
    fin = np.where((prog >= L).any(axis=0), (prog >= L).argmax(axis=0), T)
    term = np.where(terminated.any(axis=0), terminated.argmax(axis=0), T)
    completed = fin < term
    # Last counted step (inclusive): the finishing step, or the step before termination (the env
    # resets a terminated robot inside that step, so its position after it is the spawn point).
    last = np.where(completed, fin, np.minimum(term, T) - 1)
    steps = np.arange(T)[:, None]
    alive = steps <= last[None, :]
    blocks = per_block(prog, energy_steps, edges, dt, alive)
    blen = np.diff(edges)
    crossed = blocks["distance"] >= blen[None, :] - 1e-9
    blocks["cot"] = cost_of_transport(blocks["energy"], mass, blocks["distance"])
    total_e = np.where(alive, energy_steps, 0.0).sum(axis=0)
    reach = np.clip(np.where(alive, prog, -np.inf).max(axis=0), 0.0, L) if T else np.zeros(N)
    run_time = (last + 1) * dt
    robots = []
    for i in range(N):
        k = max(int(last[i]) + 1, 0)
        traj = np.stack([s[: k + 1, i], lat[: k + 1, i]], axis=1)[::traj_every]
        if len(traj) and not np.allclose(traj[-1], (s[k, i], lat[k, i])):
            traj = np.vstack([traj, [s[k, i], lat[k, i]]])
        robots.append({
            "robot": i,
            "completed": bool(completed[i]),
            "fell": bool(term[i] < T and not completed[i]),
            "time": float(run_time[i]) if completed[i] else None,
            "run_time": float(run_time[i]),
            "progress": float(reach[i]),
            "lateral_end": float(lat[k, i]),
            "energy": float(total_e[i]),
            "cot": float(cost_of_transport(total_e[i], mass, reach[i])),
            "speed": float(reach[i] / run_time[i]) if run_time[i] > 0 else math.nan,
            "blocks": {name: {"crossed": bool(crossed[i, b]), "energy": float(blocks["energy"][i, b]),
                              "time": float(blocks["time"][i, b]), "distance": float(blocks["distance"][i, b]),
                              "speed": float(blocks["speed"][i, b]), "cot": float(blocks["cot"][i, b])}
                       for b, name in enumerate(block_names)},
            "trajectory": np.round(traj, 3).tolist(),
        })
    summary = summarize_run(robots, block_names)
    nb = max(1, int(round(L / bin_width)))
    bin_edges = np.linspace(0.0, L, nb + 1)
    sp = binned(prog, vel, bin_edges, alive, reduce="mean")
    eb = binned(prog, energy_steps, bin_edges, alive, reduce="sum")
    cot_bins = eb / (mass * G * np.diff(bin_edges)[None, :])
    curves = {"distance": (0.5 * (bin_edges[1:] + bin_edges[:-1])).tolist(),
              "bin_width": float(L / nb),
              "speed": {k: v.tolist() for k, v in mean_ci_columns(sp).items()},
              "cot": {k: v.tolist() for k, v in mean_ci_columns(cot_bins).items()}}
    return nan_to_none({"limb": limb, "direction": direction, "policy": policy, "mass": float(mass),
                        "dt": float(dt), "steps": int(T), "summary": summary, "curves": curves,
                        "robots": robots})


CSV_FIELDS = ("level", "limb", "direction", "robot", "block", "metric", "value", "ci_lo", "ci_hi", "n")


def csv_rows(results: dict) -> list[dict]:
    """Tidy rows: one per (robot or aggregate, block or total, metric)."""
    rows = []
    for run in results["runs"].values():
        base = {"limb": run["limb"], "direction": run["direction"]}
        for r in run["robots"]:
            rb = dict(base, level="robot", robot=r["robot"], ci_lo="", ci_hi="", n="")
            rows.append(dict(rb, block="total", metric="completed", value=int(r["completed"])))
            for m in ("time", "energy", "cot", "speed", "progress"):
                rows.append(dict(rb, block="total", metric=m, value=_cell(r[m])))
            for name, b in r["blocks"].items():
                for m in ("crossed", "energy", "time", "speed", "cot"):
                    rows.append(dict(rb, block=name, metric=m, value=_cell(b[m])))
        s = run["summary"]
        ab = dict(base, level="aggregate", robot="all")
        rows.append(dict(ab, block="total", metric="completion_rate", value=_cell(s["completion_rate"]),
                         ci_lo="", ci_hi="", n=s["robots"]))
        for m in ("time", "energy", "cot", "speed"):
            e = s[m]
            rows.append(dict(ab, block="total", metric=m, value=_cell(e["mean"]), ci_lo=_cell(e["lo"]),
                             ci_hi=_cell(e["hi"]), n=e["n"]))
        for name, b in s["blocks"].items():
            for m in ("energy", "time", "speed", "cot"):
                e = b[m]
                rows.append(dict(ab, block=name, metric=m, value=_cell(e["mean"]), ci_lo=_cell(e["lo"]),
                                 ci_hi=_cell(e["hi"]), n=e["n"]))
    return rows


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, float):
        return "" if not math.isfinite(v) else f"{v:.6g}"
    return v
