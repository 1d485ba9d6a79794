"""Make a part mesh survive the trip through a binary STL file (float32 millimetres).

Booleans can leave topologically distinct vertices nanometres apart; float32 coordinates in the
file merge them and the mesh read back is no longer manifold. Quantising to the file's precision
first, merging and dropping the collapsed triangles gives the mesh the file will hold.
"""

from __future__ import annotations

import numpy as np
import trimesh

from linkforge.mesh.errors import MeshError

FILE_SCALE = 1000.0  # the STL files are in millimetres


def stl_safe(mesh: trimesh.Trimesh, name: str = "part") -> trimesh.Trimesh:
    q = np.float32(mesh.vertices * FILE_SCALE)
    if len(np.unique(q, axis=0)) == len(q):
        return mesh
    uniq, inv = np.unique(q, axis=0, return_inverse=True)
    faces = inv.reshape(-1)[mesh.faces]
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    # keep the original (float64) coordinates of one representative per merged group
    rep = np.zeros(len(uniq), dtype=np.int64)
    rep[inv.reshape(-1)] = np.arange(len(q))
    out = trimesh.Trimesh(vertices=mesh.vertices[rep], faces=faces[keep], process=False)
    out.remove_unreferenced_vertices()
    if not out.is_watertight or not out.is_winding_consistent:
        # a pinch (two sheets meeting at a vertex): separate the sheets again by faces
        raise MeshError(f"part {name} does not survive float32 STL coordinates: nanometre features at "
                        f"{mesh.vertices[rep][0].round(4).tolist()} m")
    return out
