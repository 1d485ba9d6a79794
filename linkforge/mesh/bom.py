"""The bill of hardware of one robot, from the hardware tables: the one source for the mass
properties, design.json and docs/printing.md."""

from __future__ import annotations

from dataclasses import dataclass

from linkforge.design.hardware import MATERIALS, MOTORS, REPOSITORY_MASSES, coaxial_module, hip_module, module_mass
from linkforge.design.params import RobotDesign
from linkforge.mesh.settings import PartSettings

LIMBS = ("FL", "FR", "RL", "RR")
JOINTS_PER_LIMB = 4  # loop joints j1..j4, one shoulder bolt each
BEARINGS_PER_LINK = 2  # one in each boss


@dataclass(frozen=True)
class BomRow:
    item: str
    spec: str
    count: int
    unit_mass: float | None  # kg, None where the mass is carried by a module figure
    source: str

    def to_dict(self) -> dict:
        return {"item": self.item, "spec": self.spec, "count": self.count, "unit_mass": self.unit_mass,
                "source": self.source}


def _parts_source(parts) -> str:
    return "; ".join(f"{p.count} x {p.item} {p.mass * 1000:.1f} g ({p.source})" for p in parts)


def bill_of_hardware(design: RobotDesign, st: PartSettings) -> list[BomRow]:
    n = len(LIMBS)
    b, bolt = st.bearing_spec, st.bolt_spec
    motor = MOTORS[design.limb.motor]
    rows = [
        BomRow("ball bearing", b.name, n * 4 * BEARINGS_PER_LINK, b.mass, b.source),
        BomRow("shoulder bolt", f"{bolt.name} ({bolt.thread} thread)", n * JOINTS_PER_LIMB, bolt.mass, bolt.source),
        BomRow(f"{bolt.thread} lock nut", bolt.thread, n * JOINTS_PER_LIMB, None, "ISO 10511"),
        BomRow("hip servo module", f"{motor.name} with horn, screws and cable", n,
               module_mass(hip_module(motor.name)), _parts_source(hip_module(motor.name))),
        BomRow("co-axial servo module", f"2 x {motor.name}, GT2 pulleys and belts to {st.pulley_teeth}-tooth "
               "printed pulleys", n, module_mass(coaxial_module(motor.name)),
               _parts_source(coaxial_module(motor.name))),
        BomRow("body electronics", "controller, battery, wiring", 1, None,
               "included in the repository body mass 0.522 kg"),
    ]
    if design.limb.wheel:
        wm = MOTORS[design.limb.wheel_motor]
        rows.append(BomRow("wheel servo", wm.name, n, wm.mass, wm.source))
        rows.append(BomRow("wheel with tyre", f"{2 * design.limb.wheel_radius * 1000:g} mm, printed hub", n,
                           REPOSITORY_MASSES["wheel"], "repository wheel mass (ancorasir/BennettWheelLegRL)"))
    else:
        cap = st.toe_cap_spec
        rows.append(BomRow("rubber toe cap", f"{2 * cap.radius * 1000:g} mm ball, {cap.bore * 1000:g} mm bore onto the "
                           f"{2 * st.cap_seat_radius * 1000:g} mm seat", n, cap.mass, cap.source))
    return rows


def material_row(design: RobotDesign) -> dict:
    m = MATERIALS[design.material]
    return {"name": m.name, "density": m.density, "min_wall": m.min_wall, "source": m.source}


def bom_markdown(design: RobotDesign, st: PartSettings | None = None) -> str:
    """The bill of hardware of one robot as a Markdown table (docs/printing.md embeds it)."""
    st = st or PartSettings()
    rows = bill_of_hardware(design, st)
    out = ["| item | spec | count | unit mass | source |", "|---|---|---:|---:|---|"]
    for r in rows:
        mass = "-" if r.unit_mass is None else f"{r.unit_mass * 1000:g} g"
        out.append(f"| {r.item} | {r.spec} | {r.count} | {mass} | {r.source} |")
    return "\n".join(out)
