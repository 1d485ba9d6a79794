"""Small manifold3d building blocks placed by 4x4 poses: bars, twisted bars, arcs, cylinders.

Everything is in metres. Conversions to and from trimesh live here too, so that the rest of the
mesher speaks manifold3d for solids and trimesh only for checks and I/O.
"""

from __future__ import annotations

import math

import manifold3d as mf
import numpy as np
import trimesh


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if n < 1e-12:
        raise ValueError("zero vector has no direction")
    return v / n


def pose(origin, x, z) -> np.ndarray:
    """Right-handed pose with the given origin, z axis and x axis (x made orthogonal to z)."""
    z = unit(z)
    x = unit(np.asarray(x, float) - np.dot(x, z) * z)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, origin
    return T


def any_perpendicular(z) -> np.ndarray:
    z = unit(z)
    a = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    return unit(np.cross(z, a))


def place(m: mf.Manifold, T: np.ndarray) -> mf.Manifold:
    return m.transform(np.ascontiguousarray(np.asarray(T, float)[:3, :4]))


def rect(x0: float, x1: float, y0: float, y1: float) -> mf.CrossSection:
    return mf.CrossSection([np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)])


def box(half, T: np.ndarray | None = None) -> mf.Manifold:
    half = np.asarray(half, float)
    m = mf.Manifold.cube(tuple(2 * half), center=True)
    return m if T is None else place(m, T)


def cylinder(p, z, radius: float, z0: float, z1: float, segments: int) -> mf.Manifold:
    """Solid cylinder on the axis through p along z, spanning axial offsets [z0, z1] from p."""
    T = pose(p, any_perpendicular(z), z)
    c = mf.Manifold.cylinder(z1 - z0, radius, circular_segments=segments)
    return place(c.translate((0.0, 0.0, z0)), T)


def straight_bar(p0, p1, normal, width: float, thickness: float) -> mf.Manifold:
    """Bar of rectangular section from p0 to p1; its thickness runs along `normal` (made orthogonal)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = unit(p1 - p0)
    n = np.asarray(normal, float) - np.dot(normal, d) * d
    n = unit(n) if np.linalg.norm(n) > 1e-9 else any_perpendicular(d)
    # local frame: X = width direction, Y = thickness (n), Z = along the bar
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = np.cross(n, d), n, d, p0
    L = float(np.linalg.norm(p1 - p0))
    sec = rect(-width / 2, width / 2, -thickness / 2, thickness / 2)
    return place(mf.Manifold.extrude(sec, L), T)


def ceil_count(x: float) -> int:
    """ceil(x) for a count of divisions, with a value within 1e-9 of an integer taken as that integer: a
    length computed from the kinematics is exact in the last bit on one CPU and not on another (numpy's
    trig kernels differ), and a 0.134 m bar in 2 mm steps must get 67 divisions on both, not 68 on one."""
    return int(math.ceil(x - 1e-9 * max(1.0, abs(x))))


def smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def scissor_bar(p0, direction, normal0, length: float, twist: float, width: float, thickness: float,
                offset: float, flat0: float, flat1: float, step: float = 0.002) -> mf.Manifold:
    """The scissor bar: a rectangle swept from p0 along `direction` (the common normal of two joint
    axes) for `length`, its thickness along normal0 (the first joint axis) at the start, centred
    `offset` along it (the link's layer). It stays flat for `flat0` at the start and `flat1` at
    the end and turns smoothly by `twist` (rad, right-handed about direction) in between, so that
    its thickness ends along the second joint axis. One extrusion, warped: no internal seams."""
    d = unit(direction)
    n0 = unit(np.asarray(normal0, float) - np.dot(normal0, d) * d)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = np.cross(n0, d), n0, d, p0
    sec = rect(-width / 2, width / 2, offset - thickness / 2, offset + thickness / 2)
    if abs(twist) < 1e-12:
        return place(mf.Manifold.extrude(sec, length), T)
    ndiv = max(4, ceil_count(length / step))
    bar = mf.Manifold.extrude(sec, length, n_divisions=ndiv)
    ramp = max(length - flat0 - flat1, 1e-9)

    def warp(v):
        v = np.array(v, dtype=float, copy=True)
        a = twist * smoothstep((v[:, 2] - flat0) / ramp)
        c, s = np.cos(a), np.sin(a)
        x, y = v[:, 0].copy(), v[:, 1].copy()
        v[:, 0], v[:, 1] = c * x - s * y, s * x + c * y
        return v

    return place(bar.warp_batch(warp), T)


def arc_bar(centre, axis, start, angle: float, radius: float, width: float, thickness: float,
            segments: int) -> mf.Manifold:
    """Bar bent along a circle about `axis` through `centre`: from direction `start` turning by
    `angle` (rad, right-handed), centred at `radius`, thickness radial, width along the axis."""
    T = pose(centre, start, axis)
    sec = rect(radius - thickness / 2, radius + thickness / 2, -width / 2, width / 2)
    n = max(2, ceil_count(segments * abs(angle) / (2 * math.pi)))
    m = mf.Manifold.revolve(sec, circular_segments=int(round(n * 2 * math.pi / abs(angle))),
                            revolve_degrees=math.degrees(abs(angle)))
    # revolve makes Y of the section the Z axis: section (X radius, Y height) -> 3D (r, ., Y)
    if angle < 0:
        m = m.mirror((0.0, 1.0, 0.0))
    return place(m, T)


def union(parts) -> mf.Manifold:
    parts = [p for p in parts if p is not None]
    return mf.Manifold.batch_boolean(parts, mf.OpType.Add)


def difference(solid: mf.Manifold, cuts) -> mf.Manifold:
    cuts = [c for c in cuts if c is not None]
    if not cuts:
        return solid
    return solid - union(cuts)


def to_trimesh(m: mf.Manifold) -> trimesh.Trimesh:
    mesh = m.to_mesh64()
    # Copies, not views: a view onto nanobind's buffer keeps the Mesh64 alive as long as the Trimesh, and objects
    # still alive at interpreter exit make nanobind print a leak report.
    v = np.array(mesh.vert_properties, dtype=float)[:, :3].copy()
    f = np.array(mesh.tri_verts, dtype=np.int64)
    return trimesh.Trimesh(vertices=v, faces=f, process=False)


def from_trimesh(mesh: trimesh.Trimesh) -> mf.Manifold:
    v = np.array(mesh.vertices, dtype=np.float64, order="C").view(np.ndarray)
    f = np.array(mesh.faces, dtype=np.uint64, order="C").view(np.ndarray)
    return mf.Manifold(mf.Mesh64(vert_properties=v, tri_verts=f))


def mirror_z(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """The mirrored (right-hand) copy of a body-frame mesh: local z negated, faces re-wound."""
    v = mesh.vertices * np.array([1.0, 1.0, -1.0])
    return trimesh.Trimesh(vertices=v, faces=mesh.faces[:, ::-1].copy(), process=False)
