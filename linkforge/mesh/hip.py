"""The printed hip bracket: the snap-clutch disc on the hip motor's axis (x) and the arm to the
ring that holds the co-axial motor module around loop joint 1. Hip frame: origin on the hip axis,
x forward, y outboard, z up."""

from __future__ import annotations

import math

import numpy as np

from linkforge.design.params import RobotDesign
from linkforge.mesh import solids as S
from linkforge.mesh.settings import PartSettings

CLUTCH_HALF_THICKNESS = 0.004  # m
RING_WIDTH = 0.005  # m, axial width of the module ring
RING_RADII = (0.0075, 0.018)  # m, bore and outer radius of the module ring
ARM_Z = (0.010, 0.017)  # m, arm's vertical extent (clear of the co-axial shaft)


def ring_outer_y(inner_stack_y: float) -> float:
    """Outboard face of the module ring: 2 mm inboard of the innermost part at loop joint 1."""
    return inner_stack_y - 0.002


def build_hip(design: RobotDesign, st: PartSettings, inner_stack_y: float):
    """The bracket solid and the co-axial module's box (centre, half-extents) in the hip frame."""
    rc = st.clutch_radius
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([0.0, 1.0, 0.0])
    o = np.zeros(3)
    yr = ring_outer_y(inner_stack_y)
    solids = [S.cylinder(o, x, rc, -CLUTCH_HALF_THICKNESS, CLUTCH_HALF_THICKNESS, st.segments)]
    # three snap lugs (bayonet) around the rim, symmetric in x so front and rear limbs share the part
    for k in range(3):
        ang = 2 * math.pi * k / 3 + math.pi / 2
        T = S.pose(o + (rc + 0.0015) * np.array([0.0, math.cos(ang), math.sin(ang)]),
                   x, np.array([0.0, math.cos(ang), math.sin(ang)]))
        solids.append(S.box((CLUTCH_HALF_THICKNESS, 0.004, 0.0025), T))
    if yr > RING_WIDTH + 0.002:
        solids.append(S.box((0.007, yr / 2, (ARM_Z[1] - ARM_Z[0]) / 2),
                            _translation((0.0, yr / 2, sum(ARM_Z) / 2))))
        centre = np.array([0.0, 0.0, 0.0])
        solids.append(S.cylinder(centre, y, RING_RADII[1], yr - RING_WIDTH, yr, st.segments))
        cuts = [S.cylinder(centre, y, RING_RADII[0], yr - RING_WIDTH - 0.001, yr + 0.001, st.segments)]
    else:
        cuts = []
    cuts.append(S.cylinder(o, x, 0.0055, -0.01, 0.01, st.segments))  # motor horn boss
    for k in range(4):  # horn screws on a 16 mm circle
        ang = 2 * math.pi * k / 4 + math.pi / 4
        cuts.append(S.cylinder(o + 0.008 * np.array([0.0, math.cos(ang), math.sin(ang)]), x, 0.0013, -0.01, 0.01, 12))
    solid = S.difference(S.union(solids), cuts)
    # the co-axial pair (two servos side by side along x), inboard of the ring
    half = np.array([0.0285, 0.017, 0.02325])
    centre = np.array([0.0, yr - RING_WIDTH - half[1], 0.0])
    return solid, (centre, half)


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T
