"""Reference figures of the paper's robot, derived from its public repository's URDF files and meshes.

The paper's repository (ancorasir/BennettWheelLegRL, branch dev_0) describes the robot its RL ran on in
`resources/robots/*/*.urdf`. This script reads the joint lines of the front-left leg at the files' zero pose
and the standing pose of the legged_gym configs, and writes the figures linkforge's conformance test
compares against (tests/data/paper_robot_cad.json). It reads a fetched copy of the repository; none of the
repository's files are committed here.

    python experiments/paper_robot_cad/derive.py REPO [--out tests/data/paper_robot_cad.json]

REPO is a git directory or a checkout; the files are read from branch dev_0 with `git show`.
"""

from __future__ import annotations

import argparse
import io
import json
import re
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

BRANCH = "dev_0"
ROBOTS = "resources/robots"
CONFIGS = "legged_gym/envs/bennett"


def read(repo: Path, path: str) -> bytes:
    return subprocess.run(["git", f"--git-dir={_git_dir(repo)}", "show", f"{BRANCH}:{path}"],
                          check=True, capture_output=True).stdout


def _git_dir(repo: Path) -> Path:
    return repo / ".git" if (repo / ".git").exists() else repo


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _floats(s: str | None, default: str = "0 0 0") -> np.ndarray:
    return np.array([float(v) for v in (s or default).split()])


def joints_of(urdf: str, uncomment: bool = False) -> list[dict]:
    """Every joint of a URDF text: parent, child, its pose in the parent (4x4) and its axis.

    uncomment: also the joints inside XML comments (bennett_parallel.urdf keeps links 3 and 4 commented out)."""
    if uncomment:
        urdf = re.sub(r"<!--(.*?)-->", lambda m: m.group(1) if "<joint" in m.group(1) else "", urdf, flags=re.S)
    out = []
    for j in ET.fromstring(urdf).iter("joint"):
        o = j.find("origin")
        T = np.eye(4)
        if o is not None:
            T[:3, :3], T[:3, 3] = _rpy(*_floats(o.get("rpy"))), _floats(o.get("xyz"))
        ax = j.find("axis")
        out.append({"name": j.get("name"), "parent": j.find("parent").get("link"),
                    "child": j.find("child").get("link"), "T": T,
                    "axis": None if ax is None else _floats(ax.get("xyz"))})
    return out


def zero_pose(joints: list[dict]) -> tuple[dict, dict]:
    """World poses of links at all joint angles 0 (the first path to a link wins), and every joint's line
    (point, unit direction) in the world frame."""
    children = {j["child"] for j in joints}
    base = next(j["parent"] for j in joints if j["parent"] not in children)
    W, lines = {base: np.eye(4)}, {}
    pending = list(joints)
    while pending:
        j = next((j for j in pending if j["parent"] in W), None)
        if j is None:
            break
        pending.remove(j)
        Tj = W[j["parent"]] @ j["T"]
        d = None if j["axis"] is None else Tj[:3, :3] @ j["axis"] / np.linalg.norm(j["axis"])
        lines[j["name"]] = (Tj[:3, 3], d)
        W.setdefault(j["child"], Tj)
    return W, lines


def common_normal(p1, d1, p2, d2) -> tuple[np.ndarray, np.ndarray]:
    """The feet of the common normal of two lines (on line 1, on line 2)."""
    n = np.cross(d1, d2)
    if np.linalg.norm(n) < 1e-9:  # parallel: the foot on line 2 of p1
        return p1, p2 + np.dot(p1 - p2, d2) * d2
    A = np.array([d1, -d2, n]).T
    s, t, _ = np.linalg.solve(A, p2 - p1)
    return p1 + s * d1, p2 + t * d2


def line_angle(d1, d2) -> float:
    """Angle between two joint lines in [0, 90] deg (an axis's sign is a file convention)."""
    return float(np.degrees(np.arccos(min(1.0, abs(float(np.dot(d1, d2)))))))


def rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def leg_figures(lines: dict, names: dict, toe: np.ndarray, stance_hip: float) -> dict:
    """The limb figures linkforge's design states, from the loop's joint lines and the toe point.

    names: hip, j1 (the co-axial axis), j2, j3, j4 -> joint names. The leg is a left leg when the
    co-axial axis points to -y... any side: 'outboard' is the direction from the hip axis to the joint-1 point."""
    hp, hd = lines[names["hip"]]
    ax = {k: lines[names[k]] for k in ("j1", "j2", "j3", "j4")}
    order = ("j1", "j2", "j3", "j4", "j1")
    lengths, twists, feet = [], [], {}
    for a, b in zip(order[:-1], order[1:], strict=True):
        fa, fb = common_normal(*ax[a], *ax[b])
        lengths.append(float(np.linalg.norm(fb - fa)))
        twists.append(line_angle(ax[a][1], ax[b][1]))
        feet[(a, b)] = (fa, fb)
    P1 = feet[("j1", "j2")][0]
    P2, P3 = feet[("j2", "j3")]
    # the co-axial axis and the hip axis: do they cross, and where along the co-axial axis is joint 1?
    c_on_hip, c_on_j1 = common_normal(hp, hd, *ax["j1"])
    out_dir = ax["j1"][1] * np.sign(np.dot(P1 - c_on_j1, ax["j1"][1]))
    lateral = np.array([0.0, out_dir[1], out_dir[2]])
    lateral /= np.linalg.norm(lateral)  # outboard, perpendicular to the hip axis
    up = np.array([0.0, 0.0, 1.0])

    def below_out(p):
        r = p - hp
        return float(-np.dot(r, up)), float(np.dot(r, np.array([0.0, np.sign(lateral[1]), 0.0])))

    u2 = (P3 - P2) / np.linalg.norm(P3 - P2)
    along = float(np.dot(toe - P2, u2))
    r1 = toe - P1
    toe_axial = float(np.dot(r1, out_dir))
    side = 1.0 if lateral[1] > 0 else -1.0  # a left leg's hip turns +x to move the toe outboard
    toe_stance = hp + rot_x(side * stance_hip) @ (toe - hp)
    # link directions from joint 1 about the co-axial axis (outboard), measured from straight down in the
    # plane perpendicular to the hip axis; the robot faces -x in these files (its left legs sit at -y)
    down = np.cross(out_dir, np.cross(-up, out_dir))
    down /= np.linalg.norm(down)
    P4 = feet[("j4", "j1")][0]

    def angle_about_axis(v):
        v = v - np.dot(v, out_dir) * out_dir
        return float(np.degrees(np.arctan2(np.dot(np.cross(down, v), out_dir), np.dot(down, v))))

    b0, o0 = below_out(toe)
    b1, o1 = below_out(toe_stance)
    return {
        "link_lengths_m": lengths,  # link1 (j1-j2), link2 (j2-j3), link3 (j3-j4), link4 (j4-j1)
        "twists_deg": twists,
        "coaxial_crosses_hip_axis_m": float(np.linalg.norm(c_on_hip - c_on_j1)),
        "coaxial_tilt_deg": float(np.degrees(np.arcsin(np.dot(out_dir, up)))),
        "hip_offset_m": float(np.linalg.norm(P1 - c_on_j1)),
        "toe_from_j2_m": float(np.linalg.norm(toe - P2)),
        "toe_from_j3_m": float(np.linalg.norm(toe - P3)),
        "toe_along_link2_m": along,
        "toe_off_link2_line_m": float(np.linalg.norm(toe - P2 - along * u2)),
        "toe_radial_from_coaxial_m": float(np.linalg.norm(r1 - toe_axial * out_dir)),
        "toe_axial_from_j1_point_m": toe_axial,  # along the co-axial axis, outboard positive
        "zero_pose_toe_below_hip_m": b0, "zero_pose_toe_outboard_m": o0,
        "stance_hip_rad": stance_hip,
        "stance_toe_below_hip_m": b1, "stance_toe_outboard_m": o1,
        "link1_angle_deg": angle_about_axis(P2 - P1),  # link 1, joint 1 -> joint 2
        "link4_angle_deg": angle_about_axis(P4 - P1),  # link 4, joint 1 -> joint 4
        "toe_angle_deg": angle_about_axis(toe - P1),
        "j3_below_j1_at_hip0_m": float(np.dot(P1 - P3, up)),
        "j3_fore_of_j1_at_hip0_m": float(P3[0] - P1[0]),
    }


def stance_hip(config: str, joint: str) -> float:
    m = re.search(rf"'{re.escape(joint)}'\s*:\s*(-?[0-9.]+)", config)
    if m is None:
        raise SystemExit(f"derive: {joint} not in the config's default_joint_angles")
    return abs(float(m.group(1)))


def mesh_tip(repo: Path, path: str, pose: np.ndarray, origin: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """The mesh vertex farthest along direction from origin, world frame."""
    import trimesh

    m = trimesh.load(io.BytesIO(read(repo, path)), file_type="stl")
    v = m.vertices @ pose[:3, :3].T + pose[:3, 3]
    return v[int(np.argmax((v - origin) @ direction))]


def derive(repo: Path) -> dict:
    real = joints_of(read(repo, f"{ROBOTS}/bennett_real/bennett_real.urdf").decode())
    foot = joints_of(read(repo, f"{ROBOTS}/bennett_foot/bennett_foot.urdf").decode())
    par = joints_of(read(repo, f"{ROBOTS}/bennett_parallel/bennett_parallel.urdf").decode(), uncomment=True)
    cfg_b = read(repo, f"{CONFIGS}/bennett_foot_config.py").decode()
    cfg_p = read(repo, f"{CONFIGS}/bennett_parallel_config.py").decode()
    names_b = {"hip": "FL-Single-Motor1_FL-Single-Double_Motor", "j1": "FL-Double-Motor1_FL-Double_Motor-Link1",
               "j2": "FL-leg-link11_FL-Link1-Link2", "j3": "FL-leg-link21_FL-Link2-Link3",
               "j4": "FL-leg-link41_FL-Link4-Link3"}
    _, lf = zero_pose(foot)
    toe_b = lf["FL-leg-link21_FL-Link2-Fingertip"][0]
    bennett = leg_figures(lf, names_b, toe_b, stance_hip(cfg_b, names_b["hip"]))
    # bennett_real.urdf (the robot with the real masses) has the same loop: its lengths and twists
    names_r = {"hip": "FL-Single-Motor1_FL-Revolute", "j1": "FL-Double-Motor1_FL-Motor-Link1",
               "j2": "FL-leg-link11_FL-Link1-Link2", "j3": "FL-leg-link21_FL-Link2-Link3",
               "j4": "FL-leg-link41_FL-Link4-Link3"}
    _, lr = zero_pose(real)
    real_fig = leg_figures(lr, names_r, toe_b, 0.0)
    bennett["real_urdf_link_lengths_m"] = real_fig["link_lengths_m"]
    bennett["real_urdf_twists_deg"] = real_fig["twists_deg"]
    bennett["real_urdf_mass_kg"] = float(sum(float(m.get("value")) for m in ET.fromstring(
        read(repo, f"{ROBOTS}/bennett_real/bennett_real.urdf").decode()).iter("mass")))
    names_p = {"hip": "FL_SingleMotor_doubleMotor_joint", "j1": "FL_DoubleMotor_link12_joint",
               "j2": "FL_Leg_link12_link23_joint", "j3": "FL_Leg_link23_link34_joint",
               "j4": "FL_Leg_link41_link34_joint"}
    W, lp = zero_pose(par)
    P2, P3 = common_normal(*lp[names_p["j2"]], *lp[names_p["j3"]])
    link23 = next(j for j in par if j["child"] == "FL_Leg_link23")
    vis = ET.fromstring(read(repo, f"{ROBOTS}/bennett_parallel/bennett_parallel.urdf").decode()).find(
        "link[@name='FL_Leg_link23']/visual/origin")
    V = np.eye(4)
    V[:3, :3], V[:3, 3] = _rpy(*_floats(vis.get("rpy"))), _floats(vis.get("xyz"))
    toe_p = mesh_tip(repo, f"{ROBOTS}/bennett_parallel/meshes/FL_Leg_link231.stl", W[link23["child"]] @ V,
                     P2, (P3 - P2) / np.linalg.norm(P3 - P2))
    planar = leg_figures(lp, names_p, toe_p, stance_hip(cfg_p, names_p["hip"]))
    planar["toe_source"] = "the link-2 mesh's farthest point along the link"
    bennett["toe_source"] = "bennett_foot.urdf's fingertip frame"
    link21 = next(j for j in foot if j["child"] == "FL-leg-link21")
    Wf, _ = zero_pose(foot)
    vis = ET.fromstring(read(repo, f"{ROBOTS}/bennett_foot/bennett_foot.urdf").decode()).find(
        "link[@name='FL-leg-link21']/visual/origin")
    V[:3, :3], V[:3, 3] = _rpy(*_floats(vis.get("rpy"))), _floats(vis.get("xyz"))
    P2b, P3b = common_normal(*lf[names_b["j2"]], *lf[names_b["j3"]])
    tip = mesh_tip(repo, f"{ROBOTS}/bennett_foot/meshes/FL-leg-link21.stl", Wf[link21["child"]] @ V,
                   P2b, (P3b - P2b) / np.linalg.norm(P3b - P2b))
    bennett["link2_mesh_end_from_j2_m"] = float(np.dot(tip - P2b, (P3b - P2b) / np.linalg.norm(P3b - P2b)))
    return {"source": f"ancorasir/BennettWheelLegRL, branch {BRANCH}: bennett_foot.urdf, bennett_real.urdf, "
                      "bennett_parallel.urdf (links 3 and 4 uncommented), bennett_foot_config.py and "
                      "bennett_parallel_config.py; front-left leg at the files' zero pose",
            "bennett": bennett, "planar": planar}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repo", type=Path)
    ap.add_argument("--out", type=Path, default=Path("tests/data/paper_robot_cad.json"))
    args = ap.parse_args()
    fig = derive(args.repo)
    rounded = json.loads(json.dumps(fig), parse_float=lambda s: round(float(s), 6))
    args.out.write_text(json.dumps(rounded, indent=1) + "\n")
    print(json.dumps(rounded, indent=1))


if __name__ == "__main__":
    main()
