"""Standard Denavit-Hartenberg transforms, vectorized: T = Rz(theta) Tz(d) Tx(a) Rx(alpha)."""

from __future__ import annotations

import numpy as np


def dh_transform(theta, a, alpha, d=0.0) -> np.ndarray:
    """Homogeneous transforms of shape (..., 4, 4) for broadcastable theta, a, alpha, d."""
    theta, a, alpha, d = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (theta, a, alpha, d)))
    c, s = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0] = c
    T[..., 0, 1] = -s * ca
    T[..., 0, 2] = s * sa
    T[..., 0, 3] = a * c
    T[..., 1, 0] = s
    T[..., 1, 1] = c * ca
    T[..., 1, 2] = -c * sa
    T[..., 1, 3] = a * s
    T[..., 2, 1] = sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = d
    T[..., 3, 3] = 1.0
    return T


def rot_z(angle) -> np.ndarray:
    return dh_transform(angle, 0.0, 0.0)


def chain(*transforms: np.ndarray) -> np.ndarray:
    """Product of broadcastable transform stacks, left to right."""
    out = transforms[0]
    for T in transforms[1:]:
        out = out @ T
    return out
