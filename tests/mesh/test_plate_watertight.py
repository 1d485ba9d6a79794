"""Every STL a build writes is watertight when read back (trimesh), for every limb type and the
wheel-leg variant, and the parts on each plate keep a gap of >= 2 mm (a slicer would fuse parts
that touch)."""

from __future__ import annotations

import pytest
import shapely
import trimesh

from linkforge.build import build
from linkforge.design import design
from linkforge.mesh.plate import MIN_GAP, MM, layout

VARIANTS = [("bennett", False), ("planar", False), ("spherical", False), ("bennett", True)]


@pytest.mark.slow
@pytest.mark.parametrize("limb,wheel", VARIANTS, ids=[f"{t}{'-wheel' if w else ''}" for t, w in VARIANTS])
def test_every_written_stl_is_watertight(tmp_path, limb, wheel):
    out = tmp_path / "b"
    build(design(type=limb, wheel=wheel), out, formats="stl")
    stls = sorted(out.rglob("*.stl"))
    assert any(p.parent.name == "print" for p in stls) and any(p.parent.name == "meshes" for p in stls)
    bad = [str(p.relative_to(out)) for p in stls if not trimesh.load(p, file_type="stl").is_watertight]
    assert bad == [], bad


@pytest.mark.slow
@pytest.mark.parametrize("limb,wheel", VARIANTS, ids=[f"{t}{'-wheel' if w else ''}" for t, w in VARIANTS])
def test_parts_on_a_plate_keep_a_gap(limb, wheel):
    from linkforge.mesh import build_parts

    parts = build_parts(design(type=limb, wheel=wheel))
    meshes = {k: p.mesh for k, p in parts.parts.items()}
    for plate in layout(meshes, bed=parts.settings.bed, spacing=parts.settings.plate_spacing):
        # the outlines on the bed are a lower bound of the 3D distance between the parts
        outlines = []
        for p in plate:
            v = meshes[p.name].vertices @ p.transform[:3, :3].T + p.transform[:3, 3]
            outlines.append((p.name, shapely.convex_hull(shapely.MultiPoint(v[:, :2]))))
        for i, (a, fa) in enumerate(outlines):
            for b, fb in outlines[i + 1:]:
                assert fa.distance(fb) >= MIN_GAP * MM - 1e-6, (a, b, fa.distance(fb))


def test_a_gap_below_two_millimetres_is_refused():
    from linkforge.mesh.errors import PlateError

    box = trimesh.creation.box((0.01, 0.01, 0.01))
    with pytest.raises(PlateError, match="at least 2 mm"):
        layout({"a": box, "b": box}, spacing=0.001)
