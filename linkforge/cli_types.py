"""Bounded option types and shared checks for the command line: a bad value is one line naming the
option, the value and the valid range (the CLI turns it into exit code 2)."""

from __future__ import annotations

import math

import click

from linkforge.errors import LinkforgeError

SEED_MAX = 2**32 - 1  # numpy's seeding range (np.random.seed, legacy generators)


class Bounded(click.ParamType):
    """An int or a finite float within [lo, hi] (lo_open / hi_open make that end exclusive)."""

    def __init__(self, name: str, lo=None, hi=None, integer: bool = False, lo_open: bool = False,
                 hi_open: bool = False, unit: str = ""):
        self.param, self.lo, self.hi, self.integer = name, lo, hi, integer
        self.lo_open, self.hi_open, self.unit = lo_open, hi_open, unit
        self.name = "integer" if integer else "number"

    def valid(self) -> str:
        kind = "an integer" if self.integer else "a finite number"
        u = f" {self.unit}" if self.unit else ""
        if self.lo is not None and self.hi is not None:
            return f"{kind} in {'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}{')' if self.hi_open else ']'}{u}"
        if self.lo is not None:
            return f"{kind} {'>' if self.lo_open else '>='} {self.lo:g}{u}"
        if self.hi is not None:
            return f"{kind} {'<' if self.hi_open else '<='} {self.hi:g}{u}"
        return kind

    def convert(self, value, param, ctx):
        try:
            if isinstance(value, bool):
                raise ValueError
            if self.integer:
                v = value if isinstance(value, int) else int(str(value).strip(), 10)
            else:
                v = float(value)
        except (TypeError, ValueError):
            self.fail(f"{self.param} = {value!r} is invalid: it must be {self.valid()}", param, ctx)
        bad = not self.integer and not math.isfinite(v)
        if self.lo is not None:
            bad |= v <= self.lo if self.lo_open else v < self.lo
        if self.hi is not None:
            bad |= v >= self.hi if self.hi_open else v > self.hi
        if bad:
            self.fail(f"{self.param} = {value} is invalid: it must be {self.valid()}", param, ctx)
        return v


def seed_type(name: str = "seed") -> Bounded:
    return Bounded(name, 0, SEED_MAX, integer=True)


def check_device(device: str | None, what: str = "device") -> None:
    """cpu, cuda or cuda:N; a CUDA device must exist before any work starts."""
    if device is None:
        return
    d = str(device).strip().lower()
    if d == "cpu" or d.startswith("cpu:") and d[4:].isdigit():
        return
    if d in ("cuda", "gpu") or (d.startswith("cuda:") and d[5:].isdigit()):
        try:
            import torch
        except ImportError:
            raise LinkforgeError(f"{what} = {device!r} needs torch with CUDA: it is not installed") from None
        if not torch.cuda.is_available():
            raise LinkforgeError(f"{what} = {device!r} is unavailable: torch finds no CUDA GPU on this machine "
                                 "(use --device cpu)")
        if ":" in d and int(d[5:]) >= torch.cuda.device_count():
            raise LinkforgeError(f"{what} = {device!r} is unavailable: this machine has "
                                 f"{torch.cuda.device_count()} CUDA GPU(s), numbered from 0")
        return
    raise LinkforgeError(f"{what} = {device!r} is invalid: choose cpu, cuda or cuda:N")
