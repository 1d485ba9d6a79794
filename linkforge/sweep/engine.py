"""The sweep's engine: each trial is a plain Ray task (`ray[default]`), on a local Ray sized to this machine or on a
cluster (`address`).

Why plain tasks and not Ray Tune's Tuner: a sweep point is a whole build + training + evaluation whose value is its
row, and the row of a design that failed matters as much as a good one; ASHA-style early stopping compares designs
on their learning curves, which would stop exactly the morphologies that learn more slowly (the question is how well
each limb walks once trained, not how fast it learns; training stops instead on the walking criterion, per design).
What the sweep needs — a record per trial with its error, retries, resume, a progress line, trials on every node —
is a few lines over tasks, keeps the sweep's own folder as the only state (DIR/trials/<id>/result.json, no Tune
experiment directory to restore), and needs nothing beyond `ray[default]` (Tune pulls in pandas, pyarrow and fsspec).

Each trial runs as one task with `num_cpus = cpus_per_trial`, `num_gpus = gpus_per_trial` and no Ray-level retry:
the driver records every failed attempt (its error and node) and resubmits it, up to `retries` more times, unless the
error is a LinkforgeError (a design or config refused: the same answer every time). A task whose worker process or
node dies counts as a failed attempt and is retried; the retry resumes the trial's run from its newest checkpoint
when the trial folder is on a file system both nodes see. A small actor (no CPU) collects which trials have started
where and their training iteration, for the progress line.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import time
import traceback

from linkforge.errors import LinkforgeError, require, reraise_interruption
from linkforge.sweep.errors import SweepError

log = logging.getLogger(__name__)
INSTALL = 'pip install "ray[default]>=2.40,<3"  (or: make install, which installs the sweep extra)'


def _ray():
    return require("ray", INSTALL)


class _Tracker:
    """Started trials and their training iteration, as the tasks report them (a Ray actor)."""

    def __init__(self):
        self.state: dict = {}

    def started(self, tid: str, attempt: int, node_id: str, pid: int, host: str) -> None:
        self.state[tid] = {"attempt": attempt, "node_id": node_id, "pid": pid, "host": host, "since": time.time(),
                           "iteration": 0, "end": None}

    def iteration(self, tid: str, attempt: int, i: int, end: int) -> None:
        s = self.state.get(tid)
        if s is not None and s["attempt"] == attempt:
            s["iteration"], s["end"] = i, end

    def snapshot(self) -> dict:
        return self.state


def _trial_task(spec: dict, trial_dir: str, attempt: int, tracker) -> dict:
    """The Ray task: report the start, run the trial, return its record (with the node it ran on)."""
    import socket

    import ray

    from linkforge.sweep.trial import run_trial

    node = ray.get_runtime_context().get_node_id()
    tracker.started.remote(spec["id"], attempt, node, os.getpid(), socket.gethostname())

    def on_iteration(i, end):
        tracker.iteration.remote(spec["id"], attempt, i, end)

    return run_trial(spec, trial_dir, attempt, on_iteration=on_iteration, info={"node_id": node})


def machine_cpus() -> int:
    """The CPU cores this process may use (its affinity, else the machine's)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def connect(rcfg: dict) -> bool:
    """Join the Ray instance this process already has, the cluster at `address`, or start a local one sized to
    this machine (or to `cpus`). Returns whether this call started it (and so must shut it down)."""
    ray = _ray()
    if ray.is_initialized():
        return False
    quiet = {"log_to_driver": False, "logging_level": logging.WARNING}
    address = rcfg.get("address") or ""
    if address and address != "auto":
        _probe(address)
    handlers = _signal_handlers()
    try:
        if address:
            ray.init(address=address, **quiet)
        else:
            ray.init(num_cpus=int(rcfg.get("cpus") or 0) or machine_cpus(), include_dashboard=False,
                     object_store_memory=int(rcfg.get("object_store_mb", 256)) << 20, **quiet)
    except (ConnectionError, TimeoutError, RuntimeError, ValueError) as exc:
        where = f"the Ray cluster at {address!r}" if address else "a local Ray instance"
        raise SweepError(f"cannot start or reach {where}: {' '.join(str(exc).split())[:300]}") from None
    finally:
        _restore(handlers)  # Ray's driver installs its own SIGTERM handler: the CLI's ends a sweep cleanly (143)
    return True


def _probe(address: str) -> None:
    """Refuse an address nothing listens on: Ray's own connection attempt waits for minutes."""
    import socket

    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        socket.create_connection((host, int(port)), timeout=5.0).close()
    except (OSError, ValueError) as exc:
        raise SweepError(f"cannot reach the Ray cluster at {address!r}: {exc.strerror or exc} (is `ray start --head` "
                         "running there, and is this its port?)") from None


def _signal_handlers() -> dict:
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return {}
    return {sig: signal.getsignal(sig) for sig in (signal.SIGTERM, signal.SIGINT)}


def _restore(handlers: dict) -> None:
    import signal

    for sig, h in handlers.items():
        if h is not None and signal.getsignal(sig) is not h:
            signal.signal(sig, h)


def slots(rcfg: dict) -> int:
    """How many trials the cluster runs at once (its alive nodes, each fitting floor(resource / per-trial))."""
    ray = _ray()
    cpt, gpt = float(rcfg["cpus_per_trial"]), float(rcfg["gpus_per_trial"])
    n = 0
    for node in ray.nodes():
        if not node.get("Alive", False):
            continue
        res = node.get("Resources", {})
        k = math.floor(res.get("CPU", 0.0) / cpt + 1e-9)
        if gpt > 0:
            k = min(k, math.floor(res.get("GPU", 0.0) / gpt + 1e-9))
        n += max(k, 0)
    return n


def check_fits(rcfg: dict) -> int:
    n = slots(rcfg)
    if n < 1:
        ray = _ray()
        tot = ray.cluster_resources()
        raise SweepError(f"no node of the Ray cluster fits one trial: cpus-per-trial = {rcfg['cpus_per_trial']:g}, "
                         f"gpus-per-trial = {rcfg['gpus_per_trial']:g}, the cluster has {tot.get('CPU', 0):g} CPUs and "
                         f"{tot.get('GPU', 0):g} GPUs in all (lower the per-trial resources, or add a node that fits)")
    return n


def _failure(ray, exc: BaseException) -> tuple[str, bool, str]:
    """(one-line error, whether retrying can help, the full text) of a failed task."""
    if isinstance(exc, ray.exceptions.RayTaskError):
        cause = exc.cause if getattr(exc, "cause", None) is not None else exc
        text = str(exc)
    else:
        cause, text = exc, "".join(traceback.format_exception(exc))
    msg = " ".join(str(cause).split()) or type(cause).__name__
    if isinstance(cause, ray.exceptions.RayError) and not isinstance(cause, ray.exceptions.RayTaskError):
        msg = msg.split(". ")[0]  # Ray's worker-death messages run to a paragraph
    one = f"{type(cause).__name__}: {msg}"[:1000]
    return one, not isinstance(cause, LinkforgeError), text


@contextlib.contextmanager
def ray_session(rcfg: dict):
    """Connect (linkforge.sweep.engine.connect), refuse a cluster where no node fits one trial, yield how many
    trials run at once; a Ray this started is shut down on the way out."""
    ray = _ray()
    owned = connect(rcfg)
    try:
        yield check_fits(rcfg)
    finally:
        if owned:
            ray.shutdown()


def run_trials(specs: list[dict], trial_dir, rcfg: dict, on_record, on_progress=None, on_event=None,
               prior_walls=(), n_slots: int = 1) -> None:
    """Run every spec as a Ray task (inside `ray_session`) until it succeeds or its attempts are spent.

    trial_dir(spec) -> the trial's folder; on_record(spec, record) gets each final record (status ok or failed,
    with `attempts`); on_progress(state) about once a second; on_event(text) for a line worth printing."""
    ray = _ray()
    say = on_event or log.info
    inflight: dict = {}
    try:
        task = ray.remote(_trial_task).options(num_cpus=float(rcfg["cpus_per_trial"]),
                                               num_gpus=float(rcfg["gpus_per_trial"]), max_retries=0,
                                               retry_exceptions=False)
        tracker = ray.remote(num_cpus=0)(_Tracker).remote()
        history: dict[str, list] = {s["id"]: [] for s in specs}
        by_id = {s["id"]: s for s in specs}
        walls = list(prior_walls)
        done = failed = 0
        max_attempts = 1 + int(rcfg["retries"])

        def submit(spec, attempt):
            ref = task.remote(spec, str(trial_dir(spec)), attempt, tracker)
            inflight[ref] = (spec["id"], attempt)

        for s in specs:
            submit(s, 1)
        snap: dict = {}
        while inflight:
            ready, _ = _unwrap(ray.wait, list(inflight), num_returns=len(inflight), timeout=1.0)
            try:
                snap = _unwrap(ray.get, tracker.snapshot.remote(), timeout=10)
            except Exception:  # noqa: BLE001 - the progress line only; keep the last one
                pass
            for ref in ready:
                tid, attempt = inflight.pop(ref)
                spec, started = by_id[tid], snap.get(tid, {})
                node = started.get("node_id") if started.get("attempt") == attempt else None
                try:
                    rec = _unwrap(ray.get, ref)
                except ray.exceptions.RayError as exc:
                    one, retry, text = _failure(ray, exc)
                    if node is None:  # the start report may arrive after a quick failure: ask again
                        try:
                            snap = ray.get(tracker.snapshot.remote(), timeout=10)
                        except Exception:  # noqa: BLE001 - the node is a nicety of the record
                            pass
                        started = snap.get(tid, {})
                        node = started.get("node_id") if started.get("attempt") == attempt else None
                    history[tid].append({"attempt": attempt, "status": "failed", "error": one, "node_id": node,
                                         "ended": time.time()})
                    _write_error(trial_dir(spec), attempt, text)
                    if retry and attempt < max_attempts:
                        say(f"{spec['label']}: attempt {attempt} failed ({one}); retrying "
                            f"({attempt + 1}/{max_attempts})")
                        submit(spec, attempt + 1)
                        continue
                    failed += 1
                    say(f"{spec['label']}: failed after {attempt} attempt{'s' * (attempt > 1)}: {one}")
                    on_record(spec, {"id": tid, "status": "failed", "error": one, "attempts": history[tid]})
                    continue
                history[tid].append({"attempt": attempt, "status": "ok", "node_id": rec.get("node_id"),
                                     "ended": time.time()})
                rec["attempts"] = history[tid]
                walls.append(float(rec.get("wall_s") or 0.0))
                done += 1
                tr = rec.get("training", {})
                say(f"{spec['label']}: done in {rec.get('wall_s', 0):.0f} s, {tr.get('iterations')} iterations, "
                    + (f"walks at iteration {tr.get('walked_at')}" if tr.get("walked") else "did not walk"))
                on_record(spec, rec)
            if on_progress is not None:
                on_progress(_state(specs, inflight, snap, done, failed, walls, n_slots))
    except BaseException:
        for ref in list(inflight):
            try:
                ray.cancel(ref, force=True)
            except Exception:  # noqa: BLE001 - best effort on the way out
                pass
        raise


def _unwrap(fn, *args, **kw):
    """Call a Ray API function; a Ctrl-C or the CLI's SIGTERM exception raised by a signal handler while Ray's
    extension code ran comes back as a SystemError: raise the interruption itself."""
    try:
        return fn(*args, **kw)
    except SystemError as exc:
        reraise_interruption(exc)
        raise


def _state(specs, inflight, snap, done, failed, walls, n_slots) -> dict:
    now = time.time()
    live = {tid: a for tid, a in inflight.values()}
    running = {tid: snap[tid] for tid, a in live.items() if tid in snap and snap[tid]["attempt"] == a}
    queued = len(live) - len(running)
    mean = sum(walls) / len(walls) if walls else None
    eta = None
    if mean is not None:
        left = queued * mean + sum(max(mean - (now - r["since"]), 0.1 * mean) for r in running.values())
        eta = left / max(1, min(n_slots, len(live)) if live else 1)
    return {"total": len(specs), "done": done, "failed": failed, "running": len(running), "queued": queued,
            "eta_s": eta, "slots": n_slots,
            "trials": {tid: {"iteration": r["iteration"], "end": r["end"], "node_id": r["node_id"]}
                       for tid, r in running.items()}}


def _write_error(folder, attempt: int, text: str) -> None:
    from linkforge.export.writer import write_atomic

    try:
        write_atomic(folder / f"error-{attempt}.txt", text + "\n")
    except OSError:  # the trial folder is on another node's disk: the record keeps the one-line error
        pass
