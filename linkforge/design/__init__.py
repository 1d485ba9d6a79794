"""What a user specifies: loop, limb and robot descriptions, presets and hardware tables."""

from linkforge.design.params import BodyDesign, LimbDesign, LoopDesign, RobotDesign
from linkforge.design.presets import PRESETS, design, for_limb

__all__ = ["BodyDesign", "LimbDesign", "LoopDesign", "RobotDesign", "PRESETS", "design", "for_limb"]
