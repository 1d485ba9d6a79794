"""Contact between parts: the home-pose interference check and the loop's contact sweep.

The paper's links stop on each other; the input-angle range over which no two links of the loop
intersect (manifold intersection volume above CONTACT_VOLUME) is the joint range every exporter uses.
"""

from __future__ import annotations

import itertools
import logging
import math

import manifold3d as mf
import numpy as np

from linkforge.kinematics.limb import CoaxialLimb, limb_frames
from linkforge.mesh import solids as S

log = logging.getLogger(__name__)

CONTACT_VOLUME = 1e-11  # m^3 (0.01 mm^3): numerical floor for "intersection volume > 0"
SWEEP_STEP = math.radians(8.0)  # coarse step of the sweep (contacts persist once made; bisection finds the edge)
SWEEP_TOL = math.radians(0.1)  # bisection tolerance on the contact angle
SINGULAR_MARGIN = math.radians(1.0)  # the sweep stops this close to a flat loop


def _overlap_boxes(a: mf.Manifold, b: mf.Manifold) -> bool:
    ax0, ay0, az0, ax1, ay1, az1 = a.bounding_box()
    bx0, by0, bz0, bx1, by1, bz1 = b.bounding_box()
    return ax0 <= bx1 and bx0 <= ax1 and ay0 <= by1 and by0 <= ay1 and az0 <= bz1 and bz0 <= az1


def intersection_volume(a: mf.Manifold, b: mf.Manifold) -> float:
    if not _overlap_boxes(a, b):
        return 0.0
    return float((a ^ b).volume())


def first_contact(placed: dict[str, mf.Manifold], pairs=None) -> tuple[str, str, float] | None:
    """The first pair (in order) whose intersection volume exceeds CONTACT_VOLUME, or None."""
    names = list(placed)
    for p, q in pairs or itertools.combinations(names, 2):
        v = intersection_volume(placed[p], placed[q])
        if v > CONTACT_VOLUME:
            return p, q, v
    return None


def _pose(fr: dict, name: str, mounts: dict | None) -> np.ndarray:
    """A moving part's pose: its own body frame, or (for the wheel) its parent's times its mount."""
    if name in fr:
        return fr[name]
    parent, T = (mounts or {})[name]
    return fr[parent] @ T


def place_links(limb: CoaxialLimb, solids: dict[str, mf.Manifold], theta1: float,
                mounts: dict | None = None) -> dict[str, mf.Manifold]:
    """The loop links (and parts mounted on them: mounts[name] = (parent, pose in the parent))
    placed in the hip-mount frame at loop input angle theta1 (motor A at home)."""
    fr = limb_frames(limb, (0.0, 0.0, theta1 - limb.home[0]))
    return {k: S.place(v, _pose(fr, k, mounts)) for k, v in solids.items()}


def sweep_1d(hit, confirm, start: float, lo_bound: float, hi_bound: float, unit: str = "deg"):
    """Free range around `start` of a one-parameter motion: step out each way until `hit(t)`
    reports a contact (or the bound), bisect to SWEEP_TOL, then step back until `confirm(t)`
    (the printed solids) is free too. Returns (lo, hi, stops)."""
    stops, ends = {}, []
    for direction, bound in ((-1.0, lo_bound), (1.0, hi_bound)):
        free, t = start, start
        while True:
            t = free + direction * SWEEP_STEP
            if direction * (t - bound) >= 0:
                t = bound
                contact = hit(t)
                if contact is None:
                    free = bound
                break
            contact = hit(t)
            if contact is not None:
                break
            free = t
        key = "min" if direction < 0 else "max"
        if contact is None:
            ends.append(free)
            stops[key] = {"contact": None, f"at_{unit}": math.degrees(free), "note": "bound"}
            continue
        a, b = free, t  # free at a, in contact at b
        while abs(b - a) > SWEEP_TOL:
            m = 0.5 * (a + b)
            c = hit(m)
            if c is None:
                a = m
            else:
                b, contact = m, c
        free = a
        for _ in range(50):
            if confirm(free) is None:
                break
            free -= direction * SWEEP_TOL
        stops[key] = {"contact": f"{contact[0]}-{contact[1]}", f"at_{unit}": math.degrees(b)}
        ends.append(free)
    return ends[0], ends[1], stops


def contact_range(limb: CoaxialLimb, solids: dict[str, mf.Manifold],
                  coarse: dict[str, mf.Manifold] | None = None, mounts: dict | None = None) -> tuple[float, float, dict]:
    """(theta1_min, theta1_max) around home where no two links touch, with what stops each end.

    `coarse` (the same links with fewer facets) drives the sweep and the bisection; each end is
    then confirmed on the printed solids, stepping back by SWEEP_TOL until they are free."""
    home = limb.home[0]
    sweep = coarse or solids
    lo_bound = math.floor(home / math.pi) * math.pi + SINGULAR_MARGIN
    hi_bound = lo_bound + math.pi - 2 * SINGULAR_MARGIN
    pairs = [(p, q) for i, p in enumerate(solids) for q in list(solids)[i + 1:]
             if not (mounts and (mounts.get(p, (None,))[0] == q or mounts.get(q, (None,))[0] == p))]
    lo, hi, stops = sweep_1d(lambda t: first_contact(place_links(limb, sweep, t, mounts), pairs),
                             lambda t: first_contact(place_links(limb, solids, t, mounts), pairs), home,
                             lo_bound, hi_bound)
    for v in stops.values():
        v["theta1_deg"] = v.pop("at_deg")
        if v["contact"] is None:
            v["note"] = "singular-margin bound"
    log.debug("contact sweep: %s", stops)
    return lo, hi, stops


def motor_range(limb: CoaxialLimb, links: dict[str, mf.Manifold], fixed: dict[str, tuple[mf.Manifold, np.ndarray]],
                which: int, bounds: tuple[float, float], coarse: dict[str, mf.Manifold] | None = None,
                mounts: dict | None = None):
    """Free range of the hip motor (which = 0, the whole limb about x) or of motor A with the loop
    held at home (which = 1, links 1-4 turning together about loop joint 1) against `fixed` parts
    (solid, pose in the hip-mount frame): the hip bracket turns with the hip, the body does not."""

    def placed(q_i, sol):
        q = np.zeros(3)
        q[0] = q_i if which == 0 else 0.0
        if which == 1:
            q[1] = q[2] = q_i  # theta1 = home + qB - qA stays at home
        fr = limb_frames(limb, q)
        out = {k: S.place(v, _pose(fr, k, mounts)) for k, v in sol.items()}
        moving = list(out)
        pairs = []
        for name, (solid, T) in fixed.items():
            out[name] = S.place(solid, fr["hip"] @ T if name == "hip" else T)
            pairs += [(k, name) for k in moving]
        return out, pairs

    def hit(q_i, sol=None):
        out, pairs = placed(q_i, sol or coarse or links)
        return first_contact(out, pairs)

    return sweep_1d(hit, lambda q_i: hit(q_i, links), 0.0, bounds[0], bounds[1])
