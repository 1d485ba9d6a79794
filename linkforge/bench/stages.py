"""Resumable pipeline stages: a stage is skipped when its stamp says its inputs are unchanged and
its outputs are still the files it wrote.

A stamp (`<root>/.stamps/<stage>.json`) holds the hash of the stage's inputs (any JSON-able value:
configs, and the hashes of upstream outputs) and the sha256 of each output file. A stage reruns
when the stamp is missing (never ran, or interrupted before it finished), its inputs hash differs,
or any output is missing or changed. Because downstream inputs include upstream output hashes, a
rerun upstream stage that produces different files makes everything after it rerun too.
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from linkforge.bench.errors import StudyError
from linkforge.export.writer import sha256_file, write_atomic

log = logging.getLogger(__name__)


def hash_json(value) -> str:
    """Stable sha256 of a JSON-able value (keys sorted)."""
    return hashlib.sha256(json.dumps(value, sort_keys=True, default=str).encode()).hexdigest()



def files_of(root: Path, paths) -> list[Path]:
    """Every file under the given paths (files or directories), relative to root, sorted."""
    out = []
    for p in paths:
        full = root / p
        if full.is_dir():
            out += [q.relative_to(root) for q in full.rglob("*") if q.is_file() and not q.name.startswith(".")]
        elif full.is_file():
            out.append(Path(p))
    return sorted(set(out))


def hash_outputs(root: Path, paths) -> str:
    """One hash over the named outputs' file contents (for a downstream stage's inputs)."""
    return hash_json({str(p): sha256_file(root / p) for p in files_of(root, paths)})


@dataclass
class Stage:
    """name: unique, used for the stamp file; inputs(): what the outputs depend on (evaluated just
    before the check, after upstream stages ran); outputs: paths relative to the root (files or
    directories, each must exist after run); run(): produces the outputs."""

    name: str
    inputs: Callable[[], object]
    outputs: list[str]
    run: Callable[[], None]
    # Stages next to each other that have a child may run at once (run_stages' jobs): each then runs
    # child = (function, args), both picklable, in its own process as function(*args, threads=T); it must
    # do what run() does, on T threads (1 while another such stage runs, 0 = all when it is alone).
    child: tuple | None = None
    # only stages of one group run at once: a stage whose inputs are another's outputs (a fine-tune of a
    # pre-trained policy) belongs to a later group
    group: str = ""


def stamp_path(root: Path, name: str) -> Path:
    return Path(root) / ".stamps" / (name.replace("/", "__") + ".json")


def up_to_date(root: Path, stage: Stage, inputs_hash: str) -> tuple[bool, str]:
    """(True, "") when the stage can be skipped, else (False, why)."""
    sp = stamp_path(root, stage.name)
    if not sp.exists():
        return False, "no stamp"
    try:
        stamp = json.loads(sp.read_text())
    except (OSError, json.JSONDecodeError):
        return False, "unreadable stamp"
    if stamp.get("inputs") != inputs_hash:
        return False, "inputs changed"
    for p in stage.outputs:
        if not (Path(root) / p).exists():
            return False, f"output {p} missing"
    for rel, digest in stamp.get("files", {}).items():
        f = Path(root) / rel
        if not f.is_file():
            return False, f"output {rel} missing"
        if sha256_file(f) != digest:
            return False, f"output {rel} changed"
    return True, ""


def run_stages(root: Path, stages: list[Stage], force: bool = False,
               progress: Callable[[str], None] | None = None, jobs: int = 1) -> list[dict]:
    """Run each stage that is not up to date, in order; returns what happened to each. jobs > 1: stages
    next to each other that have a child run up to `jobs` at a time, each in its own process."""
    root = Path(root)
    say = progress or log.info
    names = [s.name for s in stages]
    if len(set(names)) != len(names):
        raise StudyError(f"stage names must be unique: {names}")
    done = []
    i = 0
    while i < len(stages):
        st = stages[i]
        batch = [st]
        while jobs > 1 and st.child is not None and i + len(batch) < len(stages) \
                and stages[i + len(batch)].child is not None and stages[i + len(batch)].group == st.group:
            batch.append(stages[i + len(batch)])
        i += len(batch)
        todo = []
        for s in batch:
            ih = hash_json(s.inputs())
            ok, why = (False, "forced") if force else up_to_date(root, s, ih)
            if ok:
                say(f"{s.name}: up to date, skipped")
                done.append({"stage": s.name, "status": "skipped"})
                continue
            say(f"{s.name}: running ({why})")
            sp = stamp_path(root, s.name)
            if sp.exists():
                sp.unlink()  # an interrupted rerun must not leave the old stamp claiming success
            todo.append((s, ih))
        if len(todo) > 1:
            spans = _run_processes([s for s, _ in todo], jobs)
        else:
            spans = []
            for s, _ in todo:
                t0 = time.time()
                s.run()
                spans.append((t0, time.time()))
        for (s, ih), span in zip(todo, spans, strict=True):
            done.append(_finish(root, s, ih, span))
    return done


def _finish(root: Path, st: Stage, ih: str, span: tuple[float, float]) -> dict:
    """Check the stage's outputs and write its stamp; span: when it started and ended (unix time)."""
    missing = [p for p in st.outputs if not (root / p).exists()]
    if missing:
        raise StudyError(f"stage {st.name} finished without writing {', '.join(missing)}")
    files = {str(p): sha256_file(root / p) for p in files_of(root, st.outputs)}
    wall = span[1] - span[0]
    write_atomic(stamp_path(root, st.name), json.dumps({"stage": st.name, "inputs": ih, "files": files, "wall_s": wall,
                                                        "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z",
                                                                                  time.localtime(span[1])),
                                                        "ran_unix": list(span)}, indent=2) + "\n")
    return {"stage": st.name, "status": "ran", "wall_s": wall}


def _call(fn_args, threads: int) -> None:
    fn, args = fn_args
    fn(*args, threads=threads)


def _run_processes(stages: list[Stage], jobs: int) -> list[tuple[float, float]]:
    """Each stage's child in a fresh (spawned) process, `jobs` at a time; when each started and ended. A stage
    whose process fails stops the rest and raises StudyError (their stamps stay unwritten)."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter: no forked torch or MuJoCo threads
    pending, running, spans = list(enumerate(stages)), {}, [(0.0, 0.0)] * len(stages)
    failed = None
    while (pending and failed is None) or running:
        while pending and failed is None and len(running) < jobs:
            k, st = pending.pop(0)
            alone = not pending and not running
            p = ctx.Process(target=_call, args=(st.child, 0 if alone else 1), name=st.name)
            p.start()
            running[k] = (p, time.time())
        time.sleep(0.5)
        for k, (p, t0) in list(running.items()):
            if p.exitcode is None:
                continue
            p.join()
            del running[k]
            spans[k] = (t0, time.time())
            if p.exitcode != 0 and failed is None:
                failed = (stages[k].name, p.exitcode)
                for q, _ in running.values():
                    q.terminate()
    if failed is not None:
        raise StudyError(f"stage {failed[0]} failed in its process (exit code {failed[1]}): see its messages above")
    return spans
