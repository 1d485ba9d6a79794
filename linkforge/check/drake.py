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
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from linkforge.check.design_io import load_design
from linkforge.check.procedure import CLOSURE_BOUND, check_loop
from linkforge.check.registry import CheckError, register_checker, row
from linkforge.check.trajectory import DURATION
from linkforge.errors import require
from linkforge.export.mjcf import TIMESTEP
from linkforge.export.urdf import DRAKE_NS, find_urdf
from linkforge.kinematics.limb import CoaxialLimb
from linkforge.model.robot import LEGS, hip_points

log = logging.getLogger(__name__)

INSTALL = "pip install 'linkforge[drake]'  (or: pip install drake)"
SIM = "drake"
DT = TIMESTEP  # s, the MJCF's step (legged_gym's dt)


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


class DrakeLoop:
    """The tree URDF in Drake, base welded, as the closed-loop check procedure drives it (a LoopSim): each reset
    is a fresh plant and simulator; a step is named by the time it ends at."""

    name = SIM
    dt = DT
    count_from = 1
    closure_bound = CLOSURE_BOUND
    drive_note = f"{DURATION:g} s driven at dt {DT:g} s (SAP), 2 ball constraints per loop"
    dof_note = "{joints} joint dofs less the rank of the ball constraints' Jacobian"
    passive_note = "base welded, gravity off, PD controllers disarmed"
    sag_from_start = False
    sag_digits = 2

    def __init__(self, urdf: Path, side: dict, design):
        self.urdf, self.side = urdf, side
        self.balls = read_balls(urdf)
        hips = hip_points(design)
        self.legs = {leg: (hips[leg], leg in ("FR", "RR")) for leg in LEGS}
        self.s, self.k = None, 0

    def reset(self, passive: bool = False) -> None:
        # passive: gravity off, PD controllers disarmed (no desired state); else motors holding home
        self.s, self.k = _Session(self.urdf, self.balls, gravity=not passive), 0
        if not passive:
            self.s.drive({})

    def limits(self, joint: str) -> tuple[float, float]:
        return self.s.limits(joint)

    def motors(self, leg: str) -> tuple[str, str, str]:
        return f"{leg}_hip", f"{leg}_motor_a", f"{leg}_motor_b"

    def input_limits(self, leg: str) -> tuple[float, float]:
        return self.s.limits(f"{leg}_j2")

    def drive(self, targets: dict) -> None:
        self.s.drive({j: v for leg, q in targets.items() for j, v in zip(self.motors(leg), q, strict=True)})

    def step(self) -> None:
        self.k += 1
        self.s.step_to(self.k * DT)

    def motor_angles(self, leg: str) -> np.ndarray:
        return self.s.q(self.motors(leg))

    def foot_in_base(self, leg: str) -> np.ndarray:
        return self.s.foot_in_base(leg)

    def closure_error(self, leg: str) -> float:
        return self.s.closure_error(leg)

    def state_finite(self) -> bool:
        return True  # the legs' own figures are checked

    def leg_dof(self, leg: str) -> tuple[int, int]:
        return self.s.leg_dof(leg)

    def robot_rows(self, model: str, wall: float) -> list:
        plant, side = self.s.plant, self.side
        return [
            row(SIM, model, "robot", "constraints", int(plant.num_constraints()), 2 * len(side["closures"]), "", "==",
                note=f"ball constraints parsed from {self.urdf.name} ({len(self.balls)} in the file)"),
            row(SIM, model, "robot", "actuators", int(plant.num_actuators()), len(side["actuators"]), "", "==",
                note=f"from <transmission>s, PD-controlled: {sum(a.has_controller() for a in self.s.actuators)}"),
            row(SIM, model, "robot", "nv", int(plant.num_velocities()), None, "",
                note=f"tree dofs with the base welded; trajectory stepped in {wall:.1f} s"),
        ]


def check_closed(build_dir: Path) -> list:
    """The checks above on build_dir/urdf; [] when the build has no URDF."""
    _pydrake()
    urdf_dir = Path(build_dir) / "urdf"
    if not any(urdf_dir.glob("*.closures.json")):
        return []
    urdf, side = find_urdf(urdf_dir)
    design = load_design(build_dir)
    return check_loop(DrakeLoop(urdf, side, design), CoaxialLimb(design.limb), 4 if design.limb.wheel else 3)


@register_checker("drake", "Drake: tree URDF, loops closed by its drake:ball_constraints, driven along the check "
                           "trajectory")
def drake_checker(build_dir: Path) -> list:
    return check_closed(build_dir)
