"""A training config's changes to the robot (linkforge.rl.robot_setup, linkforge.rl.motor.hard_clip): body
masses by part, motors as hard torque clips with no torque-speed envelope, and a joint speed clamp."""

import mujoco
import numpy as np
import pytest
import torch

from linkforge.rl.config import ConfigError, load_config
from linkforge.rl.motor import MotorLaw, motor_limits
from linkforge.rl.scene import load_scene, robot_xml_path
from linkforge.terrain import flat_terrain

MASSES = {"base": 6.0, "hip": 2.0, "link1": 0.3, "link2": 0.25}


def _env(robot_cache, model="cut-chain", **over):
    from linkforge.rl.env import LinkforgeEnv

    cfg = load_config("planar", {"env": {"model": model, "num_envs": 4, "nthread": 1}, **over})
    return LinkforgeEnv(cfg, cache_dir=robot_cache)


def test_part_masses_are_set_and_inertia_scaled(robot_cache):
    plain, env = _env(robot_cache), _env(robot_cache, masses=MASSES)
    m0, m = plain.mj_model, env.mj_model
    assert m.body_mass[1:].sum() == pytest.approx(6.0 + 4 * (2.0 + 0.3 + 0.25))
    i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "RL_link1")
    assert m.body_mass[i] == 0.3
    assert np.allclose(m.body_inertia[i], m0.body_inertia[i] * 0.3 / m0.body_mass[i])
    assert np.allclose(m.body_ipos[i], m0.body_ipos[i])
    assert m.body_subtreemass[0] == pytest.approx(m.body_mass.sum())  # MuJoCo's derived constants follow


def test_a_part_the_model_lacks_or_a_bad_mass_is_refused(robot_cache):
    with pytest.raises(ConfigError, match="masses.link3 .* no link3 body"):
        _env(robot_cache, masses={"link3": 0.1})  # the cut chain has no links 3 and 4
    with pytest.raises(ConfigError, match="masses.hip = -1"):
        load_config("planar", {"masses": {"hip": -1.0}})
    with pytest.raises(ConfigError, match="control.velocity_limit"):
        load_config("planar", {"control": {"velocity_limit": -3.0}})


def test_hard_clip_is_the_pd_law_clipped_at_the_effort_at_any_speed(robot_cache):
    """No envelope: at 90% of the speed limit, pushed along, the motor still gives its full effort (the
    catalogue motor's envelope would leave a tenth of its stall torque)."""
    law = MotorLaw(kp=20.0, kd=0.5, effort_limit=5.0, velocity_limit=3.25)
    m, info, _ = load_scene(robot_xml_path("planar", "cut-chain", robot_cache), flat_terrain(), motor=law)
    assert np.allclose(m.actuator_forcerange, [-5.0, 5.0]) and (m.actuator_dyntype == 0).all()
    stall, no_load = motor_limits(m)
    assert np.allclose(stall, 5.0) and np.allclose(no_load, 3.25)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    for _ in range(50):
        mujoco.mj_resetData(m, d)
        q = d.qpos[info.act_qpos].copy()
        qd = rng.uniform(-0.9, 0.9, m.nu) * 3.25
        ctrl = q + rng.uniform(-1.0, 1.0, m.nu)
        d.qvel[info.act_dof], d.ctrl[:] = qd, ctrl
        mujoco.mj_forward(m, d)
        want = np.clip(20.0 * (ctrl - q) - 0.5 * qd, -5.0, 5.0)
        assert np.abs(d.actuator_force - want).max() < 1e-9


def test_velocity_clamp_holds_every_leg_joint_at_the_limit(robot_cache):
    env = _env(robot_cache, control={"effort_limit": 5.0, "velocity_limit": 3.25})
    free = _env(robot_cache, control={"effort_limit": 5.0})
    gen = torch.Generator().manual_seed(0)
    top = {}
    for name, e in (("clamped", env), ("free", free)):
        top[name] = 0.0
        for _ in range(25):
            e.step(torch.randn(4, e.num_actions, generator=gen) * 4.0)
            v = np.abs(np.asarray(e.backend.step_qvel)[:, :, e.info.act_dof])
            top[name] = max(top[name], float(v.max()))
    assert top["clamped"] <= 3.25 + 1e-9
    assert top["free"] > 5.0  # without the clamp the same motors go faster: the clamp is what holds them
