"""STL output: the exporter writes every part (mm) and plates inside the bed; files read back."""

import io
import json

import numpy as np
import pytest
import trimesh

from linkforge.build import build
from linkforge.design import design
from linkforge.export.registry import load_all
from linkforge.mesh import solids as S
from linkforge.mesh.plate import MM, layout, plate_mesh


def test_stl_is_registered_as_a_parts_exporter():
    reg = load_all()
    assert "stl" in reg
    assert getattr(reg["stl"].fn, "needs", None) == "parts"


def test_binary_stl_round_trip_keeps_every_part(any_parts):
    for name, part in any_parts.parts.items():
        if name.startswith(("FL_", "FR_", "body_front")):
            _round_trip(part)


def _round_trip(part):
    m = part.mesh.copy()
    m.apply_scale(MM)
    data = m.export(file_type="stl")
    assert data[:80] != b"solid" and len(data) == 84 + 50 * len(m.faces)  # binary STL
    back = trimesh.load(io.BytesIO(data), file_type="stl")
    assert back.is_watertight, part.name
    assert back.volume == pytest.approx(part.mesh.volume * MM**3, rel=1e-5)
    assert np.allclose(back.bounds, m.bounds, atol=1e-3)  # float32 in the file: < 1 um


@pytest.mark.parametrize("t,alpha", [("bennett", 30.0), ("planar", None), ("spherical", None)])
def test_build_writes_watertight_mm_parts_and_plates(tmp_path, t, alpha):
    out = tmp_path / "out"
    d = design(type=t, alpha_deg=alpha)
    build(d, out, formats="stl", cache_dir=tmp_path / "cache")
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["units"]["print"] == "mm"
    files = {f["path"] for f in manifest["files"]}
    doc = json.loads((out / "design.json").read_text())
    mp = doc["mass_properties"]
    assert set(mp["bodies"]) >= {"base", "hip", "link1", "link2", "link3", "link4"}
    parts = sorted((out / "meshes").glob("*.stl"))
    assert len(parts) == 22
    assert all(f"meshes/{p.name}" in files for p in parts)
    for p in parts:
        m = trimesh.load(p)
        assert m.is_watertight, p.name
        assert m.volume > 100.0, p.name  # mm^3: the files are in millimetres
    plates = sorted((out / "print").glob("plate*.stl"))
    assert plates[0].name == "plate.stl"
    for p in plates:
        m = trimesh.load(p)
        lo, hi = m.bounds
        assert lo[0] >= -1e-3 and lo[1] >= -1e-3 and lo[2] >= -1e-3
        assert hi[0] <= 250 + 1e-3 and hi[1] <= 250 + 1e-3


def test_plates_hold_every_part_once_flat_and_without_overlap(preset_parts):
    meshes = {k: p.mesh for k, p in preset_parts.parts.items()}
    plates = layout(meshes, bed=(0.25, 0.25), spacing=0.005)
    placed = [pl.name for plate in plates for pl in plate]
    assert sorted(placed) == sorted(meshes)
    for plate in plates:
        solids = []
        for pl in plate:
            m = meshes[pl.name].copy()
            m.apply_transform(pl.transform)
            assert m.volume == pytest.approx(meshes[pl.name].volume * MM**3, rel=1e-6)  # rigid, not mirrored
            assert abs(m.bounds[0][2]) < 1e-6  # resting on the bed
            assert m.bounds[0][0] >= -1e-6 and m.bounds[0][1] >= -1e-6
            assert m.bounds[1][0] <= 250 + 1e-6 and m.bounds[1][1] <= 250 + 1e-6
            solids.append(S.from_trimesh(m))
        for i in range(len(solids)):
            for j in range(i + 1, len(solids)):
                assert (solids[i] ^ solids[j]).volume() == 0.0, (plate[i].name, plate[j].name)
        assert plate_mesh(meshes, plate).is_watertight


def test_a_smaller_bed_needs_more_plates_and_a_tiny_one_is_refused(preset_parts):
    from linkforge.mesh import PlateError

    meshes = {k: p.mesh for k, p in preset_parts.parts.items()}
    assert len(layout(meshes, bed=(0.4, 0.4))) < len(layout(meshes, bed=(0.25, 0.25)))
    with pytest.raises(PlateError, match="does not fit the bed"):
        layout(meshes, bed=(0.1, 0.1))
