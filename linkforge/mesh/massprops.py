"""Mass properties: printed solids from their meshes and density, hardware as simple solids,
combined with the parallel-axis theorem. All in one body's frame, SI units."""

from __future__ import annotations

import numpy as np
import trimesh

from linkforge.inertia import combine_parts
from linkforge.mesh.types import MassProps


def from_mesh(mesh: trimesh.Trimesh, density: float) -> MassProps:
    mp = mesh.mass_properties  # unit density
    vol = float(mp["volume"])
    return MassProps(vol * density, np.asarray(mp["center_mass"], float), np.asarray(mp["inertia"], float) * density)


def _rotate(inertia: np.ndarray, R: np.ndarray) -> np.ndarray:
    return R @ inertia @ R.T


def box(mass: float, half, T: np.ndarray | None = None) -> MassProps:
    """Solid box of half-extents `half` at pose T."""
    a, b, c = 2 * np.asarray(half, float)
    inertia = mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    T = np.eye(4) if T is None else T
    return MassProps(mass, T[:3, 3].copy(), _rotate(inertia, T[:3, :3]))


def cylinder(mass: float, radius: float, length: float, centre, axis, inner: float = 0.0) -> MassProps:
    """Solid (or hollow with `inner` radius) cylinder centred at `centre` along `axis`."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    r2 = radius * radius + inner * inner
    Ia = 0.5 * mass * r2
    It = mass * (3 * r2 + length * length) / 12.0
    inertia = It * np.eye(3) + (Ia - It) * np.outer(axis, axis)
    return MassProps(mass, np.asarray(centre, float).copy(), inertia)


def combine(items: list[MassProps]) -> MassProps:
    return MassProps(*combine_parts(items))


def transform(p: MassProps, T: np.ndarray) -> MassProps:
    R = T[:3, :3]
    return MassProps(p.mass, R @ p.com + T[:3, 3], _rotate(p.inertia, R))


def is_valid(p: MassProps, rtol: float = 1e-9) -> bool:
    """Positive mass, symmetric positive-definite inertia, principal moments obeying the triangle inequality."""
    if not (p.mass > 0 and np.all(np.isfinite(p.inertia))):
        return False
    if not np.allclose(p.inertia, p.inertia.T, atol=1e-12):
        return False
    ev = np.linalg.eigvalsh(p.inertia)
    if ev[0] <= 0:
        return False
    tol = rtol * ev.sum()
    return bool(ev[0] + ev[1] >= ev[2] - tol)
