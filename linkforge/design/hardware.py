"""Hardware tables: motors, bearings, bolts and print materials, each number with its source.

Sources are written next to the values; `../shared/reference/facts.md` gathers them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Motor:
    name: str
    mass: float  # kg, the bare servo
    size: tuple[float, float, float]  # m, W x H x D
    stall_torque: float  # N m at 12 V
    no_load_speed: float  # rad/s at 12 V
    source: str

    def torque_limit(self, speed):
        """Linear torque-speed envelope: full stall torque at rest, zero at the no-load speed."""
        import numpy as np

        frac = 1.0 - np.abs(speed) / self.no_load_speed
        return self.stall_torque * np.clip(frac, 0.0, 1.0)


def _rpm(v: float) -> float:
    return v * 2.0 * math.pi / 60.0


MOTORS: dict[str, Motor] = {
    # The paper names "XM430-W270", which is not in ROBOTIS' published list. We use the documented
    # XM430-W210 (3.0 N m, 77 rev/min at 12 V): its no-load speed (8.1 rad/s) is what a 0.85 m/s gait
    # needs; the XH430-W350 neighbour (30 rev/min) is too slow for it. Source: ROBOTIS e-manual,
    # XM430-W210 page; family mass and size from the same manual (facts.md, "Motors").
    "XM430-W210": Motor(
        name="XM430-W210",
        mass=0.082,
        size=(0.0285, 0.0465, 0.034),
        stall_torque=3.0,
        no_load_speed=_rpm(77.0),
        source="ROBOTIS e-manual XM430-W210 (12 V): 3.0 N m stall, 77 rev/min, 82 g",
    ),
    # Documented neighbour, kept for users who build with it. Source: ROBOTIS e-manual XH430-W350.
    "XH430-W350": Motor(
        name="XH430-W350",
        mass=0.082,
        size=(0.0285, 0.0465, 0.034),
        stall_torque=3.4,
        no_load_speed=_rpm(30.0),
        source="ROBOTIS e-manual XH430-W350 (12 V): 3.4 N m stall, 30 rev/min, 82 g",
    ),
    # The wheel-leg robot's waterproof servo. Source: ROBOTIS e-manual XW540-T140 (12 V, 4.9 A).
    "XW540-T140": Motor(
        name="XW540-T140",
        mass=0.185,
        size=(0.0335, 0.0585, 0.0459),
        stall_torque=6.9,
        no_load_speed=_rpm(72.0),
        source="ROBOTIS e-manual XW540-T140 (12 V): 6.9 N m stall, 72 rev/min, 185 g",
    ),
}


@dataclass(frozen=True)
class Bearing:
    name: str
    bore: float  # m
    outer: float  # m
    width: float  # m
    mass: float  # kg
    source: str


BEARINGS: dict[str, Bearing] = {
    # Deep-groove ball bearing 685ZZ (5 x 11 x 5 mm), ISO 15 dimensions; mass from SKF's 628/5-2Z-ish
    # catalogue entry for the same envelope (about 2 g).
    "685ZZ": Bearing("685ZZ", 0.005, 0.011, 0.005, 0.002, "ISO 15 / SKF catalogue, 5x11x5 mm, 2 g"),
    "695ZZ": Bearing("695ZZ", 0.005, 0.013, 0.004, 0.0025, "ISO 15 / SKF catalogue, 5x13x4 mm, 2.5 g"),
    "625ZZ": Bearing("625ZZ", 0.005, 0.016, 0.005, 0.005, "ISO 15 / SKF catalogue, 5x16x5 mm, 5 g"),
}


@dataclass(frozen=True)
class Bolt:
    name: str
    shoulder_diameter: float  # m
    thread: str
    mass: float  # kg, a 25 mm shoulder bolt
    source: str


BOLTS: dict[str, Bolt] = {
    # ISO 7379 shoulder screw, 5 mm shoulder, M4 thread; steel, 25 mm shoulder: about 5 g.
    "ISO7379-5x25": Bolt("ISO7379-5x25", 0.005, "M4", 0.005, "ISO 7379, 5 mm shoulder x 25 mm, steel"),
}


@dataclass(frozen=True)
class Material:
    name: str
    density: float  # kg/m^3
    min_wall: float  # m, thinnest wall the process prints reliably
    source: str


MATERIALS: dict[str, Material] = {
    # PA-12 (nylon 12) as printed by SLS/MJF: 1010 kg/m^3 (HP 3D High Reusability PA 12 datasheet,
    # 1.01 g/cm^3); the paper prints its links in PA-12. Minimum wall 0.8 mm (HP MJF design guide).
    "PA12": Material("PA12", 1010.0, 0.0008, "HP 3D HR PA 12 datasheet: 1.01 g/cm^3; MJF guide: 0.8 mm wall"),
    # PLA for desktop FDM printers: 1240 kg/m^3 (NatureWorks Ingeo 4043D datasheet); 1.2 mm walls.
    "PLA": Material("PLA", 1240.0, 0.0012, "NatureWorks Ingeo 4043D datasheet: 1.24 g/cm^3"),
}

# Masses of the assembled modules of the real robot, from the paper's public repository
# (ancorasir/BennettWheelLegRL, URDF inertials; facts.md "Repository masses").
MODULE_MASSES = {
    "body": 0.522,  # kg, the body frame with electronics
    "hip_module": 0.185,  # kg, the hip motor with its snap-clutch housing
    "coaxial_module": 0.478,  # kg, the co-axial motor pair with belts and pulleys
    "wheel": 0.0965,  # kg, one wheel of the wheel-leg variant
    "total": 3.84,  # kg, whole robot
}
