"""The wheel-leg benchmark's test tiles (paper, Results, "Learning Wheel-Legged Overconstrained
Locomotion"): one legged_gym tile of each kind, centred on the world origin inside a flat border.

The robots start on the tile's central platform and are commanded outward. Slopes and stairs-up are
pits the robot climbs out of; stairs-down is a pyramid it descends. The tiles come from the same
generators as the training grids (`linkforge.terrain.tiles`), as in the paper, which trained and
tested the wheel-leg robot on legged_gym's terrain kinds.
"""

from __future__ import annotations

import numpy as np

from linkforge.terrain.heightfield import Terrain, TerrainError
from linkforge.terrain.tiles import (
    DEFAULT_TILE_PARAMS,
    discrete_obstacles,
    pyramid_slope,
    pyramid_stairs,
    quantize,
    random_uniform,
)

WHEEL_TILES = ("flat", "discrete", "rough_slope", "slope", "stairs_down", "stairs_up")


def wheel_terrain(kind: str, difficulty: float = 0.4, tile: float = 8.0, border: float = 4.0,
                  horizontal_scale: float = 0.1, seed: int = 0) -> Terrain:
    """One test tile of `kind` centred on the world origin."""
    if kind not in WHEEL_TILES:
        raise TerrainError(f"terrain = {kind!r} is unknown: choose from {', '.join(WHEEL_TILES)}")
    if not (0.0 <= difficulty <= 1.0):
        raise TerrainError(f"difficulty = {difficulty!r} is invalid: it must lie in [0, 1]")
    p = DEFAULT_TILE_PARAMS
    hs = horizontal_scale
    n = int(round(tile / hs))
    rng = np.random.default_rng(seed)
    slope = p["slope"] * difficulty
    step_h = p["step_height"][0] + p["step_height"][1] * difficulty
    if kind == "flat":
        t = np.zeros((n, n))
    elif kind in ("slope", "rough_slope"):
        t = pyramid_slope(n, hs, -slope, p["platform"])  # a pit: walking outward climbs
        if kind == "rough_slope":
            t = t + random_uniform(n, hs, rng, -p["rough_noise"], p["rough_noise"], p["vertical_scale"])
    elif kind == "stairs_up":
        t = pyramid_stairs(n, hs, p["step_width"], -step_h, p["platform"])
    elif kind == "stairs_down":
        t = pyramid_stairs(n, hs, p["step_width"], step_h, p["platform"])
    else:
        hmax = p["discrete_height"][0] + p["discrete_height"][1] * difficulty
        t = discrete_obstacles(n, hs, rng, hmax, p["discrete_size"][0], p["discrete_size"][1],
                               p["discrete_rects"], p["platform"])
    b = int(round(border / hs))
    # the border continues the tile's outer edge height so that leaving the tile is no cliff
    h = quantize(np.pad(t, b, mode="edge"), p["vertical_scale"])
    origin = (-(b + n / 2) * hs, -(b + n / 2) * hs)
    ter = Terrain(heights=h, horizontal_scale=hs, origin=origin, spawn=np.zeros((1, 1, 3)), tile_size=tile,
                  tile_types=(kind,), name=f"wheel_{kind}")
    ter.spawn[0, 0, 2] = float(ter.height_at(np.array(0.0), np.array(0.0)))
    return ter
