"""Printable parts on manifold3d: scissor links, hip bracket, body frame, wheel hub; their checks,
mass properties, collision shapes, contact-sweep joint limits and print plates."""

from linkforge.mesh.errors import InterferenceError, MeshError, PlateError, UnprintableError
from linkforge.mesh.parts import COLLISION_MODES, Parts, build_parts
from linkforge.mesh.settings import PartSettings
from linkforge.mesh.types import CollisionShape, MassProps, Part

__all__ = [
    "build_parts", "Parts", "Part", "MassProps", "CollisionShape", "PartSettings", "COLLISION_MODES",
    "MeshError", "UnprintableError", "InterferenceError", "PlateError",
]
