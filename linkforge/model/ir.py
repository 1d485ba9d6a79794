"""The intermediate robot model: the one description every simulator exporter reads.

Conventions (URDF's): every body frame has its origin on the axis of the joint to its parent and
z along that axis; a joint's `origin` is the child frame in the parent frame at q = 0 (the home
pose, where every loop is closed); `axis` is a unit vector in the child frame. Lengths in metres,
masses in kg, angles in radians. Closed loops are cut at one joint; the cut joint is a `Closure`
whose two frames (one in each body) coincide, z along the joint axis, when the loop is closed.

Arrays are numpy; the dataclasses are frozen and compared by identity (eq=False).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from linkforge.inertia import combine_parts

JOINT_TYPES = ("revolute", "continuous", "fixed", "free")
GEOM_KINDS = ("capsule", "box", "sphere", "cylinder", "mesh")
# What a collision geom is for; exporters map roles to contact filtering.
GEOM_ROLES = ("foot", "wheel", "link", "base")


@dataclass(frozen=True, eq=False)
class Inertial:
    mass: float  # kg
    com: np.ndarray  # (3,) in the body frame
    inertia: np.ndarray  # (3, 3) about the COM, body-frame axes

    def at(self, T: np.ndarray) -> "Inertial":
        """The same mass properties in another frame; T is this frame's pose in the new one."""
        R = T[:3, :3]
        return Inertial(self.mass, R @ self.com + T[:3, 3], R @ self.inertia @ R.T)


def combine(parts: list[Inertial]) -> Inertial:
    """Mass properties of rigidly joined parts given in one frame (parallel-axis theorem)."""
    return Inertial(*combine_parts(parts))


@dataclass(frozen=True, eq=False)
class Geom:
    """A visual or collision shape in its body's frame.

    size: capsule (radius, half_length along local z); cylinder (radius, half_length along z);
    box (half extents x, y, z); sphere (radius,); mesh: () with `mesh` naming an asset.
    """

    name: str
    kind: str
    pose: np.ndarray  # (4, 4) in the body frame
    size: tuple = ()
    mesh: str | None = None  # RobotModel.meshes key, for kind "mesh"
    role: str = "link"  # collision role (GEOM_ROLES); visuals keep "link"
    rgba: tuple = (0.7, 0.7, 0.7, 1.0)
    friction: float = 1.0


@dataclass(frozen=True, eq=False)
class Body:
    name: str
    inertial: Inertial
    visuals: tuple[Geom, ...] = ()
    collisions: tuple[Geom, ...] = ()
    leg: str | None = None  # "FL", ... or None for the base / a single limb's fixed mount
    part: str = ""  # the part it is built from: base, hip, link1..link4, wheel
    mirrored: bool = False  # a right limb's body (mirror image of the left part)


@dataclass(frozen=True, eq=False)
class Joint:
    name: str
    type: str  # JOINT_TYPES
    parent: str | None  # None for the root's free joint
    child: str
    origin: np.ndarray  # (4, 4) child frame in parent frame at q = 0
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))  # in the child frame
    limits: tuple[float, float] | None = None  # rad, relative to home; None = unlimited
    damping: float = 0.0  # N m s / rad
    armature: float = 0.0  # kg m^2, reflected rotor inertia
    frictionloss: float = 0.0  # N m
    actuated: bool = False
    leg: str | None = None
    role: str = ""  # hip, motor_a, motor_b, j2, j4, knee, wheel, root


@dataclass(frozen=True, eq=False)
class Closure:
    """The loop's cut joint: frame_a in body_a and frame_b in body_b coincide (z = the joint axis)
    when the loop is closed; the joint lets the two bodies turn about that common z."""

    name: str
    type: str  # "revolute"
    body_a: str
    body_b: str
    frame_a: np.ndarray  # (4, 4) in body_a
    frame_b: np.ndarray  # (4, 4) in body_b
    leg: str | None = None


@dataclass(frozen=True, eq=False)
class Actuator:
    name: str
    joint: str
    motor: str  # linkforge.design.hardware.MOTORS key
    mode: str  # "position" or "velocity"
    kp: float  # N m / rad (0 for velocity control)
    kd: float  # N m s / rad
    torque_limit: float  # N m (the motor's stall torque)
    velocity_limit: float  # rad/s (the motor's no-load speed)
    ctrl_range: tuple[float, float] | None = None  # rad (position) or rad/s (velocity)
    gear: float = 1.0


@dataclass(frozen=True, eq=False)
class Site:
    name: str
    body: str
    pose: np.ndarray  # (4, 4) in the body frame
    kind: str = "foot"
    radius: float = 0.01  # m, the contact radius (foot sphere or wheel)


@dataclass(frozen=True, eq=False)
class Leg:
    """Where a limb sits and how it maps to the analytic solver (linkforge.kinematics.CoaxialLimb):
    foot_in_base = hip_point + (MIRROR @ fk(q) if mirrored else fk(q)), q = (hip, motor_a, motor_b)."""

    name: str
    hip_point: np.ndarray  # (3,) hip-mount origin in the base frame
    mirrored: bool
    motor_joints: tuple[str, str, str]  # hip, motor_a, motor_b joint names
    foot_site: str


@dataclass(frozen=True, eq=False)
class RobotModel:
    name: str
    limb_type: str  # bennett, planar, spherical
    root: str  # the root body
    floating: bool  # True: the root has a free joint (first in `joints`)
    bodies: tuple[Body, ...]  # parents before children
    joints: tuple[Joint, ...]  # tree order (parents before children)
    closures: tuple[Closure, ...]
    actuators: tuple[Actuator, ...]
    sites: tuple[Site, ...]
    legs: tuple[Leg, ...]
    meshes: dict  # asset name -> trimesh.Trimesh (metres, asset frame)
    home: dict  # joint name -> angle at the home pose (all 0: the loops are closed at q = 0)
    base_height: float  # m, root height above the ground at home so the feet touch it
    design: object = None  # the RobotDesign it was built from
    variant: str = "closed"  # "closed", "open-chain" or "cut-chain"
    collision: str = "primitives"
    notes: tuple[str, ...] = ()  # how approximations were made (e.g. lumped masses)

    # ---- look-ups ----------------------------------------------------------------------------
    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)

    def joint(self, name: str) -> Joint:
        for j in self.joints:
            if j.name == name:
                return j
        raise KeyError(name)

    def parent_joint(self, body: str) -> Joint | None:
        for j in self.joints:
            if j.child == body:
                return j
        return None

    def children(self, body: str) -> list[Joint]:
        return [j for j in self.joints if j.parent == body]

    @property
    def total_mass(self) -> float:
        return float(sum(b.inertial.mass for b in self.bodies))

    @property
    def dof(self) -> int:
        """Degrees of freedom of the spanning tree (free joint = 6)."""
        return sum(6 if j.type == "free" else (0 if j.type == "fixed" else 1) for j in self.joints)

    @property
    def mobility(self) -> int:
        """Degrees of freedom once every loop is closed: the tree's minus the loop's independent
        constraints. Each co-axial limb's loop (with the hip as the common link of motors A and B)
        has 4 moving tree joints and mobility 2, so each closure removes 2."""
        return self.dof - 2 * len(self.closures)

    def poses(self, q: dict | None = None) -> dict[str, np.ndarray]:
        """World poses of every body for joint angles q (missing = home); root at base_height."""
        q = q or {}
        root = np.eye(4)
        root[2, 3] = self.base_height
        out: dict[str, np.ndarray] = {self.root: root}
        for j in self.joints:
            if j.type == "free":
                out[j.child] = q.get(j.name, root)
                continue
            parent = out[j.parent]
            ang = q.get(j.name, self.home.get(j.name, 0.0))
            out[j.child] = parent @ j.origin @ axis_rotation(j.axis, ang if j.type != "fixed" else 0.0)
        return out


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """4x4 rotation by angle about a unit axis (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)
    return T
