"""`linkforge train`'s robot options and the one rule between them.

The robot is named exactly one way: `--design PATH` (a build directory, its design.json, or a run), the design
flags of `linkforge build` (`--type --a --b --alpha --beta --branch --preset --wheel --motor`), or `--limb`, the
presets' shorthand. None of them: the bennett preset, or a resumed run's own robot.
"""

from __future__ import annotations

from pathlib import Path

import click

from linkforge.cli_design import (
    LOOP_PARAMS,
    VARIANT_PARAMS,
    design_options,
    given_options,
    make_design,
    variant_options,
)
from linkforge.errors import LinkforgeError
from linkforge.rl.config import LIMBS

DESIGN_PARAMS = LOOP_PARAMS + VARIANT_PARAMS


def robot_options(fn):
    """--design, --limb, then the design flags (as `linkforge build` has them)."""
    fn = variant_options(fn)
    fn = design_options(fn)
    fn = click.option("--limb", type=click.Choice(LIMBS), default=None,
                      help="A preset robot: shorthand for its design (default: bennett).")(fn)
    return click.option("--design", "design_path", type=click.Path(path_type=Path), default=None, metavar="PATH",
                        help="The robot of a build: a directory written by `linkforge build`, its design.json, "
                             "or a run trained on one. Excludes --limb and the design flags.")(fn)


def train_design(ctx: click.Context, params: dict):
    """The RobotDesign the options name, or None (the default preset, or a resumed run's own robot).

    Refuses two ways of naming the robot at once; reads and validates a --design path."""
    flags = given_options(ctx, DESIGN_PARAMS)
    path, limb = params.get("design_path"), params.get("limb")
    if path is not None and limb is not None:
        raise LinkforgeError("--design and --limb both name the robot: give one (--limb is the presets' shorthand)")
    if path is not None and flags:
        raise LinkforgeError(f"--design takes the whole robot from {str(path)!r}: drop {', '.join(flags)} (the design "
                             "flags describe a new robot, without --design)")
    if limb is not None and flags:
        raise LinkforgeError(f"--limb {limb} names a preset robot: drop {', '.join(flags)}, or leave --limb out to "
                             "train the design the flags describe")
    if path is not None:
        from linkforge.rl.robot import read_design

        return read_design(path)
    if flags:
        return make_design(*(params[k] for k in DESIGN_PARAMS))
    if limb is not None:
        from linkforge.design.presets import for_limb

        return for_limb(limb)
    return None
