"""Frozen descriptions of what a user specifies: the 4R loop, the co-axial limb and the robot.

Angles are stored in radians; lengths in metres. Every constructor validates and raises
DesignError with the parameter, its value and the valid range.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

from linkforge.errors import DesignError

LOOP_TYPES = ("bennett", "planar", "spherical")
BRANCHES = {0: "crossed", 1: "parallel"}
_RATIO_RTOL = 1e-6


def _deg(x: float) -> float:
    return math.degrees(x)


def _check_length(name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise DesignError(f"{name} = {value!r} m is invalid: a link length must be a finite number > 0 m")


def _check_twist(name: str, value: float) -> None:
    if not (math.isfinite(value) and 0.0 < value < math.pi):
        raise DesignError(
            f"{name} = {_deg(value):g} deg is invalid: a twist angle must lie in (0, 180) deg"
        )


@dataclass(frozen=True)
class LoopDesign:
    """The 4R loop in standard DH, loop order (a, alpha), (b, beta), (a, alpha), (b, beta), d = 0.

    branch 0 ("crossed") is the Bennett family: theta3 = -theta1, theta4 = -theta2 (the
    antiparallelogram in the planar limit). branch 1 ("parallel") is theta3 = theta1,
    theta4 = theta2 (the parallelogram); a skew Bennett loop has no such branch.
    """

    type: str
    a: float
    b: float
    alpha: float
    beta: float
    branch: int = 0

    def __post_init__(self):
        if self.type not in LOOP_TYPES:
            raise DesignError(f"type = {self.type!r} is invalid: choose one of {', '.join(LOOP_TYPES)}")
        if self.branch not in BRANCHES:
            raise DesignError(f"branch = {self.branch!r} is invalid: choose 0 (crossed) or 1 (parallel)")
        if self.type == "bennett":
            _check_length("a", self.a)
            _check_length("b", self.b)
            _check_twist("alpha", self.alpha)
            _check_twist("beta", self.beta)
            if abs(self.alpha - self.beta) < 1e-9:
                raise DesignError(
                    f"alpha = beta = {_deg(self.alpha):g} deg is invalid (degenerate): a bennett loop needs "
                    "alpha != beta, both in (0, 180) deg"
                )
            ra, rb = self.a / math.sin(self.alpha), self.b / math.sin(self.beta)
            if abs(ra - rb) > _RATIO_RTOL * max(ra, rb):
                raise DesignError(
                    f"a = {self.a:g} m, b = {self.b:g} m, alpha = {_deg(self.alpha):g} deg, beta = "
                    f"{_deg(self.beta):g} deg is an inconsistent Bennett quadruple: a/sin(alpha) = {ra:.6g} m != "
                    f"b/sin(beta) = {rb:.6g} m; the ratios must agree to {_RATIO_RTOL:g} (give three of the four "
                    "to derive the fourth)"
                )
            if self.branch != 0:
                raise DesignError(
                    "branch = 1 is invalid for a bennett loop: a skew Bennett loop closes only on branch 0 (crossed)"
                )
        elif self.type == "planar":
            _check_length("a", self.a)
            _check_length("b", self.b)
            if self.alpha != 0.0 or self.beta != 0.0:
                raise DesignError(
                    f"alpha = {_deg(self.alpha):g} deg, beta = {_deg(self.beta):g} deg is invalid for a planar "
                    "loop: both twists must be 0 deg (all joint axes parallel)"
                )
            if self.branch == 0 and abs(self.a - self.b) < 1e-12:
                raise DesignError(
                    f"a = b = {self.a:g} m is invalid for the planar crossed branch (antiparallelogram): "
                    "it needs a != b; use --branch 1 (parallelogram) for equal lengths"
                )
        else:  # spherical
            if self.a != 0.0 or self.b != 0.0:
                raise DesignError(
                    f"a = {self.a:g} m, b = {self.b:g} m is invalid for a spherical loop: both lengths must be "
                    "0 m (all joint axes through one point)"
                )
            _check_twist("alpha", self.alpha)
            _check_twist("beta", self.beta)
            if abs(self.alpha - self.beta) < 1e-9:
                raise DesignError(
                    f"alpha = beta = {_deg(self.alpha):g} deg is invalid (degenerate): a spherical loop needs "
                    "alpha != beta, both in (0, 180) deg"
                )
            if self.branch == 1 and abs(self.alpha + self.beta - math.pi) < 1e-9:
                raise DesignError(
                    f"branch = 1 is invalid for alpha + beta = {_deg(self.alpha + self.beta):g} deg: the parallel "
                    "spherical branch does not move there; use branch 0, or alpha + beta != 180 deg"
                )

    @property
    def K(self) -> float:
        """tan(theta1/2) tan(theta2/2) on this loop's branch."""
        if self.type == "planar":
            return (self.b + self.a) / (self.b - self.a) if self.branch == 0 else 1.0
        s, d = (self.beta + self.alpha) / 2.0, (self.beta - self.alpha) / 2.0
        if self.branch == 0:
            return math.sin(s) / math.sin(d)
        return math.cos(s) / math.cos(d)

    @classmethod
    def from_user(
        cls,
        type: str,
        a: float | None = None,
        b: float | None = None,
        alpha_deg: float | None = None,
        beta_deg: float | None = None,
        branch: int | None = None,
        default_length: float = 0.134,
        default_alpha_deg: float = 45.0,
    ) -> "LoopDesign":
        """Complete a partial specification the way the CLI documents it.

        bennett: any three of a, b, alpha, beta give the fourth; with fewer, the rest come from the
        equilateral Bennett (beta = 180 - alpha, a = b = default_length). planar: twists are 0.
        spherical: lengths are 0.
        """
        if type not in LOOP_TYPES:
            raise DesignError(f"type = {type!r} is invalid: choose one of {', '.join(LOOP_TYPES)}")
        for name, v in (("a", a), ("b", b)):
            if v is not None:
                _check_length(name, v)
        for name, v in (("alpha", alpha_deg), ("beta", beta_deg)):
            if v is not None and not (math.isfinite(v) and 0.0 < v < 180.0):
                raise DesignError(f"{name} = {v:g} deg is invalid: a twist angle must lie in (0, 180) deg")
        if type == "planar":
            for name, v in (("alpha", alpha_deg), ("beta", beta_deg)):
                if v not in (None, 0.0):
                    raise DesignError(f"{name} = {v:g} deg is invalid for a planar loop: it must be 0 deg or left out")
            br = 1 if branch is None else branch
            a_ = default_length if a is None else a
            b_ = a_ if b is None else b
            if branch is None and abs(a_ - b_) > 1e-12:
                br = 1
            return cls("planar", a_, b_, 0.0, 0.0, br)
        if type == "spherical":
            for name, v in (("a", a), ("b", b)):
                if v not in (None, 0.0):
                    raise DesignError(f"{name} = {v:g} m is invalid for a spherical loop: it must be 0 m or left out")
            al = default_alpha_deg if alpha_deg is None else alpha_deg
            be = (180.0 - al) if beta_deg is None else beta_deg
            return cls("spherical", 0.0, 0.0, math.radians(al), math.radians(be), 0 if branch is None else branch)
        given = sum(v is not None for v in (a, b, alpha_deg, beta_deg))
        if given == 3:
            a, b, alpha_deg, beta_deg = _bennett_fourth(a, b, alpha_deg, beta_deg)
        elif given < 3:
            a, b, alpha_deg, beta_deg = _bennett_equilateral(a, b, alpha_deg, beta_deg, default_length,
                                                             default_alpha_deg)
        return cls("bennett", a, b, math.radians(alpha_deg), math.radians(beta_deg), branch or 0)

    def to_dict(self) -> dict:
        return {
            "type": self.type,
            "a": self.a,
            "b": self.b,
            "alpha_deg": _deg(self.alpha),
            "beta_deg": _deg(self.beta),
            "branch": self.branch,
            "branch_name": BRANCHES[self.branch],
            "K": self.K,
        }


# The design format: 2 states the toe from loop joint 2, the co-axial module's tilt and the standing pose as joint
# angles. Format 1 stated the foot past loop joint 3 (foot_ext) and a standing height to solve the pose for
# (home_height, home_lateral); such a file is refused with one line naming the change.
DESIGN_FORMAT = 2
FORMAT_1_KEYS = ("foot_ext", "home_height", "home_lateral")


@dataclass(frozen=True)
class LimbDesign:
    """The paper's co-axial limb: a hip motor (axis along the body), then a co-axial motor module whose two motors
    drive link 1 and link 4, the two links meeting at loop joint 1. The toe rides on link 2.

    toe: the toe tip's distance from loop joint 2 along link 2 (towards and past loop joint 3), metres; for a
        spherical loop (all joints at one point) its distance from the common centre along link 2.
    hip_offset: distance along the co-axial axis from where it crosses the hip axis to the loop's joint-1 point.
    coaxial_tilt: the co-axial axis's angle above horizontal at hip angle 0 (outboard end up), radians; the
        module's part holds it.
    stance_hip: the hip angle of the standing pose, radians (a left leg's; the mirror turns it for a right leg).
    stance_theta1: the loop's input angle (link 4 to link 1 about loop joint 1) at the standing pose, radians. A
        preset's module keeps it for any loop (the same motor zero at another twist or length), so a loop other
        than the preset's stands as deep as that angle puts its toe.
    At the standing pose every motor angle is 0, and the toe lies in the plane through the co-axial axis square
    to the hip axis, below the axis.
    """

    loop: LoopDesign
    toe: float = 0.171  # m, facts.md: bennett_foot's fingertip, 0.171 m from loop joint 2 along link 2
    hip_offset: float = 0.0728  # m, facts.md: the joint-1 point sits 0.073 m out along the co-axial axis
    coaxial_tilt: float = math.radians(30.0)  # facts.md: the co-axial module holds the axis 30 deg up outboard
    stance_hip: float = 0.3  # rad, the repository's legged_gym default_joint_angles (hip +-0.3 rad)
    stance_theta1: float = math.radians(225.0)  # the repository's zero pose (facts.md "Repository geometry")
    motor: str = "XM430-W210"
    wheel: bool = False
    wheel_radius: float = 0.04  # m
    wheel_motor: str = "XW540-T140"

    def __post_init__(self):
        _check_length("toe", self.toe)
        if not (math.isfinite(self.hip_offset) and 0.0 <= self.hip_offset < 0.5):
            raise DesignError(f"hip_offset = {self.hip_offset!r} m is invalid: it must lie in [0, 0.5) m")
        if not (isinstance(self.coaxial_tilt, (int, float)) and math.isfinite(self.coaxial_tilt)
                and abs(self.coaxial_tilt) <= math.pi / 2):
            raise DesignError(f"coaxial_tilt = {_deg(self.coaxial_tilt):g} deg is invalid: it must lie in [-90, 90] deg")
        if not (isinstance(self.stance_hip, (int, float)) and math.isfinite(self.stance_hip)
                and abs(self.stance_hip) < math.pi / 2):
            raise DesignError(f"stance_hip = {_deg(self.stance_hip):g} deg is invalid: it must lie in (-90, 90) deg")
        t = self.stance_theta1
        if not (isinstance(t, (int, float)) and math.isfinite(t) and 0.0 < t < 2 * math.pi):
            raise DesignError(f"stance_theta1 = {t!r} rad is invalid: it must lie in (0, 360) deg")
        elif min(t % math.pi, math.pi - t % math.pi) < math.radians(5.0):
            raise DesignError(
                f"stance_theta1 = {_deg(t):g} deg is outside the loop's range: the loop lies flat at 0 and 180 deg; "
                "choose an angle in [5, 175] or [185, 355] deg")
        from linkforge.design.hardware import MOTORS

        for name in (self.motor, self.wheel_motor):
            if name not in MOTORS:
                raise DesignError(f"motor = {name!r} is unknown: choose one of {', '.join(MOTORS)}")
        if self.wheel:
            _check_length("wheel_radius", self.wheel_radius)

    @property
    def foot_ext(self) -> float:
        """The toe's position along link 2 past loop joint 3 (negative: between joints 2 and 3), metres."""
        return self.toe - self.loop.b

    def to_dict(self) -> dict:
        d = asdict(self)
        d["loop"] = self.loop.to_dict()
        for k in ANGLE_FIELDS:
            d[k + "_deg"] = _deg(d.pop(k))
        return d

    @classmethod
    def from_dict(cls, loop: LoopDesign, d: dict) -> "LimbDesign":
        """The limb of a design file's "limb" section (angles in degrees, as to_dict writes them)."""
        old = [k for k in FORMAT_1_KEYS if k in d]
        if old:
            raise DesignError(
                f"design.limb.{old[0]} is no longer a design key: the design format changed (the toe is now given as "
                "'toe', its distance from loop joint 2, and the standing pose as 'stance_hip_deg' and "
                "'stance_theta1_deg'); rebuild the design with `linkforge build`")
        kw = {k: v for k, v in d.items() if k != "loop" and k in cls.__dataclass_fields__ and k not in ANGLE_FIELDS}
        for k in ANGLE_FIELDS:
            if k + "_deg" in d:
                kw[k] = math.radians(d[k + "_deg"])
        return cls(loop=loop, **kw)


ANGLE_FIELDS = ("coaxial_tilt", "stance_hip", "stance_theta1")


@dataclass(frozen=True)
class BodyDesign:
    """The body frame the four limbs snap onto (x forward, y left, z up)."""

    length: float = 0.30  # m, hip-to-hip along x
    width: float = 0.12  # m, hip-to-hip along y
    height: float = 0.06  # m, frame thickness
    mass: float = 0.522  # kg, repository body mass (facts.md)

    def __post_init__(self):
        for name in ("length", "width", "height", "mass"):
            _check_length(name, getattr(self, name))


@dataclass(frozen=True)
class RobotDesign:
    name: str
    limb: LimbDesign
    body: BodyDesign = field(default_factory=BodyDesign)
    preset: str = "paper"
    material: str = "PA12"
    link_thickness: float = 0.006  # m, stacking offset of neighbouring scissor links
    link_width: float = 0.014  # m, bar width

    def __post_init__(self):
        from linkforge.design.hardware import MATERIALS

        if self.material not in MATERIALS:
            raise DesignError(f"material = {self.material!r} is unknown: choose one of {', '.join(MATERIALS)}")
        _check_length("link_thickness", self.link_thickness)
        _check_length("link_width", self.link_width)

    @property
    def loop(self) -> LoopDesign:
        return self.limb.loop

    def with_limb(self, **changes) -> "RobotDesign":
        return replace(self, limb=replace(self.limb, **changes))

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "preset": self.preset,
            "material": self.material,
            "link_thickness": self.link_thickness,
            "link_width": self.link_width,
            "limb": self.limb.to_dict(),
            "body": asdict(self.body),
        }


def _bennett_fourth(a, b, alpha_deg, beta_deg) -> tuple[float, float, float, float]:
    """A Bennett loop's a, b, alpha, beta (deg) from three of them: a / sin(alpha) = b / sin(beta)."""
    if a is None:
        return b * math.sin(math.radians(alpha_deg)) / math.sin(math.radians(beta_deg)), b, alpha_deg, beta_deg
    if b is None:
        return a, a * math.sin(math.radians(beta_deg)) / math.sin(math.radians(alpha_deg)), alpha_deg, beta_deg
    # sin(alpha) = (a / b) sin(beta), sin(beta) = (b / a) sin(alpha)
    if alpha_deg is None:
        s = (a / b) * math.sin(math.radians(beta_deg))
    else:
        s = (b / a) * math.sin(math.radians(alpha_deg))
    if not (0.0 < s <= 1.0):
        missing = "alpha" if alpha_deg is None else "beta"
        given_twist = "beta" if missing == "alpha" else "alpha"
        given_val = beta_deg if missing == "alpha" else alpha_deg
        raise DesignError(
            f"{missing} cannot be derived from a = {a:g} m, b = {b:g} m, {given_twist} = {given_val:g} deg: "
            f"a/sin(alpha) = b/sin(beta) needs sin({missing}) = {s:.6g}, which must lie in (0, 1]"
        )
    x = math.degrees(math.asin(s))
    # Of the two solutions (x, 180 - x) take the one that makes alpha + beta = 180 when
    # a = b (equilateral), otherwise the acute one.
    if alpha_deg is None:
        alpha_deg = 180.0 - x if abs(a - b) < 1e-12 else x
        if abs(alpha_deg - beta_deg) < 1e-9:
            alpha_deg = 180.0 - alpha_deg
    else:
        beta_deg = 180.0 - x if abs(a - b) < 1e-12 else x
        if abs(alpha_deg - beta_deg) < 1e-9:
            beta_deg = 180.0 - beta_deg
    return a, b, alpha_deg, beta_deg


def _bennett_equilateral(a, b, alpha_deg, beta_deg, default_length, default_alpha_deg):
    """Fewer than three of a, b, alpha, beta (deg) given: the rest from the equilateral Bennett
    (beta = 180 - alpha, a = default_length)."""
    if alpha_deg is None and beta_deg is None:
        alpha_deg = default_alpha_deg
    if alpha_deg is None:
        alpha_deg = 180.0 - beta_deg
    if beta_deg is None:
        beta_deg = 180.0 - alpha_deg
    if a is None and b is None:
        a = default_length
    if a is None:
        a = b * math.sin(math.radians(alpha_deg)) / math.sin(math.radians(beta_deg))
    if b is None:
        b = a * math.sin(math.radians(beta_deg)) / math.sin(math.radians(alpha_deg))
    return a, b, alpha_deg, beta_deg
