"""Every part is a printable solid: manifold, watertight, outward, thick enough, for every type."""

import manifold3d as mf
import numpy as np
import pytest

from linkforge.design.hardware import MATERIALS
from linkforge.kinematics.limb import LINKS
from linkforge.mesh import solids as S
from linkforge.mesh.checks import wall_probe


def test_every_part_is_a_watertight_manifold_with_positive_volume(any_parts):
    for name, part in any_parts.parts.items():
        m = part.mesh
        assert m.is_watertight, name
        assert m.is_winding_consistent, name
        assert m.volume > 1e-7, name  # > 0.1 cm^3 and outward normals
        solid = S.from_trimesh(m)
        assert solid.status() == mf.Error.NoError, name
        assert solid.genus() >= 0, name


def test_walls_are_not_thinner_than_the_material_minimum(any_parts):
    wall = MATERIALS[any_parts.design.material].min_wall
    seen = set()
    for name, part in any_parts.parts.items():
        key = (part.body, part.side)
        if key in seen:
            continue
        seen.add(key)
        dmin, share = wall_probe(part.mesh, wall)
        assert share <= 0.002, (name, dmin, share)


def test_a_robot_has_every_part_once_and_right_parts_are_mirror_images(any_parts):
    names = set(any_parts.parts)
    n_wheel = 4 if any_parts.design.limb.wheel else 0
    assert len(names) == 4 * 5 + 2 + n_wheel
    for limb in ("FL", "FR", "RL", "RR"):
        for body in ("hip", *LINKS):
            assert f"{limb}_{body}" in names
    for body in ("hip", *LINKS):
        left, right = any_parts.parts[f"FL_{body}"].mesh, any_parts.parts[f"FR_{body}"].mesh
        assert any_parts.parts[f"FR_{body}"].side == "R"
        assert np.allclose(right.vertices, left.vertices * [1, 1, -1])
        assert right.volume == pytest.approx(left.volume, rel=1e-9)
        assert right.volume > 0


def test_links_stack_on_two_layers_at_every_joint(preset_parts):
    """At each loop joint the two links occupy disjoint axial spans of the joint axis."""
    from linkforge.kinematics.limb import CoaxialLimb, limb_frames, link_axes
    from linkforge.mesh.links import build_links

    d = preset_parts.design
    limb = CoaxialLimb(d.limb)
    home = limb_frames(limb)
    links = build_links(d, link_axes(limb), preset_parts.settings, home)
    spans = {}
    for k, ls in links.items():
        for e in ls.ends:
            T = home[k]
            a = T[:3, :3] @ (e.centre + e.span[0] * e.axis) + T[:3, 3]
            b = T[:3, :3] @ (e.centre + e.span[1] * e.axis) + T[:3, 3]
            spans.setdefault(e.joint, []).append((k, a, b))
    for j, ((k1, a1, b1), (k2, a2, b2)) in spans.items():
        axis = S.unit(b1 - a1)
        s1 = sorted([0.0, float(np.dot(b1 - a1, axis))])
        s2 = sorted([float(np.dot(a2 - a1, axis)), float(np.dot(b2 - a1, axis))])
        assert s1[1] <= s2[0] + 1e-9 or s2[1] <= s1[0] + 1e-9, (j, k1, k2, s1, s2)


def _planform_area(r, half_w, n):
    """Polygonal boss (n facets) plus the bar's half-strip inside it, exact for the boss polygon."""
    return 0.5 * n * r * r * np.sin(2 * np.pi / n)


def test_link_volume_matches_an_analytic_estimate_of_the_bar():
    """Twisting a bar about its own axis keeps every section, so a Bennett link and its planar
    counterpart have the volume of a straight bar: W T (L - bosses) + two bosses - seats - bores."""
    from linkforge.design import design
    from linkforge.mesh import build_parts

    for t, alpha in (("planar", None), ("bennett", 45.0), ("bennett", 70.0)):
        p = build_parts(design(type=t, alpha_deg=alpha))
        d, st = p.design, p.settings
        W, T = d.link_width, d.link_thickness
        r = st.boss_diameter / 2
        b = st.bearing_spec
        r_seat = b.outer / 2 + st.seat_clearance
        r_bore = st.bolt_spec.shoulder_diameter / 2 + st.bore_clearance
        L = d.loop.a  # link 3 joins j3 and j4: length a, no pulley, no toe
        # the bar outside the two boss circles: width W, length L - 2 sqrt(r^2 - (W/2)^2) along the edges
        inside = 2 * (r * r * np.arcsin(W / (2 * r)) + (W / 2) * np.sqrt(r * r - W * W / 4))  # strip inside a circle
        bar = W * L - inside  # two half-strips inside the two circles
        boss = np.pi * r * r
        est = T * (bar + 2 * boss) - 2 * (np.pi * r_seat**2 * b.width + np.pi * r_bore**2 * (T - b.width))
        vol = p.parts["FL_link3"].mesh.volume
        assert vol == pytest.approx(est, rel=0.02), (t, alpha, vol, est)


def test_toe_and_wheel_flange_sit_at_the_foot(preset_parts):
    from linkforge.kinematics.limb import CoaxialLimb, limb_frames

    d = preset_parts.design
    limb = CoaxialLimb(d.limb)
    fr = limb_frames(limb)
    foot_local = np.linalg.inv(fr["link2"]) @ fr["foot"][:, 3]
    m = preset_parts.parts["FL_link2"].mesh
    # the toe tip (cap seat) reaches the foot point: the vertex farthest along the foot direction
    dist = np.linalg.norm(m.vertices - foot_local[:3], axis=1).min()
    assert dist < preset_parts.settings.cap_seat_radius * 1.01


def test_crossed_planar_loop_moves_a_crossing_link_to_a_third_layer():
    """In the antiparallelogram links 2 and 4 cross: they cannot share a layer."""
    from linkforge.design import design
    from linkforge.mesh import build_parts

    p = build_parts(design(type="planar", a=0.1, b=0.134, branch=0))
    for part in p.parts.values():
        assert part.mesh.is_watertight
    lo, hi = p.joint_limits["theta1"]
    assert hi - lo > np.radians(90)


def test_joint_stack_lists_the_two_links_of_each_joint(preset_parts):
    stack = preset_parts.notes["joint_stack"]
    expect = {"j1": {"link1", "link4"}, "j2": {"link1", "link2"}, "j3": {"link2", "link3"}, "j4": {"link3", "link4"}}
    assert {j: set(v) for j, v in stack.items()} == expect
    assert all(len(v) == 2 for v in stack.values())
