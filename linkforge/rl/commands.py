"""`linkforge train`, `linkforge play`, `linkforge export-policy`: option parsing and rich progress.

Each command calls one library function (runner.train, play.play, export.export_policy); bad
arguments raise LinkforgeError, which the CLI group turns into one stderr line and exit code 2.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

import click

from linkforge.cli_types import Bounded, check_device, seed_type
from linkforge.errors import LinkforgeError
from linkforge.rl.config import BACKENDS, MAX_ENVS, MAX_ITERATIONS, MODELS, TERRAINS
from linkforge.rl.design_args import robot_options

CKPT_KEYS = ("env_cfg", "obs_dim", "critic_obs_dim", "num_actions", "actor_state_dict", "iter")


def check_checkpoint(file: Path, what: str = "checkpoint") -> dict:
    """A linkforge training checkpoint that rebuilds its actor, or one line naming the file."""
    from linkforge.inputs import InputFileError, load_torch
    from linkforge.rl.config import ConfigError, check_config_doc
    from linkforge.rl.policy import actor_from_checkpoint

    d = load_torch(file, what)
    if not isinstance(d, dict):
        raise InputFileError(f"{what} = {str(file)!r} is not a linkforge checkpoint (it holds {type(d).__name__})")
    missing = [k for k in CKPT_KEYS if k not in d]
    if missing:
        raise InputFileError(f"{what} = {str(file)!r} is not a linkforge checkpoint: key {missing[0]!r} is missing")
    try:
        check_config_doc(d["env_cfg"])
    except ConfigError as exc:
        raise InputFileError(f"{what} = {str(file)!r} holds an invalid training config: {exc}") from None
    _check_recorded_design(d["env_cfg"], f"{what} = {str(file)!r}")
    try:
        actor_from_checkpoint(d)
    except Exception as exc:
        raise InputFileError(f"{what} = {str(file)!r} holds an actor that does not load: "
                             f"{type(exc).__name__}: {' '.join(str(exc).split())[:200]}") from None
    return d


def check_run_config(file: Path, what: str = "config") -> dict:
    from linkforge.inputs import InputFileError, read_json
    from linkforge.rl.config import ConfigError, check_config_doc

    doc = read_json(file, what)
    try:
        check_config_doc(doc)
    except ConfigError as exc:
        raise InputFileError(f"{what} = {str(file)!r}: {exc}") from None
    for sec in ("env", "train"):
        if sec not in doc:
            raise InputFileError(f"{what} = {str(file)!r} is not a training config: section {sec!r} is missing")
    _check_recorded_design(doc, f"{what} = {str(file)!r}")
    return doc


def _check_recorded_design(cfg: dict, where: str) -> None:
    """A recorded env.design must read back as a design (the robot every consumer rebuilds)."""
    from linkforge.rl.robot import design_of_env

    if isinstance(cfg.get("env"), dict) and cfg["env"].get("design") is not None:
        design_of_env(cfg["env"], where)


def check_policy_source(path: Path, what: str = "policy", limb: str | None = None) -> None:
    """What `play`, `export-policy` and `bench --policy` accept (a run, a checkpoint, a policy
    folder or a TorchScript file), read once before any work: a bad file is one line naming it.

    limb: the robot asked for (bennett, planar, spherical, bennett-wheel); a policy trained on another is refused."""
    _check_policy_files(path, what)
    if limb is not None:
        from linkforge.rl.artifacts import policy_env_config
        from linkforge.rl.robot import RobotMismatchError, design_of_env, limb_of

        cfg = policy_env_config(Path(path))
        design = design_of_env(cfg["env"], f"{what} = {str(path)!r}")
        if limb_of(design) != limb:
            raise RobotMismatchError(f"{what} = {str(path)!r} was trained on {design.name} (a {limb_of(design)} "
                                     f"robot), not a {limb} one: give a policy trained on a {limb} design")


def _check_policy_files(path: Path, what: str) -> None:
    from linkforge.inputs import InputFileError, load_torchscript
    from linkforge.rl.checkpoints import latest_checkpoint

    p = Path(path)
    if not p.exists():
        raise InputFileError(f"{what} = {str(p)!r} does not exist: give a run directory, a checkpoint or a policy folder")
    if p.is_dir():
        if (p / "policy.pt").exists():
            load_torchscript(p / "policy.pt", what)
            check_run_config(p / "config.json", f"{what} config")
            return
        ck = latest_checkpoint(p)
        if ck is None:
            raise InputFileError(f"run = {str(p)!r} holds no checkpoints/model_*.pt and no policy.pt")
        check_checkpoint(ck, what)
        return
    if p.suffix != ".pt":
        raise InputFileError(f"{what} = {str(p)!r} is not a .pt checkpoint or TorchScript file")
    try:
        load_torchscript(p, what)
    except InputFileError:
        check_checkpoint(p, what)
        return
    check_run_config(p.parent / "config.json", f"{what} config")


@click.command()
@robot_options
@click.option("--model", "model", type=click.Choice(MODELS), default="closed", show_default=True,
              help="closed: the true loop; open-chain: the loop cut into a serial chain, links 3 and 4 lumped; "
                   "cut-chain: cut as the paper's repository cut it, links 3 and 4 dropped.")
@click.option("--terrain", type=click.Choice(TERRAINS), default="flat", show_default=True)
@click.option("--envs", type=Bounded("envs", 1, MAX_ENVS, integer=True), default=None,
              help="Robots stepped together (default: the limb config's, sized for 2 cores).")
@click.option("--iterations", type=Bounded("iterations", 1, MAX_ITERATIONS, integer=True), default=None,
              help="Total PPO iterations of the run (default: the config's).")
@click.option("--backend", type=click.Choice(BACKENDS), default="mujoco", show_default=True)
@click.option("--device", default="cpu", show_default=True, help="cpu, or cuda / cuda:N with --backend warp.")
@click.option("--seed", type=seed_type(), default=0, show_default=True)
@click.option("--out", type=click.Path(path_type=Path), default=Path("runs/default"), show_default=True,
              help="Run directory (config.json, checkpoints/, tb/).")
@click.option("--resume", is_flag=True, help="Continue the run in --out from its newest checkpoint.")
@click.option("--save-interval", type=Bounded("save-interval", 1, MAX_ITERATIONS, integer=True), default=None,
              help="Checkpoint every N iterations.")
@click.option("--config", "config_path", type=click.Path(path_type=Path, dir_okay=False), default=None,
              help="A TOML file to use instead of the limb's configs/<limb>.toml.")
@click.option("--threads", type=Bounded("threads", 0, 4096, integer=True), default=0, show_default=True,
              help="CPU threads for physics and PPO (0: all cores). Use 1 per run when several runs share a machine.")
@click.option("--init-from", "init_from", type=click.Path(path_type=Path), default=None,
              help="Start from a trained policy: a run, a checkpoint, or a policy folder with weights.pt "
                   "(e.g. examples/policies/bennett). Height-sample inputs it lacks start at zero weight.")
@click.option("--quiet", is_flag=True, help="One log line per checkpoint instead of the live panel.")
@click.pass_context
def train(ctx, design_path, limb, type_, a, b, alpha, beta, branch, preset, wheel, motor, model, terrain, envs,
          iterations, backend, device, seed, out, resume, save_interval, config_path, threads, init_from, quiet):
    """Train a locomotion policy with PPO (rsl_rl) on a robot linkforge builds.

    The robot is named one way: --design PATH (a `linkforge build` directory, its design.json, or a run), the
    design flags of `linkforge build` (--type --a --b --alpha --beta --branch --preset --wheel --motor), or
    --limb (a preset); none of them: the bennett preset, or with --resume the run's own robot. The run records
    its design (config.json env.design, design.json) and the robot.xml trained on (robot.sha256, and its
    fingerprint env.robot_fingerprint); play, export-policy and the benchmarks rebuild that robot and compare.

    \b
    Example:
      linkforge train --limb bennett --terrain flat --envs 512 --iterations 300 --out runs/bennett_flat
      linkforge build --type bennett --alpha 45 --a 0.12 --b 0.15 --out b45 && linkforge train --design b45 --out runs/b45
      linkforge train --type planar --a 0.12 --b 0.16 --out runs/planar_12_16
      linkforge train --out runs/bennett_flat --resume
      linkforge train --limb bennett --terrain course-types --init-from examples/policies/bennett --out runs/b_ct
    """
    from rich.console import Console

    from linkforge.inputs import mujoco_log_to
    from linkforge.rl.design_args import train_design
    from linkforge.rl.runner import TrainRequest
    from linkforge.rl.runner import train as run_train
    from linkforge.rl.train_panel import TrainPanel, num

    design = train_design(ctx, ctx.params)
    robot = _check_train_inputs(design, model, terrain, envs, iterations, backend, device, seed, out, resume,
                                config_path, threads, init_from)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    panel = TrainPanel(Console(stderr=True), f"linkforge train {robot} ({model}, {terrain}) -> {out}", quiet)
    overrides = {"train": {"save_interval": save_interval}} if save_interval else {}
    if threads:
        overrides["env"] = {"nthread": threads}
    absolute = [None if p is None else Path(p).absolute() for p in (out, config_path, init_from)]
    request = TrainRequest(limb=None, design=design, model=model, terrain=terrain, envs=envs, iterations=iterations,
                           backend=backend, device=device, seed=seed, out=absolute[0], resume=resume,
                           overrides=overrides, config_path=absolute[1], init_from=absolute[2])
    try:
        with mujoco_log_to(absolute[0]):  # MuJoCo's warnings log goes into the run, not the cwd
            stats = run_train(request, callback=panel.on_iteration, on_start=panel.on_start)
    finally:
        panel.close()
    click.echo(f"trained {stats.get('iteration', '?')} iterations into {out} "
               f"(mean reward {num(stats.get('mean_reward'))}, {stats.get('unstable_total', 0)} unstable resets)")


def _check_train_inputs(design, model, terrain, envs, iterations, backend, device, seed, out, resume, config_path,
                        threads, init_from) -> str:
    """Everything `train` reads or writes, checked before the robot is built; returns the robot's name."""
    from linkforge.export.writer import check_output_dir, output_kinds
    from linkforge.rl.checkpoints import latest_checkpoint
    from linkforge.rl.config import load_config
    from linkforge.rl.robot import canonical, design_of_env, first_difference, limb_of

    check_device(device)
    if resume and (out / "config.json").is_file():
        check_run_config(out / "config.json", "run config")  # a broken config.json is named as such
    out_abs = check_output_dir(out, kinds=("run",), into=True)
    if "export" in output_kinds(out_abs):
        raise LinkforgeError(f"out = {str(out)!r} is an exported policy, not a run: choose another --out")
    if resume:
        if init_from is not None:
            raise LinkforgeError("init-from starts a new run: a resumed run continues from its own checkpoint")
        if not (out / "config.json").exists():
            raise LinkforgeError(f"run = {str(out)!r} does not exist or has no config.json: nothing to resume")
        doc = check_run_config(out / "config.json", "run config")
        ck = latest_checkpoint(out)
        if ck is None:
            raise LinkforgeError(f"run = {str(out)!r} holds no checkpoints/model_*.pt: nothing to resume "
                                 "(start it again without --resume)")
        check_checkpoint(ck)
        trained = design_of_env(doc["env"], "run config")
        diff = design is not None and first_difference(canonical(design).to_dict(), trained.to_dict())
        if diff:
            raise LinkforgeError(f"run = {str(out)!r} was trained on another robot ({diff}): a resumed run keeps its "
                                 "robot (leave the robot options out, or train a new run)")
        return trained.name
    if out_abs.exists() and latest_checkpoint(out) is not None:
        raise LinkforgeError(f"run = {str(out)!r} already holds checkpoints: pass --resume, or choose another --out")
    if init_from is not None:
        from linkforge.rl.warmstart import load_weights

        load_weights(init_from)  # a missing, corrupted or TorchScript source is one line
    over = {"env": {"model": model, "backend": backend, "device": device, "seed": int(seed)},
            "terrain": {"kind": terrain}}
    if envs is not None:
        over["env"]["num_envs"] = int(envs)
    if iterations is not None:
        over["train"] = {"max_iterations": int(iterations)}
    if threads:
        over["env"]["nthread"] = threads
    if design is None:
        from linkforge.design.presets import for_limb

        design = for_limb("bennett")
    load_config(limb_of(design), over, path=config_path)  # the TOML's keys, types and ranges
    return design.name


VIDEO_SUFFIXES = (".mp4",)


def _check_video(video: Path, width: int, height: int, force: bool) -> None:
    from linkforge.export.writer import MAX_NAME_BYTES, nearest_existing, unwritable

    v = Path(video).expanduser().absolute()
    if v.suffix.lower() not in VIDEO_SUFFIXES:
        raise LinkforgeError(f"video = {str(video)!r} has no .mp4 extension: name the file *.mp4")
    if len(v.name.encode()) > MAX_NAME_BYTES:
        raise LinkforgeError(f"video name is {len(v.name.encode())} bytes long: it must be at most {MAX_NAME_BYTES}")
    if v.is_dir():
        raise LinkforgeError(f"video = {str(video)!r} is a directory")
    if v.exists() and not force:
        raise LinkforgeError(f"video = {str(video)!r} already exists: pass --force to replace it")
    anc = nearest_existing(v.parent)
    if not anc.is_dir():
        raise LinkforgeError(f"video = {str(video)!r} cannot be written: {str(anc)!r} is a file")
    why = unwritable(anc)
    if why:
        raise LinkforgeError(f"video = {str(video)!r} cannot be written: {str(anc)!r} is not writable ({why})")
    for name, n in (("width", width), ("height", height)):
        if n % 2:
            raise LinkforgeError(f"{name} = {n} is invalid with --video: H.264 needs an even number of pixels")


@click.command()
@click.argument("run", type=click.Path(path_type=Path))
@click.option("--video", type=click.Path(path_type=Path, dir_okay=False), default=None, help="Write an MP4 here.")
@click.option("--terrain", type=click.Choice(TERRAINS), default=None, help="Default: the run's terrain.")
@click.option("--seconds", type=Bounded("seconds", 0, 3600, lo_open=True, unit="s"), default=10.0, show_default=True)
@click.option("--command", "command", nargs=3, type=Bounded("command", -10, 10), default=(0.8, 0.0, 0.0),
              show_default=True, help="vx (m/s), vy (m/s), heading (rad).")
@click.option("--envs", type=Bounded("envs", 1, 4096, integer=True), default=1, show_default=True,
              help="Robots to evaluate (the video shows the first).")
@click.option("--width", type=Bounded("width", 16, 4096, integer=True), default=640, show_default=True)
@click.option("--height", type=Bounded("height", 16, 4096, integer=True), default=480, show_default=True)
@click.option("--force", is_flag=True, help="Replace an existing video file.")
def play(run, video, terrain, seconds, command, envs, width, height, force):
    """Run a trained policy (a run directory, a checkpoint or a shipped policy folder); optionally film it.

    \b
    Example:
      linkforge play examples/policies/bennett --video bennett.mp4
    """
    if video is not None:
        # mujoco picks its OpenGL backend when it is first imported: choose the CPU one before that
        # (a user's MUJOCO_GL=egl or glfw wins)
        os.environ.setdefault("MUJOCO_GL", "osmesa")
    from linkforge.rl.play import play as run_play

    if video is not None:
        _check_video(video, width, height, force)
    check_policy_source(run)
    from linkforge.inputs import mujoco_log_to

    run_abs, video_abs = Path(run).absolute(), None if video is None else Path(video).absolute()
    with mujoco_log_to(None):  # (it changes the working directory: paths are made absolute before it)
        res = run_play(run_abs, video=video_abs,
                       terrain=terrain, seconds=seconds, command=tuple(command), envs=envs, width=width,
                       height=height)
    click.echo(f"{res['robots']} robot(s), {res['seconds']:.1f} s at command {tuple(command)}: forward speed "
               f"{res['mean_forward_speed']:.3f} m/s, lateral {res['mean_lateral_speed']:.3f} m/s, falls "
               f"{res['falls']}, energy {res['energy_J']:.1f} J per robot"
               + (f"; video {video}" if video else ""))


@click.command("export-policy")
@click.argument("run", type=click.Path(path_type=Path))
@click.option("--onnx", is_flag=True, help="Also write policy.onnx (TorchScript policy.pt is always written).")
@click.option("--out", type=click.Path(path_type=Path, file_okay=False), default=None,
              help="Output folder (default: RUN/exported).")
def export_policy(run, onnx, out):
    """Export a trained policy for deployment: TorchScript (policy.pt) and ONNX (policy.onnx).

    \b
    Example:
      linkforge export-policy runs/bennett_flat --onnx
    """
    from linkforge.export.writer import check_output_dir
    from linkforge.rl.artifacts import resolve_policy

    check_policy_source(run)
    kind, _, _ = resolve_policy(run)
    if kind == "ckpt":
        target = out if out is not None else (Path(run) if Path(run).is_dir() else Path(run).parent) / "exported"
        check_output_dir(target, kinds=("export",), into=True, what="out")
    from linkforge.rl.export import export_policy as run_export

    target = out if out is not None else (Path(run) if Path(run).is_dir() else Path(run).parent) / "exported"
    for p in _export_staged(lambda tmp: run_export(run, out=tmp, onnx=onnx), Path(target)):
        click.echo(str(p))


def _export_staged(export, target: Path) -> list[Path]:
    """Export into a staging folder, then move it into place: a new folder appears complete or not at
    all; an existing export gets each file replaced, its marker policy.json last."""
    import shutil

    from linkforge.export.writer import atomic_output_dir, clean_stale_staging, staging_dir

    if not target.exists():
        with atomic_output_dir(target, kinds=("export",)) as tmp:
            names = [p.name for p in export(tmp)]
        return [target / n for n in names]
    clean_stale_staging(target)
    tmp = staging_dir(target)
    try:
        names = [p.name for p in export(tmp)]
        for n in sorted(names, key=lambda n: n == "policy.json"):
            os.replace(tmp / n, target / n)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return [target / n for n in names]
