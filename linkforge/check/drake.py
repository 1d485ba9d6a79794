"""Drake checks of the tree URDF (urdf/<robot>.urdf), whose loops Drake closes natively from the
file's own <drake:ball_constraint>s and whose motors are its <transmission>s.

Why simulate rather than solve positions: a position solve that honours the ball constraints
closes the loop by construction (its residual is the solver's tolerance, not Drake's), so it
would show only that the constraint points are placed right. Simulating shows that, and also that
Drake's dynamics keeps the loops closed and the mechanism has the right freedom, with the motors
driven as the file declares them (PD-controlled actuators from drake:controller_gains, effort
limited to the joint's <limit effort>). The figures are the MuJoCo checker's, with its bounds:

Base welded to the world, no SceneGraph (no contact: the sweep drives all four legs over their
full ranges at once, where neighbouring legs would touch), discrete SAP at the MJCF's step:
  closure_error  max distance between the two points of every ball constraint while the motors'
                 desired positions follow the check trajectory (linkforge.check.trajectory), 1e-4 m
  foot_error     max |foot frame - CoaxialLimb.fk at Drake's simulated motor angles|, 1 mm
  dof            the leg's joint dofs minus the rank of its ball constraints' Jacobian at home
                 (Drake's own kinematics), 3 per leg (4 with a wheel)
  passive_drift  max foot displacement over 10 s with gravity off and the PD controllers disarmed
                 (desired-state port unconnected), from home, 1 mm
  hold_creep     foot displacement between t = 2 s and 10 s holding the home pose under gravity, 1 mm
Informational: constraints (ball constraints in the plant, 2 per loop), actuators, nv.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from linkforge.check.design_io import load_design
from linkforge.check.mujoco import CLOSURE_BOUND, DRIFT_BOUND, FOOT_BOUND, PASSIVE_TIME, expected_foot
from linkforge.check.registry import CheckError, register_checker, row
from linkforge.check.trajectory import DURATION, motor_trajectory
from linkforge.errors import require
from linkforge.export.mjcf import TIMESTEP
from linkforge.export.urdf import DRAKE_NS, find_urdf
from linkforge.kinematics.limb import CoaxialLimb
from linkforge.model.robot import LEGS, hip_points

log = logging.getLogger(__name__)

INSTALL = "pip install 'linkforge[drake]'  (or: pip install drake)"
SIM = "drake"
DT = TIMESTEP  # s, the MJCF's step (legged_gym's dt)
SETTLE = 2.0  # s, hold_creep measures from here


def _pydrake():
    return require("pydrake.multibody.plant", INSTALL)


@dataclass(frozen=True)
class Ball:
    """One <drake:ball_constraint> as written in the file: point p_AP on body_a meets p_BQ on body_b."""

    body_a: str
    body_b: str
    p_ap: np.ndarray
    p_bq: np.ndarray

    @property
    def leg(self) -> str:
        return self.body_a.split("_", 1)[0]


def read_balls(urdf: Path) -> list[Ball]:
    """The file's ball constraints (Drake's parser reads the same elements)."""
    from lxml import etree

    ns = {"drake": DRAKE_NS}

    def val(el, tag, attr):
        node = el.find(f"drake:{tag}", ns)
        if node is None or node.get(attr) is None:
            raise CheckError(f"{urdf.name}: a drake:ball_constraint lacks {tag} {attr}=")
        return node.get(attr)

    def vec(el, tag):
        return np.array([float(v) for v in val(el, tag, "value").split()])

    out = []
    for el in etree.parse(str(urdf)).getroot().findall("drake:ball_constraint", ns):
        out.append(Ball(val(el, "ball_constraint_body_A", "name"), val(el, "ball_constraint_body_B", "name"),
                        vec(el, "ball_constraint_p_AP"), vec(el, "ball_constraint_p_BQ")))
    return out


class _Session:
    """One plant from the URDF, base welded, with its simulator and look-ups."""

    def __init__(self, urdf: Path, balls: list[Ball], gravity: bool = True):
        mbp = _pydrake()
        parsing = require("pydrake.multibody.parsing", INSTALL)
        analysis = require("pydrake.systems.analysis", INSTALL)
        self.plant = plant = mbp.MultibodyPlant(time_step=DT)
        plant.set_discrete_contact_approximation(mbp.DiscreteContactApproximation.kSap)
        try:
            [self.instance] = parsing.Parser(plant).AddModels(str(urdf))
            self.base = plant.GetFrameByName("base", self.instance)
            plant.WeldFrames(plant.world_frame(), self.base)
            if not gravity:
                plant.mutable_gravity_field().set_gravity_vector(np.zeros(3))
            plant.Finalize()
        except (RuntimeError, ValueError) as exc:  # pydrake's parse and topology errors
            raise CheckError(f"urdf = {str(urdf)!r} does not load in Drake: {exc}") from exc
        self.balls = balls
        self.sim = analysis.Simulator(plant)
        self.ctx = self.sim.get_mutable_context()
        self.actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices(self.instance)]
        plant.get_actuation_input_port().FixValue(self.ctx, np.zeros(plant.num_actuated_dofs()))
        self.sim.Initialize()

    def frame(self, name):
        return self.plant.GetFrameByName(name, self.instance)

    def q(self, joints) -> np.ndarray:
        return np.array([self.plant.GetJointByName(n, self.instance).get_angle(self.ctx) for n in joints])

    def limits(self, joint: str) -> tuple[float, float]:
        j = self.plant.GetJointByName(joint, self.instance)
        return float(j.position_lower_limits()[0]), float(j.position_upper_limits()[0])

    def foot_in_base(self, leg: str) -> np.ndarray:
        return self.plant.CalcRelativeTransform(self.ctx, self.base, self.frame(f"{leg}_foot")).translation()

    def closure_error(self, leg: str) -> float:
        e = 0.0
        for b in self.balls:
            if b.leg == leg:
                X_A = self.plant.CalcRelativeTransform(self.ctx, self.base, self.frame(b.body_a))
                X_B = self.plant.CalcRelativeTransform(self.ctx, self.base, self.frame(b.body_b))
                e = max(e, float(np.linalg.norm(X_A.multiply(b.p_ap) - X_B.multiply(b.p_bq))))
        return e

    def drive(self, targets: dict) -> None:
        """Desired state of every PD-controlled actuator: q from targets (home if absent), v = 0
        (as MuJoCo's position actuators: kp (q* - q) - kd qdot)."""
        qd = [float(targets.get(a.joint().name(), 0.0)) for a in self.actuators]
        xd = np.concatenate([qd, np.zeros(len(qd))])
        self.plant.get_desired_state_input_port(self.instance).FixValue(self.ctx, xd)

    def step_to(self, t: float) -> None:
        self.sim.AdvanceTo(t)

    def leg_dof(self, leg: str) -> tuple[int, int]:
        """(the leg's joint dofs, those minus the rank of its ball constraints' Jacobian)."""
        plant = self.plant
        tree = require("pydrake.multibody.tree", INSTALL)
        cols = []
        for i in plant.GetJointIndices(self.instance):
            j = plant.get_joint(i)
            if j.name().startswith(f"{leg}_") and j.num_velocities() > 0:
                cols += list(range(j.velocity_start(), j.velocity_start() + j.num_velocities()))
        rows = []
        W = plant.world_frame()
        for b in self.balls:
            if b.leg != leg:
                continue
            Ja = plant.CalcJacobianTranslationalVelocity(self.ctx, tree.JacobianWrtVariable.kV, self.frame(b.body_a),
                                                         b.p_ap, W, W)
            Jb = plant.CalcJacobianTranslationalVelocity(self.ctx, tree.JacobianWrtVariable.kV, self.frame(b.body_b),
                                                         b.p_bq, W, W)
            rows.append((Ja - Jb)[:, cols])
        if not rows:
            return len(cols), len(cols)
        s = np.linalg.svd(np.vstack(rows), compute_uv=False)
        rank = int(np.sum(s > 1e-6 * max(1.0, s.max())))
        return len(cols), len(cols) - rank


def _legs(design):
    limb = CoaxialLimb(design.limb)
    hips = hip_points(design)
    return limb, {leg: (hips[leg], leg in ("FR", "RR")) for leg in LEGS}


def _trajectories(s: _Session, limb: CoaxialLimb, t: np.ndarray) -> dict:
    """The check trajectory per leg over Drake's joint limits (as the MuJoCo checker's _ranges)."""
    from linkforge.model.open_chain import chain_to_motor

    out = {}
    for leg in LEGS:
        lo, hi = s.limits(f"{leg}_j2")
        ends = chain_to_motor(limb, np.array([[0.0, 0.0, lo], [0.0, 0.0, hi]]))
        dd = ends[:, 2] - ends[:, 1]
        out[leg] = motor_trajectory(t, s.limits(f"{leg}_hip"), s.limits(f"{leg}_motor_a"),
                                    s.limits(f"{leg}_motor_b"), (float(dd.min()), float(dd.max())))
    return out


def check_closed(build_dir: Path) -> list:
    """The checks above on build_dir/urdf; [] when the build has no URDF."""
    _pydrake()
    urdf_dir = Path(build_dir) / "urdf"
    if not any(urdf_dir.glob("*.closures.json")):
        return []
    urdf, side = find_urdf(urdf_dir)
    design = load_design(build_dir)
    limb, legs = _legs(design)
    balls = read_balls(urdf)
    per_leg = 4 if design.limb.wheel else 3
    rows = []
    # --- driven trajectory ----------------------------------------------------------------------
    s = _Session(urdf, balls)
    n = int(round(DURATION / DT))
    t = np.arange(1, n + 1) * DT
    traj = _trajectories(s, limb, t)
    motors = {leg: (f"{leg}_hip", f"{leg}_motor_a", f"{leg}_motor_b") for leg in LEGS}
    closure = dict.fromkeys(LEGS, 0.0)
    qlog = {leg: np.zeros((n, 3)) for leg in LEGS}
    flog = {leg: np.zeros((n, 3)) for leg in LEGS}
    t0 = time.perf_counter()
    for k in range(n):
        s.drive({j: v for leg in LEGS for j, v in zip(motors[leg], traj[leg][k], strict=True)})
        s.step_to(t[k])
        for leg in LEGS:
            closure[leg] = max(closure[leg], s.closure_error(leg))
            qlog[leg][k] = s.q(motors[leg])
            flog[leg][k] = s.foot_in_base(leg)
    wall = time.perf_counter() - t0
    for leg in LEGS:
        ok = bool(np.all(np.isfinite(flog[leg])) and np.all(np.isfinite(qlog[leg])))
        exp = expected_foot(limb, legs[leg][0], legs[leg][1], qlog[leg])
        foot = float(np.max(np.linalg.norm(flog[leg] - exp, axis=-1))) if ok else float("nan")
        span = np.ptp(qlog[leg], axis=0)
        rows.append(row(SIM, "closed", leg, "closure_error", closure[leg] if ok else float("nan"), CLOSURE_BOUND, "m",
                        note=f"{DURATION:g} s driven at dt {DT:g} s (SAP), 2 ball constraints per loop"))
        rows.append(row(SIM, "closed", leg, "foot_error", foot, FOOT_BOUND, "m",
                        note="swept (hip, A, B) = (" + ", ".join(f"{np.degrees(v):.0f}" for v in span) + ") deg"))
    # --- degrees of freedom at home -------------------------------------------------------------
    home = _Session(urdf, balls)
    for leg in LEGS:
        joints, dof = home.leg_dof(leg)
        rows.append(row(SIM, "closed", leg, "dof", dof, per_leg, "", "==",
                        note=f"{joints} joint dofs less the rank of the ball constraints' Jacobian"))
    plant = home.plant
    rows.append(row(SIM, "closed", "robot", "constraints", int(plant.num_constraints()), 2 * len(side["closures"]), "",
                    "==", note=f"ball constraints parsed from {urdf.name} ({len(balls)} in the file)"))
    rows.append(row(SIM, "closed", "robot", "actuators", int(plant.num_actuators()), len(side["actuators"]), "", "==",
                    note="from <transmission>s, PD-controlled: "
                         f"{sum(a.has_controller() for a in home.actuators)}"))
    rows.append(row(SIM, "closed", "robot", "nv", int(plant.num_velocities()), None, "",
                    note=f"tree dofs with the base welded; trajectory stepped in {wall:.1f} s"))
    rows += _passive(urdf, balls, limb, legs)
    return rows


def _passive(urdf: Path, balls, limb, legs) -> list:
    n = int(round(PASSIVE_TIME / DT))
    # gravity off, PD controllers disarmed (no desired state): the mechanism must stay where it is
    s = _Session(urdf, balls, gravity=False)
    f0 = {leg: s.foot_in_base(leg) for leg in LEGS}
    drift = dict.fromkeys(LEGS, 0.0)
    for k in range(1, n + 1):
        s.step_to(k * DT)
        for leg in LEGS:
            drift[leg] = max(drift[leg], float(np.linalg.norm(s.foot_in_base(leg) - f0[leg])))
    # gravity on, motors holding home: after settling the foot must not creep
    s = _Session(urdf, balls)
    s.drive({})
    f2 = {}
    settle = int(round(SETTLE / DT))
    for k in range(1, n + 1):
        s.step_to(k * DT)
        if k == settle:
            f2 = {leg: s.foot_in_base(leg) for leg in LEGS}
    rows = []
    for leg in LEGS:
        f = s.foot_in_base(leg)
        creep = float(np.linalg.norm(f - f2[leg])) if np.all(np.isfinite(f)) else float("nan")
        sag = float(np.linalg.norm(f - expected_foot(limb, legs[leg][0], legs[leg][1], np.zeros(3))))
        rows.append(row(SIM, "closed", leg, "passive_drift", drift[leg], DRIFT_BOUND, "m",
                        note=f"{PASSIVE_TIME:g} s, base welded, gravity off, PD controllers disarmed"))
        rows.append(row(SIM, "closed", leg, "hold_creep", creep, DRIFT_BOUND, "m",
                        note=f"{SETTLE:g}-{PASSIVE_TIME:g} s holding home under gravity; sag from home "
                             f"{sag * 1e3:.2f} mm"))
    return rows


@register_checker("drake", "Drake: tree URDF, loops closed by its drake:ball_constraints, driven along the check "
                           "trajectory")
def drake_checker(build_dir: Path) -> list:
    return check_closed(build_dir)
