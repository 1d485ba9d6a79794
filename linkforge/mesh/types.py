"""The mesher's value types: mass properties, collision shapes and printable parts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh


@dataclass(frozen=True)
class MassProps:
    mass: float  # kg
    com: np.ndarray  # (3,) m, body frame
    inertia: np.ndarray  # (3, 3) kg m^2 about the COM, body-frame axes

    def to_dict(self) -> dict:
        return {"mass": float(self.mass), "com": [float(v) for v in self.com],
                "inertia": [[float(v) for v in row] for row in self.inertia]}


@dataclass(frozen=True)
class CollisionShape:
    kind: str  # "capsule" | "box" | "sphere" | "mesh"
    pose: np.ndarray  # (4, 4) in the body frame
    size: tuple  # capsule (radius, half_length along local z); box half-extents; sphere (radius,); mesh ()
    mesh: trimesh.Trimesh | None = None  # for "mesh": body frame, metres


@dataclass
class Part:
    name: str  # e.g. "FL_link2"
    mesh: trimesh.Trimesh  # metres, in its body's frame
    body: str  # simulated body it belongs to: base, hip, link1..link4, wheel
    side: str | None  # "L", "R" or None (the body frame)
    material: str
    limb: str | None = None  # FL, FR, RL, RR (None for the body frame)
