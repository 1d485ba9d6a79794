"""Which side of each loop joint each scissor link sits on, so that neighbours never share a layer.

Bennett and planar links: at every joint the two links sit on opposite sides of the DH origin on
that axis. A link whose twist exceeds 90 deg is built in the "alternative form": its second end is
on the other side of its axis, which turns the bar by (twist - 180 deg) instead, so no bar twists
by more than 90 deg. Spherical links: each joint sits on one ray of its axis from the centre; a
ray flip does the same for the arcs, and links 1, 3 and links 2, 4 take two radii.
"""

from __future__ import annotations

import math

import numpy as np

LOOP_JOINTS = {"link1": ("j1", "j2"), "link2": ("j2", "j3"), "link3": ("j3", "j4"), "link4": ("j4", "j1")}


def _angle(u, v) -> float:
    return math.acos(float(np.clip(np.dot(u, v), -1.0, 1.0)))


def end_signs(axes: dict) -> dict[str, tuple[int, int]]:
    """For each link, the signs (s_first, s_second) of its two ends along its joint axes.

    Bennett/planar: the side of the joint's DH origin each end sits on (neighbours differ).
    Spherical: the ray of each joint (neighbours agree: both links meet on one ray).
    """
    flips = {k: _angle(v[1], v[3]) > math.pi / 2 + 1e-9 for k, v in axes.items()}
    s_a = 1
    out = {}
    for k in ("link1", "link2", "link3", "link4"):
        s_b = -s_a if flips[k] else s_a
        out[k] = (s_a, s_b)
        s_a = -s_b  # the next link starts on the other side of the shared joint
    if out["link4"][1] == out["link1"][0]:  # pragma: no cover - impossible for a 4R loop (pairs of equal twists)
        raise AssertionError("layer assignment does not close around the loop")
    return out


def ray_signs(axes: dict) -> dict[str, tuple[int, int]]:
    """Spherical loops: the ray (+1 / -1 along the DH axis) on which each joint sits, per link end,
    chosen so that every arc subtends at most 90 deg."""
    sigma = {"j1": 1}
    order = ("link1", "link2", "link3")
    for k in order:
        ja, jb = LOOP_JOINTS[k]
        flip = _angle(axes[k][1], axes[k][3]) > math.pi / 2 + 1e-9
        sigma[jb] = -sigma[ja] if flip else sigma[ja]
    return {k: (sigma[LOOP_JOINTS[k][0]], sigma[LOOP_JOINTS[k][1]]) for k in axes}


SPHERE_LAYER = {"link1": 0, "link2": 1, "link3": 0, "link4": 1}
