"""PyBullet: load the URDF tree and close every loop from the closure sidecar.

    body = linkforge.export.pybullet.load("build/urdf", client)

loads `<robot>.urdf` (inertia from the file, no self-collision), resets every joint to the home
pose (where the loops are closed), turns off PyBullet's default joint velocity motors (so the loop
joints are passive), and closes each revolute closure with two JOINT_POINT2POINT constraints on the
cut joint's axis, CLOSURE_SPAN apart: two coincident points on a common axis leave exactly the
rotation about it. The "pybullet" exporter writes `pybullet/load.py`, a standalone script that
does the same without linkforge installed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from linkforge.errors import LinkforgeError, require
from linkforge.export.registry import register
from linkforge.export.urdf import find_urdf, rpy_matrix

CLOSURE_SPAN = 0.03  # m, distance between the two point constraints along the closure axis
CLOSURE_FORCE = 1e4  # N, the constraint solver's force limit per point constraint
CLOSURE_ERP = 0.2  # error reduction per step of the closure constraints
INSTALL = "pip install pybullet"


class PyBulletLoadError(LinkforgeError):
    """The URDF or its sidecar does not match what PyBullet loaded."""


@dataclass
class Loaded:
    """What load_robot returns: the body and the name -> index look-ups."""

    body: int
    client: int
    links: dict  # link name -> link index (-1 = base)
    joints: dict  # joint name -> joint index
    constraints: list = field(default_factory=list)  # (closure name, constraint id)
    sidecar: dict = field(default_factory=dict)
    urdf: Path | None = None
    com_inv: dict = field(default_factory=dict)  # link index -> inverse of its COM frame in the link frame


def _com_frame(p, body: int, link: int, client: int):
    """A link's inertial (COM) frame in its URDF link frame: PyBullet's constraint frames live there."""
    info = p.getDynamicsInfo(body, link, physicsClientId=client)
    return np.asarray(info[3]), np.asarray(p.getMatrixFromQuaternion(info[4])).reshape(3, 3)


def _in_com(p, body: int, link: int, client: int, point: np.ndarray) -> list[float]:
    c, R = _com_frame(p, body, link, client)
    return list(R.T @ (np.asarray(point) - c))


def load_robot(directory, client: int, base_position=None, fixed_base: bool = False) -> Loaded:
    """Load the URDF in `directory` (or directory/urdf) into `client` with its loops closed."""
    p = require("pybullet", INSTALL)
    urdf, side = find_urdf(directory)
    if base_position is None:
        base_position = [0.0, 0.0, float(side.get("base_height", 0.0)) if side.get("floating", True) else 0.0]
    flags = p.URDF_USE_INERTIA_FROM_FILE
    body = p.loadURDF(str(urdf), basePosition=base_position, useFixedBase=fixed_base or not side.get("floating", True),
                      flags=flags, physicsClientId=client)
    if body < 0:  # pragma: no cover - loadURDF raises on failure in current releases
        raise PyBulletLoadError(f"urdf = {str(urdf)!r} did not load in PyBullet")
    links = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
    joints, movable = {}, []
    for i in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, i, physicsClientId=client)
        joints[info[1].decode()] = i
        links[info[12].decode()] = i
        if info[2] != p.JOINT_FIXED:
            movable.append(i)
    home = side.get("home", {})
    for name, i in joints.items():
        p.resetJointState(body, i, float(home.get(name, 0.0)), 0.0, physicsClientId=client)
    # PyBullet drives every joint with a velocity motor by default: zero force frees the joint.
    p.setJointMotorControlArray(body, movable, p.VELOCITY_CONTROL, forces=[0.0] * len(movable),
                                physicsClientId=client)
    out = Loaded(body, client, links, joints, [], side, urdf)
    for c in side.get("closures", []):
        out.constraints += [(c["name"], cid) for cid in _close(p, out, c)]
    return out


def _close(p, lo: Loaded, c: dict) -> list[int]:
    if c.get("type") != "revolute":
        raise PyBulletLoadError(f"closure {c.get('name')!r} type = {c.get('type')!r} is unsupported: "
                                "only revolute closures are written by linkforge")
    (fa, fb) = c["frames"]
    try:
        ia, ib = lo.links[fa["link"]], lo.links[fb["link"]]
    except KeyError as exc:
        raise PyBulletLoadError(f"closure {c['name']!r} names link {exc.args[0]!r}, which the URDF lacks") from exc
    axis = np.asarray(c.get("axis", [0.0, 0.0, 1.0]), dtype=float)
    axis = axis / np.linalg.norm(axis)
    ids = []
    for s in (-0.5, 0.5):
        pts = []
        for f, idx in ((fa, ia), (fb, ib)):
            R = rpy_matrix(np.asarray(f["rpy"], dtype=float))
            pt = np.asarray(f["xyz"], dtype=float) + s * CLOSURE_SPAN * (R @ axis)
            pts.append(_in_com(p, lo.body, idx, lo.client, pt))
        cid = p.createConstraint(lo.body, ia, lo.body, ib, p.JOINT_POINT2POINT, [0, 0, 0], pts[0], pts[1],
                                 physicsClientId=lo.client)
        p.changeConstraint(cid, maxForce=CLOSURE_FORCE, erp=CLOSURE_ERP, physicsClientId=lo.client)
        ids.append(cid)
    return ids


def load(directory, client: int) -> int:
    """Load the robot in `directory` into PyBullet `client` with every loop closed; the body id."""
    return load_robot(directory, client).body


def link_pose(p, lo: Loaded, link: str) -> np.ndarray:
    """World pose (4x4) of a URDF link frame (PyBullet reports the COM frame)."""
    i = lo.links[link]
    if i == -1:
        pos, orn = p.getBasePositionAndOrientation(lo.body, physicsClientId=lo.client)
    else:
        st = p.getLinkState(lo.body, i, computeForwardKinematics=True, physicsClientId=lo.client)
        pos, orn = st[0], st[1]
    T = np.eye(4)
    T[:3, :3] = np.asarray(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
    T[:3, 3] = pos
    if i not in lo.com_inv:
        c, R = _com_frame(p, lo.body, i, lo.client)
        C = np.eye(4)
        C[:3, :3], C[:3, 3] = R, c
        lo.com_inv[i] = np.linalg.inv(C)
    return T @ lo.com_inv[i]


SCRIPT = '''"""Load {robot} in PyBullet with its loops closed (written by linkforge; needs only pybullet, numpy).

    python pybullet/load.py          # GUI when a display is available, else DIRECT
"""
import json, os, sys
from pathlib import Path

import numpy as np
import pybullet as p

HERE = Path(__file__).resolve().parent
SIDE = json.loads((HERE.parent / "urdf" / "{sidecar}").read_text())
SPAN = {span!r}


def rpy_matrix(r):
    return np.asarray(p.getMatrixFromQuaternion(p.getQuaternionFromEuler(r))).reshape(3, 3)


def load(client):
    body = p.loadURDF(str(HERE.parent / "urdf" / SIDE["urdf"]), [0, 0, SIDE["base_height"]],
                      useFixedBase=not SIDE["floating"], flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client)
    links = {{p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}}
    movable = []
    for i in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, i, physicsClientId=client)
        links[info[12].decode()] = i
        p.resetJointState(body, i, SIDE["home"].get(info[1].decode(), 0.0), physicsClientId=client)
        if info[2] != p.JOINT_FIXED:
            movable.append(i)
    p.setJointMotorControlArray(body, movable, p.VELOCITY_CONTROL, forces=[0.0] * len(movable),
                                physicsClientId=client)
    for c in SIDE["closures"]:
        fa, fb = c["frames"]
        for s in (-0.5, 0.5):
            pts = []
            for f in (fa, fb):
                i = links[f["link"]]
                info = p.getDynamicsInfo(body, i, physicsClientId=client)
                Rc = np.asarray(p.getMatrixFromQuaternion(info[4])).reshape(3, 3)
                pt = np.asarray(f["xyz"]) + s * SPAN * (rpy_matrix(f["rpy"]) @ np.asarray(c["axis"]))
                pts.append(list(Rc.T @ (pt - np.asarray(info[3]))))
            cid = p.createConstraint(body, links[fa["link"]], body, links[fb["link"]], p.JOINT_POINT2POINT,
                                     [0, 0, 0], pts[0], pts[1], physicsClientId=client)
            p.changeConstraint(cid, maxForce={force!r}, physicsClientId=client)
    return body


if __name__ == "__main__":
    gui = bool(os.environ.get("DISPLAY")) and "--direct" not in sys.argv
    client = p.connect(p.GUI if gui else p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    body = load(client)
    print(f"loaded {{SIDE['robot']}} as body {{body}} with {{len(SIDE['closures'])}} closed loop(s)")
    if gui:
        import time
        while p.isConnected(client):
            p.stepSimulation(physicsClientId=client)
            time.sleep(1.0 / 240.0)
'''


def load_script(robot: str, sidecar: str) -> str:
    return SCRIPT.format(robot=robot, sidecar=sidecar, span=CLOSURE_SPAN, force=CLOSURE_FORCE)


@register("pybullet", "PyBullet load script (the URDF with point constraints closing each loop)")
def export_pybullet(ctx, out: Path) -> list[Path]:
    """pybullet/load.py, reading ../urdf/ (written by the urdf exporter, which it writes if absent)."""
    out = Path(out)
    model = ctx.model
    side = out / "urdf" / f"{model.name}.closures.json"
    written = []
    if not side.exists():
        from linkforge.export.urdf import write_urdf

        written += write_urdf(model, out / "urdf")
    script = out / "pybullet" / "load.py"
    script.parent.mkdir(parents=True, exist_ok=True)
    script.write_text(load_script(model.name, side.name))
    json.loads(side.read_text())  # fail here, not in the user's hands, if the sidecar is unreadable
    return written + [script]
