"""docs/img/gait_<limb>.png: eight frames (every 0.1 s) of each shipped flat-terrain policy walking
at a 0.8 m/s command, from the MP4 that `linkforge play` renders offscreen.

    MUJOCO_GL=osmesa .venv/bin/python docs/scripts/gait_strips.py            # all three limbs
    MUJOCO_GL=osmesa .venv/bin/python docs/scripts/gait_strips.py bennett
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def strip(limb: str, out_dir: Path) -> dict:
    from linkforge.rl.play import play

    with tempfile.TemporaryDirectory() as tmp:
        video = Path(tmp) / f"{limb}.mp4"
        res = play(ROOT / "examples" / "policies" / limb, video=video, seconds=4.0, command=(0.8, 0.0, 0.0),
                   width=480, height=360, camera=(0.9, -15.0, 90.0))
        png = out_dir / f"gait_{limb}.png"
        # frames 2.0-2.8 s (the gait settled), every 5th policy step (0.1 s), 4 x 2 tiles
        subprocess.run(["ffmpeg", "-v", "error", "-y", "-i", str(video), "-vf",
                        "select='between(n,100,139)*not(mod(n,5))',scale=320:-1,tile=4x2",
                        "-frames:v", "1", "-update", "1", str(png)], check=True)
    print(f"{png.relative_to(ROOT)}: {limb}, {res['mean_forward_speed']:.2f} m/s at a 0.8 m/s command")
    return res


def main(argv):
    os.environ.setdefault("MUJOCO_GL", "osmesa")
    out = ROOT / "docs" / "img"
    out.mkdir(parents=True, exist_ok=True)
    for limb in argv or ["bennett", "planar", "spherical"]:
        strip(limb, out)


if __name__ == "__main__":
    main(sys.argv[1:])
