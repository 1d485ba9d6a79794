"""The parallel-axis sum shared by the mesh mass properties and the model IR's inertials."""

from __future__ import annotations

import numpy as np


def combine_parts(parts) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, COM, inertia about the COM) of rigidly joined parts given in one frame. Each part has
    `.mass` (kg), `.com` (3,) and `.inertia` (3, 3) about its own COM in that frame's axes."""
    m = sum(p.mass for p in parts)
    com = sum(p.mass * p.com for p in parts) / m
    inertia = np.zeros((3, 3))
    for p in parts:
        d = p.com - com
        inertia += p.inertia + p.mass * (d @ d * np.eye(3) - np.outer(d, d))
    return m, com, 0.5 * (inertia + inertia.T)
