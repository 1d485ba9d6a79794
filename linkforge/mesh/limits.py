"""Joint limits from contact: the loop's input-angle range where no two links touch, and the hip
motor and motor A swept against the body frame and the hip bracket, within the kinematic defaults."""

from __future__ import annotations

import manifold3d as mf
import numpy as np

from linkforge.design.params import RobotDesign
from linkforge.kinematics.limb import CoaxialLimb
from linkforge.mesh import solids as S
from linkforge.mesh.body import HIP_CLEARANCE, half_width, hip_points
from linkforge.mesh.contact import contact_range, motor_range


def sweep_joint_limits(design: RobotDesign, limb: CoaxialLimb, fine: dict[str, mf.Manifold],
                       coarse: dict[str, mf.Manifold], hip_solid: mf.Manifold, mounts: dict | None = None):
    """(joint_limits, stops): "hip", "motor_a", "motor_b" relative to home and "theta1" absolute,
    radians; stops says what ends each range (a contact pair, or the bound). `fine` and `coarse`
    may hold the wheel too, placed by mounts["wheel"] = ("link2", pose)."""
    t_lo, t_hi, t_stops = contact_range(limb, fine, coarse, mounts)
    lim = limb.default_limits()
    th_home = limb.home[0]
    L, H = design.body.length, design.body.height
    frame_box = S.box((L / 2 - HIP_CLEARANCE, half_width(design), H / 2))  # the trays' envelope
    ranges = {"hip": [], "motor_a": []}
    for mount in ("FL", "RL"):  # right limbs are mirror images; front and rear see the body differently
        T_body = np.eye(4)
        T_body[:3, 3] = -hip_points(design)[mount]  # base frame seen from the hip mount
        ranges["hip"].append(motor_range(limb, fine, {"body": (frame_box, T_body)}, 0, (lim[0, 0], lim[0, 1]),
                                         coarse, mounts))
        ranges["motor_a"].append(motor_range(limb, fine, {"hip": (hip_solid, np.eye(4)), "body": (frame_box, T_body)},
                                             1, (lim[1, 0], lim[1, 1]), coarse, mounts))
    h_lo, h_hi, h_stops = _narrowest(ranges["hip"])
    a_lo, a_hi, a_stops = _narrowest(ranges["motor_a"])
    limits = {
        "hip": (float(h_lo), float(h_hi)),
        "motor_a": (float(a_lo), float(a_hi)),
        # theta1 = home + qB - qA: motor B's range is the loop's widened by motor A's
        "motor_b": (float(t_lo - th_home + a_lo), float(t_hi - th_home + a_hi)),
        "theta1": (float(t_lo), float(t_hi)),
    }
    return limits, {"theta1": t_stops, "hip": h_stops, "motor_a": a_stops}


def _narrowest(results):
    """Intersection of (lo, hi, stops) ranges; each end's stop from the range that set it."""
    lo = max(results, key=lambda r: r[0])
    hi = min(results, key=lambda r: r[1])
    return lo[0], hi[1], {"min": lo[2]["min"], "max": hi[2]["max"]}
