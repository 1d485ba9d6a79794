"""`linkforge train`, `linkforge play`, `linkforge export-policy`: option parsing and rich progress.

Each command calls one library function (runner.train, play.play, export.export_policy); bad
arguments raise LinkforgeError, which the CLI group turns into one stderr line and exit code 2.
"""

from __future__ import annotations

import logging
import math
import os
import time
from pathlib import Path

import click

from linkforge.errors import LinkforgeError
from linkforge.rl.config import BACKENDS, LIMBS, MODELS, TERRAINS


def _num(v, fmt="{:.3g}"):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)


@click.command()
@click.option("--limb", type=click.Choice(LIMBS), default="bennett", show_default=True, help="Limb type.")
@click.option("--model", "model", type=click.Choice(MODELS), default="closed", show_default=True,
              help="closed: the true loop; open-chain: the loop cut into a serial chain (the paper's Isaac Gym model).")
@click.option("--terrain", type=click.Choice(TERRAINS), default="flat", show_default=True)
@click.option("--envs", type=int, default=None, help="Robots stepped together (default: the limb config's, sized for 2 cores).")
@click.option("--iterations", type=int, default=None, help="Total PPO iterations of the run (default: the config's).")
@click.option("--backend", type=click.Choice(BACKENDS), default="mujoco", show_default=True)
@click.option("--device", default="cpu", show_default=True, help="cpu, or cuda / cuda:N with --backend warp.")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--out", type=click.Path(path_type=Path), default=Path("runs/default"), show_default=True,
              help="Run directory (config.json, checkpoints/, tb/).")
@click.option("--resume", is_flag=True, help="Continue the run in --out from its newest checkpoint.")
@click.option("--save-interval", type=int, default=None, help="Checkpoint every N iterations.")
@click.option("--config", "config_path", type=click.Path(path_type=Path, dir_okay=False), default=None,
              help="A TOML file to use instead of the limb's configs/<limb>.toml.")
@click.option("--threads", type=int, default=0, show_default=True,
              help="CPU threads for physics and PPO (0: all cores). Use 1 per run when several runs share a machine.")
@click.option("--init-from", "init_from", type=click.Path(path_type=Path), default=None,
              help="Start from a trained policy: a run, a checkpoint, or a policy folder with weights.pt "
                   "(e.g. examples/policies/bennett). Height-sample inputs it lacks start at zero weight.")
@click.option("--quiet", is_flag=True, help="One log line per checkpoint instead of the live panel.")
def train(limb, model, terrain, envs, iterations, backend, device, seed, out, resume, save_interval, config_path,
          threads, init_from, quiet):
    """Train a locomotion policy with PPO (rsl_rl) on the closed-loop robot.

    \b
    Example:
      linkforge train --limb bennett --terrain flat --envs 512 --iterations 300 --out runs/bennett_flat
      linkforge train --out runs/bennett_flat --resume
      linkforge train --limb bennett --terrain course-types --init-from examples/policies/bennett --out runs/b_ct
    """
    from rich.console import Console
    from rich.live import Live
    from rich.table import Table

    from linkforge.rl.runner import train as run_train

    if envs is not None and envs < 1:
        raise LinkforgeError(f"envs = {envs} is invalid: must be an integer >= 1")
    if iterations is not None and iterations < 1:
        raise LinkforgeError(f"iterations = {iterations} is invalid: must be an integer >= 1")
    if save_interval is not None and save_interval < 1:
        raise LinkforgeError(f"save-interval = {save_interval} is invalid: must be an integer >= 1")
    if resume and not (out / "config.json").exists():
        raise LinkforgeError(f"run = {str(out)!r} does not exist or has no config.json: nothing to resume")
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    console = Console(stderr=True)
    t0 = time.time()
    live = {"obj": None}

    def table(st):
        t = Table(title=f"linkforge train {limb} ({model}, {terrain}) -> {out}", expand=False)
        for col in ("iter", "env steps/s", "mean reward", "ep length", "terrain lvl", "energy/ep (J)",
                    "unstable", "falls", "elapsed"):
            t.add_column(col, justify="right")
        t.add_row(f"{st['iteration']}/{st['end']}", _num(st.get("env_steps_per_s"), "{:.0f}"),
                  _num(st.get("mean_reward")), _num(st.get("mean_episode_length"), "{:.0f}"),
                  _num(st.get("terrain_level"), "{:.2f}"), _num(st.get("energy_J"), "{:.1f}"),
                  str(st.get("unstable_total", 0)), str(st.get("falls_total", 0)), f"{time.time() - t0:.0f} s")
        return t

    def on_start(env, trainer, total):
        console.print(f"[bold]{env.num_envs}[/] robots, {env.num_actions} actions, {env.num_obs} observations, "
                      f"policy dt {env.dt:g} s, backend {env.cfg['env']['backend']}; iteration "
                      f"{trainer.iteration} of {total}")

    def cb(st):
        if quiet:
            if st["iteration"] % 10 == 0 or st["iteration"] == st["end"]:
                console.print(f"it {st['iteration']}/{st['end']}  {st['env_steps_per_s']:.0f} steps/s  reward "
                              f"{_num(st.get('mean_reward'))}  len {_num(st.get('mean_episode_length'), '{:.0f}')}  "
                              f"energy {_num(st.get('energy_J'), '{:.1f}')} J  unstable {st['unstable_total']}  "
                              f"falls {st['falls_total']}  {time.time() - t0:.0f} s")
            return
        if live["obj"] is None:
            live["obj"] = Live(table(st), console=console, refresh_per_second=2)
            live["obj"].start()
        live["obj"].update(table(st))

    if threads < 0:
        raise LinkforgeError(f"threads = {threads} is invalid: must be >= 0 (0: all cores)")
    overrides = {"train": {"save_interval": save_interval}} if save_interval else {}
    if threads:
        overrides["env"] = {"nthread": threads}
    try:
        stats = run_train(limb=limb, model=model, terrain=terrain, envs=envs, iterations=iterations, backend=backend,
                          device=device, seed=seed, out=out, resume=resume, overrides=overrides, callback=cb,
                          on_start=on_start, config_path=config_path, init_from=init_from)
    finally:
        if live["obj"] is not None:
            live["obj"].stop()
    click.echo(f"trained {stats.get('iteration', '?')} iterations into {out} "
               f"(mean reward {_num(stats.get('mean_reward'))}, {stats.get('unstable_total', 0)} unstable resets)")


@click.command()
@click.argument("run", type=click.Path(path_type=Path))
@click.option("--video", type=click.Path(path_type=Path, dir_okay=False), default=None, help="Write an MP4 here.")
@click.option("--terrain", type=click.Choice(TERRAINS), default=None, help="Default: the run's terrain.")
@click.option("--seconds", type=float, default=10.0, show_default=True)
@click.option("--command", "command", nargs=3, type=float, default=(0.8, 0.0, 0.0), show_default=True,
              help="vx (m/s), vy (m/s), heading (rad).")
@click.option("--envs", type=int, default=1, show_default=True, help="Robots to evaluate (the video shows the first).")
@click.option("--width", type=int, default=640, show_default=True)
@click.option("--height", type=int, default=480, show_default=True)
def play(run, video, terrain, seconds, command, envs, width, height):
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

    if envs < 1:
        raise LinkforgeError(f"envs = {envs} is invalid: must be an integer >= 1")
    if not seconds > 0:
        raise LinkforgeError(f"seconds = {seconds} is invalid: must be > 0")
    res = run_play(run, video=video, terrain=terrain, seconds=seconds, command=tuple(command), envs=envs,
                   width=width, height=height)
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
    from linkforge.rl.export import export_policy as run_export

    written = run_export(run, out=out, onnx=onnx)
    for p in written:
        click.echo(str(p))
