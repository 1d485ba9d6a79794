"""`linkforge play --video` renders an MP4 offscreen on the CPU from a plain shell (no MUJOCO_GL set),
and ffprobe, the video's consumer, reads back its size, length and frame count."""

import json
import os
import subprocess
import sys

from tests.conftest import ROOT


def test_play_writes_a_video_without_mujoco_gl(tmp_path, robot_cache):
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env["LINKFORGE_CACHE"] = str(robot_cache.parent / "video_cache")
    video = tmp_path / "bennett.mp4"
    res = subprocess.run([sys.executable, "-m", "linkforge.cli", "play", str(ROOT / "examples/policies/bennett"),
                          "--video", str(video), "--seconds", "1", "--width", "160", "--height", "120"],
                         env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    assert "video" in res.stdout and video.stat().st_size > 0
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=width,height,nb_read_frames,codec_name", "-of", "json", str(video)],
                           capture_output=True, text=True, check=True)
    s = json.loads(probe.stdout)["streams"][0]
    assert (s["width"], s["height"]) == (160, 120) and int(s["nb_read_frames"]) == 50  # 1 s at the 50 Hz policy rate
