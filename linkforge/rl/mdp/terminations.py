"""Termination terms and their manager: when an episode ends.

A termination term is `f(env, params) -> (N,) bool`. Terms declared time_out end the episode
without a fall (PPO bootstraps them: rsl_rl's `time_outs`); the others are falls. A robot whose
physics went wrong is reset by the env itself (it is not part of the MDP).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from linkforge.rl.mdp.terms import Registry, resolve_params

TERMINATIONS = Registry("termination")
termination = TERMINATIONS.register


@termination(when=lambda env: bool(env.cfg["termination"]["base_contact"]))
def base_contact(env, p):
    """The base touches anything."""
    return env.base_contact


@termination(params=("termination.max_tilt_cos",))
def bad_orientation(env, p):
    """The body's up axis is within acos(max_tilt_cos) of horizontal."""
    return env.projected_gravity[:, 2] > -float(p["max_tilt_cos"])


@termination(params=("termination.min_base_height",))
def base_too_low(env, p):
    """The base is closer than min_base_height to the ground under it."""
    return (env.base_pos[:, 2] - env.ground_under_base) < float(p["min_base_height"])


@termination(time_out=True)
def time_out(env, p):
    """The episode reached env.episode_length_s."""
    return env.episode_length_buf >= env.max_episode_length


@dataclass(frozen=True)
class TerminationTerm:
    """A termination term as a config builds it: function, parameters, and whether it is a time-out."""

    name: str
    func: object
    params: dict
    time_out: bool = False


class TerminationManager:
    def __init__(self, env):
        self.terms = [TerminationTerm(d.name, d.func, resolve_params(env.cfg, d.params),
                                      bool(d.meta.get("time_out", False)))
                      for d in TERMINATIONS if d.active(env)]

    def compute(self, env) -> tuple[torch.Tensor, torch.Tensor]:
        """(fallen, timed out), (N,) bool each."""
        fallen = torch.zeros(env.num_envs, dtype=torch.bool, device=env.device)
        timed_out = torch.zeros_like(fallen)
        for t in self.terms:
            if t.time_out:
                timed_out |= t.func(env, t.params)
            else:
                fallen |= t.func(env, t.params)
        return fallen, timed_out
