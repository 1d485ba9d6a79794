"""Terrain the legged_gym way: a grid of tiles, rows = difficulty levels, columns = terrain types.

A `Terrain` is a plain height array in metres (``heights[i, j]`` is the ground height at
``x = origin[0] + i * horizontal_scale``, ``y = origin[1] + j * horizontal_scale``) plus one spawn
point per tile. The env turns it into a MuJoCo heightfield and samples heights around each robot
from the same array, so what the policy perceives is what the simulator collides with.

Anyone can build a Terrain by hand (the benchmark's traverse course does) and pass it to the env.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from linkforge.errors import LinkforgeError

TERRAIN_TYPES = ("smooth_slope", "rough_slope", "stairs_up", "stairs_down", "discrete")
DEFAULT_PROPORTIONS = (0.1, 0.1, 0.35, 0.25, 0.2)


class TerrainError(LinkforgeError, ValueError):
    """A terrain parameter is invalid."""


@dataclass
class Terrain:
    """Ground heights on a regular grid, and where robots start.

    heights: (nx, ny) metres. spawn: (levels, types, 3) world points at the tile centres (z = ground).
    tile_types: the type name of each column. A flat terrain has ``heights is None`` (a plane).
    """

    heights: np.ndarray | None
    horizontal_scale: float = 0.1
    origin: tuple[float, float] = (0.0, 0.0)
    spawn: np.ndarray = field(default_factory=lambda: np.zeros((1, 1, 3)))
    tile_size: float = 8.0
    tile_types: tuple[str, ...] = ("flat",)
    name: str = "custom"

    def __post_init__(self):
        if self.heights is not None:
            self.heights = np.asarray(self.heights, dtype=np.float64)
            if self.heights.ndim != 2 or min(self.heights.shape) < 2:
                raise TerrainError(f"heights shape = {self.heights.shape} is invalid: need a 2-D array of at least 2 x 2")
            if not np.all(np.isfinite(self.heights)):
                raise TerrainError("heights contain NaN or inf: every cell must be a finite height in metres")
        if not self.horizontal_scale > 0:
            raise TerrainError(f"horizontal_scale = {self.horizontal_scale!r} is invalid: must be > 0 m")
        self.spawn = np.asarray(self.spawn, dtype=np.float64)
        if self.spawn.ndim == 2:
            self.spawn = self.spawn[None]
        if self.spawn.ndim != 3 or self.spawn.shape[-1] != 3:
            raise TerrainError(f"spawn shape = {self.spawn.shape} is invalid: need (levels, types, 3)")

    @property
    def flat(self) -> bool:
        return self.heights is None

    @property
    def levels(self) -> int:
        return self.spawn.shape[0]

    @property
    def types(self) -> int:
        return self.spawn.shape[1]

    @property
    def extent(self) -> tuple[float, float]:
        """Size of the height grid in metres (x, y)."""
        if self.heights is None:
            return (0.0, 0.0)
        nx, ny = self.heights.shape
        return ((nx - 1) * self.horizontal_scale, (ny - 1) * self.horizontal_scale)

    def height_at(self, x, y):
        """Bilinear ground height at world points; works on numpy arrays or torch tensors."""
        if self.heights is None:
            return x * 0.0
        try:
            import torch
        except ImportError:  # pragma: no cover
            torch = None
        if torch is not None and isinstance(x, torch.Tensor):
            hmap = _torch_heights(self, x.device)
            fx = (x - self.origin[0]) / self.horizontal_scale
            fy = (y - self.origin[1]) / self.horizontal_scale
            nx, ny = hmap.shape
            fx = fx.clamp(0, nx - 1.000001)
            fy = fy.clamp(0, ny - 1.000001)
            # clamp the cell index too: in float32 nx - 1.000001 rounds to nx - 1 for large maps
            i0 = fx.floor().long().clamp(0, nx - 2)
            j0 = fy.floor().long().clamp(0, ny - 2)
            tx = (fx - i0).to(hmap.dtype)
            ty = (fy - j0).to(hmap.dtype)
            h00 = hmap[i0, j0]
            h10 = hmap[i0 + 1, j0]
            h01 = hmap[i0, j0 + 1]
            h11 = hmap[i0 + 1, j0 + 1]
            out = h00 * (1 - tx) * (1 - ty) + h10 * tx * (1 - ty) + h01 * (1 - tx) * ty + h11 * tx * ty
            return out.to(x.dtype)
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        nx, ny = self.heights.shape
        fx = np.clip((x - self.origin[0]) / self.horizontal_scale, 0, nx - 1.000001)
        fy = np.clip((y - self.origin[1]) / self.horizontal_scale, 0, ny - 1.000001)
        i0 = np.clip(np.floor(fx).astype(int), 0, nx - 2)
        j0 = np.clip(np.floor(fy).astype(int), 0, ny - 2)
        tx, ty = fx - i0, fy - j0
        h = self.heights
        return (h[i0, j0] * (1 - tx) * (1 - ty) + h[i0 + 1, j0] * tx * (1 - ty)
                + h[i0, j0 + 1] * (1 - tx) * ty + h[i0 + 1, j0 + 1] * tx * ty)


_TORCH_CACHE: dict = {}


def _torch_heights(terrain: Terrain, device):
    import torch

    key = (id(terrain), str(device))
    hit = _TORCH_CACHE.get(key)
    if hit is None or hit[0] is not terrain.heights:
        hit = (terrain.heights, torch.as_tensor(terrain.heights, dtype=torch.float32, device=device))
        _TORCH_CACHE[key] = hit
    return hit[1]


def flat_terrain(levels: int = 1) -> Terrain:
    """A plane: every robot starts at the origin (each robot lives in its own physics world)."""
    return Terrain(heights=None, spawn=np.zeros((levels, 1, 3)), tile_types=("flat",), name="flat")


# --- tile generators (legged_gym / isaacgym terrain_utils, in metres) -------------------------------

def _quantize(h: np.ndarray, vertical_scale: float) -> np.ndarray:
    return np.round(h / vertical_scale) * vertical_scale


def pyramid_slope(n: int, hs: float, slope: float, platform: float) -> np.ndarray:
    """A pyramid rising (slope > 0) or sinking (slope < 0) toward a flat platform at the centre."""
    c = n // 2
    idx = np.arange(n)
    r = (c - np.abs(c - idx)) / c
    max_h = slope * hs * (n / 2)
    h = max_h * r[:, None] * r[None, :]
    p = int(platform / hs / 2)
    corner = h[c - p, c - p]
    return np.clip(h, min(corner, 0.0), max(corner, 0.0))


def random_uniform(n: int, hs: float, rng: np.random.Generator, lo: float, hi: float, step: float,
                   downsample: float = 0.2) -> np.ndarray:
    """Uniform noise in [lo, hi] on a coarser grid, bilinearly upsampled (isaacgym random_uniform)."""
    m = max(2, int(round(n * hs / downsample)))
    levels = np.arange(lo, hi + step / 2, step)
    coarse = rng.choice(levels, size=(m, m))
    src = np.linspace(0, m - 1, n)
    i0 = np.clip(np.floor(src).astype(int), 0, m - 2)
    t = src - i0
    rows = coarse[i0] * (1 - t)[:, None] + coarse[i0 + 1] * t[:, None]
    return rows[:, i0] * (1 - t)[None, :] + rows[:, i0 + 1] * t[None, :]


def pyramid_stairs(n: int, hs: float, step_width: float, step_height: float, platform: float) -> np.ndarray:
    """Concentric steps: positive step_height climbs toward the centre, negative descends into a pit."""
    h = np.zeros((n, n))
    w = max(1, int(step_width / hs))
    p = int(platform / hs)
    lo, hi, height = 0, n, 0.0
    while hi - lo > p:
        lo += w
        hi -= w
        if hi <= lo:
            break
        height += step_height
        h[lo:hi, lo:hi] = height
    return h


def discrete_obstacles(n: int, hs: float, rng: np.random.Generator, max_height: float, min_size: float,
                       max_size: float, num_rects: int, platform: float) -> np.ndarray:
    """Random boxes of height +-max_height and +-max_height/2, a flat platform at the centre."""
    h = np.zeros((n, n))
    sizes = np.arange(int(min_size / hs), max(int(min_size / hs) + 1, int(max_size / hs)), 4)
    heights = np.array([-max_height, -max_height / 2, max_height / 2, max_height])
    for _ in range(num_rects):
        wi, wj = rng.choice(sizes), rng.choice(sizes)
        si = rng.choice(np.arange(0, max(1, n - wi), 4))
        sj = rng.choice(np.arange(0, max(1, n - wj), 4))
        h[si:si + wi, sj:sj + wj] = rng.choice(heights)
    p = int(platform / hs)
    a = (n - p) // 2
    h[a:a + p, a:a + p] = 0.0
    return h


def tile_type_of(column: int, columns: int, proportions=DEFAULT_PROPORTIONS) -> str:
    """The terrain type of a column: legged_gym's choice = column / columns against cumulative proportions."""
    cum = np.cumsum(proportions) / np.sum(proportions)
    choice = column / columns + 0.001
    for name, edge in zip(TERRAIN_TYPES, cum, strict=True):
        if choice < edge:
            return name
    return TERRAIN_TYPES[-1]


def make_tile(kind: str, difficulty: float, n: int, hs: float, rng: np.random.Generator, p: dict) -> np.ndarray:
    """One tile of the given type at difficulty in [0, 1] (legged_gym's formulas, scales in `p`)."""
    slope = p["slope"] * difficulty
    if kind in ("smooth_slope", "rough_slope"):
        # Half the slope tiles go down toward the centre (legged_gym inverts them).
        sign = -1.0 if rng.random() < 0.5 else 1.0
        h = pyramid_slope(n, hs, sign * slope, p["platform"])
        if kind == "rough_slope":
            h = h + random_uniform(n, hs, rng, -p["rough_noise"], p["rough_noise"], p["vertical_scale"])
        return h
    step_h = p["step_height"][0] + p["step_height"][1] * difficulty
    if kind == "stairs_up":
        # The robot starts in the pit at the centre and climbs out (legged_gym's negative step).
        return pyramid_stairs(n, hs, p["step_width"], -step_h, p["platform"])
    if kind == "stairs_down":
        return pyramid_stairs(n, hs, p["step_width"], step_h, p["platform"])
    if kind == "discrete":
        hmax = p["discrete_height"][0] + p["discrete_height"][1] * difficulty
        return discrete_obstacles(n, hs, rng, hmax, p["discrete_size"][0], p["discrete_size"][1],
                                  p["discrete_rects"], p["platform"])
    if kind == "flat":
        return np.zeros((n, n))
    raise TerrainError(f"terrain type = {kind!r} is unknown: choose one of {', '.join(TERRAIN_TYPES + ('flat',))}")


DEFAULT_TILE_PARAMS = {
    "slope": 0.4,  # legged_gym: slope = 0.4 * difficulty
    "platform": 3.0,  # m
    "rough_noise": 0.05,  # m, +- uniform
    "vertical_scale": 0.005,  # m
    "step_width": 0.31,  # m
    "step_height": (0.05, 0.18),  # m, 0.05 + 0.18 d
    "discrete_height": (0.05, 0.2),  # m, 0.05 + 0.2 d
    "discrete_size": (1.0, 2.0),  # m
    "discrete_rects": 20,
}


def generate(levels: int = 5, columns: int = 20, tile_size: float = 8.0, horizontal_scale: float = 0.1,
             proportions=DEFAULT_PROPORTIONS, border: float = 4.0, seed: int = 0,
             params: dict | None = None, difficulty_scale: float = 1.0) -> Terrain:
    """A legged_gym-style curriculum terrain: `levels` rows of rising difficulty x `columns` types.

    difficulty of row r is r / levels (legged_gym), times `difficulty_scale` (a small robot can
    ask for gentler terrain without changing the shape of the curriculum).
    """
    for name, v in (("levels", levels), ("columns", columns)):
        if int(v) != v or v < 1:
            raise TerrainError(f"{name} = {v!r} is invalid: must be an integer >= 1")
    if not tile_size > 1.0:
        raise TerrainError(f"tile_size = {tile_size!r} is invalid: must be > 1 m")
    if len(proportions) != len(TERRAIN_TYPES) or min(proportions) < 0 or sum(proportions) <= 0:
        raise TerrainError(f"proportions = {tuple(proportions)} is invalid: need {len(TERRAIN_TYPES)} non-negative weights "
                           f"for {', '.join(TERRAIN_TYPES)}")
    p = dict(DEFAULT_TILE_PARAMS, **(params or {}))
    rng = np.random.default_rng(seed)
    hs = horizontal_scale
    n = int(round(tile_size / hs))
    b = int(round(border / hs))
    heights = np.zeros((2 * b + levels * n + 1, 2 * b + columns * n + 1))
    spawn = np.zeros((levels, columns, 3))
    types = tuple(tile_type_of(c, columns, proportions) for c in range(columns))
    for r in range(levels):
        diff = r / levels * difficulty_scale
        for c in range(columns):
            tile = make_tile(types[c], diff, n, hs, rng, p)
            i0, j0 = b + r * n, b + c * n
            heights[i0:i0 + n, j0:j0 + n] = tile
    heights = _quantize(heights, p["vertical_scale"])
    t = Terrain(heights=heights, horizontal_scale=hs, origin=(-b * hs, -b * hs), spawn=spawn,
                tile_size=tile_size, tile_types=types, name="rough")
    for r in range(levels):
        for c in range(columns):
            x, y = (r + 0.5) * tile_size, (c + 0.5) * tile_size
            spawn[r, c] = (x, y, float(t.height_at(np.array(x), np.array(y))))
    t.spawn = spawn
    return t


def update_levels(levels, distance, command_distance, tile_size: float, max_level: int, rng):
    """legged_gym's curriculum for the robots being reset (numpy or torch, same shapes).

    Up a level after walking more than half a tile; down after walking less than half the commanded
    distance; past the top level a robot goes to a random level. Returns the new levels.
    """
    try:
        import torch

        is_torch = isinstance(levels, torch.Tensor)
    except ImportError:  # pragma: no cover
        is_torch = False
    up = distance > tile_size / 2
    down = (distance < command_distance * 0.5) & ~up
    if is_torch:
        new = levels + up.long() - down.long()
        rand = torch.randint(0, max_level, new.shape, device=new.device, generator=rng) if max_level > 0 else new * 0
        return torch.where(new >= max_level, rand, new.clamp(min=0))
    new = levels + up.astype(int) - down.astype(int)
    rand = rng.integers(0, max(max_level, 1), size=new.shape)
    return np.where(new >= max_level, rand, np.clip(new, 0, None))
