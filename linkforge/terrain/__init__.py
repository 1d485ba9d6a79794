"""Terrains: the heightfield type, legged_gym's tiles and training grids, the benchmark course,
the wheel-leg test tiles, and a registry by name that the rl and bench layers both use.

Below rl and bench in the layering: it imports numpy (scipy and torch lazily), never a linkforge
layer above it.
"""

from linkforge.terrain.heightfield import Terrain, TerrainError, flat_terrain
from linkforge.terrain.registry import TerrainKind, build, get, names, register, require_training, training_terrain

__all__ = ["Terrain", "TerrainError", "TerrainKind", "build", "flat_terrain", "get", "names", "register",
           "require_training", "training_terrain"]
