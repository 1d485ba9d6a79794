"""Invariants of the intermediate model: names, counts, masses, closed loops, mirrored limbs."""

import numpy as np
import pytest

from linkforge.kinematics.limb import MIRROR, CoaxialLimb
from linkforge.model import LEGS, build_limb
from linkforge.model.limb import loop_joint_angles
from linkforge.model.robot import lowest_point
from tests.model._models import LIMBS, design_for, parts_for, robot_for

PARTS = ("hip", "link1", "link2", "link3", "link4")


def _q_map(model, q, legs=LEGS):
    """Tree joint angles for motor angles q (3,) on every leg, the loops closed."""
    limb = CoaxialLimb(model.design.limb)
    j2, j4 = loop_joint_angles(limb, q)
    out = {}
    for leg in legs:
        p = f"{leg}_" if leg else ""
        out.update({f"{p}hip": q[0], f"{p}motor_a": q[1], f"{p}motor_b": q[2], f"{p}j2": float(j2), f"{p}j4": float(j4)})
    return out


def _site(model, name, poses):
    s = next(s for s in model.sites if s.name == name)
    return (poses[s.body] @ s.pose)[:3, 3]


@pytest.mark.parametrize("limb", LIMBS)
def test_names_and_counts(limb):
    m = robot_for(limb)
    wheel = limb.endswith("wheel")
    bodies = ["base"] + [f"{leg}_{p}" for leg in LEGS for p in PARTS + (("wheel",) if wheel else ())]
    assert sorted(b.name for b in m.bodies) == sorted(bodies)
    acts = [f"{leg}_{k}" for leg in LEGS for k in ("hip", "motor_a", "motor_b")]
    acts += [f"{leg}_wheel" for leg in LEGS] if wheel else []
    assert [a.name for a in m.actuators] == acts
    assert len(m.actuators) == (16 if wheel else 12)
    assert [c.name for c in m.closures] == [f"{leg}_j3" for leg in LEGS]
    assert [s.name for s in m.sites] == [f"{leg}_foot" for leg in LEGS]
    assert m.dof == 6 + 4 * (6 if wheel else 5)
    assert m.mobility == 6 + 4 * (4 if wheel else 3)
    # tree order: every joint's parent body is the root or the child of an earlier joint
    seen = {m.root}
    for j in m.joints:
        assert j.parent is None or j.parent in seen, j.name
        seen.add(j.child)
    for j in m.joints:
        if j.type != "free":
            assert np.isclose(np.linalg.norm(j.axis), 1.0)
            assert np.allclose(j.origin[3], [0, 0, 0, 1])
            assert np.allclose(j.origin[:3, :3] @ j.origin[:3, :3].T, np.eye(3), atol=1e-12)
    for a in m.actuators:
        assert a.torque_limit > 0 and a.velocity_limit > 0
        if a.mode == "position":
            assert (a.kp, a.kd) == (20.0, 0.5)


@pytest.mark.parametrize("limb", LIMBS)
def test_masses_match_parts(limb):
    m, parts = robot_for(limb), parts_for(limb)
    assert m.total_mass == pytest.approx(parts.total_mass(), rel=1e-9)
    for b in m.bodies:
        src = parts.bodies[b.part]
        assert b.inertial.mass == pytest.approx(src.mass)
        ev = np.linalg.eigvalsh(b.inertial.inertia)
        assert ev.min() > 0, b.name
        assert np.allclose(b.inertial.inertia, b.inertial.inertia.T)


@pytest.mark.parametrize("limb", LIMBS)
def test_loops_closed_for_any_motor_angles(limb):
    """The tree's joint frames close every loop at home and for sampled motor angles."""
    m = robot_for(limb)
    limb_k = CoaxialLimb(m.design.limb)
    rng = np.random.default_rng(1)
    lo = np.array([m.joint(f"FL_{n}").limits[0] for n in ("hip", "motor_a", "motor_b")])
    hi = np.array([m.joint(f"FL_{n}").limits[1] for n in ("hip", "motor_a", "motor_b")])
    qs = [np.zeros(3)] + [rng.uniform(0.5 * lo, 0.5 * hi) for _ in range(6)]
    for q in qs:
        if limb_k.singular(q):
            continue
        poses = m.poses(_q_map(m, q))
        for c in m.closures:
            A, B = poses[c.body_a] @ c.frame_a, poses[c.body_b] @ c.frame_b
            assert np.allclose(A[:3, 3], B[:3, 3], atol=1e-9), (c.name, q)
            assert np.allclose(A[:3, 2], B[:3, 2], atol=1e-9), (c.name, q)
        base = poses["base"][:3, 3]
        for leg in m.legs:
            f = _site(m, leg.foot_site, poses) - base
            exp = limb_k.fk(q)
            exp = leg.hip_point + (exp @ MIRROR if leg.mirrored else exp)
            assert np.allclose(f, exp, atol=1e-9), (leg.name, q)


@pytest.mark.parametrize("limb", LIMBS)
def test_right_limbs_mirror_left(limb):
    m = robot_for(limb)
    for left, right in (("FL", "FR"), ("RL", "RR")):
        for p in PARTS:
            a, b = m.body(f"{left}_{p}"), m.body(f"{right}_{p}")
            D = np.diag([1.0, 1.0, -1.0])
            assert np.allclose(b.inertial.com, D @ a.inertial.com)
            assert np.allclose(b.inertial.inertia, D @ a.inertial.inertia @ D)
        ja, jb = m.joint(f"{left}_hip"), m.joint(f"{right}_hip")
        assert np.allclose(ja.axis, [1, 0, 0]) and np.allclose(jb.axis, [-1, 0, 0])
    # the same motor command moves the right foot to the mirror image of the left one
    q = np.array([0.2, 0.3, 0.5])
    poses = m.poses(_q_map(m, q))
    fl, fr = _site(m, "FL_foot", poses), _site(m, "FR_foot", poses)
    assert np.allclose(fr, fl * [1, -1, 1])


@pytest.mark.parametrize("limb", LIMBS)
def test_feet_touch_the_ground_at_home(limb):
    m = robot_for(limb)
    poses = m.poses()
    low = min(lowest_point(g, poses[b.name], m.meshes) for b in m.bodies for g in b.collisions)
    assert low == pytest.approx(0.0, abs=1e-9)
    assert all(v == 0.0 for v in m.home.values())
    for leg in m.legs:
        f = _site(m, leg.foot_site, poses)
        assert f[2] < 0.05, "the foot sits near the ground"


def test_single_limb():
    d = design_for("bennett")
    m = build_limb(d, parts_for("bennett"))
    assert not m.floating
    assert [j.name for j in m.joints] == ["hip", "motor_a", "j4", "motor_b", "j2"]
    assert [a.name for a in m.actuators] == ["hip", "motor_a", "motor_b"]
    assert m.dof == 5 and m.mobility == 3
    poses = m.poses(_q_map(m, np.array([0.1, -0.2, 0.3]), legs=(None,)))
    c = m.closures[0]
    assert np.allclose((poses[c.body_a] @ c.frame_a)[:3, 3], (poses[c.body_b] @ c.frame_b)[:3, 3], atol=1e-9)
