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
from linkforge.check.registry import CheckError, register_checker, register_viewer, row
from linkforge.check.trajectory import DURATION, motor_trajectory
from linkforge.errors import LinkforgeError, require
from linkforge.kinematics.limb import MIRROR, CoaxialLimb
from linkforge.model.robot import LEGS, hip_points

CLOSURE_BOUND = 1e-4  # m
FOOT_BOUND = 1e-3  # m
OPEN_CHAIN_BOUND = 1e-6  # m
DRIFT_BOUND = 1e-3  # m
PASSIVE_TIME = 10.0  # s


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


def expected_foot(limb, hip_point, mirrored, q):
    f = limb.fk(q)
    return hip_point + (f @ MIRROR if mirrored else f)


def _ranges(m, probe, limb, leg):
    """Motor ranges from the MJCF and the loop input range from j2's range (in d = qB - qA)."""
    from linkforge.model.open_chain import chain_to_motor

    r = {n: tuple(m.jnt_range[probe.jid(f"{leg}_{n}")]) for n in ("hip", "motor_a", "motor_b", "j2")}
    ends = chain_to_motor(limb, np.array([[0.0, 0.0, r["j2"][0]], [0.0, 0.0, r["j2"][1]]]))
    dd = ends[:, 2] - ends[:, 1]
    return r["hip"], r["motor_a"], r["motor_b"], (float(dd.min()), float(dd.max()))


def _leg_joints(mujoco, m, leg) -> list[int]:
    return [j for j in range(m.njnt) if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or "").startswith(f"{leg}_")]


def _leg_dof(mujoco, m, d, probe, leg) -> int:
    """Hinge dofs of one leg minus the rank of its closure rows at the current state."""
    dofs = [m.jnt_dofadr[j] for j in _leg_joints(mujoco, m, leg)]
    eq = set(probe.eq.get(leg, []))
    rows = [i for i in range(d.nefc) if d.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_EQUALITY and d.efc_id[i] in eq]
    if not rows:
        return len(dofs)
    J = np.asarray(d.efc_J).reshape(d.nefc, m.nv)  # dense: load_fixed sets mjJAC_DENSE
    sub = J[np.ix_(rows, dofs)]
    s = np.linalg.svd(sub, compute_uv=False)
    rank = int(np.sum(s > 1e-6 * max(1.0, s.max())))
    return len(dofs) - rank


def check_closed(build_dir: Path) -> list:
    mujoco = _mj()
    path = Path(build_dir) / "mjcf" / "robot.xml"
    if not path.is_file():
        return []
    design, limb = _design(build_dir)
    hips = hip_points(design)
    m, d = load_fixed(path)
    probe = _Probe(m, LEGS)
    wheel = design.limb.wheel
    rows = []
    # --- driven trajectory --------------------------------------------------------------------
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    n = int(round(DURATION / m.opt.timestep))
    t = np.arange(n) * m.opt.timestep
    trajs, qadr, act = {}, {}, {}
    for leg in LEGS:
        trajs[leg] = motor_trajectory(t, *_ranges(m, probe, limb, leg))
        qadr[leg] = probe.qadr([f"{leg}_hip", f"{leg}_motor_a", f"{leg}_motor_b"])
        act[leg] = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{leg}_{k}") for k in ("hip", "motor_a", "motor_b")]
    closure = dict.fromkeys(LEGS, 0.0)
    foot = dict.fromkeys(LEGS, 0.0)
    qlog = {leg: np.zeros((n, 3)) for leg in LEGS}
    flog = {leg: np.zeros((n, 3)) for leg in LEGS}
    for k in range(n):
        for leg in LEGS:
            d.ctrl[act[leg]] = trajs[leg][k]
        mujoco.mj_step(m, d)
        mujoco.mj_kinematics(m, d)  # site positions of the new state (mj_step leaves the old ones)
        for leg in LEGS:
            closure[leg] = max(closure[leg], probe.closure_error(d, leg))
            qlog[leg][k] = d.qpos[qadr[leg]]
            flog[leg][k] = probe.foot_in_base(d, leg)
    finite = bool(np.all(np.isfinite(d.qpos)))
    for leg in LEGS:
        exp = expected_foot(limb, hips[leg], leg in ("FR", "RR"), qlog[leg])
        foot[leg] = float(np.max(np.linalg.norm(flog[leg] - exp, axis=-1))) if finite else float("nan")
        span = np.ptp(qlog[leg], axis=0)
        rows.append(row("mujoco", "closed", leg, "closure_error", closure[leg] if finite else float("nan"),
                        CLOSURE_BOUND, "m", note=f"{DURATION:g} s driven at dt {m.opt.timestep:g} s"))
        rows.append(row("mujoco", "closed", leg, "foot_error", foot[leg], FOOT_BOUND, "m",
                        note="swept (hip, A, B) = (" + ", ".join(f"{np.degrees(v):.0f}" for v in span) + ") deg"))
    # --- degrees of freedom ----------------------------------------------------------------------
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    per_leg = 4 if wheel else 3
    for leg in LEGS:
        rows.append(row("mujoco", "closed", leg, "dof", _leg_dof(mujoco, m, d, probe, leg), per_leg, "", "==",
                        note=f"{len(_leg_joints(mujoco, m, leg))} hinges less the rank of the closure rows"))
    rows.append(row("mujoco", "closed", "robot", "nv", int(m.nv), None, "", note="tree dofs with the body fixed"))
    rows += _passive("closed", m, d, probe, design, limb)
    return rows


def _passive(variant, m, d, probe, design, limb) -> list:
    mujoco = _mj()
    rows = []
    n = int(round(PASSIVE_TIME / m.opt.timestep))
    # gravity and actuation off: the mechanism must stay where it is
    gravity = m.opt.gravity.copy()
    flags = m.opt.disableflags
    m.opt.gravity[:] = 0.0
    m.opt.disableflags = flags | mujoco.mjtDisableBit.mjDSBL_ACTUATION
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    f0 = {leg: probe.foot_in_base(d, leg) for leg in LEGS}
    drift = dict.fromkeys(LEGS, 0.0)
    for _ in range(n):
        mujoco.mj_step(m, d)
        mujoco.mj_kinematics(m, d)
        for leg in LEGS:
            drift[leg] = max(drift[leg], float(np.linalg.norm(probe.foot_in_base(d, leg) - f0[leg])))
    m.opt.gravity[:] = gravity
    m.opt.disableflags = flags
    # gravity on, motors holding home: after settling the foot must not creep
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    f2, sag = {}, {}
    for k in range(n):
        mujoco.mj_step(m, d)
        mujoco.mj_kinematics(m, d)
        if k == int(round(2.0 / m.opt.timestep)):
            f2 = {leg: probe.foot_in_base(d, leg) for leg in LEGS}
    hips = hip_points(design)
    for leg in LEGS:
        f = probe.foot_in_base(d, leg)
        creep = float(np.linalg.norm(f - f2[leg])) if np.all(np.isfinite(f)) else float("nan")
        sag[leg] = float(np.linalg.norm(f - expected_foot(limb, hips[leg], leg in ("FR", "RR"), np.zeros(3))))
        rows.append(row("mujoco", variant, leg, "passive_drift", drift[leg], DRIFT_BOUND, "m",
                        note=f"{PASSIVE_TIME:g} s, body fixed, gravity and actuation off"))
        rows.append(row("mujoco", variant, leg, "hold_creep", creep, DRIFT_BOUND, "m",
                        note=f"2-{PASSIVE_TIME:g} s holding home under gravity; sag from home {sag[leg] * 1e3:.2f} mm"))
    return rows


def chain_from_mapping(doc: dict, q: np.ndarray) -> np.ndarray:
    """Chain angles from motor angles with the formulas and constants of mapping.json."""
    lp = doc["loop"]
    K, t1h, t2h = lp["K"], lp["theta1_home"], lp["theta2_home"]
    th1 = t1h + q[..., 2] - q[..., 1]
    th2 = 2.0 * np.arctan2(K * np.cos(th1 / 2.0), np.sin(th1 / 2.0))
    knee = np.angle(np.exp(1j * (th2 - t2h)))
    return np.stack([q[..., 0], q[..., 2], knee], axis=-1)


def check_open_chain(build_dir: Path) -> list:
    mujoco = _mj()
    base = Path(build_dir) / "open_chain"
    path = base / "mjcf" / "robot.xml"
    if not path.is_file():
        return []
    doc = json.loads((base / "mapping.json").read_text())
    design, limb = _design(build_dir)
    hips = hip_points(design)
    m, d = load_fixed(path)
    probe = _Probe(m, LEGS)
    rows = []
    # motor angles: the closed-model check trajectory, sampled every 10 ms
    t = np.arange(0.0, DURATION, 0.01)
    err = dict.fromkeys(LEGS, 0.0)
    qs = {}
    from linkforge.model.open_chain import chain_to_motor

    for leg in LEGS:
        r = [tuple(m.jnt_range[probe.jid(f"{leg}_{n}")]) for n in ("hip", "thigh", "knee")]
        ends = chain_to_motor(limb, np.array([[0.0, 0.0, r[2][0]], [0.0, 0.0, r[2][1]]]))
        dd = ends[:, 2] - ends[:, 1]
        qs[leg] = motor_trajectory(t, r[0], r[1], r[1], (float(dd.min()), float(dd.max())))
    adr = {leg: probe.qadr([f"{leg}_hip", f"{leg}_thigh", f"{leg}_knee"]) for leg in LEGS}
    for k in range(len(t)):
        for leg in LEGS:
            d.qpos[adr[leg]] = chain_from_mapping(doc, qs[leg][k])
        mujoco.mj_kinematics(m, d)
        for leg in LEGS:
            e = probe.foot_in_base(d, leg) - expected_foot(limb, hips[leg], leg in ("FR", "RR"), qs[leg][k])
            err[leg] = max(err[leg], float(np.linalg.norm(e)))
    per_leg = 4 if design.limb.wheel else 3
    for leg in LEGS:
        rows.append(row("mujoco", "open-chain", leg, "foot_vs_closed", err[leg], OPEN_CHAIN_BOUND, "m",
                        note="motor angles through mapping.json, against the closed loop's foot"))
        rows.append(row("mujoco", "open-chain", leg, "dof", len(_leg_joints(mujoco, m, leg)), per_leg, "", "=="))
    rows.append(row("mujoco", "open-chain", "robot", "nv", int(m.nv), None, "", note="tree dofs with the body fixed"))
    rows += _passive("open-chain", m, d, probe, design, limb)
    return rows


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
