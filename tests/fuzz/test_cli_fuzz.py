"""Hypothesis fuzzing of every subcommand's options: each example gives a command plausible values
for some options and at least one hostile value (a non-finite or out-of-range number, an unknown
name, an empty list, a path that is a file, a user's folder, a read-only place, a 300-character
name, a corrupted file). Every example must end in exit 2 with exactly one `linkforge:` line on
stderr, no traceback, and no file in its workspace changed; for the cheap commands (solve, ik) a
valid example may also succeed (exit 0).

The option lists come from the click commands themselves, so a new option is fuzzed without new
test code (its values come from its type; a new type needs an entry in HOSTILE / PLAUSIBLE).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import click
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from tests.fuzz.cases import SHIPPED, restore_permissions, snapshot
from tests.fuzz.conftest import invoke

RO = Path("/sys/linkforge-fuzz") if hasattr(os, "geteuid") and os.geteuid() == 0 else None

HOSTILE_NUMBERS = ["nan", "inf", "-inf", "1e999", "x", "", str(2**70), "-" + str(2**70), "1e308", "0x10", "1,5"]
HOSTILE_INTS = ["nan", "inf", "x", "", "1.5", str(2**70), "-" + str(2**70), "1e9", "-1"]
HOSTILE_BY_NAME = {"envs": ["1000000000", "0"], "robots": ["1000000000", "0"], "iterations": ["0", "-5"],
                   "width": ["5000", "0"], "height": ["1", "-3"]}
HOSTILE_NAMES = ["lava", "", ",,", " ", "x" * 300, "bennett,,planar", "..", "\u00e9\u00e8"]
HOSTILE_OUT = ["@file", "@userdir", "@ro", "@long", "@cwd", "@filechild"]
HOSTILE_IN = ["@missing", "@garbage", "@emptydir", "@userdir", "@truncated-toml", "@garbage.pt"]

# option name -> values that are valid on their own (so the hostile one decides the outcome)
PLAUSIBLE = {
    "type_": ["bennett", "planar", "spherical"], "a": ["0.134", "0.1"], "b": ["0.134", "0.2"],
    "alpha": ["30", "45"], "beta": ["150"], "branch": ["0", "1"], "preset": None, "input_angle": ["60", "120"],
    "foot": [("0.03", "0.045", "-0.25")], "branch_ik": ["0"], "out": ["@new"], "formats": ["mjcf", "stl,mjcf"],
    "collision": None, "bed": ["250x250"], "limb": None, "model": None, "terrain": None, "envs": ["4"],
    "iterations": ["1"], "backend": ["mujoco"], "device": ["cpu"], "seed": ["0", "7"], "save_interval": ["1"],
    "threads": ["1"], "seconds": ["0.1"], "command": [("0.5", "0", "0")], "width": ["64"], "height": ["48"],
    "limbs": ["bennett"], "robots": ["1"], "direction": None, "time_limit": ["1"], "stall_time": ["0"],
    "command_speed": ["0.5"], "terrains": ["flat"], "cmds": ["forward"], "duration": ["1"], "difficulty": ["0.4"],
    "sims": ["mujoco"], "simulator": ["mujoco"],
}
# options whose value names something to read (hostile inputs) rather than to write
INPUTS = {"config_path", "init_from", "policy", "policies", "run", "build_dir"}
CHEAP = {"solve", "ik"}  # a valid example may simply succeed


def _commands():
    from linkforge.cli import cli

    ctx = click.Context(cli)
    out = []

    def walk(cmd, prefix):
        if isinstance(cmd, click.Group):
            for n in cmd.list_commands(ctx):
                walk(cmd.get_command(ctx, n), [*prefix, n])
        else:
            out.append((tuple(prefix), cmd))

    walk(cli, [])
    return out


# `view` serves until Ctrl-C: a hostile value it ignores (the replay-only --terrain in the designer,
# any --host string) would serve forever; its refusals have their own tests (tests/view)
SERVERS = {"view"}
COMMANDS = [(p, c) for p, c in _commands() if p[0] not in SERVERS]


def _hostile(p: click.Parameter) -> list:
    if p.name in INPUTS:
        return HOSTILE_IN
    if p.name in ("out", "cache_dir", "video"):
        return HOSTILE_OUT + (["@noext"] if p.name == "video" else [])
    t = p.type
    if p.name in HOSTILE_BY_NAME:
        return HOSTILE_BY_NAME[p.name] + (HOSTILE_INTS if t.name == "integer" else HOSTILE_NUMBERS)
    if isinstance(t, click.Choice):
        return ["lava", "", "BENNETT"]
    if t.name == "integer":
        return HOSTILE_INTS
    if t.name == "number":
        return HOSTILE_NUMBERS
    return HOSTILE_NAMES


def _plausible(p: click.Parameter) -> list | None:
    if isinstance(p.type, click.Choice):
        return list(p.type.choices)
    return PLAUSIBLE.get(p.name)


def _materialise(token, ws: Path):
    """Turn a token into a real path inside the example's workspace."""
    if isinstance(token, tuple):
        return list(token)
    if not isinstance(token, str) or not token.startswith("@"):
        return [token]
    kind = token[1:]
    if kind == "new":
        return [str(ws / "new-out")]
    if kind == "file":
        (ws / "a-file").write_text("mine")
        return [str(ws / "a-file")]
    if kind == "filechild":
        (ws / "a-file").write_text("mine")
        return [str(ws / "a-file" / "out")]
    if kind == "userdir":
        d = ws / "mine"
        d.mkdir(exist_ok=True)
        (d / "config.json").write_text('{"mine": 1}')
        (d / "notes.txt").write_text("user data")
        return [str(d)]
    if kind == "ro":
        if RO is not None:
            return [str(RO / "out")]
        d = ws / "ro"
        d.mkdir(exist_ok=True)
        d.chmod(0o500)
        return [str(d / "out")]
    if kind == "long":
        return [str(ws / ("n" * 300))]
    if kind == "cwd":
        (ws / "keep.txt").write_text("user data")
        return ["."]
    if kind == "noext":
        return [str(ws / "video")]
    if kind == "missing":
        return [str(ws / "nope")]
    if kind == "garbage":
        (ws / "garbage").write_bytes(b"\x00\xffnot anything\x00" * 20)
        return [str(ws / "garbage")]
    if kind == "garbage.pt":
        (ws / "g.pt").write_bytes(b"\x00\xffnot a checkpoint\x00" * 20)
        return [str(ws / "g.pt")]
    if kind == "emptydir":
        (ws / "empty").mkdir(exist_ok=True)
        return [str(ws / "empty")]
    if kind == "truncated-toml":
        (ws / "t.toml").write_text("[sim\ndt = ")
        return [str(ws / "t.toml")]
    raise AssertionError(token)


@st.composite
def examples(draw, prefix, cmd):
    params = [p for p in cmd.params if not (isinstance(p, click.Option) and p.is_flag)]
    flags = [p for p in cmd.params if isinstance(p, click.Option) and p.is_flag]
    args_pos = [p for p in params if isinstance(p, click.Argument)]
    opts = [p for p in params if isinstance(p, click.Option)]
    hostile_on = draw(st.sampled_from(params))
    chosen = {}
    for p in params:
        if p is hostile_on:
            h = draw(st.sampled_from(_hostile(p)))
            chosen[p.name] = (h, *(["0"] * (p.nargs - 1))) if p.nargs > 1 else h
        elif p.required or isinstance(p, click.Argument) or draw(st.booleans()):
            pool = _plausible(p)
            if p.name in ("run", "init_from"):
                pool = [str(SHIPPED / "bennett")]
            elif p.name == "policy" or p.name == "policies":
                pool = None
            elif p.name == "build_dir":
                pool = ["@emptydir"]
            elif p.name == "config_path":
                pool = None
            if pool:
                chosen[p.name] = draw(st.sampled_from(pool))
            elif p.required or isinstance(p, click.Argument):
                chosen[p.name] = draw(st.sampled_from(_hostile(p)))
    on = [f for f in flags if f.name not in ("resume",) and draw(st.booleans())]
    cheap_valid = prefix[0] in CHEAP and draw(st.booleans())
    if cheap_valid and _plausible(hostile_on):
        chosen[hostile_on.name] = draw(st.sampled_from(_plausible(hostile_on)))
    return prefix, args_pos, opts, chosen, on, cheap_valid


def _argv(prefix, args_pos, opts, chosen, on, ws):
    argv = list(prefix)
    for p in args_pos:
        argv += _materialise(chosen[p.name], ws)
    for p in opts:
        if p.name in chosen:
            vals = _materialise(chosen[p.name], ws)
            argv += [p.opts[0], *vals]
    argv += [f.opts[0] for f in on]
    return argv


def _one(prefix, args_pos, opts, chosen, on, cheap_valid):
    ws = Path(tempfile.mkdtemp(prefix="lf-fuzz-"))
    try:
        argv = _argv(prefix, args_pos, opts, chosen, on, ws)
        before = snapshot(ws)
        rc, out, err = invoke(argv, ws)
        after = snapshot(ws)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        if prefix[0] in CHEAP and rc == 0:
            return
        assert rc == 2, (argv, rc, err[-3000:])
        assert "Traceback" not in err, (argv, err[-3000:])
        assert len(lines) == 1 and lines[0].startswith("linkforge: "), (argv, err)
        assert before == after, (argv, sorted(set(before) ^ set(after)))
    finally:
        restore_permissions(ws)
        import shutil

        shutil.rmtree(ws, ignore_errors=True)


FAST = {"solve": 60, "ik": 60, "build": 40, "check": 25, "sim": 15, "train": 40, "play": 30,
        "export-policy": 20, "bench": 40, "study": 30}


@pytest.mark.parametrize("prefix,cmd", [pytest.param(p, c, id=" ".join(p)) for p, c in COMMANDS])
def test_fuzz_command(prefix, cmd):
    n = FAST.get(prefix[0], 20)

    # no shrinking: a failing example is printed as found (shrinking real CLI runs takes minutes)
    @settings(max_examples=n, deadline=None, derandomize=True, database=None,
              phases=(Phase.explicit, Phase.generate),
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(examples(prefix, cmd))
    def run(ex):
        _one(*ex)

    run()
