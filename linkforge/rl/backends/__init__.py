"""Physics backends behind one small interface (`base.Backend`): native MuJoCo on the CPU and MuJoCo Warp."""

from __future__ import annotations

from linkforge.rl.config import ConfigError


def make_backend(name: str, models, nworld: int, device: str = "cpu", nthread: int = 0):
    """models: the compiled MjModel variants (index 0 is the nominal one)."""
    if name == "mujoco":
        from linkforge.rl.backends.mujoco_cpu import MujocoCPU

        if device not in ("cpu",) and not str(device).startswith("cpu"):
            raise ConfigError(f"device = {device!r} is invalid for backend mujoco: it steps on the CPU (use --device cpu)")
        return MujocoCPU(models, nworld, nthread=nthread)
    if name == "warp":
        from linkforge.rl.backends.warp import WarpBackend

        return WarpBackend(models, nworld, device=device)
    raise ConfigError(f"backend = {name!r} is unknown: choose one of mujoco, warp")
