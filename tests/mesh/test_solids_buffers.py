"""Meshes handed out by the mesher own their arrays: a view onto manifold3d's (nanobind's) buffer keeps the
Mesh64 alive as long as the Trimesh, and Mesh64s still alive at interpreter exit make nanobind print a leak
report at the end of every test run."""

import manifold3d as mf
import numpy as np

from linkforge.mesh.solids import to_trimesh


def _owner(a):
    while isinstance(a, np.ndarray) and a.base is not None:
        a = a.base
    return a


def test_to_trimesh_copies_out_of_manifold_buffers():
    mesh = to_trimesh(mf.Manifold.cube((0.01, 0.02, 0.03), center=True))
    assert mesh.is_watertight and abs(mesh.volume - 6e-6) < 1e-12
    for arr in (mesh.vertices, mesh.faces):
        assert isinstance(_owner(np.asarray(arr)), np.ndarray), f"{type(_owner(arr))} keeps manifold3d's buffer alive"
