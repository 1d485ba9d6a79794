"""The pseudo-open chain: same foot as the closed loop for every motor pair, honest masses, and
a motor <-> chain mapping whose torques do the same work."""

import json

import numpy as np
import pytest

from linkforge.check.procedure import chain_from_mapping
from linkforge.kinematics.limb import MIRROR, CoaxialLimb
from linkforge.model import LEGS
from linkforge.model import open_chain as oc
from tests.model._models import LIMBS, open_chain_for, robot_for


def _motor_samples(model, n=40, seed=0):
    limb = CoaxialLimb(model.design.limb)
    lo = np.array([model.joint(f"FL_{k}").limits[0] for k in ("hip", "motor_a", "motor_b")])
    hi = np.array([model.joint(f"FL_{k}").limits[1] for k in ("hip", "motor_a", "motor_b")])
    j2 = model.joint("FL_j2").limits
    q = np.random.default_rng(seed).uniform(lo, hi, size=(4 * n, 3))
    # keep motor pairs whose loop input angle lies inside its range (where the knee is defined)
    c = oc.motor_to_chain(limb, q)
    ok = (c[:, 2] > j2[0]) & (c[:, 2] < j2[1]) & ~limb.singular(q)
    return limb, q[ok][:n]


@pytest.mark.parametrize("limb", LIMBS)
def test_foot_equals_closed_loop(limb):
    closed, chain = robot_for(limb), open_chain_for(limb)
    lk, qs = _motor_samples(closed)
    assert len(qs) >= 20
    worst = 0.0
    for q in qs:
        c = oc.motor_to_chain(lk, q)
        angles = {}
        for leg in LEGS:
            angles.update({f"{leg}_hip": c[0], f"{leg}_thigh": c[1], f"{leg}_knee": c[2]})
        poses = chain.poses(angles)
        base = poses["base"][:3, 3]
        for leg in chain.legs:
            s = next(s for s in chain.sites if s.name == leg.foot_site)
            foot = (poses[s.body] @ s.pose)[:3, 3] - base
            f = lk.fk(q)
            exp = leg.hip_point + (f @ MIRROR if leg.mirrored else f)
            worst = max(worst, float(np.linalg.norm(foot - exp)))
    assert worst < 1e-6


@pytest.mark.parametrize("limb", LIMBS)
def test_structure_and_lumped_mass(limb):
    closed, chain = robot_for(limb), open_chain_for(limb)
    wheel = limb.endswith("wheel")
    assert chain.closures == ()
    assert chain.total_mass == pytest.approx(closed.total_mass, rel=1e-12)
    assert not any(b.part in ("link3", "link4") for b in chain.bodies)
    for leg in LEGS:
        l1 = chain.body(f"{leg}_link1").inertial.mass
        assert l1 == pytest.approx(closed.body(f"{leg}_link1").inertial.mass + closed.body(f"{leg}_link4").inertial.mass)
        assert np.linalg.eigvalsh(chain.body(f"{leg}_link2").inertial.inertia).min() > 0
    names = [a.name for a in chain.actuators]
    assert names[:12] == [f"{leg}_{k}" for leg in LEGS for k in ("hip", "thigh", "knee")]
    assert len(names) == (16 if wheel else 12)
    assert chain.dof == 6 + 4 * (4 if wheel else 3) == chain.mobility
    assert chain.base_height == pytest.approx(closed.base_height)


@pytest.mark.parametrize("limb", ["bennett", "planar", "spherical"])
def test_mapping_round_trip_jacobian_and_work(limb):
    closed = robot_for(limb)
    lk, qs = _motor_samples(closed, seed=3)
    c = oc.motor_to_chain(lk, qs)
    assert np.allclose(oc.chain_to_motor(lk, c), qs, atol=1e-12)
    J = oc.jacobian(lk, qs)
    eps = 1e-6
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = eps
        num = (oc.motor_to_chain(lk, qs + dq) - oc.motor_to_chain(lk, qs - dq)) / (2 * eps)
        assert np.allclose(J[:, :, k], num, atol=1e-6)
    # virtual work: tau_motor . dq == tau_chain . dc for the mapped torques
    rng = np.random.default_rng(4)
    tau_c = rng.normal(size=qs.shape)
    tau_m = oc.motor_torque(lk, qs, tau_c)
    dq = rng.normal(size=qs.shape)
    dc = np.einsum("nij,nj->ni", J, dq)
    assert np.allclose(np.sum(tau_m * dq, axis=1), np.sum(tau_c * dc, axis=1))
    assert np.allclose(oc.chain_torque(lk, qs, tau_m), tau_c)


def test_mapping_document_reproduces_the_transform(tmp_path):
    from linkforge.export.open_chain import write_mapping

    closed = robot_for("bennett")
    p = write_mapping(closed, tmp_path)
    doc = json.loads(p.read_text())
    lk, qs = _motor_samples(closed, seed=5)
    assert np.allclose(chain_from_mapping(doc, qs), oc.motor_to_chain(lk, qs), atol=1e-12)
    rows = np.array(doc["table"]["rows"])
    c = np.stack([np.zeros(len(rows)), np.zeros(len(rows)), rows[:, 0]], axis=1)
    m = oc.chain_to_motor(lk, c)
    assert np.allclose(m[:, 2] - m[:, 1], rows[:, 1])
    assert [leg["chain_joints"] for leg in doc["legs"]][0] == ["FL_hip", "FL_thigh", "FL_knee"]
