"""The closed-loop check, written once for every simulator (MuJoCo, Drake, PyBullet each implement LoopSim).

Body fixed, contacts off, at the simulator's own step:
  closure_error  max distance between the two sides of every loop closure while the motors follow the check
                 trajectory (linkforge.check.trajectory), below the simulator's closure bound
  foot_error     max |foot - analytic foot (CoaxialLimb.fk at the simulated motor angles)|, 1 mm
  dof            the leg's joint dofs less the rank of its closure constraints at home (3 per leg, 4 with a wheel)
  passive_drift  max foot displacement over 10 s with gravity off and the motors free, from home, 1 mm
  hold_creep     foot displacement between 2 s and 10 s holding the home pose under gravity, 1 mm
and the simulator's own whole-robot figures (LoopSim.robot_rows).

The pseudo-open chain's check, also written once (MuJoCo and PyBullet each implement ChainSim), kinematics only:
  foot_vs_closed max |foot - the closed loop's foot| at the check trajectory's motor angles mapped to chain angles
                 through open_chain/mapping.json, 1e-6 m
  dof            the leg's movable joints (3 per leg, 4 with a wheel)
"""

from __future__ import annotations

import time
from typing import Protocol

import numpy as np

from linkforge.check.registry import row
from linkforge.check.trajectory import DURATION, motor_trajectory
from linkforge.kinematics.limb import MIRROR, CoaxialLimb

CLOSURE_BOUND = 1e-4  # m, a simulator that closes its loops exactly (MuJoCo's connects, Drake's ball constraints)
FOOT_BOUND = 1e-3  # m
OPEN_CHAIN_BOUND = 1e-6  # m
DRIFT_BOUND = 1e-3  # m
PASSIVE_TIME = 10.0  # s
SETTLE = 2.0  # s, hold_creep measures from here


class LoopSim(Protocol):
    """One simulator holding one robot, base fixed. A step is named by the time it starts at (count_from 0: the
    motors' targets are that time's) or by the time it ends at (count_from 1)."""

    name: str  # the simulator, as the rows name it
    dt: float  # s, one step
    count_from: int
    legs: dict[str, tuple[np.ndarray, bool]]  # leg -> (hip point in the base, mirrored)
    closure_bound: float  # m
    drive_note: str  # how the trajectory is driven (closure_error's note)
    dof_note: str  # dof's note, formatted with joints= (the leg's joint dofs)
    passive_note: str  # passive_drift's note after "10 s, "
    sag_from_start: bool  # the sag is measured from the foot at the hold's start, not from the analytic home foot
    sag_digits: int  # decimals of the sag in mm

    def reset(self, passive: bool = False) -> None:
        """Home, at rest; passive: gravity off and the motors free, else gravity on and the motors holding home."""

    def limits(self, joint: str) -> tuple[float, float]: ...

    def motors(self, leg: str) -> tuple[str, str, str]:
        """The leg's hip, motor A and motor B joints."""

    def input_limits(self, leg: str) -> tuple[float, float]:
        """The range of the loop's input joint (j2)."""

    def drive(self, targets: dict[str, np.ndarray]) -> None:
        """Each leg's (hip, A, B) motor targets, rad."""

    def step(self) -> None: ...

    def motor_angles(self, leg: str) -> np.ndarray: ...

    def foot_in_base(self, leg: str) -> np.ndarray: ...

    def closure_error(self, leg: str) -> float: ...

    def state_finite(self) -> bool:
        """Whether the whole state is finite (a simulator that reads only the legs' figures: True)."""

    def leg_dof(self, leg: str) -> tuple[int, int]:
        """(the leg's joint dofs, those less the rank of its closure constraints), at the current state."""

    def robot_rows(self, model: str, wall: float) -> list:
        """The simulator's own whole-robot figures; wall: the seconds the trajectory took."""


class ChainSim(Protocol):
    """One simulator holding the pseudo-open chain's robot, base fixed, posed joint by joint (no dynamics)."""

    name: str
    legs: dict[str, tuple[np.ndarray, bool]]  # leg -> (hip point in the base, mirrored)

    def chain_joints(self, leg: str) -> tuple[str, str, str]:
        """The leg's hip, thigh and knee joints."""

    def limits(self, joint: str) -> tuple[float, float]: ...

    def set_chain(self, leg: str, q: np.ndarray) -> None:
        """The leg's (hip, thigh, knee) angles, rad."""

    def kinematics(self) -> None:
        """Frames brought up to the angles set."""

    def foot_in_base(self, leg: str) -> np.ndarray: ...

    def leg_dof(self, leg: str) -> tuple[int, int]: ...


def chain_from_mapping(doc: dict, q: np.ndarray) -> np.ndarray:
    """Chain angles from motor angles with the formulas and constants of mapping.json."""
    lp = doc["loop"]
    K, t1h, t2h = lp["K"], lp["theta1_home"], lp["theta2_home"]
    th1 = t1h + q[..., 2] - q[..., 1]
    th2 = 2.0 * np.arctan2(K * np.cos(th1 / 2.0), np.sin(th1 / 2.0))
    knee = np.angle(np.exp(1j * (th2 - t2h)))
    return np.stack([q[..., 0], q[..., 2], knee], axis=-1)


def open_chain_rows(sim: ChainSim, limb: CoaxialLimb, doc: dict, per_leg: int) -> list:
    """foot_vs_closed and dof per leg: the check trajectory's motor angles (every 10 ms, over the chain's hip and
    thigh ranges and the knee's range as a motor difference), each leg posed at their chain angles."""
    t = np.arange(0.0, DURATION, 0.01)
    qs, chain = {}, {}
    for leg in sim.legs:
        hip, thigh, knee = (sim.limits(j) for j in sim.chain_joints(leg))
        qs[leg] = leg_trajectory(limb, t, hip, thigh, thigh, knee)  # both motors over the thigh's range
        chain[leg] = chain_from_mapping(doc, qs[leg])
    err = dict.fromkeys(sim.legs, 0.0)
    for k in range(len(t)):
        for leg in sim.legs:
            sim.set_chain(leg, chain[leg][k])
        sim.kinematics()
        for leg, (hip, mirrored) in sim.legs.items():
            e = sim.foot_in_base(leg) - expected_foot(limb, hip, mirrored, qs[leg][k])
            err[leg] = max(err[leg], float(np.linalg.norm(e)))
    rows = []
    for leg in sim.legs:
        rows.append(row(sim.name, "open-chain", leg, "foot_vs_closed", err[leg], OPEN_CHAIN_BOUND, "m",
                        note="motor angles through mapping.json, against the closed loop's foot"))
        rows.append(row(sim.name, "open-chain", leg, "dof", sim.leg_dof(leg)[1], per_leg, "", "=="))
    return rows


def expected_foot(limb: CoaxialLimb, hip_point, mirrored: bool, q) -> np.ndarray:
    """The analytic foot in the base at motor angles q (..., 3)."""
    f = limb.fk(q)
    return np.asarray(hip_point) + (f @ MIRROR if mirrored else f)


def trajectories(sim: LoopSim, limb: CoaxialLimb, t: np.ndarray) -> dict:
    """The check trajectory per leg over the simulator's joint limits: each motor's range, and the loop input's
    range (j2's, in d = qB - qA)."""
    return {leg: leg_trajectory(limb, t, *(sim.limits(j) for j in sim.motors(leg)), sim.input_limits(leg))
            for leg in sim.legs}


def leg_trajectory(limb: CoaxialLimb, t: np.ndarray, hip, a, b, input_range) -> np.ndarray:
    """One leg's check trajectory over its motors' ranges (hip, A, B) and the loop input's range (j2's), the
    latter as the range of d = qB - qA it spans."""
    from linkforge.model.open_chain import chain_to_motor

    lo, hi = input_range
    ends = chain_to_motor(limb, np.array([[0.0, 0.0, lo], [0.0, 0.0, hi]]))
    dd = ends[:, 2] - ends[:, 1]
    return motor_trajectory(t, hip, a, b, (float(dd.min()), float(dd.max())))


def check_loop(sim: LoopSim, limb: CoaxialLimb, per_leg: int, model: str = "closed") -> list:
    """Every figure of the closed-loop check: driven, degrees of freedom at home, the robot's, passive."""
    rows, wall = driven_rows(sim, limb, model)
    sim.reset()
    for leg in sim.legs:
        joints, dof = sim.leg_dof(leg)
        rows.append(row(sim.name, model, leg, "dof", dof, per_leg, "", "==", note=sim.dof_note.format(joints=joints)))
    rows += sim.robot_rows(model, wall)
    return rows + passive_rows(sim, limb, model)


def driven_rows(sim: LoopSim, limb: CoaxialLimb, model: str) -> tuple[list, float]:
    """closure_error and foot_error per leg along the check trajectory, and the seconds it took."""
    sim.reset()
    n = int(round(DURATION / sim.dt))
    t = (np.arange(n) + sim.count_from) * sim.dt
    traj = trajectories(sim, limb, t)
    closure = dict.fromkeys(sim.legs, 0.0)
    qlog = {leg: np.zeros((n, 3)) for leg in sim.legs}
    flog = {leg: np.zeros((n, 3)) for leg in sim.legs}
    t0 = time.perf_counter()
    for k in range(n):
        sim.drive({leg: traj[leg][k] for leg in sim.legs})
        sim.step()
        for leg in sim.legs:
            closure[leg] = max(closure[leg], sim.closure_error(leg))
            qlog[leg][k] = sim.motor_angles(leg)
            flog[leg][k] = sim.foot_in_base(leg)
    wall = time.perf_counter() - t0
    finite = sim.state_finite()
    rows = []
    for leg, (hip, mirrored) in sim.legs.items():
        ok = finite and bool(np.all(np.isfinite(flog[leg])) and np.all(np.isfinite(qlog[leg])))
        exp = expected_foot(limb, hip, mirrored, qlog[leg])
        foot = float(np.max(np.linalg.norm(flog[leg] - exp, axis=-1))) if ok else float("nan")
        span = np.ptp(qlog[leg], axis=0)
        rows.append(row(sim.name, model, leg, "closure_error", closure[leg] if ok else float("nan"),
                        sim.closure_bound, "m", note=sim.drive_note))
        rows.append(row(sim.name, model, leg, "foot_error", foot, FOOT_BOUND, "m",
                        note="swept (hip, A, B) = (" + ", ".join(f"{np.degrees(v):.0f}" for v in span) + ") deg"))
    return rows, wall


def passive_rows(sim: LoopSim, limb: CoaxialLimb, model: str) -> list:
    """passive_drift (gravity off, motors free) and hold_creep (gravity on, motors holding home) per leg."""
    n = int(round(PASSIVE_TIME / sim.dt))
    sim.reset(passive=True)  # the mechanism must stay where it is
    f0 = {leg: sim.foot_in_base(leg) for leg in sim.legs}
    drift = dict.fromkeys(sim.legs, 0.0)
    for _ in range(n):
        sim.step()
        for leg in sim.legs:
            drift[leg] = max(drift[leg], float(np.linalg.norm(sim.foot_in_base(leg) - f0[leg])))
    sim.reset()  # after settling the foot must not creep
    start = {leg: sim.foot_in_base(leg) for leg in sim.legs}
    settle = int(round(SETTLE / sim.dt))
    f2 = {}
    for k in range(n):
        sim.step()
        if k + sim.count_from == settle:
            f2 = {leg: sim.foot_in_base(leg) for leg in sim.legs}
    rows = []
    for leg, (hip, mirrored) in sim.legs.items():
        f = sim.foot_in_base(leg)
        creep = float(np.linalg.norm(f - f2[leg])) if np.all(np.isfinite(f)) else float("nan")
        home = start[leg] if sim.sag_from_start else expected_foot(limb, hip, mirrored, np.zeros(3))
        sag = float(np.linalg.norm(f - home))
        rows.append(row(sim.name, model, leg, "passive_drift", drift[leg], DRIFT_BOUND, "m",
                        note=f"{PASSIVE_TIME:g} s, {sim.passive_note}"))
        rows.append(row(sim.name, model, leg, "hold_creep", creep, DRIFT_BOUND, "m",
                        note=f"{SETTLE:g}-{PASSIVE_TIME:g} s holding home under gravity; sag from home "
                             f"{sag * 1e3:.{sim.sag_digits}f} mm"))
    return rows
