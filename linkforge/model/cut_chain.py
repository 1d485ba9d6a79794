"""The cut chain: each closed loop cut into a serial chain the way the paper's public repository
modelled its robots for Isaac Gym, as a model variant beside the pseudo-open chain.

Per leg the chain is hip -> link1 -> link2 -> foot with three actuated joints, all in the closed
model's own frames (so the foot is where the closed loop puts it for every (thigh, knee) pair the
loop can reach):
  {leg}_hip    the hip motor's joint (unchanged)
  {leg}_thigh  link1 about the co-axial axis (motor B's joint)
  {leg}_knee   link2 relative to link1 (the loop's joint 2), driven directly by a motor of its own
What differs from the pseudo-open chain (linkforge.model.open_chain):
  - links 3 and 4 are dropped with their mass: nothing is lumped, so the robot is lighter by their
    mass (the repository's file has no bodies for them);
  - no motor <-> chain mapping: each chain joint has one motor of the catalogue at its own stall
    torque and no-load speed, with the same PD gains, rotor inertia and damping as a motor joint
    of the closed model (the repository drives the knee with the same PD as the other joints).
The joint ranges are the closed model's: the thigh motor B's, the knee joint 2's (the range the
loop reaches).
"""

from __future__ import annotations

from linkforge.errors import DesignError
from linkforge.model.ir import Actuator, Joint, RobotModel
from linkforge.model.open_chain import _rename, chain_model

DROPPED = ("link3", "link4")  # parts removed with their mass
RENAME = {"motor_b": "thigh", "j2": "knee"}  # closed-model joint role -> chain joint role


def _chain_joint(j: Joint, motor: Joint) -> Joint:
    """A kept joint of the closed model as a chain joint: renamed, actuated, with a motor's rotor
    inertia and damping (the motor joint `motor` of the same leg)."""
    if j.role not in RENAME:
        return j
    role = RENAME[j.role]
    return Joint(_rename(j.leg, role), j.type, j.parent, j.child, j.origin, j.axis, j.limits,
                 motor.damping, motor.armature, motor.frictionloss, True, j.leg, role)


def _chain_actuators(model: RobotModel, joints: dict[str, Joint]) -> list[Actuator]:
    """hip as it is; thigh and knee each a copy of the leg's motor B actuator on its own joint."""
    acts, wheels = [], []
    for a in model.actuators:
        jt = model.joint(a.joint)
        if jt.role == "hip":
            acts.append(a)
        elif jt.role == "motor_b":
            for role in ("thigh", "knee"):
                name = _rename(jt.leg, role)
                acts.append(Actuator(name, name, a.motor, a.mode, a.kp, a.kd, a.torque_limit, a.velocity_limit,
                                     joints[name].limits, a.gear))
        elif jt.role == "wheel":
            wheels.append(a)
    return acts + wheels


def build_cut_chain(model: RobotModel) -> RobotModel:
    """The cut-chain counterpart of a closed model (see the module docstring)."""
    if model.variant != "closed":
        return model
    dropped = {b.name for b in model.bodies if b.part in DROPPED}
    on_dropped = [s.name for s in model.sites if s.body in dropped]
    if on_dropped:
        raise DesignError(f"the cut chain drops links 3 and 4, but site {on_dropped[0]!r} is on one of them")
    bodies = tuple(b for b in model.bodies if b.name not in dropped)
    motor = {j.leg: j for j in model.joints if j.role == "motor_b"}
    joints = tuple(_chain_joint(j, motor.get(j.leg)) for j in model.joints if j.child not in dropped)
    acts = _chain_actuators(model, {j.name: j for j in joints})
    notes = ("links 3 and 4 removed with their mass (not lumped): the repository's cut chain",
             "thigh = motor B's joint, knee = loop joint 2, each driven directly by its own motor and PD")
    return chain_model(model, bodies, joints, tuple(acts), "cut-chain", notes)
