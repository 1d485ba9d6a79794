"""The motor law, inside MuJoCo: each actuator of the training scene is a MuJoCo `dcmotor`.

The law (legged_gym's P control and the servo's torque-speed envelope): a leg motor commanded the joint
target q* gives tau = kp (q* - q) - kd qdot, a wheel commanded the speed w* gives tau = kd_wheel (w* - qdot);
either is limited to stall (1 - |qdot| / no-load) while motoring (tau and qdot of one sign) and to the
stall torque while braking. A `dcmotor` with nominal (supply voltage, stall torque, no-load speed), a
position (or velocity) controller with these gains, the supply voltage as its voltage limit and the stall
torque as its current (force) limit computes exactly this below the no-load speed: the controller's
voltage is the torque's plus the back-EMF, clamped to the supply, so the motoring side ends at
stall (1 - |qdot| / no-load) and the braking side at -stall (1 + |qdot| / no-load), cut to -stall by the
force limit. Above the no-load speed a motor still commanded forward is braked by its back-EMF
(stall (1 - |qdot| / no-load) < 0), where `motor_envelope` gives 0: that is the one difference
(benchmarks/motor_fidelity.py measures how often walking gets there).

With the motor in the model, one `mujoco.rollout` call (or one batch of MuJoCo Warp steps) advances a whole
policy step with no Python between its physics steps; `motor_envelope` is the same law in array code, for
the reward terms that read the limit and for the measurements that compare the two.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from linkforge.rl.config import ConfigError

VOLTS = 12.0  # the dcmotor's supply voltage: any value gives the same envelope (stall torque and no-load speed)
POS, VEL = 1, 2  # mjtCtrlSpec bits of a dcmotor's input: a position target, a velocity target


class MotorError(ConfigError):
    """The robot model's motor data or the motor law's gains are invalid."""


@dataclass(frozen=True)
class MotorLaw:
    """The gains of the training scene's motors: leg kp (N m/rad), kd (N m s/rad), the wheels' kd, and
    a factor on every motor's stall torque (the paper's torque raise for the wheel-leg robot)."""

    kp: float = 20.0
    kd: float = 0.5
    wheel_kd: float = 0.5
    torque_scale: float = 1.0
    # > 0: every leg motor is a PD servo clipped at this torque (N m), with no torque-speed envelope; and the
    # speed limit its user data records (rad/s; 0: the motor's no-load speed). See hard_clip.
    effort_limit: float = 0.0
    velocity_limit: float = 0.0

    def __post_init__(self):
        for k in ("kp", "kd", "wheel_kd", "effort_limit", "velocity_limit"):
            if not getattr(self, k) >= 0:
                raise MotorError(f"{k} = {getattr(self, k)!r} is invalid: must be >= 0")
        if not self.torque_scale > 0:
            raise MotorError(f"torque_scale = {self.torque_scale!r} is invalid: must be > 0")

    @classmethod
    def from_control(cls, c: dict) -> MotorLaw:
        """From a training config's `control` section."""
        return cls(kp=float(c["stiffness"]), kd=float(c["damping"]), wheel_kd=float(c["wheel_damping"]),
                   torque_scale=float(c["torque_scale"]), effort_limit=float(c.get("effort_limit", 0.0)),
                   velocity_limit=float(c.get("velocity_limit", 0.0)))


def motor_envelope(tau, qd, stall, no_load):
    """(torque, limit) of motors commanded `tau` at joint speed `qd`: the torque-speed envelope limits
    motoring (tau, qd of one sign) to stall (1 - |qd| / no_load); braking gets the full stall torque.
    torch tensors or numpy arrays (the same arithmetic, element by element)."""
    xp = np if isinstance(tau, np.ndarray) else torch
    env_lim = stall * xp.clip(1.0 - abs(qd) / no_load, 0.0, 1.0)
    lim = xp.where(tau * qd > 0, env_lim, stall)  # (A,) broadcast over the robots
    return xp.clip(tau, -lim, lim), lim


def motor_limits(m: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """(stall torque N m, no-load speed rad/s) per actuator of a compiled robot model: the motor
    envelope the MJCF exporter writes into each actuator's user data (never scaled)."""
    if m.nuser_actuator < 2:
        raise MotorError("the robot model carries no motor data (actuator user = stall torque, no-load speed): "
                         "rebuild it with this linkforge (`linkforge build`)")
    stall, no_load = m.actuator_user[:, 0].copy(), m.actuator_user[:, 1].copy()
    _check(stall, no_load)
    return stall, no_load


def _check(stall, no_load) -> None:
    stall, no_load = np.asarray(stall, float), np.asarray(no_load, float)
    if not (np.all(stall > 0) and np.all(no_load > 0)):
        raise MotorError(f"the robot model's motor data is invalid: stall {stall.tolist()} N m, no-load "
                         f"{no_load.tolist()} rad/s must all be > 0")


def plain_force_actuators(m: mujoco.MjModel) -> None:
    """A compiled scene's actuators (dcmotors or position servos) turned into plain force inputs, in place:
    force = ctrl x gear, no bias, no activation dynamics. Limits are the caller's."""
    m.actuator_gaintype[:] = mujoco.mjtGain.mjGAIN_FIXED
    m.actuator_gainprm[:] = 0.0
    m.actuator_gainprm[:, 0] = 1.0
    m.actuator_biastype[:] = mujoco.mjtBias.mjBIAS_NONE
    m.actuator_biasprm[:] = 0.0
    m.actuator_dyntype[:] = mujoco.mjtDyn.mjDYN_NONE


def is_wheel(name: str) -> bool:
    """Whether an actuator (by its name in robot.xml) drives a wheel: a velocity input."""
    return name.endswith("_wheel")


def law_of(spec: mujoco.MjSpec) -> MotorLaw:
    """The gains robot.xml's own actuators carry (position kp and kv, the wheels' velocity kv), at the
    catalogue stall torque: the motors of a scene loaded without a training config."""
    kp, kd, wheel_kd = MotorLaw.kp, MotorLaw.kd, MotorLaw.wheel_kd
    for a in reversed(list(spec.actuators)):  # the first leg (and wheel) actuator's, as the exporter writes one per motor
        if is_wheel(a.name):
            wheel_kd = float(a.gainprm[0])
        elif a.biastype == mujoco.mjtBias.mjBIAS_AFFINE:
            kp, kd = float(a.gainprm[0]), float(-a.biasprm[2])
    return MotorLaw(kp=kp, kd=kd, wheel_kd=wheel_kd)


def set_dcmotors(spec: mujoco.MjSpec, law: MotorLaw) -> None:
    """Every actuator of a robot spec (robot.xml's position and velocity actuators, with the motor data in
    their user fields) becomes a dcmotor of its motor under `law`, in place: inputs are the joint targets
    (rad) of the legs and the target speeds (rad/s) of the wheels, unclipped, as the env commands them."""
    for a in spec.actuators:
        user = np.asarray(a.userdata, float)
        if user.size < 2:
            raise MotorError(f"actuator {a.name!r} carries no motor data (user = stall torque, no-load speed): "
                             "rebuild the robot with this linkforge (`linkforge build`)")
        stall, no_load = float(user[0]) * law.torque_scale, float(user[1])
        _check([stall], [no_load])
        wheel = is_wheel(a.name)
        if law.effort_limit > 0 and not wheel:
            hard_clip(a, law, no_load)
            continue
        kp, kd = (0.0, law.wheel_kd) if wheel else (law.kp, law.kd)
        a.set_to_dcmotor(motorconst=[0, 0], resistance=0, nominal=[VOLTS, stall, no_load],
                         controller=[kp, 0, kd, 0, 0, VOLTS], saturation=[stall, 0, 0], ctrlspec=VEL if wheel else POS)
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.forcerange = [-stall, stall]


def hard_clip(a, law: MotorLaw, no_load: float) -> None:
    """A leg actuator as a plain PD servo, tau = clip(kp (q* - q) - kd qdot, +-effort): legged_gym's torque
    clip with the URDF's effort, no torque-speed envelope. Its user data becomes (effort, speed limit), the
    limits the env's reward terms read (motor_limits), the speed limit being law.velocity_limit (else the
    motor's no-load speed); the speed itself is clamped by linkforge.rl.robot_setup, not here."""
    effort = law.effort_limit * law.torque_scale
    a.gaintype, a.biastype = mujoco.mjtGain.mjGAIN_FIXED, mujoco.mjtBias.mjBIAS_AFFINE
    a.dyntype = mujoco.mjtDyn.mjDYN_NONE
    a.gainprm[:3] = [law.kp, 0.0, 0.0]
    a.biasprm[:3] = [0.0, -law.kp, -law.kd]
    a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.forcerange = [-effort, effort]
    a.userdata = [law.effort_limit, law.velocity_limit or no_load]
