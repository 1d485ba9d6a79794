"""Joint limits from geometry: inside the swept range no two links touch, just outside they do."""

import math

import numpy as np
import pytest

from linkforge.kinematics.limb import LINKS, CoaxialLimb, limb_frames, link_axes
from linkforge.mesh.contact import CONTACT_VOLUME, first_contact, intersection_volume, place_links
from linkforge.mesh.links import build_links


def _links(parts):
    d = parts.design
    limb = CoaxialLimb(d.limb)
    links = build_links(d, link_axes(limb), parts.settings, limb_frames(limb))
    return limb, {k: links[k].solid for k in LINKS}


def test_the_loop_is_free_inside_its_range_and_in_contact_just_outside(preset_parts):
    limb, solids = _links(preset_parts)
    lo, hi = preset_parts.joint_limits["theta1"]
    home = limb.home[0]
    assert lo < home < hi
    for t in np.linspace(lo, hi, 7):
        assert first_contact(place_links(limb, solids, t)) is None, math.degrees(t)
    for end, sign in (("min", -1.0), ("max", 1.0)):
        stop = preset_parts.contact["theta1"][end]
        if stop["contact"] is None:  # stopped by the singular margin, not by a contact
            continue
        t = (lo if sign < 0 else hi) + sign * math.radians(1.0)
        c = first_contact(place_links(limb, solids, t))
        assert c is not None, (end, math.degrees(t))
        assert c[2] > CONTACT_VOLUME


def test_motor_limits_follow_the_loop_range(preset_parts):
    jl = preset_parts.joint_limits
    assert set(jl) == {"hip", "motor_a", "motor_b", "theta1"}
    for k, (a, b) in jl.items():
        assert a < b, k
    lo, hi = jl["theta1"]
    # theta1 = home + qB - qA: the widest qB range is the loop range widened by motor A's range
    assert jl["motor_b"][1] - jl["motor_b"][0] == pytest.approx((hi - lo) + (jl["motor_a"][1] - jl["motor_a"][0]))
    assert 0.0 < lo and hi < 2 * math.pi


def test_intersection_volume_sees_overlap_and_clearance():
    import manifold3d as mf

    a = mf.Manifold.cube((1.0, 1.0, 1.0))
    assert intersection_volume(a, a.translate((0.5, 0.0, 0.0))) == pytest.approx(0.5)
    assert intersection_volume(a, a.translate((1.001, 0.0, 0.0))) == 0.0


def test_motor_sweep_stops_at_an_obstacle_in_the_path(preset_parts):
    """A box where the toe will be at motor A = +30 deg stops motor A before 30 deg, and only there."""
    from linkforge.mesh import solids as S
    from linkforge.mesh.contact import motor_range

    limb, solids = _links(preset_parts)
    q = np.array([0.0, math.radians(30.0), math.radians(30.0)])
    foot = limb_frames(limb, q)["foot"]
    box = S.box((0.01, 0.01, 0.01))
    lo, hi, stops = motor_range(limb, solids, {"body": (box, foot)}, 1, (-math.pi / 2, math.pi / 2))
    assert lo == pytest.approx(-math.pi / 2)
    assert 0.0 < hi < math.radians(30.0)
    assert stops["max"]["contact"] == "link2-body"
    assert intersection_volume(place_links(limb, solids, limb.home[0])["link2"], S.place(box, foot)) == 0.0
