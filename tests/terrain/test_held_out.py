"""The benchmark is never the training set: no registered training terrain, at any seed of a
sample, contains the course's rough surface (or a patch of it), laid forward or sideways.

The search: the discrete Laplacian of a height map removes flat ground and constant ramps and
leaves the rough surface; patches of the course's Laplacian are slid over every training
terrain's Laplacian in all 8 orientations (forward, sideways, mirrored) and the best normalized
cross-correlation is kept. A copy scores 1; independent noise scores well under 0.5. The positive
controls show the search finds the course where it is (the old `terrain = "traverse"`, a course
pasted into a grid) and tells one course seed from another.
"""

import numpy as np
import pytest
from scipy import fft

from linkforge.terrain import build, get, names
from linkforge.terrain.course import COURSE_SEED, CourseSpec, build_course, to_terrain

SEEDS = tuple(sorted({0, 1, 2, 42, 2**31 - 1, COURSE_SEED}))
COURSE_SEEDS = (COURSE_SEED, 1, 2)  # the committed course and the held-out robustness seeds
COPY, INDEPENDENT = 0.99, 0.6


def _laplacian(h: np.ndarray) -> np.ndarray:
    return 4 * h[1:-1, 1:-1] - h[:-2, 1:-1] - h[2:, 1:-1] - h[1:-1, :-2] - h[1:-1, 2:]


def _course_patches(seed: int) -> list[np.ndarray]:
    """2 m x 6 m patches of the course's rough surface (Laplacian): one on its up ramp, one on its
    down ramp (the ramps' kinks left out), on either half of the course's width."""
    m = build_course(CourseSpec(seed=seed))
    lap = _laplacian(m.heights)
    x, y = m.x[1:-1], m.y[1:-1]
    out = []
    for x0, y0 in ((18.3, -6.5), (21.6, 0.5)):
        i, j = np.searchsorted(x, x0 - 1e-9), np.searchsorted(y, y0 - 1e-9)
        out.append(lap[i:i + 20, j:j + 60])
    return out


def _orientations(p: np.ndarray) -> list[np.ndarray]:
    return [np.rot90(q, k) for q in (p, p.T) for k in range(4)]


def best_match(patches: list[np.ndarray], heights: np.ndarray) -> float:
    """Highest normalized cross-correlation of any patch, in any orientation, at any place of the
    Laplacian of `heights` (windows far flatter than the patch are no copy and are skipped)."""
    img = _laplacian(np.asarray(heights, dtype=float))
    ii = np.pad(np.cumsum(np.cumsum(img, 0), 1), ((1, 0), (1, 0)))
    ii2 = np.pad(np.cumsum(np.cumsum(img * img, 0), 1), ((1, 0), (1, 0)))
    temps = [t for p in patches for t in _orientations(p)]
    shape = [fft.next_fast_len(img.shape[k] + max(t.shape[k] for t in temps) - 1) for k in (0, 1)]
    F = fft.rfft2(img.astype(np.float32), shape)
    windows: dict = {}  # (a, b) -> (sum, variance) of every a x b window
    best = -1.0
    for t in temps:
        a, b = t.shape
        if img.shape[0] < a or img.shape[1] < b:
            continue
        if (a, b) not in windows:
            s1 = ii[a:, b:] - ii[:-a, b:] - ii[a:, :-b] + ii[:-a, :-b]
            s2 = ii2[a:, b:] - ii2[:-a, b:] - ii2[a:, :-b] + ii2[:-a, :-b]
            windows[a, b] = np.maximum(s2 - s1 * s1 / (a * b), 0.0)
        var = windows[a, b]
        t = t - t.mean()
        tn = np.linalg.norm(t)
        ok = var > (0.1 * tn) ** 2
        if not ok.any():
            continue
        kern = fft.rfft2(t[::-1, ::-1].astype(np.float32), shape)
        corr = fft.irfft2(F * kern, shape)[a - 1:img.shape[0], b - 1:img.shape[1]]
        best = max(best, float((corr[ok] / (tn * np.sqrt(var[ok]))).max()))
    return best


def _training_maps():
    """(label, heights) of every registered training terrain at every sampled seed."""
    for name in names("train"):
        kind = get(name)
        if "seed" not in kind.params:
            t = build(name)
            if t.heights is not None:
                yield name, t.heights
            continue
        for seed in SEEDS:
            yield f"{name} seed {seed}", build(name, seed=seed).heights
    # the GPU study preset's larger grid
    for seed in (0, 1):
        yield f"rough 10 levels seed {seed}", build("rough", levels=10, seed=seed).heights


@pytest.fixture(scope="module")
def patches():
    return {s: _course_patches(s) for s in COURSE_SEEDS}


def test_the_search_finds_the_course_where_it_is(patches):
    p = patches[COURSE_SEED]
    # what `terrain = "traverse"` trained on: the course itself, either way round
    for d in ("forward", "sideways"):
        assert best_match(p, to_terrain(build_course(), d).heights) > COPY
    # the course pasted into a training grid, raised by 0.3 m: still found
    grid = build("course-types", levels=4, columns=3).heights.copy()
    c = build_course().heights[::-1, :]
    grid[10:10 + c.shape[0], 20:20 + c.shape[1]] = c + 0.3
    assert best_match(p, grid) > COPY
    # another course seed is another surface
    assert best_match(p, build_course(CourseSpec(seed=1)).heights) < INDEPENDENT
    assert best_match(patches[1], build_course(CourseSpec(seed=2)).heights) < INDEPENDENT


@pytest.mark.slow
def test_no_training_terrain_reproduces_the_course(patches):
    assert set(names("train")) >= {"flat", "rough", "course-types"} and not set(names("train")) & set(names("test"))
    every = [q for s in COURSE_SEEDS for q in patches[s]]
    scores = {label: best_match(every, h) for label, h in _training_maps()}
    worst = max(scores, key=scores.get)
    assert scores[worst] < INDEPENDENT, f"{worst} matches the course's rough surface: {scores[worst]:.2f}"
