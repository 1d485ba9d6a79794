"""One trial of a sweep: build the design, train it on flat ground until it walks, measure it. No Ray here: the
engine runs `run_trial` as a task, and a test can call it directly.

Everything goes into the trial's folder (DIR/trials/<id>/): run/ (the rl run: config.json, design.json, robot.xml,
checkpoints), walk.json (every walking check), trial.log, traverse/ when enabled. A trial that is run again (a
retry after its worker died, or a rerun of the sweep) resumes its run from the newest checkpoint.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import socket
import time
from pathlib import Path

log = logging.getLogger(__name__)


class _Walked(Exception):
    """Raised from the training callback to stop training at the first checkpoint that walks."""


@contextlib.contextmanager
def _trial_log(path: Path):
    """linkforge's log records (INFO and up) into the trial's own file while the trial runs."""
    path.parent.mkdir(parents=True, exist_ok=True)
    h = logging.FileHandler(path)
    h.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    h.setLevel(logging.INFO)
    lg = logging.getLogger("linkforge")
    old = lg.level
    lg.addHandler(h)
    lg.setLevel(logging.INFO)
    try:
        yield
    finally:
        lg.removeHandler(h)
        lg.setLevel(old)
        h.close()


def _read_json(path: Path, default):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return default


def train_to_walk(design, run_dir: Path, spec: dict, on_iteration=None) -> dict:
    """Train (or resume) `design` in `run_dir` until a walking check passes or train.max_iterations is reached.

    Checkpoints every train.eval_every iterations; each checkpoint (and the last) is checked with benchmarks/train.py's
    test (linkforge.sweep.metrics.WalkCheck) when walk.enabled. Returns the checkpoint to evaluate and the history."""
    from linkforge.rl.checkpoints import atomic_write_text, latest_checkpoint
    from linkforge.rl.runner import TrainRequest, train
    from linkforge.sweep.metrics import WalkCheck

    t, w = spec["train"], spec["walk"]
    walk_file = run_dir.parent / "walk.json"
    checks = _read_json(walk_file, [])
    walked = next((c for c in checks if c["walks"]), None)
    resume = (run_dir / "config.json").is_file() and latest_checkpoint(run_dir) is not None
    resumed_from = int(latest_checkpoint(run_dir).stem.split("_")[1]) if resume else 0
    every, total = int(t["eval_every"]), int(t["max_iterations"])
    check = WalkCheck(w)

    def cb(st):
        i, end = int(st["iteration"]), int(st["end"])
        if on_iteration is not None:
            on_iteration(i, end)
        if w["enabled"] and (i % every == 0 or i == end):
            c = check(run_dir / "checkpoints" / f"model_{i}.pt")
            checks.append(c)
            atomic_write_text(walk_file, json.dumps(checks, indent=1) + "\n")
            log.info("walking check at iteration %d: %.3f m/s, %.1f%% falls%s", i, c["forward_speed"],
                     100 * c["fall_fraction"], ", walks" if c["walks"] else "")
            if c["walks"]:
                raise _Walked(i)

    if resume and w["enabled"] and walked is None and (resumed_from % every == 0 or resumed_from == total) \
            and all(c["iteration"] != resumed_from for c in checks):
        # killed between writing a checkpoint and checking it: check it now
        checks.append(check(latest_checkpoint(run_dir)))
        atomic_write_text(walk_file, json.dumps(checks, indent=1) + "\n")
        walked = next((c for c in checks if c["walks"]), None)
    over = {"train": {"save_interval": every}, "env": {"nthread": max(1, int(spec["threads"]))}}
    from linkforge.rl.config import merge

    over = merge(t["overrides"], over)
    try:
        if walked is None and not (resume and resumed_from >= total):
            train(TrainRequest(design=design, model=t["model"], terrain=t["terrain"], envs=int(t["envs"]),
                               iterations=total, backend=t["backend"], device=t["device"], seed=int(t["seed"]),
                               out=run_dir, resume=resume, overrides=over, cache_dir=spec.get("cache_dir"),
                               init_from=None if resume else spec.get("init_from")), callback=cb)
    except _Walked:
        pass
    finally:
        check.close()
    walked = next((c for c in checks if c["walks"]), None)
    ck = run_dir / "checkpoints" / f"model_{walked['iteration']}.pt" if walked else latest_checkpoint(run_dir)
    import torch

    d = torch.load(ck, map_location="cpu", weights_only=False)
    return {"checkpoint": ck, "iterations": int(d["iter"]), "walked": walked is not None,
            "walked_at": walked["iteration"] if walked else None, "train_wall_s": float(d.get("wall", 0.0)),
            "steps": int(d.get("total_steps", 0)), "walk_checks": checks, "resumed_from": resumed_from}


def run_trial(spec: dict, trial_dir, attempt: int = 1, on_iteration=None, info: dict | None = None) -> dict:
    """Build, train and evaluate one design; returns the trial's record (JSON-able). Raises on failure (the engine
    records the error and retries)."""
    from linkforge.design.io import design_from_dict
    from linkforge.rl.checkpoints import atomic_write_text
    from linkforge.rl.robot import limb_of
    from linkforge.rl.scene import robot_xml_path
    from linkforge.sweep.metrics import evaluate_policy, traverse_metrics

    t0 = time.time()
    trial_dir = Path(trial_dir)
    trial_dir.mkdir(parents=True, exist_ok=True)
    who = {"attempt": int(attempt), "pid": os.getpid(), "host": socket.gethostname(), "started": time.time(),
           **(info or {})}
    atomic_write_text(trial_dir / "worker.json", json.dumps(who, indent=1) + "\n")
    from linkforge.inputs import mujoco_log_to

    with _trial_log(trial_dir / "trial.log"), mujoco_log_to(trial_dir):
        log.info("trial %s attempt %d on %s (pid %d)", spec["id"], attempt, who["host"], who["pid"])
        design = design_from_dict(spec["design"])
        xml = robot_xml_path(design, spec["train"]["model"], spec.get("cache_dir"))  # the build: meshes, MJCF
        log.info("built %s: %s", design.name, xml)
        tr = train_to_walk(design, trial_dir / "run", spec, on_iteration)
        log.info("trained %d iterations (%s)", tr["iterations"],
                 f"walks at {tr['walked_at']}" if tr["walked"] else "did not walk")
        metrics = evaluate_policy(tr["checkpoint"], spec["evaluate"], spec["train"]["device"], spec.get("cache_dir"))
        traverse = None
        if spec["traverse"]["enabled"]:
            from linkforge.bench.traverse import run_traverse

            tv, limb = spec["traverse"], limb_of(design)
            res = run_traverse(limbs=[limb], policies={limb: tr["checkpoint"]}, robots=int(tv["robots"]),
                               directions=list(tv["directions"]), seed=int(spec["evaluate"]["seed"]),
                               out=trial_dir / "traverse", time_limit=float(tv["time_limit"]),
                               command_speed=float(tv["speed"]), stall_time=float(tv["stall_time"]), force=True,
                               device=spec["train"]["device"], command_line=f"linkforge sweep (trial {spec['id']})",
                               cache_dir=spec.get("cache_dir"))
            traverse = traverse_metrics(res, limb)
    from linkforge.bench.aggregate import nan_to_none

    return nan_to_none({
        "id": spec["id"], "status": "ok", "metrics": metrics, "traverse": traverse,
        "training": {k: v for k, v in tr.items() if k != "checkpoint"},
        "policy": str(Path(tr["checkpoint"]).relative_to(trial_dir)), "wall_s": time.time() - t0, **who})
