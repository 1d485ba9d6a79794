"""MuJoCo checks of the closed-loop MJCF (mjcf/robot.xml) and the open chain
(open_chain/mjcf/robot.xml with open_chain/mapping.json).

Closed model, body fixed (the free joint removed), contacts off, at the model's own timestep:
  closure_error  max distance between the two sites of every closure connect while the motors
                 follow the check trajectory (linkforge.check.trajectory), bound 1e-4 m
  foot_error     max |foot site - analytic foot (CoaxialLimb.fk at the simulated motor angles)|, 1 mm
  dof            degrees of freedom MuJoCo sees per leg: the leg's hinge dofs minus the rank of its
                 closure constraint rows at home (3 per leg, 4 with a wheel)
  passive_drift  max foot displacement over 10 s with gravity and actuation off, from home, 1 mm
  hold_creep     foot displacement between t = 2 s and 10 s holding the home pose under gravity, 1 mm
Open chain (kinematics): foot_vs_closed  max |foot site - closed-loop foot| over the trajectory's
motor angles mapped through mapping.json, bound 1e-6 m; dof = 3 per leg (4 with a wheel).
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

from linkforge.check.design_io import load_design
from linkforge.check.procedure import CLOSURE_BOUND, check_loop, open_chain_rows, passive_rows
from linkforge.check.registry import CheckError, register_checker, register_viewer, row
from linkforge.check.trajectory import DURATION
from linkforge.errors import LinkforgeError, require
from linkforge.kinematics.limb import CoaxialLimb
from linkforge.model.robot import LEGS, hip_points


def _mj():
    return require("mujoco", "pip install mujoco")


@lru_cache(maxsize=None)
def _limb(design_json: str):
    from linkforge.check.design_io import design_from_dict

    d = design_from_dict(json.loads(design_json))
    return d, CoaxialLimb(d.limb)


def _design(build_dir: Path):
    d = load_design(build_dir)
    return _limb(json.dumps(d.to_dict(), sort_keys=True))


def load_fixed(path: Path):
    """The MJCF at `path` with its root's free joint removed (the body welded in place)."""
    mujoco = _mj()
    spec = mujoco.MjSpec.from_file(str(path))
    for j in list(spec.joints):
        if j.type == mujoco.mjtJoint.mjJNT_FREE:
            spec.delete(j)
    for k in list(spec.keys):
        spec.delete(k)
    m = spec.compile()
    m.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE  # efc_J dense, for the closure rank
    # The checks measure the mechanism: the sweep drives all four legs over their full ranges at
    # once, where neighbouring legs would hit each other, so contacts are off.
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return m, mujoco.MjData(m)


class _Probe:
    """Name look-ups on a compiled model: legs, motor qpos addresses, foot and closure sites."""

    def __init__(self, m, legs):
        mujoco = _mj()
        self.m = m
        self.legs = legs

        def jid(n):
            i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
            if i < 0:
                raise CheckError(f"joint {n!r} is missing from the MJCF")
            return i

        self.jid = jid
        self.site = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, n)
        self.base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base")
        self.eq = {}
        for i in range(m.neq):
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_EQUALITY, i) or ""
            self.eq.setdefault(name.split("_")[0], []).append(i)

    def qadr(self, names):
        return np.array([self.m.jnt_qposadr[self.jid(n)] for n in names])

    def foot_in_base(self, d, leg):
        R = d.xmat[self.base].reshape(3, 3)
        return R.T @ (d.site_xpos[self.site(f"{leg}_foot")] - d.xpos[self.base])

    def closure_error(self, d, leg):
        e = 0.0
        for i in self.eq.get(leg, []):
            e = max(e, float(np.linalg.norm(d.site_xpos[self.m.eq_obj1id[i]] - d.site_xpos[self.m.eq_obj2id[i]])))
        return e


def _leg_joints(mujoco, m, leg) -> list[int]:
    return [j for j in range(m.njnt) if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or "").startswith(f"{leg}_")]


class MujocoLoop:
    """The MJCF at `path` in MuJoCo, body fixed, as the closed-loop check procedure drives it (a LoopSim), or
    the pseudo-open chain's, as its check poses it (a ChainSim)."""

    name = "mujoco"
    count_from = 0
    closure_bound = CLOSURE_BOUND
    dof_note = "{joints} hinges less the rank of the closure rows"
    passive_note = "body fixed, gravity and actuation off"
    sag_from_start = False
    sag_digits = 2

    def __init__(self, path: Path, design):
        self.mujoco = mujoco = _mj()
        self.m, self.d = load_fixed(path)
        m = self.m
        self.probe = _Probe(m, LEGS)
        self.dt = m.opt.timestep
        self.drive_note = f"{DURATION:g} s driven at dt {self.dt:g} s"
        hips = hip_points(design)
        self.legs = {leg: (hips[leg], leg in ("FR", "RR")) for leg in LEGS}
        self.gravity, self.flags = m.opt.gravity.copy(), m.opt.disableflags
        self._act = {leg: [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in self.motors(leg)]
                     for leg in LEGS}
        self._qadr = {}

    def reset(self, passive: bool = False) -> None:
        mujoco, m = self.mujoco, self.m
        m.opt.gravity[:] = 0.0 if passive else self.gravity
        m.opt.disableflags = (self.flags | mujoco.mjtDisableBit.mjDSBL_ACTUATION) if passive else self.flags
        mujoco.mj_resetData(m, self.d)
        mujoco.mj_forward(m, self.d)

    def limits(self, joint: str) -> tuple[float, float]:
        return tuple(self.m.jnt_range[self.probe.jid(joint)])

    def motors(self, leg: str) -> tuple[str, str, str]:
        return f"{leg}_hip", f"{leg}_motor_a", f"{leg}_motor_b"

    def input_limits(self, leg: str) -> tuple[float, float]:
        return self.limits(f"{leg}_j2")

    def drive(self, targets: dict) -> None:
        for leg, q in targets.items():
            self.d.ctrl[self._act[leg]] = q

    def step(self) -> None:
        self.mujoco.mj_step(self.m, self.d)
        self.mujoco.mj_kinematics(self.m, self.d)  # site positions of the new state (mj_step leaves the old ones)

    def motor_angles(self, leg: str) -> np.ndarray:
        return self.d.qpos[self._adr(self.motors(leg))]

    def _adr(self, joints: tuple[str, ...]) -> np.ndarray:
        if joints not in self._qadr:
            self._qadr[joints] = self.probe.qadr(joints)
        return self._qadr[joints]

    def chain_joints(self, leg: str) -> tuple[str, str, str]:
        return f"{leg}_hip", f"{leg}_thigh", f"{leg}_knee"

    def set_chain(self, leg: str, q: np.ndarray) -> None:
        self.d.qpos[self._adr(self.chain_joints(leg))] = q

    def kinematics(self) -> None:
        self.mujoco.mj_kinematics(self.m, self.d)

    def foot_in_base(self, leg: str) -> np.ndarray:
        return self.probe.foot_in_base(self.d, leg)

    def closure_error(self, leg: str) -> float:
        return self.probe.closure_error(self.d, leg)

    def state_finite(self) -> bool:
        return bool(np.all(np.isfinite(self.d.qpos)))

    def leg_dof(self, leg: str) -> tuple[int, int]:
        """The leg's hinge dofs, and those less the rank of its closure rows at the current state."""
        mujoco, m, d = self.mujoco, self.m, self.d
        dofs = [m.jnt_dofadr[j] for j in _leg_joints(mujoco, m, leg)]
        eq = set(self.probe.eq.get(leg, []))
        rows = [i for i in range(d.nefc) if d.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_EQUALITY and d.efc_id[i] in eq]
        if not rows:
            return len(dofs), len(dofs)
        J = np.asarray(d.efc_J).reshape(d.nefc, m.nv)  # dense: load_fixed sets mjJAC_DENSE
        s = np.linalg.svd(J[np.ix_(rows, dofs)], compute_uv=False)
        return len(dofs), len(dofs) - int(np.sum(s > 1e-6 * max(1.0, s.max())))

    def robot_rows(self, model: str, wall: float) -> list:
        return [row("mujoco", model, "robot", "nv", int(self.m.nv), None, "", note="tree dofs with the body fixed")]


def check_closed(build_dir: Path) -> list:
    _mj()
    path = Path(build_dir) / "mjcf" / "robot.xml"
    if not path.is_file():
        return []
    design, limb = _design(build_dir)
    return check_loop(MujocoLoop(path, design), limb, 4 if design.limb.wheel else 3)


def check_open_chain(build_dir: Path) -> list:
    path = Path(build_dir) / "open_chain" / "mjcf" / "robot.xml"
    if not path.is_file():
        return []
    doc = json.loads((path.parents[1] / "mapping.json").read_text())
    design, limb = _design(build_dir)
    sim = MujocoLoop(path, design)
    rows = open_chain_rows(sim, limb, doc, 4 if design.limb.wheel else 3)
    return rows + sim.robot_rows("open-chain", 0.0) + passive_rows(sim, limb, "open-chain")


@register_checker("mujoco", "MuJoCo: closed-loop MJCF driven along the check trajectory, passive drift")
def mujoco_checker(build_dir: Path) -> list:
    return check_closed(build_dir)


@register_checker("open-chain", "MuJoCo: the pseudo-open chain's foot against the closed loop's")
def open_chain_checker(build_dir: Path) -> list:
    return check_open_chain(build_dir)


@register_viewer("mujoco")
def view(build_dir: Path) -> None:
    """Open mjcf/scene.xml in MuJoCo's interactive viewer at the home keyframe (needs a display)."""
    import os

    path = Path(build_dir) / "mjcf" / "scene.xml"
    if not path.is_file():
        raise CheckError(f"dir = {str(build_dir)!r} holds no mjcf/scene.xml: build with --formats mjcf")
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise LinkforgeError("no display: `linkforge sim mujoco` needs DISPLAY or WAYLAND_DISPLAY set "
                             "(run it on a desktop, or use `linkforge check` headless)")
    mujoco = _mj()
    viewer = require("mujoco.viewer", "pip install mujoco")
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    if m.nkey:
        mujoco.mj_resetDataKeyframe(m, d, 0)
    viewer.launch(m, d)
