"""Native MuJoCo on the CPU: every world stepped by `mujoco.rollout` on a thread pool.

One MjData per thread, one state row per world; a physics step for all worlds is one rollout call
(nstep = 1, so torques can be recomputed from the new state every physics step), with no Python loop
over robots. Domain randomization passes a per-world list of model variants (same size signature).

`qpos`, `qvel`, `sensordata` are float64 torch views of the current state rows. Sensor values are
those MuJoCo computed during the last step (the standard one-step lag of `mj_step`'s sensors).
"""

from __future__ import annotations

import os

import mujoco
import numpy as np
import torch
from mujoco import rollout

from linkforge.rl.backends.base import Backend

SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS


def state_layout(m: mujoco.MjModel) -> dict[str, slice]:
    """Where time, qpos and qvel sit in a FULLPHYSICS state row (bit order, checked with mj_stateSize)."""
    S = mujoco.mjtState
    t = mujoco.mj_stateSize(m, S.mjSTATE_TIME)
    q = mujoco.mj_stateSize(m, S.mjSTATE_QPOS)
    v = mujoco.mj_stateSize(m, S.mjSTATE_QVEL)
    return {"time": slice(0, t), "qpos": slice(t, t + q), "qvel": slice(t + q, t + q + v)}


class MujocoCPU(Backend):
    def __init__(self, models, nworld: int, nthread: int = 0):
        self.models = list(models) if isinstance(models, (list, tuple)) else [models]
        m = self.models[0]
        self.m = m
        self.nworld = int(nworld)
        self.nthread = int(nthread) if nthread else (os.cpu_count() or 1)
        self.nthread = max(1, min(self.nthread, self.nworld))
        self.device = torch.device("cpu")
        self.datas = [mujoco.MjData(mm) for mm in [m] * self.nthread]
        self.pool = rollout.Rollout(nthread=self.nthread if self.nthread > 1 else 0)
        self.nstate = mujoco.mj_stateSize(m, SPEC)
        self.lay = state_layout(m)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        row = np.zeros(self.nstate)
        mujoco.mj_getState(m, d, row, SPEC)
        row[self.lay["time"]] = 1.0  # a MuJoCo auto-reset (bad state) sets time to 0: that is how we see it
        self._row0 = row
        self._buf = [np.tile(row, (self.nworld, 1, 1)), np.tile(row, (self.nworld, 1, 1))]
        self._cur = 0
        self._sens = np.zeros((self.nworld, 1, m.nsensordata))
        self._ctrl = np.zeros((self.nworld, 1, m.nu))
        self._variant = np.zeros(self.nworld, dtype=np.int64)
        self._model_list = [m] * self.nworld
        self._bad = np.zeros(self.nworld, dtype=bool)
        self._bind()

    def _bind(self):
        st = self._buf[self._cur][:, 0, :]
        self._state = st
        self.qpos = torch.from_numpy(st[:, self.lay["qpos"]])
        self.qvel = torch.from_numpy(st[:, self.lay["qvel"]])
        self.time = torch.from_numpy(st[:, self.lay["time"]])[:, 0]
        self.sensordata = torch.from_numpy(self._sens[:, 0, :])

    def set_variant(self, ids, variant):
        ids = np.asarray(ids.cpu() if isinstance(ids, torch.Tensor) else ids)
        var = np.asarray(variant.cpu() if isinstance(variant, torch.Tensor) else variant)
        self._variant[ids] = var
        for i, v in zip(ids.tolist(), var.tolist(), strict=True):
            self._model_list[i] = self.models[v]

    def arrays(self):
        """numpy views of the current state rows (what the torch views share)."""
        return self._state[:, self.lay["qpos"]], self._state[:, self.lay["qvel"]]

    def step(self, ctrl) -> None:
        self._ctrl[:, 0, :] = ctrl if isinstance(ctrl, np.ndarray) else ctrl.detach().cpu().numpy()
        src = self._buf[self._cur]
        dst = self._buf[1 - self._cur]
        t0 = src[:, 0, self.lay["time"]][:, 0].copy()
        self.pool.rollout(self._model_list, self.datas, src[:, 0, :], self._ctrl, nstep=1,
                          state=dst, sensordata=self._sens, skip_checks=True)
        self._cur = 1 - self._cur
        self._bind()
        t1 = self._state[:, self.lay["time"]][:, 0]
        self._bad = ~np.isfinite(self._state).all(axis=1) | (t1 <= t0)

    def set_state(self, ids, qpos, qvel) -> None:
        idx = ids.cpu().numpy() if isinstance(ids, torch.Tensor) else np.asarray(ids)
        st = self._state
        st[idx, self.lay["qpos"]] = qpos.detach().cpu().numpy() if isinstance(qpos, torch.Tensor) else qpos
        st[idx, self.lay["qvel"]] = qvel.detach().cpu().numpy() if isinstance(qvel, torch.Tensor) else qvel
        rest = slice(self.lay["qvel"].stop, self.nstate)
        st[idx, rest] = self._row0[rest]  # act, mocap, plugin state as compiled
        st[idx, self.lay["time"]] = 1.0
        self._sens[idx] = 0.0
        self._bad[idx] = False

    def unstable(self) -> torch.Tensor:
        return torch.from_numpy(self._bad.copy())

    def close(self) -> None:
        pool, self.pool = getattr(self, "pool", None), None
        if pool is not None:
            pool.close()

    def __del__(self):  # pragma: no cover - interpreter shutdown order
        try:
            self.close()
        except Exception:
            pass
