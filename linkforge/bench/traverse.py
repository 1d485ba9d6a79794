"""`linkforge bench traverse`: each limb's policy on the paper's course, forward and sideways,
measured, aggregated, plotted and reported; every output written into one directory atomically.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import platform
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path

from linkforge.bench.errors import BenchError
from linkforge.bench.records import CSV_FIELDS, DIRECTIONS, csv_rows, measure_run
from linkforge.bench.steering import HEADING_GAIN
from linkforge.paths import SHIPPED
from linkforge.terrain.course import COURSE_SEED, CourseSpec, build_course, heights_sha256

log = logging.getLogger(__name__)

LIMBS = ("bennett", "planar", "spherical")
SHIPPED_POLICIES = SHIPPED


def parse_limbs(text: str | list[str] | tuple[str, ...], allowed=LIMBS + ("bennett-wheel",)) -> list[str]:
    items = [t.strip() for t in (text.split(",") if isinstance(text, str) else text) if t.strip()]
    if not items:
        raise BenchError(f"limbs = {text!r} is empty: name one or more of {', '.join(LIMBS)}")
    for t in items:
        if t not in allowed:
            raise BenchError(f"limb = {t!r} is unknown: choose from {', '.join(allowed)}")
    if len(set(items)) != len(items):
        raise BenchError(f"limbs = {text!r} names a limb twice")
    return items


def parse_directions(text: str) -> list[str]:
    if text == "both":
        return list(DIRECTIONS)
    if text in DIRECTIONS:
        return [text]
    raise BenchError(f"direction = {text!r} is unknown: choose forward, sideways or both")


def parse_policy_args(items) -> dict[str, Path]:
    """`LIMB=PATH` strings -> {limb: path}."""
    out = {}
    for it in items or ():
        if "=" not in it:
            raise BenchError(f"policy = {it!r} is invalid: write LIMB=PATH, for example bennett=runs/b/model.pt")
        limb, path = it.split("=", 1)
        limb = limb.strip()
        if limb in out:
            raise BenchError(f"policy for limb {limb!r} is given twice")
        out[limb] = Path(path.strip())
    return out


def shipped_policy(limb: str) -> Path:
    """The policy shipped in examples/policies/<limb>/ (the flat-terrain policies)."""
    d = SHIPPED_POLICIES / limb
    if not d.exists():
        raise BenchError(f"no shipped policy for limb {limb!r} (looked in {d}): pass --policy {limb}=PATH")
    return d


def resolve_policies(limbs: list[str], given: dict[str, Path]) -> dict[str, Path]:
    extra = set(given) - set(limbs)
    if extra:
        raise BenchError(f"policy given for limb {sorted(extra)[0]!r}, which is not in --limbs {','.join(limbs)}")
    out = {}
    for limb in limbs:
        p = given.get(limb) or shipped_policy(limb)
        if not Path(p).exists():
            raise BenchError(f"policy for {limb} = {str(p)!r} does not exist")
        out[limb] = Path(p)
    return out


def course_doc(spec: CourseSpec) -> dict:
    """The course as the records give it: its blocks, its noise seed, its height map's sha256 and the
    geoms the simulator collides with (forward layout: boxes where planar, heightfields where rough)."""
    from linkforge.terrain.course import course_pieces

    course = build_course(spec)
    return {
        "blocks": [asdict(b) for b in spec.blocks],
        "block_names": spec.block_names,
        "block_kinds": [b.kind for b in spec.blocks],
        "edges": [float(e) for e in spec.edges],
        "width": spec.width,
        "run_up": spec.run_up,
        "run_out": spec.run_out,
        "horizontal_scale": spec.horizontal_scale,
        "noise": spec.noise,
        "seed": spec.seed,
        "heights_sha256": heights_sha256(course),
        "ground": [{"kind": type(p).__name__.lower(), **asdict(p)} for p in course_pieces(course, "forward")],
    }


def write_outputs(results: dict, tmp: Path, plots: bool = True) -> list[str]:
    """results.json, results.csv, the plots (unless plots is False) and report.md into tmp; returns the file
    names."""
    from linkforge.bench.plots import write_plots
    from linkforge.bench.report import render

    (tmp / "results.json").write_text(json.dumps(results, separators=(",", ":")) + "\n")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    w.writerows(csv_rows(results))
    (tmp / "results.csv").write_text(buf.getvalue())
    names = [p.name for p in write_plots(results, tmp)] if plots else []
    (tmp / "report.md").write_text(render(results, names))
    return ["results.json", "results.csv", *names, "report.md"]


def run_traverse(
    limbs=LIMBS,
    policies: dict[str, Path] | None = None,
    robots: int = 30,
    directions=("forward", "sideways"),
    seed: int = 0,
    out: Path = Path("bench/traverse"),
    course_seed: int | None = None,
    time_limit: float = 60.0,
    command_speed: float = 1.0,
    spec: CourseSpec | None = None,
    force: bool = False,
    device: str = "cpu",
    command_line: str = "",
    progress: Callable[[str], None] | None = None,
    cache_dir: Path | None = None,
    stall_time: float = 20.0,
    heading_gain: float = HEADING_GAIN,
    plots: bool = True,
) -> dict:
    """Run the benchmark and write its outputs into `out`; returns the results document.

    plots: also write trajectories.png, speed.png and cot.png (the figures alone; results and report are the same).

    seed: the simulation's (observation noise); course_seed: the course's rough surface (default
    COURSE_SEED, the committed course; a `spec` carries its own and then course_seed must be None or agree).
    """
    from linkforge.bench.rollout import run_course
    from linkforge.export.writer import atomic_output_dir
    from linkforge.paths import shown

    say = progress or log.info
    limbs = parse_limbs(limbs)
    _check_options(robots, time_limit, stall_time, heading_gain, command_speed, directions)
    pol = resolve_policies(limbs, dict(policies or {}))
    out = Path(out)
    if out.exists() and not force:
        raise BenchError(f"out = {str(out)!r} already exists: pass --force to replace it")
    if course_seed is not None and not (isinstance(course_seed, int) and course_seed >= 0):
        raise BenchError(f"course-seed = {course_seed!r} is invalid: it must be an integer >= 0")
    if spec is not None and course_seed is not None and spec.seed != course_seed:
        raise BenchError(f"course-seed = {course_seed} differs from the given course spec's seed {spec.seed}")
    spec = spec or CourseSpec(seed=COURSE_SEED if course_seed is None else course_seed)
    t0 = time.time()
    runs = {}
    for limb in limbs:
        for d in directions:
            say(f"{limb} {d}: {robots} robots, up to {time_limit:g} s")
            raw = run_course(pol[limb], limb=limb, spec=spec, direction=d, robots=robots, seed=seed,
                             time_limit=time_limit, command_speed=command_speed, device=device,
                             cache_dir=cache_dir, stall_time=stall_time, heading_gain=heading_gain)
            run = measure_run(limb=limb, direction=d, policy=shown(pol[limb], out), mass=raw["mass"], dt=raw["dt"],
                              edges=spec.edges, block_names=spec.block_names, pos=raw["pos"],
                              energy_steps=raw["energy_steps"], terminated=raw["terminated"],
                              start_xy=raw["start_xy"])
            run["wall_s"] = raw.get("wall_s")
            run["model_matches_policy"] = raw.get("model_matches_policy")
            run["unstable"] = raw.get("unstable")
            s = run["summary"]
            say(f"{limb} {d}: {s['completed']}/{s['robots']} completed")
            runs[f"{limb}/{d}"] = run
    from linkforge import __version__

    results = {
        "course": course_doc(spec),
        "meta": {"command_speed": command_speed, "robots": robots, "time_limit": time_limit, "seed": seed,
                 "course_seed": spec.seed, "heading_gain": heading_gain,
                 "stall_time": stall_time, "directions": list(directions), "limbs": limbs, "command": command_line or "run_traverse()",
                 "linkforge_version": __version__, "wall_time_s": time.time() - t0,
                 "machine": f"{platform.machine()} {platform.system()}, {_cpus()} CPU cores, device {device}"},
        "runs": runs,
    }
    with atomic_output_dir(out, force=force) as tmp:
        write_outputs(results, tmp, plots)
    return results


def _check_options(robots, time_limit, stall_time, heading_gain, command_speed, directions) -> None:
    """One `linkforge:` line on the first option of run_traverse out of its range."""
    if not (isinstance(robots, int) and robots >= 1):
        raise BenchError(f"robots = {robots!r} is invalid: it must be an integer >= 1")
    if not (time_limit > 0):
        raise BenchError(f"time-limit = {time_limit!r} s is invalid: it must be > 0 s")
    if not (stall_time >= 0):
        raise BenchError(f"stall-time = {stall_time!r} s is invalid: it must be >= 0 s (0: never)")
    if not (0 < heading_gain <= 20.0):
        raise BenchError(f"heading-gain = {heading_gain!r} /s is invalid: it must lie in (0, 20] /s")
    if not (0 < command_speed <= 2.0):
        raise BenchError(f"command speed = {command_speed!r} m/s is invalid: it must lie in (0, 2] m/s")
    for d in directions:
        parse_directions(d)


def _cpus() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)

