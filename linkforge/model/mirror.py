"""Right limbs are mirror images of the left limb across the body's sagittal plane (y -> -y).

A right body's frame is R' = M R D with M = diag(1, -1, 1) (the reflection) and D = diag(1, 1, -1)
(flip the local z so the frame stays right-handed); positions are M p. Joint angles then equal the
left limb's (the same motor command gives the mirrored motion); an x axis (the hip's) becomes -x.
In the body frame, a right part's geometry is the left part's with local z negated.
"""

from __future__ import annotations

import numpy as np

from linkforge.model.ir import Geom, Inertial

M4 = np.diag([1.0, -1.0, 1.0, 1.0])
D4 = np.diag([1.0, 1.0, -1.0, 1.0])
D3 = D4[:3, :3]


def mirror_pose(T: np.ndarray) -> np.ndarray:
    """A left body or joint frame (in a mount frame with body axes) -> the right one."""
    return M4 @ T @ D4


def mirror_local(P: np.ndarray) -> np.ndarray:
    """A pose inside a body frame (geom, site, closure frame) -> the same inside the mirrored body."""
    return D4 @ P @ D4


def mirror_axis_in_child(axis: np.ndarray) -> np.ndarray:
    """A joint axis in its child frame -> the right limb's, so that the joint angle is unchanged.

    Rotation about z commutes with D, so z axes stay; D Rx(q) D = Rx(-q), so x (and y) flip.
    """
    a = np.asarray(axis, dtype=float)
    return np.array([-a[0], -a[1], a[2]])


def mirror_inertial(i: Inertial) -> Inertial:
    return Inertial(i.mass, D3 @ i.com, D3 @ i.inertia @ D3)


def mirror_mesh(mesh):
    """The mesh with local z negated (faces reversed so normals point outwards)."""
    m = mesh.copy()
    m.vertices = np.asarray(m.vertices) * np.array([1.0, 1.0, -1.0])
    m.faces = np.asarray(m.faces)[:, ::-1]
    return m


def mirror_geom(g: Geom, mesh_name: str | None = None) -> Geom:
    return Geom(
        name=g.name, kind=g.kind, pose=mirror_local(g.pose), size=g.size,
        mesh=mesh_name if g.kind == "mesh" else g.mesh, role=g.role, rgba=g.rgba, friction=g.friction,
    )
