"""The env's per-physics-step PD law and motor envelope run on whatever arrays the backend hands out
(`Backend.arrays()`): numpy views on the CPU backend, torch tensors on the others (MuJoCo Warp). Both
paths are the same arithmetic: the CPU backend driven through its torch views steps exactly as through
its numpy views."""

import torch

from linkforge.rl.backends.base import Backend
from linkforge.rl.config import load_config
from linkforge.rl.env import LinkforgeEnv, _BackendOps


def _run(robot_cache, limb, torch_path: bool, steps=15):
    env = LinkforgeEnv(load_config(limb, {"env": {"num_envs": 3, "nthread": 1}}), cache_dir=robot_cache)
    try:
        if torch_path:  # the base class's arrays(): the backend's torch views, as a GPU backend gives them
            env.backend.arrays = lambda: Backend.arrays(env.backend)
            env._ops = _BackendOps(env)
        assert env._ops.numpy is not torch_path
        env.reset()
        g = torch.Generator().manual_seed(1)
        out = []
        for _ in range(steps):
            obs, rew, done, _ = env.step(torch.randn(3, env.num_actions, generator=g) * 0.5)
            out.append((obs["policy"].clone(), rew.clone(), env.energy_step.clone(), env.motor_torque.clone()))
        return out
    finally:
        env.close()


def test_torch_and_numpy_paths_step_alike(robot_cache):
    for limb in ("bennett", "bennett-wheel"):  # the wheel-leg robot takes the wheels' velocity branch
        a, b = _run(robot_cache, limb, False), _run(robot_cache, limb, True)
        for x, y in zip(a, b, strict=True):
            for u, v in zip(x, y, strict=True):
                torch.testing.assert_close(u, v, rtol=0, atol=1e-6)
