"""Assembly of the intermediate model: one limb on a fixed mount, or the quadruped.

Legs FL, FR, RL, RR sit at the hip points (+-length/2, +-width/2, 0) of the base frame (x forward,
y left, z up); FL and RL are left limbs, FR and RR their mirror images. Actuators come in leg order,
hip, motor_a, motor_b per leg (12), then the four wheels when the design has them (16).
"""

from __future__ import annotations

import numpy as np

from linkforge.design.params import RobotDesign
from linkforge.model.ir import Body, Geom, Inertial, Joint, Leg, RobotModel
from linkforge.model.limb import LimbPieces, _inertial, build_limb_pieces, part_geoms

LEGS = ("FL", "FR", "RL", "RR")
_BODY_ORDER = ("hip", "link4", "link3", "link1", "link2", "wheel")


def hip_points(design: RobotDesign) -> dict[str, np.ndarray]:
    L, W = design.body.length / 2.0, design.body.width / 2.0
    return {"FL": np.array([L, W, 0.0]), "FR": np.array([L, -W, 0.0]),
            "RL": np.array([-L, W, 0.0]), "RR": np.array([-L, -W, 0.0])}


def _ordered(pieces: LimbPieces) -> list[Body]:
    rank = {p: i for i, p in enumerate(_BODY_ORDER)}
    return sorted(pieces.bodies, key=lambda b: rank[b.part])


def _attach(pieces: LimbPieces, parent: str, mount: np.ndarray) -> list[Joint]:
    out = []
    for j in pieces.joints:
        if j.parent is None:
            j = Joint(j.name, j.type, parent, j.child, mount @ j.origin, j.axis, j.limits, j.damping,
                      j.armature, j.frictionloss, j.actuated, j.leg, j.role)
        out.append(j)
    return out


def lowest_point(geom: Geom, T: np.ndarray, meshes: dict) -> float:
    """Lowest world z of a collision geom whose body has world pose T."""
    P = T @ geom.pose
    c, R = P[:3, 3], P[:3, :3]
    if geom.kind == "sphere":
        return float(c[2] - geom.size[0])
    if geom.kind in ("capsule", "cylinder"):
        r, h = geom.size[0], geom.size[1]
        az = R[2, 2]
        if geom.kind == "capsule":
            return float(c[2] - abs(h * az) - r)
        return float(c[2] - abs(h * az) - r * np.sqrt(max(0.0, 1.0 - az * az)))
    if geom.kind == "box":
        s = np.array(geom.size)
        return float(c[2] - np.abs(R[2, :]) @ s)
    v = np.asarray(meshes[geom.mesh].vertices)
    return float((v @ R.T + c)[:, 2].min())


def _base_height(bodies, poses, meshes) -> float:
    low = min(lowest_point(g, poses[b.name], meshes) for b in bodies for g in b.collisions)
    return -low


def build_robot(design: RobotDesign, parts, collision: str = "primitives") -> RobotModel:
    """The quadruped: a floating base and four limbs (see the module docstring)."""
    meshes: dict = {}
    base_inertial = _inertial(parts, "base")
    vis, col = part_geoms(parts, "base", "base", meshes, role="base")
    bodies = [Body("base", base_inertial, tuple(vis), tuple(col), None, "base", False)]
    root = np.eye(4)
    joints = [Joint("root", "free", None, "base", root, np.zeros(3), role="root")]
    closures, acts, wheels, sites, legs = [], [], [], [], []
    poses = {"base": np.eye(4)}
    for leg, hp in hip_points(design).items():
        mirrored = leg in ("FR", "RR")
        pieces = build_limb_pieces(design, parts, leg, mirrored, meshes)
        mount = np.eye(4)
        mount[:3, 3] = hp
        bodies += _ordered(pieces)
        joints += _attach(pieces, "base", mount)
        closures.append(pieces.closure)
        acts += [a for a in pieces.actuators if not a.name.endswith("_wheel")]
        wheels += [a for a in pieces.actuators if a.name.endswith("_wheel")]
        sites.append(pieces.site)
        poses.update({k: mount @ v for k, v in pieces.poses.items()})
        legs.append(Leg(leg, hp, mirrored, (f"{leg}_hip", f"{leg}_motor_a", f"{leg}_motor_b"), pieces.site.name))
    return RobotModel(
        name=design.name, limb_type=design.loop.type, root="base", floating=True,
        bodies=tuple(bodies), joints=tuple(joints), closures=tuple(closures), actuators=tuple(acts + wheels),
        sites=tuple(sites), legs=tuple(legs), meshes=meshes,
        home={j.name: 0.0 for j in joints if j.type != "free"},
        base_height=_base_height(bodies, poses, meshes), design=design, variant="closed", collision=collision,
    )


def build_limb(design: RobotDesign, parts, collision: str = "primitives") -> RobotModel:
    """One left limb on a fixed mount body "base" (the hip-mount frame; it carries no geometry).

    Names carry no leg prefix: hip, motor_a, motor_b, j2, j4 (+ wheel), closure j3, site foot.
    """
    meshes: dict = {}
    pieces = build_limb_pieces(design, parts, None, False, meshes)
    mount = Body("base", Inertial(1e-3, np.zeros(3), 1e-7 * np.eye(3)), (), (), None, "mount", False)
    bodies = [mount] + _ordered(pieces)
    joints = _attach(pieces, "base", np.eye(4))
    poses = {"base": np.eye(4), **pieces.poses}
    return RobotModel(
        name=f"{design.name}_limb", limb_type=design.loop.type, root="base", floating=False,
        bodies=tuple(bodies), joints=tuple(joints), closures=(pieces.closure,), actuators=pieces.actuators,
        sites=(pieces.site,), legs=(Leg("limb", np.zeros(3), False, ("hip", "motor_a", "motor_b"), "foot"),),
        meshes=meshes, home={j.name: 0.0 for j in joints},
        base_height=_base_height(bodies[1:], poses, meshes), design=design, variant="closed", collision=collision,
    )
