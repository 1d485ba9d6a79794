"""The body frame the four limbs snap onto, printed as two trays (front and rear) bolted at x = 0.
Base frame: x forward, y left, z up; hips at (+-length/2, +-width/2, 0)."""

from __future__ import annotations

import numpy as np

from linkforge.design.params import RobotDesign
from linkforge.mesh import solids as S
from linkforge.mesh.settings import PartSettings

WALL = 0.003  # m
HIP_CLEARANCE = 0.021  # m, from the hip point back to the front (rear) wall: clears the module ring (r 18 mm) when the hip link is turned at home
HIP_MODULE_HALF = np.array([0.02325, 0.01425, 0.017])  # m, XM430 (46.5 x 28.5 x 34 mm) lying along x


def hip_points(design: RobotDesign) -> dict[str, np.ndarray]:
    L, W = design.body.length, design.body.width
    return {"FL": np.array([L / 2, W / 2, 0.0]), "FR": np.array([L / 2, -W / 2, 0.0]),
            "RL": np.array([-L / 2, W / 2, 0.0]), "RR": np.array([-L / 2, -W / 2, 0.0])}


def hip_module_centres(design: RobotDesign) -> dict[str, np.ndarray]:
    """Where each hip servo sits inside the frame: centred on the hip axis, its horn at the front
    (rear) wall."""
    out = {}
    for k, p in hip_points(design).items():
        sx = np.sign(p[0])
        out[k] = p - np.array([sx * (HIP_CLEARANCE + HIP_MODULE_HALF[0]), 0.0, 0.0])
    return out


def half_width(design: RobotDesign) -> float:
    """Half the frame's outer width: the hip servos are centred on the hip axes, inside the walls."""
    return design.body.width / 2 + HIP_MODULE_HALF[1] + WALL


def build_body(design: RobotDesign, st: PartSettings):
    """(front tray, rear tray) solids in the base frame."""
    L, W, H = design.body.length, design.body.width, design.body.height
    hw = half_width(design)
    xe = L / 2 - HIP_CLEARANCE
    out = []
    for sx in (1.0, -1.0):
        x0, x1 = (0.0005, xe) if sx > 0 else (-xe, -0.0005)
        outer = S.box(((x1 - x0) / 2, hw, H / 2), _t(((x0 + x1) / 2, 0.0, 0.0)))
        # open-topped tray: hollow out everything but the floor and the walls
        inner = S.box(((x1 - x0) / 2 - WALL, hw - WALL, H / 2), _t(((x0 + x1) / 2, 0.0, WALL)))
        cuts = [inner]
        xw = x1 if sx > 0 else x0  # the outer end wall, where the hip horns come through
        for sy in (1.0, -1.0):
            p = np.array([xw, sy * W / 2, 0.0])
            cuts.append(S.cylinder(p, np.array([1.0, 0.0, 0.0]), 0.0075, -WALL - 0.001, WALL + 0.001, st.segments))
            for z in (-H / 4, H / 4):  # bolts joining the two trays through the split walls
                cuts.append(S.cylinder(np.array([0.0, sy * (hw - 0.012), z]), np.array([1.0, 0.0, 0.0]),
                                       0.0017, -0.01, 0.01, 16))
        out.append(S.difference(outer, cuts))
    return tuple(out)


def _t(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def tray_boxes(design: RobotDesign) -> list[tuple[np.ndarray, np.ndarray]]:
    """Exact convex decomposition of the two trays (ignoring bolt holes): (centre, half-extents)
    of each floor and wall, base frame."""
    L, H = design.body.length, design.body.height
    hw = half_width(design)
    xe = L / 2 - HIP_CLEARANCE
    out = []
    for x0, x1 in ((0.0005, xe), (-xe, -0.0005)):
        cx, hx = (x0 + x1) / 2, (x1 - x0) / 2
        out.append((np.array([cx, 0.0, -H / 2 + WALL / 2]), np.array([hx, hw, WALL / 2])))  # floor
        zc, hz = WALL / 2, H / 2 - WALL / 2
        for sy in (1.0, -1.0):  # side walls
            out.append((np.array([cx, sy * (hw - WALL / 2), zc]), np.array([hx, WALL / 2, hz])))
        for xw in (x0 + WALL / 2, x1 - WALL / 2):  # end walls
            out.append((np.array([xw, 0.0, zc]), np.array([WALL / 2, hw - WALL, hz])))
    return out
