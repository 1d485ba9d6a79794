"""`linkforge bench traverse|wheel` and `linkforge study`: parse options, call one library function.

Heavy work (MuJoCo, torch, matplotlib) is imported inside the library calls.
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import click

from linkforge.bench.steering import HEADING_GAIN
from linkforge.cli_types import Bounded, check_device, seed_type

ROBOTS = Bounded("robots", 1, 10000, integer=True)


def _say(msg: str) -> None:
    click.echo(f"  {msg}", err=True)


def _command_line(out: Path) -> str:
    """The command as typed, absolute paths shown relative to the output folder (linkforge.paths)."""
    from linkforge.paths import shown_command

    return shown_command(["linkforge", *sys.argv[1:]], out)


@click.group()
def bench():
    """Benchmarks of trained policies: the paper's traverse course and the wheel-leg terrains.

    \b
    Example:
      linkforge bench traverse --robots 30 --direction both --out bench/traverse
      linkforge bench wheel --policy runs/wheel --out bench/wheel
    """


@bench.command()
@click.option("--limbs", default="bennett,planar,spherical", show_default=True,
              help="Comma-separated limbs to benchmark.")
@click.option("--policy", "policies", multiple=True, metavar="LIMB=PATH",
              help="A limb's policy (run directory or checkpoint); repeatable. Default: examples/policies/LIMB.")
@click.option("--robots", type=ROBOTS, default=30, show_default=True, help="Robots per limb and direction.")
@click.option("--direction", type=click.Choice(["forward", "sideways", "both"]), default="both", show_default=True)
@click.option("--seed", type=seed_type(), default=0, show_default=True,
              help="Seed of the simulation (observation noise).")
@click.option("--course-seed", type=seed_type("course-seed"), default=None,
              help="Seed of the course's rough surface. Default: the committed course's (linkforge.terrain.course.COURSE_SEED).")
@click.option("--time-limit", type=Bounded("time-limit", 0, 3600, lo_open=True, unit="s"), default=60.0,
              show_default=True, help="Seconds a robot has to finish the 24 m course.")
@click.option("--stall-time", type=Bounded("stall-time", 0, 3600, unit="s"), default=20.0, show_default=True,
              help="A robot gaining < 0.25 m in this many seconds is stuck and stops (0: never).")
@click.option("--speed", "command_speed", type=Bounded("speed", 0, 2, lo_open=True, unit="m/s"), default=1.0,
              show_default=True, help="Commanded speed, m/s.")
@click.option("--heading-gain", type=Bounded("heading-gain", 0, 20, lo_open=True, unit="/s"), default=HEADING_GAIN,
              show_default=True, help="Steering: yaw rate = gain x heading error (training samples with 0.5).")
@click.option("--device", default="cpu", show_default=True, help="Torch device of the env and policy.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("bench/traverse"), show_default=True,
              help="Output directory (written atomically).")
@click.option("--force", is_flag=True, help="Replace an existing output directory.")
@click.option("--plots/--no-plots", default=True, show_default=True, help="Write the three figures.")
def traverse(limbs, policies, robots, direction, seed, course_seed, time_limit, stall_time, command_speed, heading_gain,
             device, out, force, plots):
    """The paper's traverse course: flat, flat, slope, rough slope (4 x 6 m), commanded 1 m/s.

    Writes results.json, results.csv, trajectories.png, speed.png, cot.png (not with --no-plots) and report.md.

    \b
    Example:
      linkforge bench traverse --limbs bennett,planar --robots 10 --direction forward --out bench/t
      linkforge bench traverse --policy bennett=runs/bennett --limbs bennett --out bench/b --force
      linkforge bench traverse --course-seed 1 --out bench/seed1     # the same course, another rough surface
    """
    from linkforge.bench.traverse import (
        parse_directions,
        parse_limbs,
        parse_policy_args,
        resolve_policies,
        run_traverse,
    )
    from linkforge.export.writer import check_output_dir
    from linkforge.rl.commands import check_policy_source

    check_device(device)
    check_output_dir(out, force=force, kinds=("benchmark",))
    for limb, p in resolve_policies(parse_limbs(limbs), parse_policy_args(policies)).items():
        check_policy_source(p, f"policy for {limb}", limb=limb)  # trained on a robot of that limb
    res = run_traverse(limbs=parse_limbs(limbs), policies=parse_policy_args(policies), robots=robots,
                       directions=parse_directions(direction), seed=seed, course_seed=course_seed, out=out,
                       time_limit=time_limit,
                       command_speed=command_speed, force=force, device=device, command_line=_command_line(out),
                       progress=_say, stall_time=stall_time, heading_gain=heading_gain, plots=plots)
    _summary(res, out)


def _summary(res: dict, out: Path) -> None:
    from rich.console import Console
    from rich.table import Table

    from linkforge.bench.report import claims

    t = Table(title="traverse benchmark")
    for c in ("limb", "direction", "completed", "reached (m)", "time (s)", "energy (J)", "COT"):
        t.add_column(c)
    for run in res["runs"].values():
        s = run["summary"]

        def f(e, d):
            return "n/a" if e["mean"] is None else f"{e['mean']:.{d}f}"

        t.add_row(run["limb"], run["direction"], f"{s['completed']}/{s['robots']}", f(s["progress"], 1), f(s["time"], 1),
                  f(s["energy"], 0), f(s["cot"], 3))
    con = Console(stderr=False)
    con.print(t)
    for c in claims(res):
        con.print(f"[bold]{c['verdict']}[/bold]: {c['key']} (paper {c['paper']}; this run {c['measured']})")
    click.echo(f"wrote {out}/ (results.json, results.csv, plots, report.md)")


@bench.command()
@click.option("--policy", type=click.Path(path_type=Path), default=None,
              help="The wheel-leg policy (run directory or checkpoint). Default: examples/policies/bennett-wheel.")
@click.option("--terrains", default="flat,discrete,rough_slope,slope,stairs_down,stairs_up", show_default=True)
@click.option("--commands", "cmds", default="forward,backward,left,right", show_default=True)
@click.option("--robots", type=ROBOTS, default=10, show_default=True, help="Robots per terrain and command.")
@click.option("--speed", "command_speed", type=Bounded("speed", 0, 2, lo_open=True, unit="m/s"), default=0.6,
              show_default=True, help="Commanded speed, m/s.")
@click.option("--duration", type=Bounded("duration", 0, 3600, lo_open=True, unit="s"), default=10.0,
              show_default=True, help="Seconds per trial.")
@click.option("--difficulty", type=Bounded("difficulty", 0, 1), default=0.4, show_default=True,
              help="Terrain difficulty in [0, 1].")
@click.option("--seed", type=seed_type(), default=0, show_default=True)
@click.option("--device", default="cpu", show_default=True)
@click.option("--out", type=click.Path(path_type=Path), default=Path("bench/wheel"), show_default=True)
@click.option("--force", is_flag=True, help="Replace an existing output directory.")
def wheel(policy, terrains, cmds, robots, command_speed, duration, difficulty, seed, device, out, force):
    """The wheel-leg policy on flat, discrete, rough slope, slope, stairs down and stairs up, commanded
    forward, backward, left and right: success rate and speed per terrain and command.

    \b
    Example:
      linkforge bench wheel --policy runs/wheel --robots 5 --out bench/wheel
    """
    from linkforge.bench.traverse import shipped_policy
    from linkforge.bench.wheel import run_wheel
    from linkforge.export.writer import check_output_dir
    from linkforge.rl.commands import check_policy_source

    check_device(device)
    check_output_dir(out, force=force, kinds=("benchmark",))
    check_policy_source(policy if policy is not None else shipped_policy("bennett-wheel"), limb="bennett-wheel")
    res = run_wheel(policy=policy, terrains=terrains, commands=cmds, robots=robots, command_speed=command_speed,
                    duration=duration, difficulty=difficulty, seed=seed, device=device, out=out, force=force,
                    command_line=_command_line(out), progress=_say)
    from rich.console import Console
    from rich.table import Table

    t = Table(title="wheel-leg benchmark: success rate / speed along the command (m/s)")
    t.add_column("terrain")
    for c in res["commands"]:
        t.add_column(c)
    for ter in res["terrains"]:
        row = []
        for c in res["commands"]:
            cell = res["cells"][f"{ter}/{c}"]
            sp = cell["speed"]["mean"]
            row.append(f"{cell['success_rate']:.0%} / " + ("n/a" if sp is None else f"{sp:.2f}"))
        t.add_row(ter, *row)
    Console().print(t)
    click.echo(f"wrote {out}/ (results.json, results.csv, report.md)")


@click.command()
@click.option("--preset", type=click.Choice(["cpu", "gpu"]), default="cpu", show_default=True,
              help="cpu: 3 policies per limb, each pre-trained on flat ground and fine-tuned on the rough curriculum "
                   "on its own seed, a budget for 2 cores; gpu: 5 policies per limb from scratch on the paper's rough "
                   "curriculum, 2048 robots.")
@click.option("--config", "config_path", type=click.Path(path_type=Path, dir_okay=False), default=None,
              help="A study TOML merged over the preset.")
@click.option("--limbs", default=None, help="Comma-separated limbs (default: the config's).")
@click.option("--iterations", type=Bounded("iterations", 1, 10**7, integer=True), default=None,
              help="Iterations of every training stage (a pre-training stage of 0 iterations stays off).")
@click.option("--envs", type=Bounded("envs", 1, 65536, integer=True), default=None, help="Training robots per limb.")
@click.option("--robots", type=ROBOTS, default=None,
              help="Robots per policy and direction of every test (course, capability speed, wheel cell).")
@click.option("--seed", type=seed_type(), default=None)
@click.option("--device", default=None, help="Torch device (cpu, cuda); cpu trains on native MuJoCo, cuda on MuJoCo Warp.")
@click.option("--jobs", type=Bounded("jobs", 1, 64, integer=True), default=None,
              help="Trainings at once, each in its own process on one thread (default: the preset's; cpu 2, gpu 1).")
@click.option("--out", type=click.Path(path_type=Path), default=Path("study"), show_default=True,
              help="Study directory; rerunning resumes it.")
@click.option("--force", is_flag=True, help="Rerun every stage even when it is up to date.")
def study(preset, config_path, limbs, iterations, envs, robots, seed, device, jobs, out, force):
    """The whole comparison, resumable: build the limbs, train each, run the benchmarks, write the report.

    Each stage is skipped when its outputs exist and its inputs (configs, upstream outputs) are
    unchanged; an interrupted study resumes where it stopped.

    \b
    Example:
      linkforge study --out study/                      # CPU default
      linkforge study --preset gpu --device cuda --out study-gpu/
      linkforge study --iterations 2 --envs 8 --robots 2 --out tiny-study   # a smoke run
    """
    from linkforge.bench.study import load_study_config, run_study
    from linkforge.export.writer import check_output_dir

    if config_path is not None:
        check_study_toml(config_path, preset)
    check_output_dir(out, kinds=("study",), into=True)
    cfg = load_study_config(preset=preset, path=config_path, limbs=limbs, iterations=iterations, envs=envs,
                            robots=robots, seed=seed, device=device, jobs=jobs)
    check_study_values(cfg)
    done = run_study(cfg, out, force=force, progress=_say, command_line=_command_line(out))
    for d in done:
        click.echo(f"{d['stage']}: {d['status']}" + (f" ({d['wall_s']:.0f} s)" if "wall_s" in d else ""))
    click.echo(f"report: {out}/report.md")


def check_study_toml(path: Path, preset: str) -> None:
    """A study TOML: known keys (nearest valid one named) with values of the preset's types."""
    from linkforge.bench.presets import OPTIONAL
    from linkforge.bench.study import PRESETS
    from linkforge.dicts import deep_merge
    from linkforge.inputs import check_schema, read_toml
    from linkforge.rl.config import check_config_doc

    doc = read_toml(path, "config")
    where = f"config {str(path)!r}"
    from linkforge.bench.errors import BenchError

    try:
        tmpl = deep_merge(copy.deepcopy(PRESETS.get(preset, PRESETS["cpu"])), OPTIONAL)
        tmpl["train"]["overrides"], tmpl["train"]["limb"] = {}, {}
        check_schema(doc, tmpl, open_keys=("train.overrides", "train.limb"), error=BenchError)
        check_config_doc((doc.get("train") or {}).get("overrides") or {})
        for _limb, over in ((doc.get("train") or {}).get("limb") or {}).items():
            check_config_doc(over)
    except BenchError as exc:
        raise BenchError(f"{where}: {exc}") from None
    except Exception as exc:
        from linkforge.errors import LinkforgeError

        if isinstance(exc, LinkforgeError):
            raise BenchError(f"{where}: {exc}") from None
        raise


def check_study_values(cfg: dict) -> None:
    """Ranges of the study's numbers (the types are the TOML schema's), before any stage runs."""
    from linkforge.bench.errors import BenchError

    def within(name, v, lo, hi, lo_open=False):
        import math

        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v > hi or (
                v <= lo if lo_open else v < lo):
            raise BenchError(f"{name} = {v!r} is invalid: it must be a finite number in "
                             f"{'(' if lo_open else '['}{lo:g}, {hi:g}]")

    tv, wh = cfg["traverse"], cfg["wheel"]
    within("traverse.time_limit", tv["time_limit"], 0, 3600, lo_open=True)
    within("traverse.speed", tv["speed"], 0, 2, lo_open=True)
    within("traverse.stall_time", tv["stall_time"], 0, 3600)
    within("traverse.robots", tv["robots"], 1, 10000)
    within("wheel.speed", wh["speed"], 0, 2, lo_open=True)
    within("wheel.duration", wh["duration"], 0, 3600, lo_open=True)
    within("wheel.difficulty", wh["difficulty"], 0, 1)
    within("wheel.robots", wh["robots"], 1, 10000)
    within("wheel.iterations", wh["iterations"], 1, 10**7)
    within("seed", cfg["seed"], 0, 2**32 - 1)
    check_device(cfg["train"].get("device"), "train.device")
