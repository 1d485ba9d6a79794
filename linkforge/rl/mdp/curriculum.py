"""Curriculum terms and their manager: what changes with the robots' progress, at reset.

A curriculum term is `f(env, ids, params)` for the robots being reset, called before their new
state is drawn (so a new terrain level takes effect in the same reset).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from linkforge.rl.mdp.terms import Registry, resolve_params
from linkforge.terrain.grid import update_levels

CURRICULA = Registry("curriculum")
curriculum = CURRICULA.register


def _terrain_has_levels(env) -> bool:
    T = env.terrain
    return bool(env.cfg["terrain"]["curriculum"]) and not T.flat and T.levels > 1


@curriculum(when=_terrain_has_levels)
def terrain_levels(env, ids, p):
    """legged_gym's: up a level after walking more than half a tile, down after walking less than
    half the commanded distance, past the top level to a random level."""
    dist = torch.norm(env.base_pos[ids, :2] - env.spawn_xy[ids], dim=1)
    cmd_dist = torch.norm(env.commands.commands[ids, :2], dim=1) * env.max_episode_length * env.dt
    env.levels[ids] = update_levels(env.levels[ids], dist, cmd_dist, env.terrain.tile_size, env.terrain.levels,
                                    env.gen)


@dataclass(frozen=True)
class CurriculumTerm:
    name: str
    func: object
    params: dict


class CurriculumManager:
    def __init__(self, env):
        self.terms = [CurriculumTerm(d.name, d.func, resolve_params(env.cfg, d.params))
                      for d in CURRICULA if d.active(env)]

    def on_reset(self, env, ids: torch.Tensor) -> None:
        for t in self.terms:
            t.func(env, ids, t.params)
