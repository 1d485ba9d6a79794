"""Exact 4R loop kinematics and the co-axial limb (numpy only)."""

from linkforge.kinematics.dh import dh_transform
from linkforge.kinematics.limb import CoaxialLimb, mirror_points
from linkforge.kinematics.loop import LoopSolution, closure_residual, solve_loop

__all__ = ["dh_transform", "CoaxialLimb", "mirror_points", "LoopSolution", "closure_residual", "solve_loop"]
