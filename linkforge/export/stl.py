"""STL for printing: one binary STL per part in meshes/ and the print plates in print/, in mm."""

from __future__ import annotations

import logging
from pathlib import Path

from linkforge.export.registry import register

log = logging.getLogger(__name__)
MM = 1000.0


def _stl_bytes(mesh) -> bytes:
    return mesh.export(file_type="stl")


@register("stl", "binary STL of every printable part (meshes/, mm) and print plates (print/plate*.stl)")
def export_stl(ctx, out: Path) -> list[Path]:
    from linkforge.mesh.plate import layout, plate_mesh, plate_names

    parts = ctx.parts
    out = Path(out)
    (out / "meshes").mkdir(parents=True, exist_ok=True)
    (out / "print").mkdir(parents=True, exist_ok=True)
    written = []
    for name, part in parts.parts.items():
        m = part.mesh.copy()
        m.apply_scale(MM)
        path = out / "meshes" / f"{name}.stl"
        path.write_bytes(_stl_bytes(m))
        written.append(path)
    meshes = {k: p.mesh for k, p in parts.parts.items()}
    st = parts.settings
    plates = layout(meshes, bed=st.bed, spacing=st.plate_spacing)
    for fname, plate in zip(plate_names(len(plates)), plates, strict=True):
        path = out / "print" / fname
        path.write_bytes(_stl_bytes(plate_mesh(meshes, plate)))
        written.append(path)
    log.info("stl: %d parts on %d plate(s)", len(parts.parts), len(plates))
    return written


export_stl.needs = "parts"
