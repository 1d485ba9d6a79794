"""`linkforge play`: run a trained policy at a fixed command and optionally film it offscreen.

Rendering uses mujoco.Renderer (MUJOCO_GL=osmesa on a CPU-only machine) with a camera tracking the
first robot; frames are piped as raw RGB to an ffmpeg subprocess (H.264 MP4). The renderer is closed
explicitly (its destructor at interpreter exit would print an OpenGL error otherwise).
"""

from __future__ import annotations

import logging
import os
import shutil
import subprocess
from pathlib import Path

from linkforge.errors import LinkforgeError
from linkforge.rl.evaluate import evaluate
from linkforge.rl.policy import load_policy, make_eval_env

log = logging.getLogger(__name__)


class VideoError(LinkforgeError):
    """The video cannot be written (no ffmpeg, no offscreen OpenGL)."""


class FFmpegWriter:
    def __init__(self, path: Path, width: int, height: int, fps: float):
        exe = shutil.which("ffmpeg")
        if exe is None:
            raise VideoError("ffmpeg is not installed: run `apt-get install ffmpeg` to write videos")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        self.tmp = path.with_name(f".{path.stem}.linkforge-part-{os.getpid()}{path.suffix}")
        self.proc = subprocess.Popen(
            [exe, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{width}x{height}",
             "-r", f"{fps:g}", "-i", "-", "-an", "-vcodec", "libx264", "-pix_fmt", "yuv420p", "-movflags",
             "+faststart", str(self.tmp)],
            stdin=subprocess.PIPE, stderr=subprocess.PIPE)

    def write(self, frame) -> None:
        try:
            self.proc.stdin.write(frame.tobytes())
        except OSError:  # ffmpeg exited (it refused the size or the file): say why
            self.abort()
            raise VideoError(f"ffmpeg failed writing {self.path}: {self.error}") from None

    def close(self) -> None:
        try:
            self.proc.stdin.close()
        except OSError:
            pass
        self.error = self.proc.stderr.read().decode(errors="replace").strip()[:200]
        if self.proc.wait() != 0:
            self.tmp.unlink(missing_ok=True)
            raise VideoError(f"ffmpeg failed writing {self.path}: {' '.join(self.error.split())}")
        os.replace(self.tmp, self.path)

    def abort(self) -> None:
        """Stop ffmpeg and remove the partial file."""
        try:
            self.proc.stdin.close()
        except OSError:
            pass
        self.proc.kill()
        self.proc.wait()
        self.error = " ".join(self.proc.stderr.read().decode(errors="replace").split())[:200] or "it exited"
        self.tmp.unlink(missing_ok=True)


def play(run, video=None, terrain=None, seconds: float = 10.0, command=(0.8, 0.0, 0.0), envs: int = 1,
         width: int = 640, height: int = 480, cache_dir=None, camera=(1.6, -20.0, 120.0)) -> dict:
    """Run a policy at a fixed command; with `video`, render the first robot to an MP4 under a
    tracking camera at (distance m, elevation deg, azimuth deg)."""
    policy_fn, env_cfg = load_policy(run)
    env = make_eval_env(env_cfg, num_envs=envs, command=command, terrain=terrain, visual=video is not None,
                        cache_dir=cache_dir)
    renderer = writer = None
    try:
        frame_cb = None
        if video is not None:
            os.environ.setdefault("MUJOCO_GL", "osmesa")
            import mujoco

            m = env.mj_model
            m.vis.global_.offwidth = max(m.vis.global_.offwidth, width)
            m.vis.global_.offheight = max(m.vis.global_.offheight, height)
            data = mujoco.MjData(m)
            try:
                renderer = mujoco.Renderer(m, height=height, width=width)
            except Exception as exc:
                raise VideoError(f"offscreen rendering failed ({exc}): install libosmesa6 and set MUJOCO_GL=osmesa") from exc
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
            cam.trackbodyid = env.info.base_body
            cam.distance, cam.elevation, cam.azimuth = (float(c) for c in camera)
            writer = FFmpegWriter(Path(video), width, height, 1.0 / env.dt)

            def frame_cb(k):
                data.qpos[:] = env.backend.qpos[0].cpu().numpy()
                data.qvel[:] = env.backend.qvel[0].cpu().numpy()
                mujoco.mj_forward(m, data)
                renderer.update_scene(data, camera=cam)
                writer.write(renderer.render())

        res = evaluate(policy_fn, env, seconds=seconds, warmup_s=min(2.0, seconds / 4), frame_cb=frame_cb)
        if writer is not None:
            writer.close()
            writer = None
    finally:
        if renderer is not None:
            renderer.close()
        if writer is not None:
            writer.abort()  # interrupted or failed: no partial video
        env.close()
    return res
