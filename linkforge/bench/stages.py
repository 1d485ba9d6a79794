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
               progress: Callable[[str], None] | None = None) -> list[dict]:
    """Run each stage that is not up to date, in order; returns what happened to each."""
    root = Path(root)
    say = progress or log.info
    names = [s.name for s in stages]
    if len(set(names)) != len(names):
        raise StudyError(f"stage names must be unique: {names}")
    done = []
    for st in stages:
        ih = hash_json(st.inputs())
        ok, why = (False, "forced") if force else up_to_date(root, st, ih)
        if ok:
            say(f"{st.name}: up to date, skipped")
            done.append({"stage": st.name, "status": "skipped"})
            continue
        say(f"{st.name}: running ({why})")
        sp = stamp_path(root, st.name)
        if sp.exists():
            sp.unlink()  # an interrupted rerun must not leave the old stamp claiming success
        t0 = time.time()
        st.run()
        wall = time.time() - t0
        missing = [p for p in st.outputs if not (root / p).exists()]
        if missing:
            raise StudyError(f"stage {st.name} finished without writing {', '.join(missing)}")
        files = {str(p): sha256_file(root / p) for p in files_of(root, st.outputs)}
        write_atomic(sp, json.dumps({"stage": st.name, "inputs": ih, "files": files, "wall_s": wall,
                                     "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}, indent=2) + "\n")
        done.append({"stage": st.name, "status": "ran", "wall_s": wall})
    return done
