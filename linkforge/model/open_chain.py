"""The pseudo-open chain: each closed loop replaced by an equivalent serial chain, for simulators
that cannot close loops (Isaac Gym, Gazebo Sim).

Per leg the chain is hip -> link1 -> link2 -> foot with three joints:
  {leg}_hip    the hip motor's angle q0 (unchanged)
  {leg}_thigh  link1's angle about the co-axial axis: motor B's angle qB (link1 is driven by motor B)
  {leg}_knee   link2 relative to link1: the loop's theta2 relation,
               knee = theta2(theta1) - theta2_home, theta1 = theta1_home + qB - qA,
               tan(theta1/2) tan(theta2/2) = K (linkforge.kinematics.loop)
The frames are the closed model's own (link2's pose depends only on qB and theta2), so the foot is
exactly where the closed loop puts it for every motor pair. Links 3 and 4 are removed: link 4 is
lumped into link 1 and link 3 into link 2, rigidly at the home pose (parallel-axis theorem in
`combine`). Mass is conserved exactly; the lumped COM and inertia are exact at home and approximate
away from it (link 4 turns with motor A, not B; link 3 turns about joint 3 relative to link 2).
Their visual and collision geoms are dropped (they would not follow the links).

Motor angles q = (q0, qA, qB) <-> chain angles c = (q0, qB, knee); torques map through the
Jacobian J = dc/dq by virtual work: tau_motor = J^T tau_chain.
"""

from __future__ import annotations

import numpy as np

from linkforge.kinematics.limb import CoaxialLimb
from linkforge.kinematics.loop import solve_loop, theta2_of
from linkforge.model.ir import Actuator, Body, Inertial, Joint, Leg, RobotModel, combine
from linkforge.model.robot import lowest_point

CHAIN_ROLES = ("hip", "thigh", "knee")
LUMPED = {"link4": "link1", "link3": "link2"}  # removed body -> the body that carries its mass


def _wrap(x):
    return np.angle(np.exp(1j * np.asarray(x, dtype=float)))


def _theta2_home(limb: CoaxialLimb) -> float:
    return float(solve_loop(limb.loop, limb.home[0], check_singular=False).theta[1])


def motor_to_chain(limb: CoaxialLimb, q) -> np.ndarray:
    """Chain angles (..., 3) = (q0, qB, knee) from motor angles (..., 3) = (q0, qA, qB)."""
    q = np.asarray(q, dtype=float)
    th2, _ = theta2_of(limb.loop, limb.theta1(q))
    knee = _wrap(th2 - _theta2_home(limb))
    return np.stack([q[..., 0], q[..., 2], knee], axis=-1)


def chain_to_motor(limb: CoaxialLimb, c) -> np.ndarray:
    """Motor angles (q0, qA, qB) from chain angles (q0, qB, knee); theta1 is taken on the home
    angle's side (the relation is one-to-one there)."""
    c = np.asarray(c, dtype=float)
    th2 = _theta2_home(limb) + c[..., 2]
    th1 = 2.0 * np.arctan2(limb.loop.K * np.cos(th2 / 2.0), np.sin(th2 / 2.0))
    th1 = limb.home[0] + _wrap(th1 - limb.home[0])
    qA = c[..., 1] - (th1 - limb.home[0])
    return np.stack([c[..., 0], qA, c[..., 1]], axis=-1)


def jacobian(limb: CoaxialLimb, q) -> np.ndarray:
    """J = d(chain angles)/d(motor angles), shape (..., 3, 3); rows (hip, thigh, knee), columns
    (q0, qA, qB)."""
    q = np.asarray(q, dtype=float)
    _, dth2 = theta2_of(limb.loop, limb.theta1(q))
    J = np.zeros(q.shape[:-1] + (3, 3))
    J[..., 0, 0] = 1.0
    J[..., 1, 2] = 1.0
    J[..., 2, 1] = -dth2
    J[..., 2, 2] = dth2
    return J


def motor_torque(limb: CoaxialLimb, q, tau_chain) -> np.ndarray:
    """tau_motor = J^T tau_chain (the motor torques that do the chain torques' work)."""
    J = jacobian(limb, q)
    return np.einsum("...ji,...j->...i", J, np.asarray(tau_chain, dtype=float))


def chain_torque(limb: CoaxialLimb, q, tau_motor) -> np.ndarray:
    """tau_chain = J^-T tau_motor."""
    J = jacobian(limb, q)
    return np.linalg.solve(np.swapaxes(J, -1, -2), np.asarray(tau_motor, dtype=float)[..., None])[..., 0]


def _rename(leg: str | None, role: str) -> str:
    return f"{leg}_{role}" if leg else role


def build_open_chain(model: RobotModel) -> RobotModel:
    """The open-chain counterpart of a closed model (see the module docstring)."""
    if model.variant != "closed":
        return model
    limb = CoaxialLimb(model.design.limb)
    poses = model.poses()
    removed = {b.name for b in model.bodies if b.part in LUMPED}
    lumped: dict[str, list[Inertial]] = {}
    for b in model.bodies:
        if b.name in removed:
            target = _rename(b.leg, LUMPED[b.part])
            T = np.linalg.inv(poses[target]) @ poses[b.name]  # removed body's frame in the target's
            lumped.setdefault(target, []).append(b.inertial.at(T))
    bodies = []
    for b in model.bodies:
        if b.name in removed:
            continue
        inertial = combine([b.inertial] + lumped[b.name]) if b.name in lumped else b.inertial
        bodies.append(Body(b.name, inertial, b.visuals, b.collisions, b.leg, b.part, b.mirrored))
    rename = {"motor_b": "thigh", "j2": "knee"}
    _, g = theta2_of(limb.loop, limb.home[0])
    g = abs(float(g))
    arm = {j.leg: j.armature for j in model.joints if j.role == "motor_a"}
    damp = {j.leg: j.damping for j in model.joints if j.role == "motor_a"}
    joints = []
    for j in model.joints:
        if j.child in removed:
            continue
        if j.role in rename:
            role = rename[j.role]
            limits = j.limits  # thigh: motor B's range; knee: j2's (theta1's range through the loop)
            # The motors' rotor inertia and damping seen by the chain joints (diagonal of
            # J^-T diag J^-1): the thigh moves both motors (knee held), the knee moves motor A by 1/g.
            scale = 2.0 if role == "thigh" else 1.0 / (g * g)
            j = Joint(_rename(j.leg, role), j.type, j.parent, j.child, j.origin, j.axis, limits,
                      scale * damp[j.leg], scale * arm[j.leg], j.frictionloss, True, j.leg, role)
        joints.append(j)
    acts, wheels = [], []
    dth2_home = g
    for a in model.actuators:
        jt = model.joint(a.joint)
        if jt.role == "hip":
            acts.append(a)
        elif jt.role == "motor_b":
            thigh = _rename(jt.leg, "thigh")
            # thigh torque = tau_A + tau_B; knee torque = -tau_A / theta2'(theta1) (at home)
            acts.append(Actuator(thigh, thigh, a.motor, "position", a.kp, a.kd, 2.0 * a.torque_limit,
                                 a.velocity_limit, jt.limits))
            knee = _rename(jt.leg, "knee")
            kj = model.joint(_rename(jt.leg, "j2"))
            acts.append(Actuator(knee, knee, a.motor, "position", a.kp, a.kd,
                                 a.torque_limit / abs(float(dth2_home)), 2.0 * a.velocity_limit * abs(float(dth2_home)),
                                 kj.limits))
        elif jt.role == "wheel":
            wheels.append(a)
    notes = (
        "links 3 and 4 removed: link4's mass lumped into link1, link3's into link2, rigidly at the home pose",
        "thigh = motor B angle; knee = theta2(theta1) - theta2_home, theta1 = theta1_home + qB - qA",
        "tau_motor = J^T tau_chain, J = d(hip, thigh, knee)/d(hip, motor_a, motor_b)",
    )
    return chain_model(model, tuple(bodies), tuple(joints), tuple(acts + wheels), "open-chain", notes)


def chain_model(model: RobotModel, bodies: tuple, joints: tuple, actuators: tuple, variant: str,
                notes: tuple) -> RobotModel:
    """A serial-chain variant of a closed model: its bodies, joints and actuators, legs of the chain
    roles (hip, thigh, knee), no closures, the meshes its bodies use, and the feet on the ground."""
    poses = model.poses()
    legs = tuple(Leg(lg.name, lg.hip_point, lg.mirrored,
                     tuple(_rename(None if lg.name == "limb" else lg.name, r) for r in CHAIN_ROLES), lg.foot_site)
                 for lg in model.legs)
    low = [lowest_point(g, poses[b.name], model.meshes) for b in bodies for g in b.collisions]
    return RobotModel(
        name=f"{model.name}_{variant.replace('-', '_')}", limb_type=model.limb_type, root=model.root,
        floating=model.floating, bodies=bodies, joints=joints, closures=(), actuators=actuators,
        sites=model.sites, legs=legs, meshes=_used_meshes(model.meshes, bodies),
        home={j.name: 0.0 for j in joints if j.type != "free"},
        base_height=model.base_height - min(low) if low else model.base_height,
        design=model.design, variant=variant, collision=model.collision, notes=notes,
    )


def _used_meshes(meshes: dict, bodies) -> dict:
    used = {g.mesh for b in bodies for g in (*b.visuals, *b.collisions) if g.mesh}
    return {k: v for k, v in meshes.items() if k in used}


def mapping_doc(model: RobotModel, samples: int = 181) -> dict:
    """The motor <-> chain mapping as a JSON-able document (written to open_chain/mapping.json)."""
    limb = CoaxialLimb(model.design.limb)
    th1h, _ = limb.home
    th2h = _theta2_home(limb)
    legs = []
    for lg in model.legs:
        p = "" if lg.name == "limb" else f"{lg.name}_"
        legs.append({"leg": lg.name, "mirrored": lg.mirrored,
                     "motor_joints": [f"{p}hip", f"{p}motor_a", f"{p}motor_b"],
                     "chain_joints": [f"{p}{r}" for r in CHAIN_ROLES]})
    chain = build_open_chain(model)
    role = "j2" if model.variant == "closed" else "knee"
    kj = next(j for j in model.joints if j.role == role)
    lo, hi = kj.limits if kj.limits else (-np.pi / 2, np.pi / 2)
    knee = np.linspace(lo, hi, samples)
    c = np.stack([np.zeros_like(knee), np.zeros_like(knee), knee], axis=-1)
    qm = chain_to_motor(limb, c)
    d = qm[:, 2] - qm[:, 1]
    _, dth2 = theta2_of(limb.loop, th1h + d)
    return {
        "schema": "linkforge.open_chain.mapping/1",
        "limb_type": model.limb_type,
        "loop": {"K": limb.loop.K, "branch": limb.loop.branch, "theta1_home": th1h, "theta2_home": th2h},
        "motor_angles": "q = (hip, motor_a, motor_b), radians, 0 at home",
        "chain_angles": "c = (hip, thigh, knee), radians, 0 at home",
        "motor_to_chain": "hip = q0; thigh = qB; knee = wrap(theta2(theta1_home + qB - qA) - theta2_home), "
                          "theta2(t) = 2 atan2(K cos(t/2), sin(t/2))",
        "chain_to_motor": "q0 = hip; qB = thigh; theta1 = 2 atan2(K cos(t2/2), sin(t2/2)) with "
                          "t2 = theta2_home + knee, taken within pi of theta1_home; qA = qB - (theta1 - theta1_home)",
        "jacobian": "J = d(hip, thigh, knee)/d(q0, qA, qB) = [[1,0,0],[0,0,1],[0,-g,g]], "
                    "g = dtheta2/dtheta1 = -K / (sin(t/2)^2 + K^2 cos(t/2)^2) at t = theta1",
        "torque": "tau_motor = J^T tau_chain: tau_hip = t_hip, tau_A = -g t_knee, tau_B = t_thigh + g t_knee; "
                  "inverse: t_thigh = tau_A + tau_B, t_knee = -tau_A / g",
        "motor_limits": "the real limits are on the motors: |tau_A| = |g t_knee| and |tau_B| = |t_thigh + g t_knee| "
                        "at most the stall torque; the chain actuators' forceranges (thigh 2 x stall, knee stall / |g| "
                        "at home) are the envelope of that at home",
        "chain_actuators": [
            {"name": a.name, "joint": a.joint, "mode": a.mode, "kp": a.kp, "kd": a.kd,
             "torque_limit": a.torque_limit, "velocity_limit": a.velocity_limit}
            for a in chain.actuators
        ],
        "legs": legs,
        "lumped": {k: v for k, v in LUMPED.items()},
        "table": {
            "columns": ["knee", "qB_minus_qA", "dknee_d(qB_minus_qA)"],
            "rows": [[float(a), float(b), float(g)] for a, b, g in zip(knee, d, dth2, strict=True)],
        },
    }
