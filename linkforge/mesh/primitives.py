"""Cheap collision primitives fitted to the parts: capsules along the bars, a sphere at the toe,
boxes for the bracket, module and body frame, a convex cylinder for the wheel."""

from __future__ import annotations

import numpy as np
import trimesh

from linkforge.mesh import solids as S
from linkforge.mesh.types import CollisionShape


def capsule(p0, p1, radius: float) -> CollisionShape:
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    L = float(np.linalg.norm(d))
    z = d / L if L > 1e-12 else np.array([0.0, 0.0, 1.0])
    T = S.pose(0.5 * (p0 + p1), S.any_perpendicular(z), z)
    return CollisionShape("capsule", T, (float(radius), 0.5 * L))


def sphere(centre, radius: float) -> CollisionShape:
    T = np.eye(4)
    T[:3, 3] = centre
    return CollisionShape("sphere", T, (float(radius),))


def box(centre, half, R: np.ndarray | None = None) -> CollisionShape:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    T[:3, 3] = centre
    return CollisionShape("box", T, tuple(float(v) for v in half))


def oriented_box(mesh: trimesh.Trimesh) -> CollisionShape:
    """The minimum-volume oriented box around a mesh."""
    T, ext = trimesh.bounds.oriented_bounds(mesh)
    Tinv = np.linalg.inv(T)
    return CollisionShape("box", Tinv, tuple(float(v) / 2 for v in ext))


def convex(mesh: trimesh.Trimesh) -> CollisionShape:
    return CollisionShape("mesh", np.eye(4), (), mesh.convex_hull)
