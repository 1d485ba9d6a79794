"""Golden figures of the four training limbs' models: masses, DOF counts, joint limits.

Regenerate deliberately (after a change to the parts or the model) with
    .venv/bin/python -m tests.model.test_golden
and review the diff of tests/data/golden_model.json.
"""

import json
from pathlib import Path

import pytest

from tests.model._models import LIMBS, open_chain_for, robot_for

GOLDEN = Path(__file__).resolve().parents[1] / "data" / "golden_model.json"
# Masses and limits come from the meshed parts: the tolerances absorb re-meshing noise (vertex
# quantisation, the contact sweep's step) but not a changed part.
TOL = {"mass_rtol": 0.02, "length_atol": 1e-3, "angle_atol": 0.02}


def figures(limb: str) -> dict:
    m, oc = robot_for(limb), open_chain_for(limb)
    lim = {n: list(m.joint(f"FL_{n}").limits) for n in ("hip", "motor_a", "motor_b", "j2", "j4")}
    return {
        "total_mass": m.total_mass,
        "body_masses": {b.part: b.inertial.mass for b in m.bodies if b.leg in (None, "FL")},
        "base_height": m.base_height,
        "dof": m.dof,
        "mobility": m.mobility,
        "actuators": len(m.actuators),
        "closures": len(m.closures),
        "open_chain": {"dof": oc.dof, "actuators": len(oc.actuators), "total_mass": oc.total_mass},
        "joint_limits": lim,
    }


def regenerate() -> None:
    doc = {"tolerances": TOL, "limbs": {limb: figures(limb) for limb in LIMBS}}
    GOLDEN.write_text(json.dumps(doc, indent=2) + "\n")


@pytest.mark.parametrize("limb", LIMBS)
def test_golden_figures(limb):
    doc = json.loads(GOLDEN.read_text())
    tol, want = doc["tolerances"], doc["limbs"][limb]
    got = figures(limb)
    for k in ("dof", "mobility", "actuators", "closures"):
        assert got[k] == want[k], k
    assert got["open_chain"]["dof"] == want["open_chain"]["dof"]
    assert got["open_chain"]["actuators"] == want["open_chain"]["actuators"]
    assert got["total_mass"] == pytest.approx(want["total_mass"], rel=tol["mass_rtol"])
    assert got["open_chain"]["total_mass"] == pytest.approx(want["total_mass"], rel=tol["mass_rtol"])
    for part, mass in want["body_masses"].items():
        assert got["body_masses"][part] == pytest.approx(mass, rel=tol["mass_rtol"]), part
    assert got["base_height"] == pytest.approx(want["base_height"], abs=tol["length_atol"])
    for j, (lo, hi) in want["joint_limits"].items():
        assert got["joint_limits"][j] == pytest.approx([lo, hi], abs=tol["angle_atol"]), j


if __name__ == "__main__":
    regenerate()
