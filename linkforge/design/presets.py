"""Presets: the paper's prototype and its planar and spherical counterparts.

All three share the motors, the body and the standing height; each number's source is beside it.
"""

from __future__ import annotations

import math

from linkforge.design.params import BodyDesign, LimbDesign, LoopDesign, RobotDesign
from linkforge.errors import DesignError

# Repository geometry (ancorasir/BennettWheelLegRL; facts.md "The paper's prototype"): the equilateral
# Bennett limb a = b = 0.134 m with twists 45 / 135 deg, foot 0.171 m past the distal joint.
PAPER_LENGTH = 0.134  # m
PAPER_ALPHA_DEG = 45.0  # deg (beta = 135 deg)
PAPER_FOOT_EXT = 0.171  # m
# Standing height of the home pose, shared by all three types so that they stand equally tall
# (the issue asks for heights within 10%; they are equal by construction). 0.26 m is inside every
# type's reach (Bennett/planar 0.17-0.44 m, spherical 0.21-0.30 m from the co-axial axis).
HOME_HEIGHT = 0.26  # m
# The spherical limb has zero link lengths; its foot is a point on link 2 at this distance from the
# common centre, chosen so that the standing height above is in the middle of its radial range.
SPHERICAL_FOOT_EXT = 0.30  # m

PRESETS = ("paper", "paper-planar", "paper-spherical")
TYPE_OF_PRESET = {"paper": "bennett", "paper-planar": "planar", "paper-spherical": "spherical"}
PRESET_OF_TYPE = {v: k for k, v in TYPE_OF_PRESET.items()}


def foot_ext_for(loop_type: str) -> float:
    return SPHERICAL_FOOT_EXT if loop_type == "spherical" else PAPER_FOOT_EXT


def design(
    type: str | None = None,
    a: float | None = None,
    b: float | None = None,
    alpha_deg: float | None = None,
    beta_deg: float | None = None,
    branch: int | None = None,
    preset: str = "paper",
    wheel: bool = False,
    name: str | None = None,
) -> RobotDesign:
    """A complete robot design from what the user gave; the preset fills in the rest."""
    if preset not in PRESETS:
        raise DesignError(f"preset = {preset!r} is unknown: choose one of {', '.join(PRESETS)}")
    loop_type = type or TYPE_OF_PRESET[preset]
    loop = LoopDesign.from_user(
        loop_type, a, b, alpha_deg, beta_deg, branch,
        default_length=PAPER_LENGTH, default_alpha_deg=PAPER_ALPHA_DEG,
    )
    limb = LimbDesign(
        loop=loop,
        foot_ext=foot_ext_for(loop_type),
        home_height=HOME_HEIGHT,
        wheel=wheel,
        # The wheel-leg robot uses the waterproof XW540-T140 throughout (paper, Method).
        motor="XW540-T140" if wheel else "XM430-W210",
    )
    if name is None:
        tag = f"{loop_type}"
        if loop_type != "planar":
            tag += f"_a{math.degrees(loop.alpha):g}"
        name = tag.replace(".", "p") + ("_wheel" if wheel else "")
    return RobotDesign(name=name, limb=limb, body=BodyDesign(), preset=preset)


def for_limb(limb: str) -> RobotDesign:
    """The preset robot for a training limb name: bennett, planar, spherical or bennett-wheel."""
    names = {"bennett": ("bennett", False), "planar": ("planar", False),
             "spherical": ("spherical", False), "bennett-wheel": ("bennett", True)}
    if limb not in names:
        raise DesignError(f"limb = {limb!r} is unknown: choose one of {', '.join(names)}")
    t, wheel = names[limb]
    return design(type=t, preset=PRESET_OF_TYPE[t], wheel=wheel)
