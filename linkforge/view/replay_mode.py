"""The replay mode: a trained policy walks in MuJoCo (linkforge.rl's eval env, one robot) in real
time, streamed to the page, with the velocity command as sliders and live plots of the base's
speed and the motors' mechanical power.

The simulation runs on its own thread paced to the wall clock; a frame (every body's pose) is
sent FPS times a second on average, and the plots are refreshed PLOT_HZ times a second. Frames can
only leave between policy steps (50 a second at dt 20 ms), so they are paced by a credit of FPS
per wall second, spent one per frame: at 50 steps a second that sends 3 frames in every 5 steps
(30 a second; waiting a full 1 / FPS after each frame sent one every other step, 25 a second).
"""

from __future__ import annotations

import collections
import copy
import logging
import threading
import time
from pathlib import Path

import numpy as np

from linkforge.view import scenekit as K
from linkforge.view.mjscene import MjScene

log = logging.getLogger(__name__)

FPS = 30.0
PLOT_HZ = 5.0
HISTORY_S = 10.0
GROUND_HALF = 6.0  # m, the drawn patch of a non-flat terrain around the start
GROUND_STEP = 0.1  # m
FOLLOW_BELOW = 0.1  # m, a following camera looks this far below the base
FOLLOW_OFFSET = (0.75, -0.75, 0.25)  # m, from where it looks until the client reports its own camera
SPEED_MEAN = 10  # policy steps in the plotted speed's moving mean


class FramePacer:
    """Frames at `fps` on average from a loop that ticks at its own rate (see the module docstring)."""

    def __init__(self, fps: float, now: float):
        self.fps = float(fps)
        self.restart(now)

    def restart(self, now: float) -> None:
        self.last, self.credit = now, 1.0  # the first tick sends a frame

    def due(self, now: float) -> bool:
        """Whether the tick at wall time `now` sends a frame."""
        self.credit = min(self.credit + (now - self.last) * self.fps, 2.0)  # no burst after a stall
        self.last = now
        if self.credit >= 1.0:
            self.credit -= 1.0
            return True
        return False


class ReplayView:
    def __init__(self, server, run: Path, terrain: str | None = None, cache_dir=None, command=(0.5, 0.0, 0.0),
                 start: bool = True):
        import mujoco

        from linkforge.rl.policy import load_policy, make_eval_env

        self.server = server
        self.run = Path(run)
        self.policy, env_cfg = load_policy(self.run)
        cfg = copy.deepcopy(env_cfg)
        cfg["commands"]["heading_command"] = False  # the yaw slider is a rate, not a heading
        self.cmd_ranges = {k: tuple(float(v) for v in cfg["commands"].get(k, (-1.0, 1.0)))
                           for k in ("lin_vel_x", "lin_vel_y", "ang_vel_yaw")}
        self.env = make_eval_env(cfg, num_envs=1, command=command, terrain=terrain, visual=True, cache_dir=cache_dir)
        self.m = self.env.mj_model
        self.d = mujoco.MjData(self.m)
        self._mj = mujoco
        self.sim_time = 0.0
        self.frames = 0
        self.steps = 0
        self.fps = 0.0
        self.realtime = 0.0
        self._stop = threading.Event()
        self._paused = not start
        self._lock = threading.Lock()
        n = int(HISTORY_S / self.env.dt)
        self.hist = {k: collections.deque(maxlen=n) for k in ("t", "speed", "cmd", "power")}
        server.scene.set_up_direction("+z")
        cam = server.initial_camera
        cam.position, cam.look_at = (0.75, -0.75, 0.45), (0.0, 0.0, 0.2)  # FOLLOW_OFFSET
        self._ground()
        self.scene = MjScene(server, self.m, "/robot", layers=("visual",))
        self._make_gui(command)
        self._push_frame()
        self._thread = threading.Thread(target=self._loop, name="linkforge-view-replay", daemon=True)
        self._thread.start()

    # ---- scene and GUI ------------------------------------------------------------------------
    def _ground(self) -> None:
        T = self.env.terrain
        sc = self.server.scene
        if T.flat:
            sc.add_grid("/ground", width=20.0, height=20.0, cell_size=0.5)
            return
        x0, y0 = (float(v) for v in self.env.base_pos[0, :2])
        xs = np.arange(x0 - GROUND_HALF, x0 + GROUND_HALF + 1e-9, GROUND_STEP)
        ys = np.arange(y0 - GROUND_HALF, y0 + GROUND_HALF + 1e-9, GROUND_STEP)
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        Z = np.asarray(T.height_at(X.ravel(), Y.ravel()), dtype=float).reshape(X.shape)
        nx, ny = X.shape
        v = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
        i = np.arange(nx * ny).reshape(nx, ny)
        a, b, c, d = i[:-1, :-1].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel(), i[:-1, 1:].ravel()
        f = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
        sc.add_mesh_simple("/ground", v.astype(np.float32), f.astype(np.uint32), color=(150, 160, 170),
                           flat_shading=True, side="double")

    def _make_gui(self, command) -> None:
        g = self.server.gui
        with g.add_folder("Command"):
            self.sliders = {}
            for i, (key, label) in enumerate((("lin_vel_x", "vx (m/s)"), ("lin_vel_y", "vy (m/s)"),
                                              ("ang_vel_yaw", "yaw rate (rad/s)"))):
                lo, hi = self.cmd_ranges[key]
                lo, hi = min(lo, -abs(hi)), max(hi, abs(lo))
                s = g.add_slider(label, min=round(lo, 2), max=round(hi, 2), step=0.05,
                                 initial_value=float(np.clip(command[i], lo, hi)))
                s.on_update(lambda _e: self._set_command())
                self.sliders[key] = s
            self.pause = g.add_button("Pause" if not self._paused else "Play")
            self.pause.on_click(lambda _e: self._toggle())
            self.reset = g.add_button("Reset")
            self.reset.on_click(lambda _e: self.restart())
            self.follow = g.add_checkbox("camera follows", initial_value=True)
        with g.add_folder("Live"):
            self.info = g.add_markdown("")
            ax = {"x": {"time": False, "auto": True}}
            self.speed_plot = g.add_uplot(
                (np.zeros(2), np.zeros(2), np.zeros(2)),
                (dict(label="t (s)"), dict(label=f"vx, {SPEED_MEAN}-step mean (m/s)", stroke="#1971c2", width=2),
                 dict(label="command vx", stroke="#e8590c", width=1, dash=[4, 4])),
                title="forward speed (base frame)", scales=ax, aspect=2.0)
            self.power_plot = g.add_uplot(
                (np.zeros(2), np.zeros(2)),
                (dict(label="t (s)"), dict(label="motor power (W)", stroke="#2f9e44", width=2)),
                title="motor power (mechanical, all motors)", scales=ax, aspect=2.0)
        self._set_command()

    def command(self) -> tuple[float, float, float]:
        return tuple(float(self.sliders[k].value) for k in ("lin_vel_x", "lin_vel_y", "ang_vel_yaw"))

    def _set_command(self) -> None:
        import torch

        c = self.command()
        with self._lock:
            self.env.commands.cfg["fixed"] = list(c)  # kept over the env's resampling and resets
            self.env.commands.commands[:] = torch.tensor(c, dtype=self.env.commands.commands.dtype)

    def _toggle(self) -> None:
        self._paused = not self._paused
        self.pause.label = "Play" if self._paused else "Pause"

    def restart(self) -> None:
        import torch

        with self._lock:
            self.env.reset_idx(torch.arange(self.env.num_envs, device=self.env.device))
            self.env._refresh()
            self.env._compute_observations()
            for h in self.hist.values():
                h.clear()
        self._set_command()
        self._push_frame()

    # ---- the loop -----------------------------------------------------------------------------------
    def step(self) -> None:
        """One policy step (env.dt of simulated time)."""
        with self._lock:
            obs = self.env.get_observations()
            self.env.step(self.policy(obs))
            self.sim_time += self.env.dt
            self.steps += 1
            e = self.env
            v = e.base_lin_vel[0].cpu().numpy()
            self.hist["t"].append(self.sim_time)
            self.hist["speed"].append(float(v[0]))
            self.hist["cmd"].append(float(e.commands.commands[0, 0]))
            self.hist["power"].append(float(e.energy_step[0]) / e.dt)

    def base_position(self) -> np.ndarray:
        return self.env.base_pos[0].cpu().numpy().astype(float)

    def _push_frame(self) -> None:
        with self._lock:
            self.d.qpos[:] = self.env.backend.qpos[0].cpu().numpy()
        self._mj.mj_kinematics(self.m, self.d)
        self.scene.update(self.d)
        self.frames += 1

    def _loop(self) -> None:
        wall0 = time.perf_counter()
        sim0 = self.sim_time
        last_plot = last_rate = wall0
        pacer = FramePacer(FPS, wall0)
        frames0, sim_rate0 = self.frames, self.sim_time
        while not self._stop.is_set():
            if self._paused:
                time.sleep(0.05)
                wall0, sim0 = time.perf_counter(), self.sim_time
                pacer.restart(wall0)
                continue
            try:
                self.step()
            except BaseException as exc:  # noqa: BLE001 - keep the page alive, say why the replay stopped
                if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                    raise
                self.info.content = f"**{K.error_line(exc)}**"
                self._paused = True
                continue
            now = time.perf_counter()
            ahead = (self.sim_time - sim0) - (now - wall0)
            if ahead > 0:
                time.sleep(ahead)
            elif ahead < -0.25:  # fell behind (a slow machine): drop the debt instead of racing
                wall0, sim0 = now, self.sim_time
            now = time.perf_counter()
            if pacer.due(now):
                self._push_frame()
                if self.follow.value:
                    self._follow(self.base_position())
            if now - last_plot >= 1.0 / PLOT_HZ:
                self._plots()
                last_plot = now
            if now - last_rate >= 1.0:
                self.fps = (self.frames - frames0) / (now - last_rate)
                self.realtime = (self.sim_time - sim_rate0) / (now - last_rate)
                frames0, sim_rate0, last_rate = self.frames, self.sim_time, now

    def _follow(self, base: np.ndarray) -> None:
        """Keep each client's camera on the base, at the distance and angle that client chose."""
        target = np.array([base[0], base[1], base[2] - FOLLOW_BELOW])
        for client in list(self.server.get_clients().values()):
            cam = client.camera
            offset = np.asarray(cam.position) - np.asarray(cam.look_at)
            if not 0.05 < np.linalg.norm(offset) < 50.0:  # the client has not reported its camera yet
                offset = np.asarray(FOLLOW_OFFSET)
            with client.atomic():
                cam.look_at = target
                cam.position = target + offset

    def _plots(self) -> None:
        h = {k: np.asarray(v, dtype=float) for k, v in self.hist.items()}
        if h["t"].size < 2:
            return
        k = min(SPEED_MEAN, h["speed"].size)
        speed = np.convolve(h["speed"], np.ones(k) / k, mode="same")
        self.speed_plot.data = (h["t"], speed, h["cmd"])
        self.power_plot.data = (h["t"], h["power"])
        p = self.base_position()
        self.info.content = (
            f"`{self.run}`, {self.env.terrain.name} terrain  \nt = {self.sim_time:.1f} s, "
            f"{self.fps:.0f} frames/s streamed, {self.realtime:.2f} x real time  \n"
            f"base at ({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f}) m, vx {speed[-k:].mean():+.2f} m/s, "
            f"power {h['power'][-1]:.1f} W")

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.env.close()



