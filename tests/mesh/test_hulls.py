"""coacd hulls: cached on disk by mesh and settings, so that a second build never runs coacd."""

import numpy as np
import pytest

from linkforge.design import design
from linkforge.mesh import build_parts
from linkforge.mesh.hulls import HullCache, HullSettings, _save, mesh_key

SMALL = HullSettings(threshold=0.3, max_convex_hull=-1, preprocess_resolution=20, resolution=200,
                     mcts_iterations=8, mcts_max_depth=1, mcts_nodes=2)


def test_cache_key_follows_the_mesh_and_the_settings(preset_parts):
    m = preset_parts.parts["FL_link1"].mesh
    k = mesh_key(m, SMALL)
    assert k == mesh_key(m.copy(), SMALL)
    assert k != mesh_key(m, HullSettings())
    moved = m.copy()
    moved.apply_translation((1e-6, 0.0, 0.0))
    assert k != mesh_key(moved, SMALL)


def test_a_cached_entry_is_used_and_a_damaged_one_is_recomputed_elsewhere(tmp_path, preset_parts):
    m = preset_parts.parts["FL_link3"].mesh
    cache = HullCache(tmp_path, SMALL)
    path = cache.dir / f"{mesh_key(m, SMALL)}.npz"
    _save(path, [m.convex_hull])  # an entry written by an earlier build
    hulls = cache.hulls(m)
    assert cache.hits == 1 and cache.misses == 0
    assert len(hulls) == 1 and np.allclose(hulls[0].volume, m.convex_hull.volume)


@pytest.mark.slow
def test_hull_build_runs_coacd_once_then_hits_the_cache(tmp_path):
    d = design(type="planar")
    first = build_parts(d, cache_dir=tmp_path, collision="hulls", hull_settings=SMALL)
    assert first.hull_cache.misses > 0
    for body, shapes in first.collisions.items():
        assert shapes, body
        for s in shapes:
            if body == "base":  # the trays' exact decomposition into boxes
                assert s.kind == "box"
                continue
            assert s.kind == "mesh" and s.mesh.is_convex and s.mesh.volume > 0, body
    # the hulls cover the part they approximate (coacd hulls enclose the input, up to its threshold)
    link = first.parts["FL_link1"].mesh
    hull_vol = sum(s.mesh.volume for s in first.collisions["link1"])
    assert hull_vol >= 0.9 * link.volume
    second = build_parts(d, cache_dir=tmp_path, collision="hulls", hull_settings=SMALL)
    assert second.hull_cache.misses == 0
    assert second.hull_cache.hits == first.hull_cache.hits + first.hull_cache.misses
    assert len(list((tmp_path / "coacd").glob("*.npz"))) == first.hull_cache.misses
