"""Per-simulator checkers and viewers, registered by name.

A checker is `fn(build_dir: Path) -> list[CheckRow]`, registered with `@register_checker(name)`.
It raises MissingDependencyError when its simulator is not installed (reported as skipped) and
returns [] when the build holds no model it can check. Modules `linkforge/check/<name>.py` are
imported by `load_checkers()`, so a new simulator registers itself by existing.

A viewer is `fn(build_dir: Path) -> None` (blocking), registered with `@register_viewer(name)`;
`linkforge sim NAME DIR` calls it.
"""

from __future__ import annotations

import importlib
import logging
import math
import pkgutil
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

from linkforge.errors import LinkforgeError, MissingDependencyError

log = logging.getLogger(__name__)

_NOT_CHECKERS = {"registry", "commands", "report", "trajectory", "design_io", "procedure"}


class CheckError(LinkforgeError):
    """A build directory cannot be checked (missing files, unknown simulator)."""


@dataclass(frozen=True)
class CheckRow:
    """One measured figure. passed is None when the figure has no bound (informational) or the
    simulator was skipped."""

    simulator: str  # mujoco, pybullet, usd, ...
    model: str  # closed, open-chain, ...
    limb: str  # leg name (FL, FR, RL, RR), "robot" for whole-model figures
    metric: str  # closure_error, foot_error, dof, passive_drift, ...
    value: float | int | str | None
    bound: float | int | str | None
    unit: str = ""
    op: str = "<"  # how value meets bound: "<", "<=", "==", or "" (no bound)
    passed: bool | None = None
    note: str = ""

    def to_dict(self) -> dict:
        d = asdict(self)
        if isinstance(d["value"], float) and not math.isfinite(d["value"]):
            d["value"] = str(d["value"])
        return d


def row(simulator, model, limb, metric, value, bound=None, unit="", op="<", note="") -> CheckRow:
    """A CheckRow whose `passed` is computed from value op bound (NaN never passes)."""
    passed = None
    if bound is not None and op:
        if isinstance(value, float) and not math.isfinite(value):
            passed = False
        elif op == "<":
            passed = bool(value < bound)
        elif op == "<=":
            passed = bool(value <= bound)
        elif op == "==":
            passed = bool(value == bound)
        else:
            raise CheckError(f"op = {op!r} is unknown: choose <, <= or ==")
    return CheckRow(simulator, model, limb, metric, value, bound, unit, op if bound is not None else "", passed, note)


@dataclass(frozen=True)
class Checker:
    name: str
    fn: Callable
    description: str


CHECKERS: dict[str, Checker] = {}
VIEWERS: dict[str, Callable] = {}


def register_checker(name: str, description: str = ""):
    def deco(fn):
        CHECKERS[name] = Checker(name, fn, description)
        return fn

    return deco


def register_viewer(name: str):
    def deco(fn):
        VIEWERS[name] = fn
        return fn

    return deco


def load_checkers() -> dict[str, Checker]:
    # the modules beside this one (not through the package, which imports this module); MuJoCo's first, the rest
    # by name: the report lists MuJoCo's rows (those of the training simulator) before the others'
    names = sorted((m.name for m in pkgutil.iter_modules([str(Path(__file__).parent)])), key=lambda n: (n != "mujoco", n))
    for name in names:
        if name in _NOT_CHECKERS:
            continue
        try:
            importlib.import_module(f"linkforge.check.{name}")
        except MissingDependencyError as exc:  # pragma: no cover - depends on the environment
            log.warning("checker module %s unavailable: %s", name, exc)
    return CHECKERS


def run_checks(build_dir: Path, only: list[str] | None = None) -> list[CheckRow]:
    """Run every registered checker (or those named in `only`) on a build directory."""
    build_dir = Path(build_dir)
    if not (build_dir / "design.json").is_file():
        raise CheckError(f"dir = {str(build_dir)!r} is not a linkforge build: it has no design.json")
    reg = load_checkers()
    names = list(reg) if not only else only
    unknown = [n for n in names if n not in reg]
    if unknown:
        raise CheckError(f"simulator = {unknown[0]!r} has no checker: choose from {', '.join(reg)}")
    rows: list[CheckRow] = []
    for n in names:
        try:
            rows += reg[n].fn(build_dir)
        except MissingDependencyError as exc:
            rows.append(CheckRow(n, "-", "robot", "available", "no", None, "", "", None, str(exc)))
    return rows


def failed(rows: list[CheckRow]) -> list[CheckRow]:
    return [r for r in rows if r.passed is False]
