"""One co-axial limb as model pieces: bodies, tree joints, the loop closure, actuators, foot site.

The left limb is assembled in its hip-mount frame (origin on the hip axis, body axes) from
`linkforge.kinematics.limb.limb_frames` at the home pose q = 0, so every joint angle is 0 at home
and the loop is closed there. Right limbs are mirrored (linkforge.model.mirror). The tree:

    mount -hip(x)-> hip -motor_a(z)-> link4 -j4(z)-> link3
                        -motor_b(z)-> link1 -j2(z)-> link2 [-wheel(z)-> wheel]
    closure j3: link2 <-> link3 (the loop's cut joint)

The wheel's frame is the parts' (`parts.frames["wheel"]`, in link2's frame: origin at the wheel
centre, z along its axis), or at the foot with z lateral when the parts give none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linkforge.design.hardware import MOTORS
from linkforge.design.params import RobotDesign
from linkforge.errors import LinkforgeError
from linkforge.kinematics.limb import CoaxialLimb, limb_frames
from linkforge.kinematics.loop import solve_loop
from linkforge.model import mirror as mir
from linkforge.model.ir import Actuator, Body, Closure, Geom, Inertial, Joint, Site

# PD gains of the paper's legged_gym config (facts.md, "Repository training config").
KP = 20.0  # N m / rad
KD = 0.5  # N m s / rad
# Wheel: velocity control with this gain (N m s / rad).
WHEEL_KV = 0.5
# Joint dissipation and reflected inertia. The XM430-W210 is geared 212.6:1 (ROBOTIS e-manual); its
# coreless motor's rotor inertia is not published: taking about 1 g cm^2 (its size class) gives
# 1e-7 kg m^2 x 212.6^2 = 0.0045 kg m^2 at the output. The armature also keeps the light links and
# the loop-closure equality stable at the legged_gym step (dt 0.005 s): with a tenth of it the
# closure error of a driven sweep grew about 5x.
MOTOR_ARMATURE = 0.005  # kg m^2, actuated joints
MOTOR_DAMPING = 0.02  # N m s / rad, actuated joints (bearing and gear losses)
PASSIVE_DAMPING = 0.002  # N m s / rad, loop joints j2, j4 (ball bearings)
PASSIVE_ARMATURE = 1e-4  # kg m^2, loop joints (regularises the light links at dt 0.005 s)
FOOT_RADIUS = 0.012  # m, rubber toe cap, used when the parts carry no foot sphere
LOOP_PARTS = ("hip", "link4", "link1", "link2", "link3")
WHEEL_HALF_WIDTH = 0.01  # m, used when the parts carry no wheel collision shape


class ModelError(LinkforgeError):
    """The parts handed to the model builder do not fit the design."""


@dataclass(frozen=True)
class LimbPieces:
    """One limb, in its mount frame (origin on the hip axis, base axes)."""

    bodies: tuple[Body, ...]
    poses: dict  # body name -> 4x4 pose in the mount frame at home
    joints: tuple[Joint, ...]  # the first has parent None: attach it to the mount
    closure: Closure
    actuators: tuple[Actuator, ...]
    site: Site
    meshes: dict


def _name(leg: str | None, s: str) -> str:
    return f"{leg}_{s}" if leg else s


def _inertial(parts, part: str) -> Inertial:
    try:
        mp = parts.bodies[part]
    except KeyError as exc:
        raise ModelError(f"parts.bodies has no {part!r}: the model needs base, hip, link1..link4 (+ wheel)") from exc
    return Inertial(float(mp.mass), np.asarray(mp.com, dtype=float).reshape(3), np.asarray(mp.inertia, dtype=float).reshape(3, 3))


def _kind(shape) -> str:
    k = str(shape.kind)
    if k not in ("capsule", "box", "sphere", "cylinder", "mesh"):
        raise ModelError(f"collision kind = {k!r} is unknown: expected capsule, box, sphere, cylinder or mesh")
    return k


def part_geoms(parts, part: str, prefix: str, meshes: dict, role: str = "link") -> tuple[list[Geom], list[Geom]]:
    """Visual and collision geoms of one (left) part; mesh assets are added to `meshes`."""
    visuals, collisions = [], []
    for i, m in enumerate(getattr(parts, "visuals", {}).get(part, []) or []):
        asset = f"{part}_visual{i}"
        meshes.setdefault(asset, m)
        visuals.append(Geom(f"{prefix}_visual{i}", "mesh", np.eye(4), (), asset, "link"))
    for i, c in enumerate(getattr(parts, "collisions", {}).get(part, []) or []):
        kind = _kind(c)
        asset = None
        if kind == "mesh":
            if getattr(c, "mesh", None) is None:
                continue
            asset = f"{part}_collision{i}"
            meshes.setdefault(asset, c.mesh)
        collisions.append(Geom(f"{prefix}_collision{i}", kind, np.asarray(c.pose, dtype=float),
                               tuple(float(v) for v in (c.size or ())), asset, role))
    return visuals, collisions


def _mirror_geoms(geoms, meshes: dict) -> list[Geom]:
    out = []
    for g in geoms:
        name = None
        if g.kind == "mesh":
            name = f"{g.mesh}_mirror"
            if name not in meshes:
                meshes[name] = mir.mirror_mesh(meshes[g.mesh])
        out.append(mir.mirror_geom(g, name))
    return out


def wheel_frame(limb: CoaxialLimb) -> np.ndarray:
    """The wheel's frame in the (left) mount frame at home: origin at the foot, z along the body's
    lateral axis (+y), x forward, so the wheel rolls forward at the home pose."""
    fr = limb_frames(limb)
    T = np.eye(4)
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]  # columns x_H, -z_H, y_H
    T[:3, 3] = fr["foot"][:3, 3]
    return T


def loop_joint_angles(limb: CoaxialLimb, q) -> tuple[np.ndarray, np.ndarray]:
    """Tree angles (j2, j4) that close the loop at motor angles q (..., 3), relative to home.

    j2 = theta2 - theta2_home; j4 turns link3 about its own z (= DH z3) relative to link4, and
    link3 = link4 inv(T4) puts the angle -theta4 there: j4 = -(theta4 - theta4_home).
    """
    th = limb.loop_solution(np.asarray(q, dtype=float)).theta
    home = solve_loop(limb.loop, limb.home[0], check_singular=False).theta
    j2 = np.angle(np.exp(1j * (th[..., 1] - home[1])))
    j4 = np.angle(np.exp(1j * -(th[..., 3] - home[3])))
    return j2, j4


def passive_limits(limb: CoaxialLimb, theta1_limits) -> dict[str, tuple[float, float]]:
    """Ranges of j2 and j4 over the theta1 range (monotonic in theta1 on a branch)."""
    lo, hi = theta1_limits
    t = np.linspace(lo, hi, 257)
    q = np.zeros((t.size, 3))
    q[:, 2] = t - limb.home[0]
    j2, j4 = loop_joint_angles(limb, q)
    return {"j2": (float(j2.min()), float(j2.max())), "j4": (float(j4.min()), float(j4.max()))}


def theta1_limits(limb: CoaxialLimb, parts) -> tuple[float, float]:
    """The loop input angle's range (absolute theta1, radians) from the parts' contact sweep, or
    (5, 175) deg on the home angle's half-turn when the parts give none."""
    th1 = limb.home[0]
    lim = getattr(parts, "joint_limits", {}) or {}
    if "theta1" in lim:
        lo, hi = (float(v) for v in lim["theta1"])
        if not lo < th1 < hi and lo < 0.0 < hi:  # given relative to home
            lo, hi = th1 + lo, th1 + hi
    else:
        base = 0.0 if np.mod(th1, 2 * np.pi) < np.pi else np.pi
        base += th1 - np.mod(th1, 2 * np.pi)
        lo, hi = base + np.radians(5.0), base + np.pi - np.radians(5.0)
    if not lo < th1 < hi:
        raise ModelError(f"theta1 limits = ({lo:.4g}, {hi:.4g}) rad do not contain the home angle {th1:.4g} rad")
    return lo, hi


def motor_limits(limb: CoaxialLimb, parts) -> dict[str, tuple[float, float]]:
    lim = getattr(parts, "joint_limits", {}) or {}
    d = limb.default_limits()
    out = {}
    for i, n in enumerate(("hip", "motor_a", "motor_b")):
        lo, hi = lim.get(n, d[i])
        out[n] = (float(lo), float(hi))
    return out


def build_limb_pieces(design: RobotDesign, parts, leg: str | None, mirrored: bool, meshes: dict) -> LimbPieces:
    """Bodies, joints, closure, actuators and foot site of one limb in its mount frame."""
    limb = CoaxialLimb(design.limb)
    fr = limb_frames(limb)
    wheel = design.limb.wheel
    names = list(LOOP_PARTS) + (["wheel"] if wheel else [])
    left_pose = {p: fr[p] for p in LOOP_PARTS}
    if wheel:
        # The parts' wheel frame (origin at the wheel centre, z along its axis) in link2's frame;
        # without one, the lateral-axis frame at the foot.
        wf = (getattr(parts, "frames", None) or {}).get("wheel")
        left_pose["wheel"] = fr["link2"] @ np.asarray(wf, dtype=float) if wf is not None else wheel_frame(limb)
    foot_in_link2 = np.linalg.inv(fr["link2"]) @ fr["foot"]

    bodies, poses = [], {}
    for p in names:
        inertial = _inertial(parts, p)
        vis, col = part_geoms(parts, p, _name(leg, p), meshes, role="wheel" if p == "wheel" else "link")
        if p == "link2" and not wheel:
            col = _with_foot(col, foot_in_link2, _name(leg, "foot"))
        if p == "wheel" and not col:
            col = [Geom(_name(leg, "wheel_collision0"), "cylinder", np.eye(4),
                        (design.limb.wheel_radius, WHEEL_HALF_WIDTH), None, "wheel")]
        pose = left_pose[p]
        if mirrored:
            inertial = mir.mirror_inertial(inertial)
            vis, col = _mirror_geoms(vis, meshes), _mirror_geoms(col, meshes)
            pose = mir.mirror_pose(pose)
        poses[_name(leg, p)] = pose
        bodies.append(Body(_name(leg, p), inertial, tuple(vis), tuple(col), leg, p, mirrored))

    lim = motor_limits(limb, parts)
    th1_lim = theta1_limits(limb, parts)
    plim = passive_limits(limb, th1_lim)
    x = np.array([1.0, 0.0, 0.0])
    z = np.array([0.0, 0.0, 1.0])
    spec = [  # (joint, parent part, child part, axis, limits, actuated)
        ("hip", None, "hip", x, lim["hip"], True),
        ("motor_a", "hip", "link4", z, lim["motor_a"], True),
        ("j4", "link4", "link3", z, plim["j4"], False),
        ("motor_b", "hip", "link1", z, lim["motor_b"], True),
        ("j2", "link1", "link2", z, plim["j2"], False),
    ]
    if wheel:
        spec.append(("wheel", "link2", "wheel", z, None, True))
    joints = []
    for jn, parent, child, axis, limits, act in spec:
        cp = poses[_name(leg, child)]
        pp = np.eye(4) if parent is None else poses[_name(leg, parent)]
        origin = np.linalg.inv(pp) @ cp
        if mirrored:
            axis = mir.mirror_axis_in_child(axis)
        passive = not act
        joints.append(Joint(
            name=_name(leg, jn), type="continuous" if jn == "wheel" else "revolute",
            parent=None if parent is None else _name(leg, parent), child=_name(leg, child),
            origin=origin, axis=axis, limits=limits,
            damping=PASSIVE_DAMPING if passive else MOTOR_DAMPING,
            armature=PASSIVE_ARMATURE if passive else MOTOR_ARMATURE,
            actuated=act, leg=leg, role=jn,
        ))

    cut = fr["joint:j3"]
    if mirrored:
        cut = mir.mirror_pose(cut)
    la, lb = poses[_name(leg, "link2")], poses[_name(leg, "link3")]
    closure = Closure(_name(leg, "j3"), "revolute", _name(leg, "link2"), _name(leg, "link3"),
                      np.linalg.inv(la) @ cut, np.linalg.inv(lb) @ cut, leg)

    motor = MOTORS[design.limb.motor]
    acts = [Actuator(_name(leg, n), _name(leg, n), motor.name, "position", KP, KD, motor.stall_torque,
                     motor.no_load_speed, lim[n]) for n in ("hip", "motor_a", "motor_b")]
    if wheel:
        wm = MOTORS[design.limb.wheel_motor]
        acts.append(Actuator(_name(leg, "wheel"), _name(leg, "wheel"), wm.name, "velocity", 0.0, WHEEL_KV,
                             wm.stall_torque, wm.no_load_speed, (-wm.no_load_speed, wm.no_load_speed)))
    site_pose = mir.mirror_local(foot_in_link2) if mirrored else foot_in_link2
    foot_r = design.limb.wheel_radius if wheel else _foot_radius(bodies)
    site = Site(_name(leg, "foot"), _name(leg, "link2"), site_pose, "foot", foot_r)
    return LimbPieces(tuple(bodies), poses, tuple(joints), closure, tuple(acts), site, meshes)


def _with_foot(col: list[Geom], foot: np.ndarray, name: str) -> list[Geom]:
    """Mark the sphere at the foot point as the foot contact, or add one of FOOT_RADIUS."""
    out, found = [], False
    for g in col:
        if not found and g.kind == "sphere" and np.linalg.norm(g.pose[:3, 3] - foot[:3, 3]) < 0.01:
            out.append(Geom(name, g.kind, g.pose, g.size, g.mesh, "foot", (0.1, 0.1, 0.1, 1.0)))
            found = True
        else:
            out.append(g)
    if not found:
        pose = np.eye(4)
        pose[:3, 3] = foot[:3, 3]
        out.append(Geom(name, "sphere", pose, (FOOT_RADIUS,), None, "foot", (0.1, 0.1, 0.1, 1.0)))
    return out


def _foot_radius(bodies) -> float:
    for b in bodies:
        for g in b.collisions:
            if g.role == "foot":
                return float(g.size[0])
    return FOOT_RADIUS
