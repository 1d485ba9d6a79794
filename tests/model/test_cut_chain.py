"""The cut chain (the paper's repository's way of cutting the loop): links 3 and 4 gone with their mass,
three actuated joints per leg, each with its own motor, and the foot where the closed loop puts it."""

import mujoco
import numpy as np
import pytest

from linkforge.build import build
from linkforge.model import LEGS
from linkforge.model.cut_chain import build_cut_chain
from tests.model._models import design_for, robot_for

LIMBS = ("bennett", "planar")


@pytest.mark.parametrize("limb", LIMBS)
def test_links_3_and_4_are_dropped_with_their_mass(limb):
    closed = robot_for(limb)
    chain = build_cut_chain(closed)
    assert chain.variant == "cut-chain" and chain.closures == ()
    assert not any(b.part in ("link3", "link4") for b in chain.bodies)
    lost = sum(b.inertial.mass for b in closed.bodies if b.part in ("link3", "link4"))
    assert lost > 0.1  # four legs of two links
    assert chain.total_mass == pytest.approx(closed.total_mass - lost, rel=1e-12)
    for leg in LEGS:  # nothing lumped: every kept body is the closed model's
        assert chain.body(f"{leg}_link1").inertial.mass == closed.body(f"{leg}_link1").inertial.mass


@pytest.mark.parametrize("limb", LIMBS)
def test_every_chain_joint_has_its_own_motor_at_the_catalogue_limits(limb):
    closed = robot_for(limb)
    chain = build_cut_chain(closed)
    motor_b = closed.actuators[[a.joint for a in closed.actuators].index("FL_motor_b")]
    for leg in LEGS:
        assert chain.legs[LEGS.index(leg)].motor_joints == (f"{leg}_hip", f"{leg}_thigh", f"{leg}_knee")
        for role in ("thigh", "knee"):
            a = next(a for a in chain.actuators if a.joint == f"{leg}_{role}")
            # no motor-to-joint mapping: the knee gets the motor's own stall torque, not stall / |g|
            assert (a.torque_limit, a.velocity_limit, a.kp, a.kd) == (
                motor_b.torque_limit, motor_b.velocity_limit, motor_b.kp, motor_b.kd)
            j = chain.joint(f"{leg}_{role}")
            assert j.actuated and j.armature == closed.joint(f"{leg}_motor_b").armature
    assert chain.joint("FL_knee").limits == closed.joint("FL_j2").limits


@pytest.mark.parametrize("limb", LIMBS)
def test_mujoco_loads_the_cut_chain_and_its_feet_are_the_closed_loops(tmp_path, limb):
    build(design_for(limb), tmp_path / "b", formats="mjcf,cut-chain", force=True)
    mc = mujoco.MjModel.from_xml_path(str(tmp_path / "b" / "mjcf" / "robot.xml"))
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "b" / "cut_chain" / "mjcf" / "robot.xml"))
    names = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(m.nbody)}
    assert not any(n.endswith(("_link3", "_link4")) for n in names)
    assert m.neq == 0 and m.nu == 12
    acts = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu)]
    assert {f"{leg}_knee" for leg in LEGS} <= set(acts)
    assert np.allclose(m.actuator_forcerange[:, 1], 6.9)  # every joint its own motor's stall torque
    feet = []
    for model in (mc, m):
        d = mujoco.MjData(model)
        mujoco.mj_forward(model, d)
        base = d.xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "base")]
        feet.append(np.array([d.site_xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{leg}_foot")] - base
                              for leg in LEGS]))
    assert np.abs(feet[0] - feet[1]).max() < 1e-6
