"""A walk recorded physics step by physics step, and replayed open loop with `mujoco.rollout`.

`record` wraps an env's backend step while a policy walks: every physics step's full state (FULLPHYSICS), its
motor input and applied torque, and the domain-randomization model each world stepped. `chunks` cuts the
recording into pieces no reset crosses; `Replay` rolls those pieces out from their recorded states with the
recorded inputs, on any compiled model of the same robot (another timestep: the inputs held or averaged on
its grid), and times it: the raw physics rate an env step is measured against."""

from __future__ import annotations

import time

import mujoco
import numpy as np
from mujoco import rollout

SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS


def record(env, policy, warmup_s: float, seconds: float) -> dict:
    """Each physics step's state row (FULLPHYSICS), motor input and applied torque while the policy walks."""
    b = env.backend
    states, ctrls, torques, variants = [], [], [], []
    inner = b.step

    def step(ctrl, nstep=1):
        c = np.array(ctrl if isinstance(ctrl, np.ndarray) else ctrl.detach().cpu().numpy(), np.float64)
        before = b._state.copy()
        inner(ctrl, nstep)
        for k in range(nstep):
            states.append(before if k == 0 else b._out[:, k - 1].copy())
            ctrls.append(c)
            torques.append(b.step_force[:, k].copy())
            variants.append(b._variant.copy())  # the domain-randomization model each world steps

    obs = env.get_observations()
    for _ in range(int(round(warmup_s / env.dt))):
        obs, *_ = env.step(policy(obs))
    b.step = step
    done = []
    try:
        for _ in range(int(round(seconds / env.dt))):
            obs, _, dones, _ = env.step(policy(obs))
            done.append(np.repeat((dones.numpy() > 0)[:, None], env.nsub, axis=1))
    finally:
        b.step = inner
    return {"state": np.stack(states, 1), "ctrl": np.stack(ctrls, 1), "torque": np.stack(torques, 1),
            "done": np.concatenate(done, 1), "variant": np.stack(variants, 1), "dt": env.physics_dt}


def chunks(rec: dict, length: int, inputs: str = "ctrl") -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(initial states, inputs (rec[inputs]: the motors' "ctrl", or the applied "torque"), states `length`
    steps later, model variant) of every chunk that no reset crosses."""
    S, C, D, V = rec["state"], rec[inputs], rec["done"], rec["variant"]
    n, T = C.shape[:2]
    init, ctrl, end, var = [], [], [], []
    for k in range(0, T - length, length):
        for r in range(n):
            if not D[r, k:k + length].any():
                init.append(S[r, k])
                ctrl.append(C[r, k:k + length])
                end.append(S[r, k + length])
                var.append(V[r, k])
    return np.array(init), np.array(ctrl), np.array(end), np.array(var, dtype=int)


def on_grid(ctrl: np.ndarray, dt_rec: float, dt: float) -> np.ndarray:
    """Inputs recorded every dt_rec held (dt < dt_rec) or averaged (dt > dt_rec) on a dt grid."""
    k = dt_rec / dt
    if abs(k - round(k)) < 1e-9 and round(k) >= 1:
        return np.ascontiguousarray(np.repeat(ctrl, int(round(k)), axis=1))
    j = dt / dt_rec
    if abs(j - round(j)) > 1e-9:
        raise ValueError(f"timestep {dt} is not a multiple or divisor of the recorded {dt_rec}")
    j = int(round(j))
    n, L, nu = ctrl.shape
    return np.ascontiguousarray(ctrl[:, : L - L % j].reshape(n, L // j, j, nu).mean(2))


def convert_states(rows: np.ndarray, src: mujoco.MjModel, dst: mujoco.MjModel) -> np.ndarray:
    """FULLPHYSICS rows of one scene as rows of a variant (same joints; another equality count changes
    the row's size): qpos, qvel and time carried over, the rest as the variant compiles it."""
    if mujoco.mj_stateSize(src, SPEC) == mujoco.mj_stateSize(dst, SPEC):
        return rows
    nq, nv = src.nq, src.nv
    d = mujoco.MjData(dst)
    out = np.zeros((len(rows), mujoco.mj_stateSize(dst, SPEC)))
    for i, r in enumerate(rows):
        d.time, d.qpos[:], d.qvel[:] = r[0], r[1:1 + nq], r[1 + nq:1 + nq + nv]
        mujoco.mj_getState(dst, d, out[i], SPEC)
    return out


class Replay:
    """Times `mujoco.rollout` of one compiled model on the recorded chunks."""

    def __init__(self, m: mujoco.MjModel, init: np.ndarray, ctrl: np.ndarray, dt_rec: float,
                 rec_model: mujoco.MjModel, variants: list | None = None, variant: np.ndarray | None = None, *,
                 nthread: int = 0, batch: int = 0, chunk_size: int = 0):
        """init, ctrl: chunks() of a recording of rec_model every dt_rec; nthread: rollout threads (0: one);
        batch: rows per rollout call (0: all); chunk_size: rollout's thread-pool chunk (0: its default);
        variants, variant: the env's domain-randomization models and the one each row stepped."""
        self.m = m
        self.nthread = nthread or 1
        self.init = np.ascontiguousarray(convert_states(init, rec_model, m))
        self.ctrl = on_grid(ctrl, dt_rec, m.opt.timestep)
        n, L = self.ctrl.shape[:2]
        self.batch = min(batch or n, n)
        self.chunk_size = chunk_size or None
        self.datas = [mujoco.MjData(m) for _ in range(self.nthread)]
        # one model per row: the env's domain-randomization variant the recorded world stepped, else m
        self.models = [m] * n if variants is None else [variants[v] for v in variant]
        self.state = self.sens = None
        self.pool = rollout.Rollout(nthread=self.nthread if self.nthread > 1 else 0)

    def _buffers(self, keep: bool):
        if keep and self.state is None:
            L = self.ctrl.shape[1]
            self.state = np.zeros((self.batch, L, mujoco.mj_stateSize(self.m, SPEC)))
            self.sens = np.zeros((self.batch, L, self.m.nsensordata))
        if not keep:
            self.state = self.sens = None

    def run(self, lo: int, hi: int | None = None) -> int:
        """Roll out rows lo .. min(lo + batch, hi); the physics steps taken."""
        hi = min(lo + self.batch, len(self.init) if hi is None else hi)
        k = hi - lo
        if k <= 0:
            return 0
        init, ctrl = self.init[lo:hi], self.ctrl[lo:hi]
        kw = {"chunk_size": self.chunk_size} if self.chunk_size else {}
        self.pool.rollout(self.models[lo:hi], self.datas, init, ctrl, nstep=ctrl.shape[1], state=self.state[:k],
                          sensordata=self.sens[:k], skip_checks=True, **kw)
        return k * ctrl.shape[1]

    def time_rows(self, lo: int, n: int) -> tuple[int, float, float]:
        """(physics steps, CPU seconds of this process, wall seconds) rolling out rows lo .. lo + n."""
        self._buffers(True)
        self.run(lo, lo + min(n, 4))  # warm up (first touch of the buffers)
        steps, c0, w0 = 0, time.process_time(), time.perf_counter()
        for start in range(lo, lo + n, self.batch):
            steps += self.run(start, lo + n)
        return steps, time.process_time() - c0, time.perf_counter() - w0

    def rate(self, min_seconds: float) -> float:
        """Physics steps per wall second over at least one pass over all chunks and min_seconds."""
        steps, t0 = 0, time.perf_counter()
        while steps == 0 or time.perf_counter() - t0 < min_seconds:
            steps += self.time_rows(0, len(self.init))[0]
        rate = steps / (time.perf_counter() - t0)
        self._buffers(False)
        return rate

    def drift(self, end: np.ndarray) -> float:
        """Mean base-position difference (m) between the replay's last state and the recorded one."""
        lay = slice(1, 4)  # FULLPHYSICS: time, then qpos (base x, y, z first)
        self._buffers(True)
        diffs = []
        for lo in range(0, len(self.init), self.batch):
            k = self.run(lo) // self.ctrl.shape[1]
            diffs.append(np.linalg.norm(self.state[:k, -1, lay] - end[lo:lo + k, lay], axis=1))
        self._buffers(False)
        return float(np.concatenate(diffs).mean())

    def close(self):
        self._buffers(False)
        self.pool.close()
