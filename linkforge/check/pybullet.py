"""PyBullet checks of the URDF with its loops closed from the sidecar (linkforge.export.pybullet),
and the `linkforge sim pybullet DIR` viewer.

Body fixed (useFixedBase) at PyBullet's step (1/240 s):
  closure_error  max distance between the paired points of every closure's two point constraints
                 while the motors follow the check trajectory (linkforge.check.trajectory), < 1e-3 m
  foot_error     max |foot - CoaxialLimb.fk at the simulated motor angles|, < 1 mm
  dof            movable joints of the leg minus the rank of its closure points' relative Jacobian
                 at home: 3 per leg (4 with a wheel)
  passive_drift  max foot displacement over 10 s with gravity off and motors free, from home, < 1 mm
  hold_creep     foot displacement between 2 s and 10 s holding home under gravity, < 1 mm
Open chain (open_chain/urdf, kinematics only): foot_vs_closed, the foot at the trajectory's motor
angles mapped through open_chain/mapping.json against the closed loop's, < 1e-6 m; dof 3 per leg.
Motors are driven with PyBullet's POSITION_CONTROL (an implicit velocity-level PD, stable for light
links at this step), force limited to the motor's stall torque from the sidecar.
"""

from __future__ import annotations

import contextlib
import logging
import os
import time
from pathlib import Path

import numpy as np

from linkforge.check.design_io import load_design
from linkforge.check.procedure import check_loop, open_chain_rows
from linkforge.check.registry import CheckError, register_checker, register_viewer, row
from linkforge.check.trajectory import DURATION
from linkforge.errors import require
from linkforge.export.pybullet import CLOSURE_SPAN, INSTALL, Loaded, link_pose, load_robot
from linkforge.export.urdf import rpy_matrix
from linkforge.inputs import native_output_to_log
from linkforge.kinematics.limb import CoaxialLimb

log = logging.getLogger(__name__)

CLOSURE_BOUND = 1e-3  # m: the loop closes to a millimetre (point constraints, solved iteratively)
DT = 1.0 / 240.0  # s, PyBullet's default step
SOLVER_ITERATIONS = 300  # Bullet's default 50 leaves the loop 1e-4 m open on the spherical limb
POSITION_GAIN = 0.3  # PyBullet POSITION_CONTROL gains (dimensionless, per step)
VELOCITY_GAIN = 1.0
SIM = "pybullet"


def _pb():
    with native_output_to_log("pybullet"):  # its build banner, printed at import
        return require("pybullet", INSTALL)


def _load(directory, client: int, **kw) -> Loaded:
    """load_robot, with what PyBullet's URDF loader prints kept off the terminal (the debug log has it)."""
    with native_output_to_log("pybullet"):
        return load_robot(directory, client, **kw)


def _pose(f: dict) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(np.asarray(f["rpy"], dtype=float))
    T[:3, 3] = f["xyz"]
    return T


class _Robot:
    """A loaded robot with the sidecar's legs, closures and sites resolved to PyBullet indices."""

    def __init__(self, p, lo: Loaded):
        self.p, self.lo = p, lo
        side = lo.sidecar
        self.legs = {lg["name"]: lg for lg in side.get("legs", [])}
        self.sites = {s["name"]: s for s in side.get("sites", [])}
        self.closures = {}
        for c in side.get("closures", []):
            pts = []
            for f in c["frames"]:
                F = _pose(f)
                pts.append([(f["link"], F[:3, 3] + s * CLOSURE_SPAN * F[:3, 2]) for s in (-0.5, 0.5)])
            self.closures.setdefault(c.get("leg"), []).append(list(zip(pts[0], pts[1], strict=True)))
        self.acts = {a["joint"]: a for a in side.get("actuators", [])}

    def point(self, link: str, p_local) -> np.ndarray:
        T = link_pose(self.p, self.lo, link)
        return T[:3, :3] @ np.asarray(p_local) + T[:3, 3]

    def base(self) -> np.ndarray:
        return link_pose(self.p, self.lo, next(k for k, v in self.lo.links.items() if v == -1))

    def closure_error(self, leg) -> float:
        e = 0.0
        for pairs in self.closures.get(leg, []):
            for (la, pa), (lb, pb) in pairs:
                e = max(e, float(np.linalg.norm(self.point(la, pa) - self.point(lb, pb))))
        return e

    def foot_in_base(self, leg: str) -> np.ndarray:
        s = self.sites[self.legs[leg]["foot_site"]]
        w = self.point(s["link"], s["xyz"])
        B = self.base()
        return B[:3, :3].T @ (w - B[:3, 3])

    def q(self, names) -> np.ndarray:
        st = self.p.getJointStates(self.lo.body, [self.lo.joints[n] for n in names], physicsClientId=self.lo.client)
        return np.array([s[0] for s in st])

    def limits(self, name: str) -> tuple[float, float]:
        info = self.p.getJointInfo(self.lo.body, self.lo.joints[name], physicsClientId=self.lo.client)
        return float(info[8]), float(info[9])

    def drive(self, targets: dict) -> None:
        names = list(targets)
        idx = [self.lo.joints[n] for n in names]
        forces = [float(self.acts[n]["torque_limit"]) if n in self.acts else 0.0 for n in names]
        self.p.setJointMotorControlArray(
            self.lo.body, idx, self.p.POSITION_CONTROL, targetPositions=[float(targets[n]) for n in names],
            forces=forces, positionGains=[POSITION_GAIN] * len(idx), velocityGains=[VELOCITY_GAIN] * len(idx),
            physicsClientId=self.lo.client)

    def free(self) -> None:
        idx = [i for n, i in self.lo.joints.items()
               if self.p.getJointInfo(self.lo.body, i, physicsClientId=self.lo.client)[2] != self.p.JOINT_FIXED]
        self.p.setJointMotorControlArray(self.lo.body, idx, self.p.VELOCITY_CONTROL, forces=[0.0] * len(idx),
                                         physicsClientId=self.lo.client)

    def leg_dof(self, leg: str) -> tuple[int, int]:
        """(movable joints of the leg, those minus the rank of its closure constraints' Jacobian).

        The Jacobian of every paired point's separation is taken by central differences through
        PyBullet's own forward kinematics (resetJointState + getLinkState) at the current pose,
        which is restored afterwards.
        """
        p, lo = self.p, self.lo
        cols = [i for n, i in lo.joints.items() if n.startswith(f"{leg}_")
                and p.getJointInfo(lo.body, i, physicsClientId=lo.client)[2] != p.JOINT_FIXED]
        pairs = [pr for group in self.closures.get(leg, []) for pr in group]
        if not pairs:
            return len(cols), len(cols)
        q0 = self.q_idx(cols)

        def sep(q):
            for i, v in zip(cols, q, strict=True):
                p.resetJointState(lo.body, i, float(v), 0.0, physicsClientId=lo.client)
            return np.concatenate([self.point(la, pa) - self.point(lb, pb) for (la, pa), (lb, pb) in pairs])

        eps = 1e-5
        E = np.eye(len(cols)) * eps
        J = np.stack([(sep(q0 + E[k]) - sep(q0 - E[k])) / (2 * eps) for k in range(len(cols))], axis=1)
        sep(q0)
        s = np.linalg.svd(J, compute_uv=False)
        rank = int(np.sum(s > 1e-6 * max(1.0, s.max())))
        return len(cols), len(cols) - rank

    def q_idx(self, idx) -> np.ndarray:
        st = self.p.getJointStates(self.lo.body, list(idx), physicsClientId=self.lo.client)
        return np.array([s[0] for s in st])


def _connect(gui: bool = False) -> int:
    p = _pb()
    with native_output_to_log("pybullet"):
        return p.connect(p.GUI if gui else p.DIRECT)


def _setup(p, client: int, gravity: bool = True) -> None:
    p.resetSimulation(physicsClientId=client)
    p.setTimeStep(DT, physicsClientId=client)
    p.setPhysicsEngineParameter(numSolverIterations=SOLVER_ITERATIONS, physicsClientId=client)
    p.setGravity(0.0, 0.0, -9.81 if gravity else 0.0, physicsClientId=client)


@contextlib.contextmanager
def _fixed_session(build_dir: Path, urdf_dir: Path):
    """A DIRECT client with the robot of `urdf_dir` on a fixed base: (client, robot, the build's
    limb kinematics, motors per leg); disconnected on exit."""
    p = _pb()
    design = load_design(build_dir)
    client = _connect()
    try:
        _setup(p, client)
        rb = _Robot(p, _load(urdf_dir, client, fixed_base=True))
        yield client, rb, CoaxialLimb(design.limb), 4 if design.limb.wheel else 3
    finally:
        p.disconnect(physicsClientId=client)


class PybulletLoop:
    """The URDF with its sidecar's closures in PyBullet, body fixed, as the closed-loop check procedure drives it
    (a LoopSim): each reset loads the robot afresh into the client; or the open chain's URDF, as its check poses it
    (a ChainSim)."""

    name = SIM
    dt = DT
    count_from = 0
    closure_bound = CLOSURE_BOUND
    drive_note = f"{DURATION:g} s driven at dt {DT:.4g} s, 2 point constraints per loop"
    dof_note = "{joints} movable joints, closure constraints removed their rank"
    passive_note = "body fixed, gravity off, motors free"
    sag_from_start = True
    sag_digits = 3

    def __init__(self, p, client: int, urdf_dir: Path, rb: _Robot):
        self.p, self.client, self.urdf_dir = p, client, urdf_dir
        self._robot(rb)

    def _robot(self, rb: _Robot) -> None:
        self.rb = rb
        self.legs = {leg: (np.asarray(lg["hip_point"]), lg["mirrored"]) for leg, lg in rb.legs.items()}

    def reset(self, passive: bool = False) -> None:
        _setup(self.p, self.client, gravity=not passive)
        self._robot(_Robot(self.p, _load(self.urdf_dir, self.client, fixed_base=True)))
        if not passive:  # passive: the motors free
            self.rb.drive({j: 0.0 for lg in self.rb.legs.values() for j in lg["motor_joints"]})

    def limits(self, joint: str) -> tuple[float, float]:
        return self.rb.limits(joint)

    def motors(self, leg: str) -> tuple[str, str, str]:
        return tuple(self.rb.legs[leg]["motor_joints"])

    def input_limits(self, leg: str) -> tuple[float, float]:
        j2 = f"{leg}_j2"
        return self.rb.limits(j2) if j2 in self.rb.lo.joints else (-0.5, 0.5)

    def drive(self, targets: dict) -> None:
        self.rb.drive({j: v for leg, q in targets.items() for j, v in zip(self.motors(leg), q, strict=True)})

    def step(self) -> None:
        self.p.stepSimulation(physicsClientId=self.client)

    def motor_angles(self, leg: str) -> np.ndarray:
        return self.rb.q(self.motors(leg))

    def chain_joints(self, leg: str) -> tuple[str, str, str]:
        return self.motors(leg)  # the open chain's driven joints: hip, thigh, knee

    def set_chain(self, leg: str, q: np.ndarray) -> None:
        for name, v in zip(self.chain_joints(leg), q, strict=True):
            self.p.resetJointState(self.rb.lo.body, self.rb.lo.joints[name], float(v), 0.0, physicsClientId=self.client)

    def kinematics(self) -> None:
        pass  # resetJointState moves the links at once

    def foot_in_base(self, leg: str) -> np.ndarray:
        return self.rb.foot_in_base(leg)

    def closure_error(self, leg: str) -> float:
        return self.rb.closure_error(leg)

    def state_finite(self) -> bool:
        return True  # the legs' own figures are checked

    def leg_dof(self, leg: str) -> tuple[int, int]:
        return self.rb.leg_dof(leg)

    def robot_rows(self, model: str, wall: float) -> list:
        return [row(SIM, model, "robot", "constraints", len(self.rb.lo.constraints), None, "",
                    note=f"JOINT_POINT2POINT; trajectory stepped in {wall:.1f} s")]


def check_closed(build_dir: Path) -> list:
    """The checks above on build_dir/urdf; [] when the build has no URDF."""
    p = _pb()
    urdf_dir = Path(build_dir) / "urdf"
    if not any(urdf_dir.glob("*.closures.json")):
        return []
    with _fixed_session(build_dir, urdf_dir) as (client, rb, limb, per_leg):
        if not rb.legs:
            raise CheckError(f"{urdf_dir} sidecar lists no legs: rebuild with this linkforge version")
        return check_loop(PybulletLoop(p, client, urdf_dir, rb), limb, per_leg)


def check_open_chain(build_dir: Path) -> list:
    """The open-chain URDF in PyBullet's kinematics: at the check trajectory's motor angles mapped
    to chain angles through open_chain/mapping.json, each foot is where the closed loop puts it
    (< 1e-6 m); 3 movable joints per leg (4 with a wheel). [] when the build has no open-chain URDF."""
    import json

    p = _pb()
    base = Path(build_dir) / "open_chain"
    if not any((base / "urdf").glob("*.closures.json")) or not (base / "mapping.json").is_file():
        return []
    doc = json.loads((base / "mapping.json").read_text())
    with _fixed_session(build_dir, base / "urdf") as (client, rb, limb, per_leg):
        return open_chain_rows(PybulletLoop(p, client, base / "urdf", rb), limb, doc, per_leg)


@register_checker("pybullet", "PyBullet: URDF + sidecar point constraints driven along the check trajectory")
def pybullet_checker(build_dir: Path) -> list:
    return check_closed(build_dir) + check_open_chain(build_dir)


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


@register_viewer("pybullet")
def view(build_dir: Path, seconds: float | None = None) -> None:
    """Open build_dir/urdf in the PyBullet GUI with a floor, loops closed, motors holding home.

    Without a display it runs DIRECT for `seconds` (1 s by default) and logs one line saying so.
    """
    p = _pb()
    gui = has_display()
    client = _connect(gui)
    try:
        _setup(p, client)
        import pybullet_data

        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
        p.loadURDF("plane.urdf", physicsClientId=client)
        rb = _Robot(p, _load(Path(build_dir), client))
        rb.drive({j: 0.0 for lg in rb.legs.values() for j in lg["motor_joints"]})
        if not gui:
            steps = int(round((1.0 if seconds is None else seconds) / DT))
            for _ in range(steps):
                p.stepSimulation(physicsClientId=client)
            err = max((rb.closure_error(leg) for leg in rb.legs), default=0.0)
            log.warning("no display: ran %s in PyBullet DIRECT mode for %.1f s (%d loops closed, closure error "
                        "%.1e m); set DISPLAY for the GUI", rb.lo.urdf.name, steps * DT, len(rb.lo.sidecar["closures"]),
                        err)
            return
        end = None if seconds is None else time.time() + seconds
        while p.isConnected(client) and (end is None or time.time() < end):
            p.stepSimulation(physicsClientId=client)
            time.sleep(DT)
    finally:
        if p.isConnected(client):
            p.disconnect(physicsClientId=client)
