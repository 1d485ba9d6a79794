"""Part dimensions that are not part of the kinematic design: hardware choice, bosses, clearances.

Defaults come from the hardware tables (linkforge.design.hardware); every length is in metres.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from linkforge.design.hardware import BEARINGS, BOLTS, TOE_CAPS
from linkforge.errors import DesignError


@dataclass(frozen=True)
class PartSettings:
    bearing: str = "685ZZ"  # ball bearing in every joint boss (BEARINGS)
    bolt: str = "ISO7379-5x25"  # shoulder bolt used as the joint shaft (BOLTS)
    boss_diameter: float = 0.017  # m, outer diameter of a joint boss
    layer_gap: float = 0.0005  # m, axial clearance between two stacked links
    bore_clearance: float = 0.0002  # m, radial clearance of the bolt bore over the shoulder
    seat_clearance: float = 0.00005  # m, radial press-fit allowance of the bearing seat
    toe_radius: float = 0.006  # m, toe extrusion radius (not equal to half the bar width: no tangent faces)
    toe_length: float = 0.012  # m, toe extrusion length (to the foot point)
    cap_seat_radius: float = 0.0045  # m, spigot the rubber cap is pushed onto
    cap_seat_length: float = 0.008  # m
    toe_cap: str = "ball-30"  # rubber foot on the cap seat (TOE_CAPS): the ground contact
    pulley_teeth: int = 40  # GT2 belt pulley on the driven links at loop joint 1
    pulley_width: float = 0.007  # m (6 mm belt + 1 mm)
    sphere_radius: float = 0.06  # m, arc radius of the inner layer of a spherical limb's links
    segments: int = 40  # facets around a full circle
    wheel_width: float = 0.02  # m
    wheel_offset: float = 0.028  # m, wheel centre beside the foot point along the foot frame's z
    clutch_radius: float = 0.018  # m, snap-clutch disc on the hip
    bed: tuple[float, float] = (0.25, 0.25)  # m, print bed (x, y)
    plate_spacing: float = 0.005  # m, gap between parts on a plate

    def __post_init__(self):
        if self.bearing not in BEARINGS:
            raise DesignError(f"bearing = {self.bearing!r} is unknown: choose one of {', '.join(BEARINGS)}")
        if self.toe_cap not in TOE_CAPS:
            raise DesignError(f"toe_cap = {self.toe_cap!r} is unknown: choose one of {', '.join(TOE_CAPS)}")
        if self.bolt not in BOLTS:
            raise DesignError(f"bolt = {self.bolt!r} is unknown: choose one of {', '.join(BOLTS)}")
        for name in ("boss_diameter", "toe_radius", "toe_length", "cap_seat_radius", "cap_seat_length",
                     "pulley_width", "sphere_radius", "wheel_width", "clutch_radius"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise DesignError(f"{name} = {v!r} m is invalid: it must be a finite number > 0 m")
        if not (8 <= self.segments <= 256):
            raise DesignError(f"segments = {self.segments} is invalid: choose 8..256")
        if len(self.bed) != 2 or min(self.bed) <= 0:
            raise DesignError(f"bed = {self.bed!r} is invalid: give (x, y) > 0 m")

    @property
    def bearing_spec(self):
        return BEARINGS[self.bearing]

    @property
    def bolt_spec(self):
        return BOLTS[self.bolt]

    @property
    def toe_cap_spec(self):
        return TOE_CAPS[self.toe_cap]

    def to_dict(self) -> dict:
        return asdict(self)
