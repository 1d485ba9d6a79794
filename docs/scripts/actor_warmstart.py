"""A warm-start weights file from a shipped TorchScript actor (policy.pt) and a fresh run's critic.

The shipped bennett-wheel folder has no weights.pt (examples/policies/README.md), so
`linkforge train --init-from` cannot start from it. This writes OUT/weights.pt with the TorchScript
policy's actor (its observation normaliser included) and the critic of SEED_RUN's newest checkpoint
(a one-iteration run of the same config: the right shapes, an untrained value function), the
critic's normaliser taken from the actor's:

    linkforge train --limb bennett-wheel --terrain rough --iterations 1 --save-interval 1 --envs 64 --out runs/wheel_seed
    .venv/bin/python docs/scripts/actor_warmstart.py examples/policies/bennett-wheel/policy.pt runs/wheel_seed runs/wheel_ws
    linkforge train --limb bennett-wheel --terrain rough --init-from runs/wheel_ws ...
"""

from __future__ import annotations

import sys
from pathlib import Path

import torch

from linkforge.rl.checkpoints import latest_checkpoint
from linkforge.rl.warmstart import WEIGHTS, weights_only


def main(policy_pt: str, seed_run: str, out: str) -> None:
    actor = torch.jit.load(policy_pt, map_location="cpu").state_dict()
    seed = weights_only(torch.load(latest_checkpoint(Path(seed_run)), map_location="cpu", weights_only=False))
    a = dict(seed["actor_state_dict"])
    for k, v in actor.items():
        assert k in a and a[k].shape == v.shape, (k, tuple(v.shape))
        a[k] = v.clone()
    c = dict(seed["critic_state_dict"])
    for k in ("obs_normalizer._mean", "obs_normalizer._var", "obs_normalizer._std", "obs_normalizer.count"):
        c[k] = actor[k].clone()
    seed.update(actor_state_dict=a, critic_state_dict=c, iter=0, total_steps=0)
    Path(out).mkdir(parents=True, exist_ok=True)
    torch.save(seed, Path(out) / WEIGHTS)
    print(f"wrote {Path(out) / WEIGHTS}: actor from {policy_pt}, critic from {seed_run}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
