"""Terrain pieces: boxes where the ground is planar, heightfield patches where it is rough.

The course's flat blocks and smooth ramps are boxes (one contact per foot wherever it lands), its rough
block a heightfield; what MuJoCo collides with is what Terrain.height_at (the height scan) says.
"""

import mujoco
import numpy as np
import pytest

from linkforge.rl.scene import add_ground
from linkforge.terrain import Terrain, TerrainError
from linkforge.terrain.course import CourseSpec, build_course, to_terrain
from linkforge.terrain.pieces import Patch, Ramp


def _compiled(terrain):
    spec = mujoco.MjSpec()
    add_ground(spec, terrain)
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return m, d


def _ray_z(m, d, x, y):
    gid = np.zeros(1, dtype=np.int32)
    return 5.0 - mujoco.mj_ray(m, d, np.array([x, y, 5.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, gid), gid[0]


@pytest.mark.parametrize("direction", ["forward", "sideways"])
def test_course_pieces_collide_where_the_height_scan_says(direction):
    course = build_course()
    t = to_terrain(course, direction)
    kinds = {type(p) for p in t.pieces}
    assert kinds == {Ramp, Patch}
    m, d = _compiled(t)
    # the same samples as one heightfield: the pieces must be the same surface, only collided differently
    m1, d1 = _compiled(Terrain(heights=t.heights, horizontal_scale=t.horizontal_scale, origin=t.origin))
    types = set(m.geom_type)
    assert mujoco.mjtGeom.mjGEOM_BOX in types and mujoco.mjtGeom.mjGEOM_HFIELD in types
    rng = np.random.default_rng(0)
    rough = course.spec.edges[3], course.spec.edges[4]
    worst_smooth = worst_same = 0.0
    for _ in range(400):
        s, lat = rng.uniform(-2.9, 26.9), rng.uniform(-7.9, 7.9)
        x, y = (s, lat) if direction == "forward" else (-lat, s)
        z, gid = _ray_z(m, d, x, y)
        worst_same = max(worst_same, abs(z - _ray_z(m1, d1, x, y)[0]))
        is_box = m.geom_type[gid] == mujoco.mjtGeom.mjGEOM_BOX
        if rough[0] - 0.1 <= s <= rough[1] + 0.1:
            assert not is_box
        else:
            assert is_box, (s, lat)
            worst_smooth = max(worst_smooth, abs(z - float(t.height_at(np.array(x), np.array(y)))))
    assert worst_smooth < 1e-6  # a box is the planar ground exactly, as the height scan has it
    assert worst_same < 1e-6


def test_a_foot_gets_one_contact_on_the_flat_block_wherever_it_lands():
    """On one heightfield of the course a sphere on a grid vertex gets 6 contacts; on the box, 1."""
    t_pieces = to_terrain(build_course(), "forward")
    t_hfield = Terrain(heights=t_pieces.heights, horizontal_scale=t_pieces.horizontal_scale,
                       origin=t_pieces.origin, spawn=t_pieces.spawn)
    counts = {}
    for name, t in (("pieces", t_pieces), ("hfield", t_hfield)):
        spec = mujoco.MjSpec()
        add_ground(spec, t)
        b = spec.worldbody.add_body(name="foot")
        b.add_freejoint()
        b.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.015, 0, 0])
        m = spec.compile()
        seen = []
        for x, y in ((5.0, 0.0), (5.05, 0.0), (5.03, 0.02), (5.07, 0.04)):  # vertex, edge, faces
            d = mujoco.MjData(m)
            d.qpos[:3] = [x, y, 0.0149]
            mujoco.mj_forward(m, d)
            seen.append(d.ncon)
        counts[name] = seen
    assert counts["pieces"] == [1, 1, 1, 1]
    assert max(counts["hfield"]) > 1  # what the pieces are for


def test_pieces_must_cover_the_grid_and_meet_its_heights():
    h = np.zeros((11, 6))
    h[6:] = 0.3
    with pytest.raises(TerrainError, match="uncovered"):
        Terrain(heights=h, horizontal_scale=0.1, pieces=(Ramp(0.0, 0.5, 0.0, 0.5),))
    with pytest.raises(TerrainError, match="off the terrain's heights"):
        Terrain(heights=h, horizontal_scale=0.1, pieces=(Ramp(0.0, 1.0, 0.0, 0.5),))
    t = Terrain(heights=h, horizontal_scale=0.1, pieces=(Ramp(0.0, 0.5, 0.0, 0.5), Patch(5, 10, 0, 5)))
    m, _ = _compiled(t)
    assert m.ngeom == 2
    with pytest.raises(TerrainError, match="leave the"):
        Terrain(heights=h, horizontal_scale=0.1, pieces=(Patch(0, 11, 0, 5),))


def test_a_course_without_noise_is_boxes_only():
    t = to_terrain(build_course(CourseSpec(noise=0.0)), "sideways")
    assert all(isinstance(p, Ramp) for p in t.pieces)
    m, _ = _compiled(t)
    assert {int(g) for g in m.geom_type} == {int(mujoco.mjtGeom.mjGEOM_BOX)}


@pytest.mark.parametrize("direction", ["forward", "sideways"])
def test_pieces_of_a_course_off_the_grid(direction):
    """Block edges and ramp ends between samples, another sampling: the pieces still cover the samples
    exactly and collide where one heightfield of them would, but for the cells around a ramp's end
    that falls between samples, where the box keeps the true corner that the heightfield cuts."""
    from linkforge.terrain.course import Block

    spec = CourseSpec(blocks=(Block("flat", length=3.33), Block("rough_slope", length=5.55, rate=0.3, height=0.4),
                              Block("slope", length=4.44, rate=0.37, height=0.5), Block("flat", length=2.0)),
                      horizontal_scale=0.07, width=6.0, noise_cell=0.21, seed=3)
    t = to_terrain(build_course(spec), direction)  # check_pieces runs in Terrain
    m, d = _compiled(t)
    m1, d1 = _compiled(Terrain(heights=t.heights, horizontal_scale=t.horizontal_scale, origin=t.origin))
    rng = np.random.default_rng(1)
    ex, ey = t.extent
    diff = []
    for _ in range(300):
        x, y = t.origin[0] + rng.uniform(0.01, ex - 0.01), t.origin[1] + rng.uniform(0.01, ey - 0.01)
        diff.append(abs(_ray_z(m, d, x, y)[0] - _ray_z(m1, d1, x, y)[0]))
    diff = np.array(diff)
    # a corner cut over one cell: at most (change of slope) x (cell) / 4 = 0.37 x 0.07 / 4 = 6.5 mm
    assert diff.max() < 0.0065
    assert np.mean(diff < 1e-6) > 0.9  # everywhere else the same surface
