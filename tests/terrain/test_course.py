"""The traverse course: block lengths, slope rate, plateau heights, the rough surface and its seed."""

import numpy as np
import pytest

from linkforge.terrain import TerrainError, build
from linkforge.terrain.course import COURSE_SEED, Block, CourseSpec, build_course, course_rng, heights_sha256


def test_paper_blocks_lengths_and_names():
    spec = CourseSpec()
    assert [b.kind for b in spec.blocks] == ["flat", "flat", "slope", "rough_slope"]
    assert [b.length for b in spec.blocks] == [6.0] * 4
    assert spec.length == 24.0
    np.testing.assert_allclose(spec.edges, [0, 6, 12, 18, 24])
    assert spec.block_names == ["flat_1", "flat_2", "slope", "rough_slope"]
    np.testing.assert_array_equal(spec.block_of([-0.5, 0.0, 5.99, 6.0, 17.9, 18.1, 24.0]), [-1, 0, 0, 1, 2, 3, 4])


def test_slope_rate_and_plateaus():
    spec = CourseSpec()
    slope, rough = spec.blocks[2], spec.blocks[3]
    assert slope.plateau_length == pytest.approx(2.0)  # the paper's "plateau of 2 meters"
    assert slope.height == pytest.approx(0.5)
    assert rough.height == pytest.approx(0.625)  # "a higher plateau at 0.625 meters"
    x = np.linspace(12.0, 24.0, 1201)
    h = spec.profile(x)
    assert h[(x >= 14.0) & (x <= 16.0)] == pytest.approx(0.5)
    assert h[(x >= 20.5) & (x <= 21.5)] == pytest.approx(0.625)
    # the ramps rise and fall at the rate 0.25 and nowhere is steeper
    grad = np.gradient(h, x)
    up = (x > 12.1) & (x < 13.9)
    down = (x > 16.1) & (x < 17.9)
    assert grad[up] == pytest.approx(0.25)
    assert grad[down] == pytest.approx(-0.25)
    assert np.abs(grad).max() <= 0.25 + 1e-9
    assert spec.profile(np.array([0.0, 3.0, 11.99, 24.0])) == pytest.approx(0.0)


def test_heightfield_matches_the_profile_and_is_uniform_across_except_noise():
    spec = CourseSpec()
    m = build_course(spec)
    assert m.heights.shape == (len(m.x), len(m.y))
    assert m.x[0] == pytest.approx(-spec.run_up) and m.x[-1] == pytest.approx(spec.length + spec.run_out)
    assert m.y[0] == pytest.approx(-spec.width / 2) and m.y[-1] == pytest.approx(spec.width / 2)
    smooth = m.x < 18.0 - 1e-9
    # smooth blocks: every row across the course is the same height, equal to the profile
    np.testing.assert_allclose(m.heights[smooth], np.repeat(spec.profile(m.x[smooth])[:, None], len(m.y), 1))
    rough = (m.x > 18.0 + 1e-9) & (m.x < 24.0 - 1e-9)
    dev = m.heights[rough] - spec.profile(m.x[rough])[:, None]
    assert np.abs(dev).max() <= spec.noise + 1e-9
    assert dev.std() > spec.noise / 5  # the surface is uneven
    plateau = (m.x >= 20.5) & (m.x <= 21.5)
    assert m.heights[plateau].mean() == pytest.approx(0.625, abs=0.01)
    assert m.height_at(15.0, 0.3) == pytest.approx(0.5)


def test_seed_changes_only_the_rough_block():
    a = build_course(CourseSpec(seed=1))
    b = build_course(CourseSpec(seed=1))
    c = build_course(CourseSpec(seed=2))
    np.testing.assert_array_equal(a.heights, b.heights)
    assert heights_sha256(a) == heights_sha256(b) != heights_sha256(c)
    rough = a.x >= 18.0 - 1e-9  # the rough block, its start line included
    assert not np.array_equal(a.heights[rough], c.heights[rough])
    np.testing.assert_array_equal(a.heights[~rough], c.heights[~rough])
    assert CourseSpec().seed == COURSE_SEED


def test_course_stream_is_not_a_training_stream():
    """Course seed N draws other numbers than numpy's default_rng(N), which the training grids use."""
    for seed in (0, 1, 7, 12345):
        assert not np.array_equal(course_rng(seed).random(16), np.random.default_rng(seed).random(16))
        np.testing.assert_array_equal(course_rng(seed).random(4), course_rng(seed).random(4))
    for bad in (-1, 1.5):
        with pytest.raises(TerrainError, match="course seed"):
            CourseSpec(seed=bad)


@pytest.mark.parametrize("kw", [dict(kind="stairs"), dict(kind="slope", rate=0.25, height=1.0),
                                dict(kind="slope", rate=0.0, height=0.5), dict(kind="flat", length=0.0)])
def test_bad_blocks_refused(kw):
    with pytest.raises(TerrainError):
        Block(**kw)


@pytest.mark.parametrize("direction", ["forward", "sideways"])
def test_env_terrain_lies_along_the_walking_direction(direction):
    from linkforge.bench.records import course_frame

    m = build_course(CourseSpec())
    t = build("course", direction=direction)  # the registry's course is the committed one
    rng = np.random.default_rng(0)
    s = rng.uniform(-0.5, 25.0, 200)
    lat = rng.uniform(-4.5, 4.5, 200)
    world = np.stack([s, lat], 1) if direction == "forward" else np.stack([-lat, s], 1)
    s2, lat2 = course_frame(world, direction)
    np.testing.assert_allclose(np.stack([s2, lat2], 1), np.stack([s, lat], 1), atol=1e-12)
    got = t.height_at(world[:, 0], world[:, 1])
    want = np.array([m.height_at(a, b) for a, b in zip(s, lat, strict=False)])
    np.testing.assert_allclose(got, want, atol=1e-9)
    assert t.spawn.shape == (1, 1, 3) and t.spawn[0, 0, 2] == 0.0


def test_env_terrain_lookups_off_the_map_stay_in_bounds():
    import torch

    from linkforge.terrain.course import to_terrain

    m = build_course(CourseSpec())
    t = to_terrain(m, "sideways")
    far = torch.tensor([-50.0, 50.0, 7.999, 8.0, 8.00001], dtype=torch.float32)
    h = t.height_at(far, torch.zeros(5, dtype=torch.float32))
    assert torch.isfinite(h).all()
    h = t.height_at(torch.zeros(2), torch.tensor([-40.0, 100.0]))
    assert torch.all(h == 0)
    assert np.isfinite(t.height_at(np.array([99.0]), np.array([-99.0]))).all()
