"""The interface every physics backend implements.

A backend owns `nworld` copies of one compiled robot-in-scene model and steps them together. Its
state is exposed as torch tensors (views where the backend allows): qpos (nworld, nq),
qvel (nworld, nv), sensordata (nworld, nsensordata). `step(ctrl)` advances every world by one
physics step with the given actuator controls (here: joint torques). `set_state(ids, qpos, qvel)`
overwrites some worlds. `unstable()` flags worlds whose last step went wrong (NaN, a MuJoCo reset).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import torch


class Backend(ABC):
    nworld: int
    qpos: torch.Tensor
    qvel: torch.Tensor
    sensordata: torch.Tensor
    device: torch.device

    @abstractmethod
    def step(self, ctrl) -> None:
        """ctrl: (nworld, nu), a torch tensor, or an array of the kind arrays() returns."""

    def arrays(self):
        """(qpos, qvel) of the current state in the backend's own array type, for code that runs every
        physics step (the env's PD law): torch tensors here; a backend may give numpy views instead."""
        return self.qpos, self.qvel

    @abstractmethod
    def set_state(self, ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None: ...

    def set_variant(self, ids: torch.Tensor, variant: torch.Tensor) -> None:  # noqa: B027
        """Give some worlds another model variant (domain randomization); default: ignored."""

    @abstractmethod
    def unstable(self) -> torch.Tensor: ...

    def forward(self) -> None:  # noqa: B027
        """Recompute sensors for the current state without stepping (after a reset)."""

    def close(self) -> None:  # noqa: B027
        """Release threads and device memory."""
