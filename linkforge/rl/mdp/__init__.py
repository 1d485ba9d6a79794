"""The MDP as declared terms (in the manner of mjlab's and Isaac Lab's managers).

One module per kind of term: `rewards`, `observations`, `terminations`, `events` (domain
randomization, reset state, pushes) and `curriculum`. Each holds its term functions, registered
with their declaration beside them (the config keys they take, their scale and noise, when they are
on), and the manager that builds the active terms from a training config and calls them for the
env (linkforge/rl/env.py). `terms` has what every kind shares; `state` the robots' state the terms read
(one immutable RobotState per step); `actuators` the actuator term (actions to motor inputs, and what the
motors did).

A new reward or observation is one function here plus one entry in linkforge/rl/config.py DEFAULTS
(a reward's default weight in rewards.scales; an observation's place in observations.terms).
"""

from linkforge.rl.mdp.curriculum import CURRICULA
from linkforge.rl.mdp.events import EVENTS
from linkforge.rl.mdp.observations import OBSERVATIONS
from linkforge.rl.mdp.rewards import REWARDS
from linkforge.rl.mdp.terminations import TERMINATIONS

REGISTRIES = {r.kind: r for r in (REWARDS, OBSERVATIONS, TERMINATIONS, EVENTS, CURRICULA)}

__all__ = ["CURRICULA", "EVENTS", "OBSERVATIONS", "REGISTRIES", "REWARDS", "TERMINATIONS"]
