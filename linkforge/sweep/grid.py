"""The swept values and the designs they make.

A sweep has one family (a loop type) whose design parameters take every combination of the swept values, and
optional anchors: the paper's preset limbs of other types (or of the same type), one design each. A parameter is
swept only for a type that has it: twists for bennett and spherical, lengths for bennett and planar, the motor for
all three; sweeping a parameter the family lacks is refused. Values are a list (`10,20,30`) or a range
`start:stop:step` (stop included when a step lands on it).

Every design is checked here, before anything runs, by the checks that need no meshing: the design's own
constructor, the limb's home-pose solve and the mesher's refusals of unprintable dimensions. A refusal that needs the
meshed parts (parts intersecting at the home pose) is found inside the trial, which then fails.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from linkforge.design.params import LOOP_TYPES, RobotDesign
from linkforge.errors import LinkforgeError
from linkforge.sweep.errors import SweepError

AXES = ("alpha_deg", "beta_deg", "a", "b", "motor")  # the order of the product and of the columns
FLAG = {"alpha_deg": "alpha", "beta_deg": "beta", "a": "a", "b": "b", "motor": "motor"}
UNIT = {"alpha_deg": "deg", "beta_deg": "deg", "a": "m", "b": "m", "motor": ""}
APPLIES = {"bennett": ("alpha_deg", "beta_deg", "a", "b", "motor"), "planar": ("a", "b", "motor"),
           "spherical": ("alpha_deg", "beta_deg", "motor")}
DESIGN_COLUMNS = ("type", "alpha_deg", "beta_deg", "a", "b", "motor")
MAX_VALUES = 1000  # per axis
MAX_POINTS = 10000  # designs in one sweep
MAX_LENGTH = 10.0  # m, as the design flags (linkforge.cli_design)


def _number(axis: str, text) -> float:
    try:
        if isinstance(text, bool):
            raise ValueError
        v = float(text)
    except (TypeError, ValueError):
        raise SweepError(f"{FLAG[axis]} = {text!r} is not a number: give a list like 10,20,30 or a range "
                         f"start:stop:step") from None
    if not math.isfinite(v):
        raise SweepError(f"{FLAG[axis]} = {text!r} is invalid: the values must be finite")
    if axis in ("alpha_deg", "beta_deg") and not 0.0 < v < 180.0:
        raise SweepError(f"{FLAG[axis]} = {v:g} deg is invalid: a twist angle must lie in (0, 180) deg")
    if axis in ("a", "b") and not 0.0 < v <= MAX_LENGTH:
        raise SweepError(f"{FLAG[axis]} = {v:g} m is invalid: a link length must lie in (0, {MAX_LENGTH:g}] m")
    return v


def _range(axis: str, text: str) -> list[float]:
    parts = text.split(":")
    if len(parts) != 3:
        raise SweepError(f"{FLAG[axis]} = {text!r} is invalid: a range is start:stop:step, e.g. 10:60:10")
    start, stop = _number(axis, parts[0]), _number(axis, parts[1])
    try:
        step = float(parts[2])
    except ValueError:
        raise SweepError(f"{FLAG[axis]} = {text!r} is invalid: the step {parts[2]!r} is not a number") from None
    if not (math.isfinite(step) and step > 0):
        raise SweepError(f"{FLAG[axis]} = {text!r} is invalid: the step must be a finite number > 0")
    if stop < start:
        raise SweepError(f"{FLAG[axis]} = {text!r} is invalid: stop {stop:g} is below start {start:g}")
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    if n > MAX_VALUES:
        raise SweepError(f"{FLAG[axis]} = {text!r} makes {n} values: at most {MAX_VALUES} per parameter")
    return [_number(axis, round(start + k * step, 12)) for k in range(n)]


def parse_values(axis: str, value) -> list:
    """The values of one axis: a string (`10,20,30` or `start:stop:step`, or motor names), a TOML list, or a
    single number; [] when not swept (None or an empty list)."""
    if axis not in AXES:
        raise SweepError(f"swept parameter = {axis!r} is unknown: choose from {', '.join(AXES)}")
    if value is None or (isinstance(value, list) and not value):
        return []
    if isinstance(value, str):
        items = [t.strip() for t in value.split(",")]
        if not value.strip() or not all(items):
            raise SweepError(f"{FLAG[axis]} = {value!r} is invalid: give a comma-separated list, none empty, or a "
                             "range start:stop:step")
    elif isinstance(value, list):
        items = list(value)
    else:
        items = [value]
    if axis == "motor":
        from linkforge.design.hardware import MOTORS

        out = []
        for m in items:
            if not isinstance(m, str) or m not in MOTORS:
                raise SweepError(f"motor = {m!r} is unknown: choose from {', '.join(MOTORS)}")
            out.append(m)
    else:
        out = []
        for t in items:
            out += _range(axis, t) if isinstance(t, str) and ":" in t else [_number(axis, t)]
    if len(out) > MAX_VALUES:
        raise SweepError(f"{FLAG[axis]} has {len(out)} values: at most {MAX_VALUES} per parameter")
    seen = set()
    for v in out:
        if v in seen:
            raise SweepError(f"{FLAG[axis]} = {value!r} names {v!r} twice")
        seen.add(v)
    return out


def parse_types(text) -> tuple[str, list[str]]:
    """`bennett,planar,spherical` (or a list): the family first, then the anchors."""
    items = [t.strip() for t in text.split(",")] if isinstance(text, str) else list(text)
    if not items or not all(isinstance(t, str) and t for t in items):
        raise SweepError(f"type = {text!r} is invalid: give loop types separated by commas, e.g. bennett,planar")
    for t in items:
        if t not in LOOP_TYPES:
            raise SweepError(f"type = {t!r} is unknown: choose from {', '.join(LOOP_TYPES)}")
    if len(set(items)) != len(items):
        raise SweepError(f"type = {text!r} names a type twice")
    return items[0], items[1:]


@dataclass(frozen=True)
class Point:
    """One design of the sweep: `swept` holds the grid's values for it ({} for an anchor)."""

    design: RobotDesign
    role: str  # "family" or "anchor"
    swept: tuple  # ((axis, value), ...)

    @property
    def paper(self) -> str:
        """The paper limb this design is (bennett, planar or spherical, its preset), or ""."""
        return paper_limb(self.design)

    @property
    def label(self) -> str:
        return _label(self.design.loop.type, self.swept)

    @property
    def slug(self) -> str:
        """A file-name-safe name: the type and the swept values (`bennett-alpha20`, `planar-preset`)."""
        vals = "-".join(f"{FLAG[k]}{v:g}" if isinstance(v, float) else f"{FLAG[k]}{v}" for k, v in self.swept)
        s = f"{self.design.loop.type}-{vals or 'preset'}"
        return "".join(c if c.isascii() and (c.isalnum() or c in ".-_") else "_" for c in s)


def design_params(design: RobotDesign) -> dict:
    """The design columns of a row: type, alpha_deg, beta_deg, a, b, motor (derived values included)."""
    lp = design.loop
    return {"type": lp.type, "alpha_deg": round(math.degrees(lp.alpha), 9), "beta_deg": round(math.degrees(lp.beta), 9),
            "a": round(lp.a, 12), "b": round(lp.b, 12), "motor": design.limb.motor}


def paper_limb(design: RobotDesign) -> str:
    from linkforge.design.presets import for_limb

    t = design.loop.type
    return t if not design.limb.wheel and for_limb(t).to_dict() == _canon(design).to_dict() else ""


def _canon(design: RobotDesign) -> RobotDesign:
    from linkforge.rl.robot import canonical

    return canonical(design)


def check_design(design: RobotDesign) -> None:
    """The refusals that need no meshing: the home pose solves, the dimensions are printable."""
    from linkforge.build import BuildContext, kinematics_report
    from linkforge.mesh.checks import check_design as printable
    from linkforge.mesh.checks import check_walls
    from linkforge.mesh.settings import PartSettings

    kinematics_report(BuildContext(design))
    printable(design, PartSettings())
    check_walls(design, PartSettings())


def designs(family: str, axes: dict[str, list], anchors=()) -> list[Point]:
    """Every design of the sweep, checked (SweepError names the first refused one), duplicates dropped."""
    from linkforge.design.presets import PRESET_OF_TYPE, design, for_limb

    if family not in LOOP_TYPES:
        raise SweepError(f"type = {family!r} is unknown: choose from {', '.join(LOOP_TYPES)}")
    for axis, vals in axes.items():
        if vals and axis not in APPLIES[family]:
            what = "twists are 0" if family == "planar" else "lengths are 0"
            raise SweepError(f"{FLAG[axis]} is not a parameter of a {family} loop ({what}): sweep "
                             f"{', '.join(FLAG[a] for a in APPLIES[family])}, or another --type")
    swept = [a for a in AXES if axes.get(a)]
    n = math.prod(len(axes[a]) for a in swept)
    if n + len(anchors) > MAX_POINTS:
        raise SweepError(f"the grid makes {n + len(anchors)} designs: at most {MAX_POINTS} in one sweep")
    kw = {"alpha_deg": "alpha_deg", "beta_deg": "beta_deg", "a": "a", "b": "b", "motor": "motor"}
    points: list[Point] = []
    for combo in itertools.product(*(axes[a] for a in swept)):
        given = tuple(zip(swept, combo, strict=True))
        label = _label(family, given)
        try:
            d = design(type=family, preset=PRESET_OF_TYPE[family], **{kw[a]: v for a, v in given})
            d = _canon(d)
            check_design(d)
        except LinkforgeError as exc:
            raise SweepError(f"grid point {label}: {exc}") from None
        points.append(Point(d, "family", given))
    for t in anchors:
        try:
            d = _canon(for_limb(t))
            check_design(d)
        except LinkforgeError as exc:  # pragma: no cover - the presets are checked by their own tests
            raise SweepError(f"anchor {t}: {exc}") from None
        points.append(Point(d, "anchor", ()))
    out, seen = [], set()
    for p in points:
        key = repr(sorted(p.design.to_dict().items()))
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out


def _label(family: str, given) -> str:
    vals = " ".join(f"{FLAG[k]}={v:g}" if isinstance(v, float) else f"{FLAG[k]}={v}" for k, v in given)
    return f"{family}" + (f" {vals}" if vals else " (preset)")
