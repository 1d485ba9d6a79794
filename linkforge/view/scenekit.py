"""Small helpers shared by the modes: poses as viser wants them, the page's error line, colours."""

from __future__ import annotations

import logging

import numpy as np

from linkforge.errors import LinkforgeError

log = logging.getLogger(__name__)

PART_RGB = (190, 190, 200)
BODY_RGB = (120, 130, 150)
COLLISION_RGB = (80, 110, 220)
WORKSPACE_RGB = (40, 160, 90)
LIMIT_RGB = (220, 40, 40)
PATH_RGB = (240, 150, 20)
AXIS_RGB = (20, 20, 20)


def light_for_software_rendering(server) -> None:
    """Default lights without shadows and no image-based lighting: a browser without a GPU
    (SwiftShader) spends most of a frame on those (the view benchmark, robot mode: a slider's
    frame 960 -> 300 ms on a loaded 2-core machine)."""
    server.scene.configure_default_lights(enabled=True, cast_shadow=False)
    server.scene.configure_environment_map(None)
    server.scene.add_light_hemisphere("/light/sky", sky_color=(255, 255, 255), ground_color=(90, 90, 100),
                                      intensity=1.2)


def wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    if t > 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(max(1.0 + R[i, i] - R[j, j] - R[k, k], 1e-300))
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q = np.asarray(q)
    return q / np.linalg.norm(q)


def set_pose(handle, T: np.ndarray) -> None:
    handle.position = np.asarray(T[:3, 3], dtype=float)
    handle.wxyz = wxyz(T[:3, :3])


def error_line(exc: BaseException) -> str:
    """The line the CLI would print for exc; anything else is an internal error, logged in full."""
    if isinstance(exc, LinkforgeError):
        return f"linkforge: error: {str(exc).replace(chr(10), ' ')}"
    log.exception("view: internal error", exc_info=exc)
    return f"linkforge: error: internal error ({type(exc).__name__}: {exc})"


def axis_segments(frames: list[np.ndarray], half: float) -> np.ndarray:
    """(n, 2, 3) segments of length 2 half along each frame's z axis, centred on its origin."""
    if not frames:
        return np.zeros((0, 2, 3))
    T = np.asarray(frames)
    c, z = T[:, :3, 3], T[:, :3, 2]
    return np.stack([c - half * z, c + half * z], axis=1)
