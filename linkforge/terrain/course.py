"""The paper's traverse course (Results, Fig. 4A-B): heights on a grid, collided as boxes where planar.

Four 6 m blocks along the walking direction (world +x): flat, flat, a smooth slope, a rough slope;
uniform across the course (world y) except for the rough block's random surface.

How the paper's words become numbers (paper.tex, "Comparing Limb Morphology"): "The sloping terrain
has a rate of 0.25 and a plateau of 2 meters. The rough terrain ... a randomly uneven surface and a
higher plateau at 0.625 meters." A 2 m *high* plateau cannot be reached at rate 0.25 inside a 6 m
block (it needs 8 m), so the 2 m is the plateau's length: each sloped block is a ridge, up at the
rate, a plateau, down at the rate (the cross-section of a legged_gym pyramid slope, whose terrain
the paper trained on). The smooth block: 2 m up to 0.5 m, a 2 m plateau, 2 m down. The rough block
is "higher": 2.5 m up to 0.625 m (exactly the legged_gym rough slope at slope 0.25), a 1 m plateau,
2.5 m down, plus uniform noise of +-0.05 m (legged_gym's rough-slope noise) on a 0.2 m grid,
interpolated to the heightfield resolution. All of it is configurable through `CourseSpec`.

The simulator gets the course as pieces (`course_pieces`, linkforge.terrain.pieces): one box per planar
stretch (run-up, flat blocks, the smooth block's ramps and plateau, run-out) and a heightfield only
over each rough block, so a foot on flat ground or a smooth ramp gets one contact wherever it lands.

The course is a test terrain, held out from training: its rough surface is drawn from its own
random stream (`course_rng`: the course seed together with a tag no training terrain uses), so no
training seed can reproduce it, and the committed seed `COURSE_SEED` is what `linkforge bench
traverse` uses unless `--course-seed` says otherwise. The training terrains are in
`linkforge.terrain.grid`; tests/terrain/test_held_out.py checks that none of them contains the course.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from linkforge.terrain.heightfield import Terrain, TerrainError

BLOCK_KINDS = ("flat", "slope", "rough_slope")
COURSE_SEED = 0  # the committed course: the seed of its rough block's surface
# Tags the course's random stream (numpy SeedSequence spawn key), so that course seed N and the
# training terrains' seed N (numpy's default_rng(N)) draw from independent streams.
COURSE_STREAM = 0x434F5253  # "CORS"


def course_rng(seed: int) -> np.random.Generator:
    """The random stream of the course's rough surface for `seed` (never a training terrain's)."""
    if int(seed) != seed or seed < 0:
        raise TerrainError(f"course seed = {seed!r} is invalid: it must be an integer >= 0")
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(COURSE_STREAM,)))


@dataclass(frozen=True)
class Block:
    """One block of the course: `kind`, its `length` along the course, and for sloped kinds the
    ramp `rate` (rise over run) and the plateau `height`; ramps go up, the plateau, ramps down."""

    kind: str
    length: float = 6.0
    rate: float = 0.0
    height: float = 0.0

    def __post_init__(self):
        if self.kind not in BLOCK_KINDS:
            raise TerrainError(f"block kind = {self.kind!r} is unknown: choose one of {', '.join(BLOCK_KINDS)}")
        if not (math.isfinite(self.length) and self.length > 0):
            raise TerrainError(f"block length = {self.length!r} m is invalid: it must be > 0 m")
        if self.kind != "flat":
            if not (math.isfinite(self.rate) and self.rate > 0):
                raise TerrainError(f"{self.kind} rate = {self.rate!r} is invalid: it must be > 0")
            if not (math.isfinite(self.height) and self.height > 0):
                raise TerrainError(f"{self.kind} height = {self.height!r} m is invalid: it must be > 0 m")
            if self.plateau_length < -1e-9:
                raise TerrainError(
                    f"{self.kind} height = {self.height:g} m at rate {self.rate:g} needs two ramps of "
                    f"{self.ramp_length:g} m, longer than the block ({self.length:g} m)"
                )

    @property
    def ramp_length(self) -> float:
        return self.height / self.rate if self.kind != "flat" else 0.0

    @property
    def plateau_length(self) -> float:
        return self.length - 2.0 * self.ramp_length if self.kind != "flat" else self.length

    def profile(self, s: np.ndarray) -> np.ndarray:
        """Height of the smooth profile at distance s (m) from the block's start (no noise)."""
        s = np.asarray(s, dtype=float)
        if self.kind == "flat":
            return np.zeros_like(s)
        up = self.rate * s
        down = self.rate * (self.length - s)
        return np.clip(np.minimum(np.minimum(up, down), self.height), 0.0, None)


def paper_blocks() -> tuple[Block, ...]:
    return (
        Block("flat"),
        Block("flat"),
        Block("slope", rate=0.25, height=0.5),  # 2 m plateau
        Block("rough_slope", rate=0.25, height=0.625),  # 1 m plateau, +-0.05 m noise
    )


@dataclass(frozen=True)
class CourseSpec:
    """The course and its heightfield sampling. Distances in metres.

    `run_up` flat ground lies behind the start line, `run_out` after the finish; `width` is the
    course's extent across (centred on y = 0). The robots start at (0, 0) on the start line.
    """

    blocks: tuple[Block, ...] = field(default_factory=paper_blocks)
    width: float = 16.0
    run_up: float = 3.0
    run_out: float = 3.0
    horizontal_scale: float = 0.1
    vertical_scale: float = 0.005
    noise: float = 0.05
    noise_cell: float = 0.2
    seed: int = COURSE_SEED

    def __post_init__(self):
        if not (isinstance(self.seed, int | np.integer) and self.seed >= 0):
            raise TerrainError(f"course seed = {self.seed!r} is invalid: it must be an integer >= 0")
        if not self.blocks:
            raise TerrainError("course blocks = () is invalid: a course needs at least one block")
        for name in ("width", "horizontal_scale"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise TerrainError(f"course {name} = {v!r} m is invalid: it must be > 0 m")
        for name in ("run_up", "run_out", "noise", "vertical_scale"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise TerrainError(f"course {name} = {v!r} m is invalid: it must be >= 0 m")
        if not (self.noise_cell >= self.horizontal_scale):
            raise TerrainError(
                f"course noise_cell = {self.noise_cell!r} m is invalid: it must be >= horizontal_scale "
                f"({self.horizontal_scale} m)"
            )

    @property
    def length(self) -> float:
        """Length of the blocks together (the task distance)."""
        return float(sum(b.length for b in self.blocks))

    @property
    def edges(self) -> np.ndarray:
        """Block boundaries along the course, from 0 (start line) to `length` (finish)."""
        return np.concatenate([[0.0], np.cumsum([b.length for b in self.blocks])])

    @property
    def block_names(self) -> list[str]:
        """Unique names: flat_1, flat_2, slope, rough_slope for the paper's course."""
        counts: dict[str, int] = {}
        for b in self.blocks:
            counts[b.kind] = counts.get(b.kind, 0) + 1
        seen: dict[str, int] = {}
        names = []
        for b in self.blocks:
            seen[b.kind] = seen.get(b.kind, 0) + 1
            names.append(f"{b.kind}_{seen[b.kind]}" if counts[b.kind] > 1 else b.kind)
        return names

    def profile(self, x: np.ndarray) -> np.ndarray:
        """Smooth height (no noise) at course coordinate x (0 = start line)."""
        x = np.asarray(x, dtype=float)
        h = np.zeros_like(x)
        e = self.edges
        for b, lo in zip(self.blocks, e[:-1], strict=False):
            inside = (x >= lo) & (x <= lo + b.length)
            h = np.where(inside, np.maximum(h, b.profile(x - lo)), h)
        return h

    def block_of(self, x: np.ndarray) -> np.ndarray:
        """Index of the block at course coordinate x; -1 before the start, len(blocks) past the end."""
        x = np.asarray(x, dtype=float)
        idx = np.searchsorted(self.edges, x, side="right") - 1
        return np.where(x >= self.length, len(self.blocks), idx)


@dataclass(frozen=True)
class CourseMap:
    """The sampled course: heights[i, j] at x = origin[0] + i*hs, y = origin[1] + j*hs (metres)."""

    spec: CourseSpec
    heights: np.ndarray
    origin: tuple[float, float]
    start: tuple[float, float, float]

    @property
    def horizontal_scale(self) -> float:
        return self.spec.horizontal_scale

    @property
    def x(self) -> np.ndarray:
        return self.origin[0] + np.arange(self.heights.shape[0]) * self.spec.horizontal_scale

    @property
    def y(self) -> np.ndarray:
        return self.origin[1] + np.arange(self.heights.shape[1]) * self.spec.horizontal_scale

    def height_at(self, x: float, y: float) -> float:
        """Bilinear height of the sampled map at world (x, y)."""
        from scipy.interpolate import RegularGridInterpolator

        f = RegularGridInterpolator((self.x, self.y), self.heights, bounds_error=False, fill_value=0.0)
        return float(f([[x, y]])[0])


def build_course(spec: CourseSpec | None = None) -> CourseMap:
    """Sample the course on its grid; the rough block's noise comes from `course_rng(spec.seed)`."""
    spec = spec or CourseSpec()
    hs = spec.horizontal_scale
    nx = int(round((spec.run_up + spec.length + spec.run_out) / hs)) + 1
    ny = int(round(spec.width / hs)) + 1
    x = -spec.run_up + np.arange(nx) * hs
    y = -spec.width / 2.0 + np.arange(ny) * hs
    h = np.repeat(spec.profile(x)[:, None], ny, axis=1)
    rng = course_rng(spec.seed)
    e = spec.edges
    for b, lo in zip(spec.blocks, e[:-1], strict=False):
        if b.kind != "rough_slope" or spec.noise == 0:
            continue
        # legged_gym's random_uniform_terrain: uniform heights on a coarse grid, interpolated.
        cx = lo + np.arange(int(math.ceil(b.length / spec.noise_cell)) + 2) * spec.noise_cell
        cy = y[0] + np.arange(int(math.ceil(spec.width / spec.noise_cell)) + 2) * spec.noise_cell
        coarse = rng.uniform(-spec.noise, spec.noise, size=(len(cx), len(cy)))
        if spec.vertical_scale > 0:
            coarse = np.round(coarse / spec.vertical_scale) * spec.vertical_scale
        from scipy.interpolate import RegularGridInterpolator

        f = RegularGridInterpolator((cx, cy), coarse, bounds_error=False, fill_value=None)
        sel = (x >= lo) & (x <= lo + b.length)
        X, Y = np.meshgrid(x[sel], y, indexing="ij")
        h[sel] += f(np.stack([X.ravel(), Y.ravel()], axis=1)).reshape(X.shape)
    h = np.maximum(h, 0.0)
    return CourseMap(spec=spec, heights=h, origin=(float(x[0]), float(y[0])), start=(0.0, 0.0, 0.0))


def to_terrain(course: CourseMap, direction: str = "forward") -> Terrain:
    """The course as the RL env's `Terrain`, laid along world +x (forward) or world +y (sideways).

    The robots start at the world origin facing +x either way; walking sideways (commanded +vy,
    to the robot's left) they traverse the course along +y. One spawn point: the start line.
    """
    hs = course.horizontal_scale
    h = course.heights
    x0, y0 = course.origin  # course frame: progress, lateral
    if direction == "forward":
        heights, origin = h, (x0, y0)
    elif direction == "sideways":
        # world x = -lateral, world y = progress
        heights = h[:, ::-1].T
        origin = (-(y0 + (h.shape[1] - 1) * hs), x0)
    else:
        raise TerrainError(f"direction = {direction!r} is unknown: choose forward or sideways")
    spawn = np.array([[[0.0, 0.0, float(course.height_at(0.0, 0.0))]]])
    return Terrain(heights=np.ascontiguousarray(heights), horizontal_scale=hs, origin=origin, spawn=spawn,
                   tile_size=course.spec.length, tile_types=("course",), name=f"course_{direction}",
                   pieces=course_pieces(course, direction))


def course_pieces(course: CourseMap, direction: str = "forward") -> tuple:
    """The course as boxes where it is planar (run-up, flat blocks, the smooth block's ramps and plateau,
    run-out) and one heightfield per rough block (its ramps and noise): linkforge.terrain.pieces."""
    from linkforge.terrain.pieces import Patch, Ramp

    spec, hs = course.spec, course.horizontal_scale
    x0, l0 = course.origin
    nx, ny = course.heights.shape
    s_end, l_end = x0 + (nx - 1) * hs, l0 + (ny - 1) * hs
    rough = [(lo, lo + b.length) for b, lo in zip(spec.blocks, spec.edges[:-1], strict=False)
             if b.kind == "rough_slope" and spec.noise > 0]
    # the smooth profile's kinks along the course, and the rough blocks' ends, one sample further out: the
    # noise starts at the block's edge, so the heightfield keeps the cell that ramps from the smooth
    # ground up to the first noisy sample (as in one heightfield of the whole course)
    cuts = {x0, s_end}
    for b, lo in zip(spec.blocks, spec.edges[:-1], strict=False):
        if b.kind != "flat":
            cuts |= {lo, lo + b.ramp_length, lo + b.length - b.ramp_length, lo + b.length}
    spans = []
    for a, c in rough:
        ia, ic = int(math.floor((a - x0) / hs + 1e-9)), int(math.ceil((c - x0) / hs - 1e-9))
        ia, ic = max(ia - 1, 0), min(ic + 1, nx - 1)
        spans.append((ia, ic))
        cuts |= {x0 + ia * hs, x0 + ic * hs}
    cuts = sorted(c for c in cuts if x0 - 1e-9 <= c <= s_end + 1e-9)
    strips = []  # (s0, s1, h0, h1) outside the rough spans, merged where the slope carries on
    for a, c in zip(cuts[:-1], cuts[1:], strict=False):
        mid = (a + c) / 2
        if c - a < 1e-9 or any(x0 + ia * hs <= mid <= x0 + ic * hs for ia, ic in spans):
            continue
        ha, hc = float(spec.profile(np.array(a))), float(spec.profile(np.array(c)))
        if strips and abs(strips[-1][1] - a) < 1e-9:
            s0, _, h0, h1 = strips[-1]
            if abs((hc - ha) / (c - a) - (h1 - h0) / (a - s0)) < 1e-9:
                strips[-1] = (s0, c, h0, hc)
                continue
        strips.append((a, c, ha, hc))
    pieces = []
    for s0, s1, h0, h1 in strips:  # course frame (progress s, lateral l) to the world frame of to_terrain
        if direction == "forward":
            pieces.append(Ramp(float(s0), float(s1), float(l0), float(l_end), h0, h1, "x"))
        else:
            pieces.append(Ramp(-float(l_end), -float(l0), float(s0), float(s1), h0, h1, "y"))
    for ia, ic in spans:
        pieces.append(Patch(ia, ic, 0, ny - 1) if direction == "forward" else Patch(0, ny - 1, ia, ic))
    return tuple(pieces)


def heights_sha256(course: CourseMap) -> str:
    """A fingerprint of the sampled course (its heights as float64), for the benchmark's records."""
    import hashlib

    return hashlib.sha256(np.ascontiguousarray(course.heights, dtype="<f8").tobytes()).hexdigest()
