"""Contact between parts: the home-pose interference check and the loop's contact sweep.

The paper's links stop on each other; the input-angle range over which no two links of the loop
intersect (manifold intersection volume above CONTACT_VOLUME) is the joint range every exporter uses.
"""

from __future__ import annotations

import itertools
import logging
import math

import manifold3d as mf

from linkforge.kinematics.limb import LINKS, CoaxialLimb, limb_frames
from linkforge.kinematics.loop import singular_mask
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


def place_links(limb: CoaxialLimb, solids: dict[str, mf.Manifold], theta1: float) -> dict[str, mf.Manifold]:
    """The loop links placed in the hip frame at loop input angle theta1 (motor A at home)."""
    fr = limb_frames(limb, (0.0, 0.0, theta1 - limb.home[0]))
    return {k: S.place(solids[k], fr[k]) for k in LINKS}


def contact_range(limb: CoaxialLimb, solids: dict[str, mf.Manifold],
                  coarse: dict[str, mf.Manifold] | None = None) -> tuple[float, float, dict]:
    """(theta1_min, theta1_max) around home where no two links touch, with what stops each end.

    `coarse` (the same links with fewer facets) drives the sweep and the bisection; each end is
    then confirmed on the printed solids, stepping back by SWEEP_TOL until they are free."""
    home = limb.home[0]
    sweep = coarse or solids
    lo_bound = math.floor(home / math.pi) * math.pi + SINGULAR_MARGIN
    hi_bound = lo_bound + math.pi - 2 * SINGULAR_MARGIN

    def hit(t, which=None):
        return first_contact(place_links(limb, which or sweep, t))

    stops = {}
    ends = []
    for direction, bound in ((-1.0, lo_bound), (1.0, hi_bound)):
        free, t = home, home
        contact = None
        while True:
            t = free + direction * SWEEP_STEP
            if direction * (t - bound) >= 0 or bool(singular_mask(limb.loop, t)):
                t = bound
                contact = hit(t)
                if contact is None:
                    free = bound
                break
            contact = hit(t)
            if contact is not None:
                break
            free = t
        if contact is not None:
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
                if hit(free, solids) is None:
                    break
                free -= direction * SWEEP_TOL
            stops["min" if direction < 0 else "max"] = {"contact": f"{contact[0]}-{contact[1]}",
                                                        "theta1_deg": math.degrees(b)}
        else:
            stops["min" if direction < 0 else "max"] = {"contact": None, "theta1_deg": math.degrees(free),
                                                        "note": "singular-margin bound"}
        ends.append(free)
    log.debug("contact sweep: %s", stops)
    return ends[0], ends[1], stops
