"""The linkforge command line: each command parses its options and calls one library function.

Commands outside design/kinematics live next to their library (`linkforge/<pkg>/commands.py`) and
are imported lazily, so `linkforge solve` never imports torch or a simulator.
"""

from __future__ import annotations

import importlib
import json
import math
import os
import signal
import sys
import threading
from pathlib import Path

import click

from linkforge import __version__
from linkforge.cli_design import Number as _Number
from linkforge.cli_design import design_options as _design_options
from linkforge.cli_design import make_design as _make_design
from linkforge.cli_design import module_changes, module_options, variant_options
from linkforge.errors import LinkforgeError, reraise_interruption

LAZY_COMMANDS = {
    "check": "linkforge.check.commands:check",
    "sim": "linkforge.check.commands:sim",
    "train": "linkforge.rl.commands:train",
    "play": "linkforge.rl.commands:play",
    "export-policy": "linkforge.rl.commands:export_policy",
    "bench": "linkforge.bench.commands:bench",
    "study": "linkforge.bench.commands:study",
    "sweep": "linkforge.sweep.commands:sweep",
    "view": "linkforge.view.commands:view",
    "deploy": "linkforge.deploy.commands:deploy",
    "calibrate": "linkforge.deploy.commands:calibrate",
    "emulate-bus": "linkforge.deploy.commands:emulate_bus",
}


def fail(message: str) -> "NoReturn":  # noqa: F821
    """One line on stderr and exit code 2."""
    click.echo(f"linkforge: error: {_one_line(message, 1000)}", err=True)
    sys.exit(2)


def _unavailable(name: str, exc: Exception) -> click.Command:
    """A stand-in for a command whose backend is missing: listed in --help, fails in one line."""

    def run(**_):
        raise LinkforgeError(f"command {name!r} is unavailable: {exc}")

    return click.Command(name, callback=run, help=f"(unavailable: {exc})",
                         context_settings={"ignore_unknown_options": True, "allow_extra_args": True})


class LinkforgeGroup(click.Group):
    """A group whose every error is one stderr line with exit code 2 (never a traceback)."""

    def list_commands(self, ctx):
        return sorted(set(super().list_commands(ctx)) | set(LAZY_COMMANDS))

    def get_command(self, ctx, name):
        if name in LAZY_COMMANDS:
            mod, attr = LAZY_COMMANDS[name].split(":")
            try:
                return getattr(importlib.import_module(mod), attr)
            except ImportError as exc:
                reraise_interruption(exc)  # a Ctrl-C or SIGTERM during the import, not a missing package
                return _unavailable(name, exc)
        return super().get_command(ctx, name)

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        args = list(sys.argv[1:] if args is None else args)
        debug = _debug_requested(args)
        previous = _install_sigterm()
        try:
            try:
                rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
            except Exception as exc:  # an interruption that extension code reported as its own error
                reraise_interruption(exc)
                if _SIGTERM_SEEN.is_set():  # ... or replaced with its own, chain and all (numpy's comparisons)
                    raise Terminated() from exc
                raise
        except click.exceptions.Exit as exc:
            sys.exit(exc.exit_code)
        except (click.exceptions.Abort, KeyboardInterrupt):
            click.echo("linkforge: aborted", err=True)
            sys.exit(130)
        except Terminated:
            click.echo("linkforge: terminated", err=True)
            sys.exit(143)
        except click.ClickException as exc:
            fail(exc.format_message())
        except LinkforgeError as exc:
            if debug:
                raise
            fail(str(exc))
        except OSError as exc:  # the file system said no: a path the user gave, not a bug
            if debug:
                raise
            fail(_os_message(exc))
        except Exception as exc:  # a bug: one line, the traceback only on request
            if debug:
                raise
            click.echo(f"linkforge: internal error: {_one_line(f'{type(exc).__name__}: {exc}')} "
                       "(rerun with --debug for the traceback)", err=True)
            sys.exit(1)
        finally:
            _restore_sigterm(previous)
        if isinstance(rv, int) and rv:
            sys.exit(rv)
        sys.exit(0)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that staging folders are cleaned up on the way out."""


# Set by the handler: a SIGTERM whose exception extension code swallowed still ends the run as one.
_SIGTERM_SEEN = threading.Event()


def _install_sigterm():
    def handler(signum, frame):
        _SIGTERM_SEEN.set()
        raise Terminated()

    _SIGTERM_SEEN.clear()
    try:
        return signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread (e.g. a test runner's worker)
        return None


def _restore_sigterm(previous) -> None:
    if previous is not None:
        try:
            signal.signal(signal.SIGTERM, previous)
        except ValueError:
            pass


def _debug_requested(args: list[str]) -> bool:
    if os.environ.get("LINKFORGE_DEBUG", "") not in ("", "0"):
        return True
    for a in args:  # the group's own options come before the command's name
        if a == "--debug":
            return True
        if not a.startswith("-"):
            return False
    return False


def _one_line(text: str, limit: int = 400) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _os_message(exc: OSError) -> str:
    what = exc.strerror or str(exc)
    if exc.filename is not None:
        return f"{str(exc.filename)!r}: {what}" + (f" (-> {str(exc.filename2)!r})" if exc.filename2 else "")
    return what


@click.group(cls=LinkforgeGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="linkforge")
@click.option("--debug", is_flag=True, help="Show the traceback of an error (also LINKFORGE_DEBUG=1).")
def cli(debug):
    """linkforge: closed-loop robot limbs, from a few numbers to printable parts, simulator models
    and trained policies.

    \b
    Example:
      linkforge build --type bennett --alpha 30 --out build/
    """


# the finest step an input angle must resolve: past about 8.6e9 deg a double cannot tell angles this far apart
ANGLE_RESOLUTION_DEG = 1e-6


@cli.command()
@_design_options
@click.option("--input-angle", type=_Number("input-angle", "an angle in degrees in (0, 180) or (180, 360)"),
              required=True, help="theta1 of the DH loop, degrees.")
@click.option("--json", "as_json", is_flag=True, help="Print exactly one JSON document.")
def solve(type_, a, b, alpha, beta, branch, preset, input_angle, as_json):
    """Solve the 4R loop exactly for one input angle.

    \b
    Example:
      linkforge solve --type bennett --alpha 30 --input-angle 60 --json
    """
    from linkforge.kinematics.dh import dh_transform
    from linkforge.kinematics.loop import dh_rows, solve_loop

    if not math.isfinite(input_angle):
        raise LinkforgeError(
            f"input-angle = {input_angle!r} deg is invalid: it must be a finite angle in (0, 180) or (180, 360) deg"
        )
    if math.ulp(input_angle) > ANGLE_RESOLUTION_DEG:
        raise LinkforgeError(
            f"input-angle = {input_angle!r} deg is past float precision (the nearest doubles lie "
            f"{math.ulp(input_angle):.3g} deg apart, coarser than {ANGLE_RESOLUTION_DEG:g} deg): give an angle in "
            "(0, 180) or (180, 360) deg"
        )
    d = _make_design(type_, a, b, alpha, beta, branch, preset)
    loop = d.loop
    sol = solve_loop(loop, math.radians(input_angle))
    arow, alrow = dh_rows(loop)
    th = sol.theta
    T1 = dh_transform(th[0], arow[0], alrow[0])
    T2 = dh_transform(th[1], arow[1], alrow[1])
    foot = (T1 @ T2 @ [d.limb.foot_ext, 0.0, 0.0, 1.0])[:3]
    doc = {
        "type": loop.type,
        "params": {"a": loop.a, "b": loop.b, "alpha_deg": math.degrees(loop.alpha),
                   "beta_deg": math.degrees(loop.beta)},
        "branch": loop.branch,
        "dh": [{"a": float(arow[i]), "alpha": float(alrow[i]), "d": 0.0, "theta": float(th[i])} for i in range(4)],
        "foot": [float(v) for v in foot],
        "closure_residual": float(sol.residual),
    }
    if as_json:
        click.echo(json.dumps(doc))
        return
    click.echo(f"{loop.type} loop, branch {loop.branch}, K = {loop.K:.6g}")
    click.echo(f"{'joint':>5} {'a (m)':>10} {'alpha (deg)':>12} {'theta (deg)':>12}")
    for i, row in enumerate(doc["dh"], 1):
        click.echo(f"{i:>5} {row['a']:>10.4f} {math.degrees(row['alpha']):>12.4f} {math.degrees(row['theta']):>12.4f}")
    click.echo(f"foot (DH frame 0, m): [{', '.join(f'{v:.5f}' for v in doc['foot'])}]")
    click.echo(f"closure residual: {doc['closure_residual']:.2e}")


@cli.command()
@_design_options
@click.option("--foot", nargs=3, type=_Number("foot", "three coordinates X Y Z in metres"), required=True,
              help="Foot point X Y Z in the hip frame (x forward, y left, z up; origin on the hip axis), metres.")
@click.option("--branch-ik", type=_Number("branch-ik", "an integer >= 0", integer=True), default=None,
              help="Which solution: the k-th in ascending theta1 (default: the one nearest the home pose).")
@click.option("--json", "as_json", is_flag=True, help="Print exactly one JSON document.")
def ik(type_, a, b, alpha, beta, branch, preset, foot, branch_ik, as_json):
    """Motor angles (hip, motor A, motor B) that put the foot of a left limb at a point.

    The point is in the hip frame with the hip motor at zero; the foot must be below the hip axis.

    \b
    Example:
      linkforge ik --type planar --foot 0.03 0.045 -0.25 --json
    """
    from linkforge.kinematics.limb import CoaxialLimb

    for name, v in zip("XYZ", foot, strict=True):
        if not math.isfinite(v):
            raise LinkforgeError(f"foot {name} = {v!r} m is invalid: it must be a finite coordinate in metres")
    if foot[2] >= 0:
        raise LinkforgeError(f"foot Z = {foot[2]!r} m is invalid: the foot must be below the hip axis (Z < 0)")
    if branch_ik is not None and branch_ik < 0:
        raise LinkforgeError(f"branch-ik = {branch_ik} is invalid: it must be an integer >= 0")
    d = _make_design(type_, a, b, alpha, beta, branch, preset)
    limb = CoaxialLimb(d.limb)
    res = limb.ik([float(v) for v in foot], branch=branch_ik)
    q = [float(v) for v in res.q]
    loop = d.loop
    doc = {
        "type": loop.type,
        "params": {"a": loop.a, "b": loop.b, "alpha_deg": math.degrees(loop.alpha),
                   "beta_deg": math.degrees(loop.beta)},
        "branch": loop.branch,
        "foot": [float(v) for v in foot],
        "q": q,
        "q_deg": [math.degrees(v) for v in q],
        "theta1": float(res.theta1),
        "residual": float(res.residual),
    }
    if as_json:
        click.echo(json.dumps(doc))
        return
    click.echo(f"{loop.type} limb, loop branch {loop.branch}; foot [{', '.join(f'{v:.4f}' for v in foot)}] m")
    for name, v in zip(("hip (q0)", "motor A (qA)", "motor B (qB)"), q, strict=True):
        click.echo(f"{name:>14}: {math.degrees(v):10.4f} deg")
    click.echo(f"{'theta1':>14}: {math.degrees(doc['theta1']):10.4f} deg")
    click.echo(f"{'|fk(q) - foot|':>14}: {doc['residual']:.2e} m")


@cli.command()
@_design_options
@variant_options
@module_options
@click.option("--out", type=click.Path(path_type=Path), default=Path("build"), show_default=True,
              help="Output directory (written atomically).")
@click.option("--formats", default=None, help="Comma-separated formats (default: all). Use 'all' or a subset.")
@click.option("--collision", type=click.Choice(["primitives", "hulls", "mesh"]), default="primitives",
              show_default=True, help="Collision geometry in the simulator models.")
@click.option("--cache-dir", type=click.Path(path_type=Path), default=None,
              help="coacd hull cache (default: ~/.cache/linkforge).")
@click.option("--bed", default="250x250", show_default=True, metavar="XxY",
              help="Print bed in millimetres; parts that do not fit one plate go onto more plates.")
@click.option("--force", is_flag=True, help="Replace an existing output directory.")
def build(type_, a, b, alpha, beta, branch, preset, wheel, motor, toe, coaxial_tilt, stance_hip, stance_theta1, out,
          formats, collision, cache_dir, bed, force):
    """Build a robot: design, printable parts and a model for every simulator.

    \b
    Example:
      linkforge build --type bennett --alpha 30 --out build/ --force
      linkforge build --type planar --formats stl,mjcf --out build/planar
    """
    from linkforge.build import build as run_build
    from linkforge.export.registry import parse_formats
    from linkforge.export.writer import check_output_dir

    d = _make_design(type_, a, b, alpha, beta, branch, preset, wheel, motor)
    changes = module_changes(toe, coaxial_tilt, stance_hip, stance_theta1)
    if changes:
        from linkforge.kinematics.limb import CoaxialLimb

        d = d.with_limb(**changes)
        _ = CoaxialLimb(d.limb).standing_height  # refuse a pose the limb cannot stand in before any meshing
    if formats is not None:
        _nonempty_list("formats", formats)
        parse_formats(formats)
    check_output_dir(out, force=force)  # refuse before any meshing, as the writer would after it
    if cache_dir is not None:
        _check_cache_dir(cache_dir)
    written = run_build(d, out, formats=formats, force=force, collision=collision, cache_dir=cache_dir,
                        progress=lambda m: click.echo(f"  {m}"), settings=_part_settings(bed))
    click.echo(f"wrote {len(written)} files to {out}/ ({d.name}):")
    for p in written:
        click.echo(f"  {out / p}")


def _nonempty_list(name: str, text: str) -> list[str]:
    items = [t.strip() for t in text.split(",")]
    if not any(items) or not all(items):
        raise LinkforgeError(f"{name} = {text!r} is invalid: give a comma-separated list of names, none empty")
    return items


def _check_cache_dir(path: Path) -> None:
    p = Path(path).expanduser().absolute()
    if p.exists() and not p.is_dir():
        raise LinkforgeError(f"cache-dir = {str(p)!r} is a file, not a directory")
    from linkforge.export.writer import nearest_existing, unwritable

    anc = nearest_existing(p)
    if not anc.is_dir():
        raise LinkforgeError(f"cache-dir = {str(p)!r} cannot be created: {str(anc)!r} is a file")
    why = unwritable(anc)
    if why:
        raise LinkforgeError(f"cache-dir = {str(p)!r} cannot be written: {str(anc)!r} is not writable ({why})")


def _part_settings(bed: str):
    from linkforge.mesh.settings import PartSettings

    try:
        x, y = (float(v) for v in bed.lower().split("x"))
    except ValueError:
        raise LinkforgeError(f"bed = {bed!r} is invalid: give the print bed as XxY millimetres, e.g. 250x250") from None
    if not (x > 0 and y > 0 and x < 1e4 and y < 1e4):
        raise LinkforgeError(f"bed = {bed!r} is invalid: both sides must lie in (0, 10000) mm")
    return PartSettings(bed=(x / 1000.0, y / 1000.0))


def main():
    cli()


if __name__ == "__main__":
    main()
