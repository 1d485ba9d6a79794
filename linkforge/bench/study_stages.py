"""The study's stage graph after training: per policy its capability test and its course runs, then the
best-of-K export, the wheel-leg stages and the report.

  capability/<policy>          flat-ground top speed and COT at matched speeds (linkforge.bench.capability)
  traverse/<policy>            the course, both directions (`traverse/<policy>/`)
  traverse/seed<N>/<policy>    the same course with held-out rough surfaces (`traverse_seed<N>/<policy>/`)
  select/<limb>                (select.enabled) the best-of-K on validation courses, exported
  wheel                        (wheel.enabled) build + train the wheel-leg robot, then its benchmark
  report                       report.md
"""

from __future__ import annotations

from pathlib import Path

from linkforge.bench.presets import traverse_plots
from linkforge.bench.stages import Stage, hash_outputs
from linkforge.bench.steering import HEADING_GAIN
from linkforge.bench.training_stages import (
    Policy,
    Run,
    all_policies,
    build_stage,
    policy_checkpoint,
    train_stage,
    training_stages,
)
from linkforge.export.writer import write_atomic
from linkforge.terrain.course import COURSE_SEED


def capability_stage(root: Path, cfg: dict, p: Policy) -> Stage:
    c = cfg["capability"]
    folder = f"capability/{p.name}"
    ckpt = policy_checkpoint(cfg, p)
    gain = float(cfg["traverse"].get("heading_gain", HEADING_GAIN))  # the course's heading controller

    def inputs():
        from linkforge import __version__

        return {"capability": c, "seed": cfg["seed"], "heading_gain": gain, "version": __version__,
                "policy": hash_outputs(root, [ckpt])}

    def run():
        from linkforge.bench.capability import run_capability, write_capability
        from linkforge.paths import shown

        doc = run_capability(root / ckpt, limb=p.limb, robots=int(c["robots"]), directions=list(c["directions"]),
                             speeds=[float(v) for v in c["speeds"]], matched_speeds=[float(v) for v in c["matched_speeds"]],
                             warmup=float(c["warmup"]), duration=float(c["duration"]), tolerance=float(c["tolerance"]),
                             seed=int(cfg["seed"]), heading_gain=gain, cache_dir=root / "cache")
        doc["meta"]["policy"] = shown(root / ckpt, root / folder)
        write_capability(doc, root / folder, doc["meta"]["policy"])

    return Stage(folder, inputs, [f"{folder}/results.json", f"{folder}/report.md"], run)


def traverse_stage(root: Path, cfg: dict, p: Policy, course_seed: int | None = None) -> Stage:
    """The policy on the study's course (course_seed None), or on the same course with another rough
    surface (a held-out seed: `traverse_seed<N>/<policy>/`)."""
    tv = dict(cfg["traverse"])
    held_out = course_seed is not None
    if held_out:
        tv["course_seed"] = int(course_seed)
    tv.pop("heldout_seeds", None)  # the seed list is not an input of one benchmark
    plots = traverse_plots(tv)  # nor whether its figures are drawn
    tv.pop("plots", None)
    folder = f"traverse_seed{course_seed}/{p.name}" if held_out else f"traverse/{p.name}"
    ckpt = policy_checkpoint(cfg, p)

    def inputs():
        from linkforge import __version__
        from linkforge.bench.traverse import course_doc
        from linkforge.terrain.course import CourseSpec

        # the course as simulated (its heights and the geoms they become), so a change of the course's
        # collision model reruns the benchmark
        course = course_doc(CourseSpec(seed=int(tv.get("course_seed", COURSE_SEED))))
        return {"traverse": tv, "seed": cfg["seed"], "version": __version__, "course": course,
                "policy": hash_outputs(root, [ckpt])}

    def run():
        from linkforge.bench.traverse import run_traverse

        run_traverse(limbs=[p.limb], policies={p.limb: root / ckpt}, robots=int(tv["robots"]),
                     directions=list(tv["directions"]), seed=int(cfg["seed"]), out=root / folder,
                     time_limit=float(tv["time_limit"]), command_speed=float(tv["speed"]),
                     stall_time=float(tv.get("stall_time", 20.0)), course_seed=int(tv.get("course_seed", COURSE_SEED)),
                     heading_gain=float(tv.get("heading_gain", HEADING_GAIN)), force=True,
                     command_line=cfg.get("_command_line", "linkforge study"), cache_dir=root / "cache", plots=plots)

    name = f"traverse/seed{course_seed}/{p.name}" if held_out else folder
    return Stage(name, inputs, [f"{folder}/results.json", f"{folder}/report.md"], run)


def wheel_stages(root: Path, cfg: dict, say, fresh: bool = False) -> list[Stage]:
    from linkforge.bench.training_stages import init_source

    w = cfg["wheel"]
    init = init_source(cfg["train"], "bennett-wheel")
    run = Run("train/bennett-wheel", "bennett-wheel", int(cfg["seed"]), w["terrain"], int(w["iterations"]),
              None if init is None else str(init))
    stages = [build_stage(root, "bennett-wheel"), train_stage(root, cfg, run, say, fresh)]

    def inputs():
        return {"wheel": w, "seed": cfg["seed"], "policy": hash_outputs(root, [run.checkpoint])}

    def go():
        from linkforge.bench.wheel import run_wheel

        run_wheel(policy=root / run.checkpoint, robots=int(w["robots"]), command_speed=float(w["speed"]),
                  duration=float(w["duration"]), difficulty=float(w["difficulty"]), seed=int(cfg["seed"]),
                  out=root / "wheel", force=True, command_line="linkforge study", cache_dir=root / "cache")

    stages.append(Stage("wheel", inputs, ["wheel/results.json", "wheel/report.md"], go))
    return stages


def report_parts(cfg: dict) -> list[str]:
    """Every file the report reads, relative to the study folder."""
    parts = []
    for p in all_policies(cfg):
        parts += [f"capability/{p.name}/results.json", f"traverse/{p.name}/results.json"]
        parts += [f"traverse_seed{int(n)}/{p.name}/results.json" for n in cfg["traverse"].get("heldout_seeds", [])]
    if cfg["select"]["enabled"]:
        parts += [f"select/{limb}/selection.json" for limb in cfg["limbs"]]
    return parts + (["wheel/report.md"] if cfg["wheel"]["enabled"] else [])


def report_stage(root: Path, cfg: dict) -> Stage:
    def inputs():
        return {"parts": hash_outputs(root, report_parts(cfg)),
                "cfg": {k: v for k, v in cfg.items() if not k.startswith("_")}}

    def run():
        from linkforge.bench.study_render import render_study

        write_atomic(root / "report.md", render_study(root, cfg))

    return Stage("report", inputs, ["report.md"], run)


def stages_for(root: Path, cfg: dict, say, fresh: bool = False) -> list[Stage]:
    """The study's stages in order; fresh: training starts over instead of resuming a checkpoint."""
    from linkforge.bench.selection import selection_stage

    pols = all_policies(cfg)
    st = training_stages(root, cfg, say, fresh)
    st += [capability_stage(root, cfg, p) for p in pols]
    st += [traverse_stage(root, cfg, p) for p in pols]
    st += [traverse_stage(root, cfg, p, int(n)) for n in cfg["traverse"].get("heldout_seeds", []) for p in pols]
    if cfg["select"]["enabled"]:
        st += [selection_stage(root, cfg, limb) for limb in cfg["limbs"]]
    if cfg["wheel"]["enabled"]:
        st += wheel_stages(root, cfg, say, fresh)
    return st + [report_stage(root, cfg)]
