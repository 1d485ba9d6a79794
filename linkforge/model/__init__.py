"""The intermediate robot model (numpy only): bodies, a spanning tree of joints, loop closures,
actuators and foot sites, for one limb or the quadruped; plus the pseudo-open-chain transform
(linkforge.model.open_chain). Every simulator exporter reads only this model."""

from linkforge.model.ir import Actuator, Body, Closure, Geom, Inertial, Joint, Leg, RobotModel, Site
from linkforge.model.robot import LEGS, build_limb, build_robot, hip_points

__all__ = [
    "Actuator", "Body", "Closure", "Geom", "Inertial", "Joint", "Leg", "RobotModel", "Site",
    "LEGS", "build_limb", "build_robot", "hip_points",
]
