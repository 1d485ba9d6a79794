"""build_parts: every printable part of one robot, and what the simulators need from them
(mass properties, visuals, collision shapes, joint limits), from the design alone."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace
from pathlib import Path

import manifold3d as mf
import numpy as np
import trimesh

from linkforge.design.hardware import MATERIALS, MODULE_MASSES, MOTORS
from linkforge.design.params import RobotDesign
from linkforge.errors import DesignError
from linkforge.kinematics.limb import LINKS, CoaxialLimb, limb_frames, link_axes
from linkforge.mesh import massprops as MP
from linkforge.mesh import primitives as P
from linkforge.mesh import solids as S
from linkforge.mesh.body import (
    HIP_CLEARANCE,
    HIP_MODULE_HALF,
    build_body,
    half_width,
    hip_module_centres,
    hip_points,
    tray_boxes,
)
from linkforge.mesh.bom import LIMBS, bill_of_hardware, material_row
from linkforge.mesh.checks import check_design, check_part, check_wall_probe, check_walls
from linkforge.mesh.clean import stl_safe
from linkforge.mesh.contact import CONTACT_VOLUME, contact_range, first_contact, intersection_volume, motor_range
from linkforge.mesh.errors import InterferenceError
from linkforge.mesh.hip import build_hip
from linkforge.mesh.hulls import HullCache, HullSettings
from linkforge.mesh.links import LinkSolid, build_links
from linkforge.mesh.settings import PartSettings
from linkforge.mesh.types import CollisionShape, MassProps, Part
from linkforge.mesh.wheel import TYRE, build_hub, wheel_pose

log = logging.getLogger(__name__)

COLLISION_MODES = ("primitives", "hulls", "mesh")
SIDES = {"FL": "L", "FR": "R", "RL": "L", "RR": "R"}


@dataclass
class Parts:
    design: RobotDesign
    parts: dict[str, Part]  # every printable part of one robot (right parts mirrored), body frames
    bodies: dict[str, MassProps]  # base, hip, link1..link4 (+ wheel) of one LEFT limb
    visuals: dict[str, list[trimesh.Trimesh]]
    collisions: dict[str, list[CollisionShape]]
    joint_limits: dict[str, tuple[float, float]]
    settings: PartSettings = field(default_factory=PartSettings)
    collision: str = "primitives"
    frames: dict[str, np.ndarray] = field(default_factory=dict)  # extra poses: "wheel" in link2's frame
    hardware: list = field(default_factory=list)  # BomRow list
    contact: dict = field(default_factory=dict)  # what stops the loop at each end of its range
    notes: dict = field(default_factory=dict)
    hull_cache: HullCache | None = None

    def total_mass(self) -> float:
        limb = sum(self.bodies[k].mass for k in self.bodies if k != "base")
        return float(self.bodies["base"].mass + len(LIMBS) * limb)

    def mass_summary(self) -> dict:
        return {
            "bodies": {k: v.to_dict() for k, v in self.bodies.items()},
            "limbs": list(LIMBS),
            "total_mass": self.total_mass(),
            "reference_total_mass": MODULE_MASSES["total"],
            "material": material_row(self.design),
            "printed_mass": {k: float(v.mesh.volume * MATERIALS[v.material].density) for k, v in self.parts.items()},
            "hardware": [r.to_dict() for r in self.hardware],
            "joint_limits": {k: [float(a), float(b)] for k, (a, b) in self.joint_limits.items()},
            "contact": self.contact,
            "collision": self.collision,
            "notes": self.notes,
        }


def build_parts(design: RobotDesign, cache_dir: Path | None = None, collision: str = "primitives",
                settings: PartSettings | None = None, hull_settings: HullSettings | None = None) -> Parts:
    """Mesh, check and measure every part of the robot; refuse an unprintable design first."""
    if collision not in COLLISION_MODES:
        raise DesignError(f"collision = {collision!r} is unknown: choose one of {', '.join(COLLISION_MODES)}")
    st = settings or PartSettings()
    check_design(design, st)
    check_walls(design, st)
    limb = CoaxialLimb(design.limb)
    axes = link_axes(limb)
    home = limb_frames(limb)
    coarse_st = replace(st, segments=max(12, st.segments // 2))
    extra, coarse = _crossing_layers(design, axes, coarse_st, home)
    links = build_links(design, axes, st, home, extra)

    inner_y = _inner_stack_y(links, home)
    hip_solid, (mod_c, mod_half) = build_hip(design, st, inner_y)
    front, rear = build_body(design, st)
    solids: dict[str, mf.Manifold] = {k: links[k].solid for k in LINKS}
    solids["hip"] = hip_solid
    hub = None
    if design.limb.wheel:
        hub, hub_r = build_hub(design, st)
        solids["wheel"] = hub

    meshes = {k: stl_safe(S.to_trimesh(v), k) for k, v in solids.items()}
    body_meshes = {"body_front": stl_safe(S.to_trimesh(front), "body_front"),
                   "body_rear": stl_safe(S.to_trimesh(rear), "body_rear")}
    wall = MATERIALS[design.material].min_wall
    for k, sol, m in [(k, solids[k], meshes[k]) for k in solids] + [
            ("body_front", front, body_meshes["body_front"]), ("body_rear", rear, body_meshes["body_rear"])]:
        check_part(k, sol, m)
        check_wall_probe(k, m, wall)

    frames = {}
    if design.limb.wheel:
        frames["wheel"] = wheel_pose(design, st)
    _check_home(design, limb, solids, home, front, rear, frames)
    if extra:
        coarse = build_links(design, axes, coarse_st, home, extra)
    t_lo, t_hi, stops = contact_range(limb, {k: solids[k] for k in LINKS}, {k: coarse[k].solid for k in LINKS})
    lim = limb.default_limits()
    th_home = limb.home[0]
    # the hip motor against the body frame, motor A (the loop turning about joint 1) against the
    # hip bracket and the body frame, each within its kinematic default range
    L, H = design.body.length, design.body.height
    frame_box = S.box((L / 2 - HIP_CLEARANCE, half_width(design), H / 2))  # the tray's envelope
    cl = {k: coarse[k].solid for k in LINKS}
    fine = {k: solids[k] for k in LINKS}
    ranges = {"hip": [], "motor_a": []}
    for mount in ("FL", "RL"):  # right limbs are mirror images; front and rear see the body differently
        T_body = np.eye(4)
        T_body[:3, 3] = -hip_points(design)[mount]  # base frame seen from the hip mount
        ranges["hip"].append(motor_range(limb, fine, {"body": (frame_box, T_body)}, 0, (lim[0, 0], lim[0, 1]), cl))
        ranges["motor_a"].append(motor_range(limb, fine, {"hip": (hip_solid, np.eye(4)), "body": (frame_box, T_body)},
                                             1, (lim[1, 0], lim[1, 1]), cl))
    (h_lo, h_hi, h_stops), (a_lo, a_hi, a_stops) = (_narrowest(ranges["hip"]), _narrowest(ranges["motor_a"]))
    stops = {"theta1": stops, "hip": h_stops, "motor_a": a_stops}
    joint_limits = {
        "hip": (float(h_lo), float(h_hi)),
        "motor_a": (float(a_lo), float(a_hi)),
        "motor_b": (float(t_lo - th_home + a_lo), float(t_hi - th_home + a_hi)),
        "theta1": (float(t_lo), float(t_hi)),
    }

    notes_stack = _joint_stack(links, home)
    rho = MATERIALS[design.material].density
    bodies, notes = _mass_props(design, st, links, meshes, body_meshes, rho, mod_c, mod_half)
    notes["joint_stack"] = notes_stack
    visuals = _visuals(design, st, meshes, body_meshes, mod_c, mod_half)
    cache = HullCache(cache_dir, hull_settings) if collision == "hulls" else None
    collisions = _collisions(design, st, collision, links, meshes, body_meshes, mod_c, mod_half, cache)

    parts: dict[str, Part] = {}
    for limb_name in LIMBS:
        side = SIDES[limb_name]
        for k, m in meshes.items():
            body = k
            name = f"{limb_name}_{'wheel_hub' if k == 'wheel' else k}"
            mesh = m if side == "L" or k == "wheel" else S.mirror_z(m)
            parts[name] = Part(name, mesh, body, side, design.material, limb_name)
    for k, m in body_meshes.items():
        parts[k] = Part(k, m, "base", None, design.material, None)
    return Parts(design, parts, bodies, visuals, collisions, joint_limits, st, collision, frames,
                 bill_of_hardware(design, st), stops, notes, cache)


def _crossing_layers(design, axes, coarse_st, home) -> tuple[dict[str, int], dict[str, LinkSolid]]:
    """Extra layers for loops whose opposite links cross at home (the antiparallelogram): two
    layers suffice at every joint, but crossing opposite links then share one; the later link of
    such a pair moves one layer further out."""
    links = build_links(design, axes, coarse_st, home)
    placed = {k: S.place(links[k].solid, home[k]) for k in LINKS}
    extra = {}
    for p, q in (("link1", "link3"), ("link2", "link4")):
        if intersection_volume(placed[p], placed[q]) > CONTACT_VOLUME:
            extra[q] = 1
    if extra:
        log.info("opposite links cross at home: moving %s one layer out", ", ".join(extra))
    return extra, links


def _narrowest(results):
    """Intersection of (lo, hi, stops) ranges; each end's stop from the range that set it."""
    lo = max(results, key=lambda r: r[0])
    hi = min(results, key=lambda r: r[1])
    return lo[0], hi[1], {"min": lo[2]["min"], "max": hi[2]["max"]}


def _joint_stack(links: dict[str, LinkSolid], home: dict) -> dict[str, list[str]]:
    """For each loop joint, its links in order along the joint's DH axis (assembly order)."""
    joint_frame = {"j1": "joint:motor_a", "j2": "joint:j2", "j3": "joint:j3", "j4": "joint:j4"}
    out: dict[str, list] = {}
    for k, ls in links.items():
        for e in ls.ends:
            Tj = np.linalg.inv(home[joint_frame[e.joint]]) @ home[k]
            z = [float((Tj[:3, :3] @ (e.centre + s * e.axis) + Tj[:3, 3])[2]) for s in e.span]
            out.setdefault(e.joint, []).append((min(z), k))
    return {j: [k for _, k in sorted(v)] for j, v in sorted(out.items())}


def _inner_stack_y(links: dict[str, LinkSolid], home: dict) -> float:
    """Innermost y (hip body frame) of the bosses and pulleys stacked at loop joint 1."""
    ys = []
    inv_hip = np.linalg.inv(home["hip"])
    for k in ("link1", "link4"):
        T = inv_hip @ home[k]
        for e in links[k].ends:
            if e.joint != "j1":
                continue
            for s in e.span:
                p = T[:3, :3] @ (e.centre + s * e.axis) + T[:3, 3]
                ys.append(p[1])
    return float(min(ys))


def _check_home(design, limb, solids, home, front, rear, frames) -> None:
    placed = {k: S.place(solids[k], home[k]) for k in (*LINKS, "hip")}
    if "wheel" in solids:
        placed["wheel"] = S.place(solids["wheel"], home["link2"] @ frames["wheel"])
    c = first_contact(placed, [(p, q) for i, p in enumerate(placed) for q in list(placed)[i + 1:]
                               if not ("wheel" in (p, q) and "link2" in (p, q))])
    if c is not None:
        raise InterferenceError(
            f"parts {c[0]} and {c[1]} intersect at the home pose ({c[2] * 1e9:.3g} mm^3): "
            f"increase the link lengths, hip_offset or sphere radius, or reduce link_thickness")
    # limbs against the body frame, in the base frame
    for limb_name, hp in hip_points(design).items():
        if SIDES[limb_name] != "L":
            continue
        T = np.eye(4)
        T[:3, 3] = hp
        for k, m in placed.items():
            for nm, tray in (("body_front", front), ("body_rear", rear)):
                v = intersection_volume(S.place(m, T), tray)
                if v > CONTACT_VOLUME:
                    raise InterferenceError(
                        f"part {limb_name}_{k} intersects {nm} at the home pose ({v * 1e9:.3g} mm^3): "
                        f"increase hip_offset or the body length")


def _hardware_of_link(design, st, link: LinkSolid) -> list[MassProps]:
    b, bolt = st.bearing_spec, st.bolt_spec
    out = []
    for i, e in enumerate(link.ends):
        lo, hi = e.span
        # the seat is at the end of the span the boss was built towards (see links._boss)
        seat_c = e.centre + (hi - b.width / 2) * e.axis if abs(hi) >= abs(lo) else e.centre + (lo + b.width / 2) * e.axis
        out.append(MP.cylinder(b.mass, b.outer / 2, b.width, seat_c, e.axis, inner=b.bore / 2))
        if i == 1:  # each link carries the shoulder bolt of its second joint
            out.append(MP.cylinder(bolt.mass, bolt.shoulder_diameter / 2, 0.025, e.centre + 0.5 * (lo + hi) * e.axis,
                                   e.axis))
    return out


def _mass_props(design, st, links, meshes, body_meshes, rho, mod_c, mod_half):
    bodies = {}
    for k in LINKS:
        bodies[k] = MP.combine([MP.from_mesh(meshes[k], rho), *_hardware_of_link(design, st, links[k])])
    T = np.eye(4)
    T[:3, 3] = mod_c
    bodies["hip"] = MP.combine([MP.from_mesh(meshes["hip"], rho), MP.box(MODULE_MASSES["coaxial_module"], mod_half, T)])
    # base: the repository body mass (frame with electronics) split into the printed trays and an
    # electronics block filling the rest, plus the four hip servo modules fixed in the frame
    printed = [MP.from_mesh(m, rho) for m in body_meshes.values()]
    m_printed = sum(p.mass for p in printed)
    m_body = design.body.mass
    items = list(printed)
    notes = {"base_mass": f"repository body mass {m_body:g} kg (frame with electronics): printed trays "
                          f"{m_printed:.3f} kg from the mesh, electronics block {max(m_body - m_printed, 0):.3f} kg; "
                          f"plus 4 hip modules x {MODULE_MASSES['hip_module']:g} kg"}
    if m_body > m_printed:
        L, W, H = design.body.length, design.body.width, design.body.height
        items.append(MP.box(m_body - m_printed, (0.3 * L, 0.3 * W, 0.25 * H)))
    else:
        log.warning("printed body frame %.3f kg exceeds the body mass %.3f kg; using the printed mass", m_printed, m_body)
    for c in hip_module_centres(design).values():
        Tm = np.eye(4)
        Tm[:3, 3] = c
        items.append(MP.box(MODULE_MASSES["hip_module"], HIP_MODULE_HALF, Tm))
    bodies["base"] = MP.combine(items)
    if design.limb.wheel:
        r = design.limb.wheel_radius
        wm = MOTORS[design.limb.wheel_motor]
        zm = -(st.wheel_width / 2 + 0.002 + min(wm.size) / 2)
        Tw = np.eye(4)
        Tw[:3, 3] = [0.0, 0.0, zm]
        bodies["wheel"] = MP.combine([
            MP.cylinder(MODULE_MASSES["wheel"], r, st.wheel_width, np.zeros(3), np.array([0.0, 0.0, 1.0])),
            MP.box(wm.mass, np.array([wm.size[1], wm.size[2], wm.size[0]]) / 2, Tw),
        ])
        notes["wheel_mass"] = (f"wheel {MODULE_MASSES['wheel']:g} kg (repository, hub and tyre) plus the "
                               f"{wm.name} wheel servo {wm.mass:g} kg on the wheel body")
    return bodies, notes


def _module_box_mesh(c, half) -> trimesh.Trimesh:
    T = np.eye(4)
    T[:3, 3] = c
    return trimesh.creation.box(extents=2 * np.asarray(half), transform=T)


def _visuals(design, st, meshes, body_meshes, mod_c, mod_half):
    vis = {k: [meshes[k]] for k in LINKS}
    vis["hip"] = [meshes["hip"], _module_box_mesh(mod_c, mod_half)]
    vis["base"] = list(body_meshes.values()) + [_module_box_mesh(c, HIP_MODULE_HALF)
                                                for c in hip_module_centres(design).values()]
    if design.limb.wheel:
        r = design.limb.wheel_radius
        tyre = trimesh.creation.annulus(r_min=r - TYRE, r_max=r, height=st.wheel_width, sections=64)
        vis["wheel"] = [meshes["wheel"], tyre]
    return vis


def _collisions(design, st, mode, links, meshes, body_meshes, mod_c, mod_half, cache):
    names = [*LINKS, "hip"] + (["wheel"] if design.limb.wheel else [])
    out: dict[str, list[CollisionShape]] = {}
    if mode == "mesh":
        for k in names:
            out[k] = [CollisionShape("mesh", np.eye(4), (), meshes[k])]
        out["base"] = [CollisionShape("mesh", np.eye(4), (), m) for m in body_meshes.values()]
        return out
    if mode == "hulls":
        for k in names:
            out[k] = [CollisionShape("mesh", np.eye(4), (), h) for h in cache.hulls(meshes[k])]
        # the trays are boxes: their exact convex decomposition is five boxes each (coacd takes
        # tens of seconds on a hollow tray and returns a coarser answer)
        out["base"] = [P.box(c, h) for c, h in tray_boxes(design)]
        return out
    r = 0.5 * max(design.link_width, design.link_thickness)
    for k in LINKS:
        shapes = [P.capsule(a, b, r) for a, b in links[k].segments]
        if k == "link2" and links[k].foot is not None and not design.limb.wheel:
            shapes.append(P.sphere(links[k].foot, st.toe_radius))
        out[k] = shapes
    out["hip"] = [P.oriented_box(meshes["hip"]), P.box(mod_c, mod_half)]
    L, H = design.body.length, design.body.height
    out["base"] = [P.box(np.zeros(3), (L / 2 - HIP_CLEARANCE, half_width(design), H / 2))]
    if design.limb.wheel:
        r_w = design.limb.wheel_radius
        cyl = trimesh.creation.cylinder(radius=r_w, height=st.wheel_width, sections=32)
        out["wheel"] = [CollisionShape("mesh", np.eye(4), (), cyl)]
    return out
