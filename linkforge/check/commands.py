"""`linkforge check DIR` and `linkforge sim SIMULATOR DIR` (imported lazily by linkforge.cli)."""

from __future__ import annotations

from pathlib import Path

import click


@click.command()
@click.argument("build_dir", type=click.Path(path_type=Path, exists=True, file_okay=False))
@click.option("--sim", "sims", multiple=True,
              help="Only these checkers (repeatable): mujoco, open-chain, pybullet, usd, drake. Default: all.")
@click.option("--json", "as_json", is_flag=True, help="Print exactly one JSON document.")
def check(build_dir, sims, as_json):
    """Load a build's models in every available simulator, drive the motors over their range and
    compare against the analytic solver. Exit code 1 when a figure misses its bound.

    \b
    Example:
      linkforge check build/
      linkforge check build/ --sim mujoco --json
    """
    from linkforge.check.registry import failed, run_checks
    from linkforge.check.report import markdown, to_json

    rows = run_checks(build_dir, list(sims) or None)
    click.echo(to_json(rows, str(build_dir)) if as_json else markdown(rows, f"linkforge check {build_dir}"))
    return 1 if failed(rows) else 0


@click.command()
@click.argument("simulator")
@click.argument("build_dir", type=click.Path(path_type=Path, exists=True, file_okay=False))
def sim(simulator, build_dir):
    """Open a build in a simulator's interactive viewer (mujoco, pybullet).

    \b
    Example:
      linkforge sim mujoco build/
    """
    from linkforge.check.registry import VIEWERS, CheckError, load_checkers

    load_checkers()
    if simulator not in VIEWERS:
        raise CheckError(f"simulator = {simulator!r} has no viewer: choose from {', '.join(sorted(VIEWERS))}")
    VIEWERS[simulator](build_dir)
