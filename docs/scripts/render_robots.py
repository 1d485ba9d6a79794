"""Render the quadruped of each limb type at its home pose: docs/img/robot_<type>.png.

Each robot is built (MJCF only) into a temporary directory, its scene.xml is loaded at the "home"
keyframe (every loop closed, feet on the floor) and drawn with MuJoCo's offscreen renderer on the
CPU (OSMesa: Debian libosmesa6, `MUJOCO_GL=osmesa`; `make system-deps` installs it).

Run from the repository root: `MUJOCO_GL=osmesa python docs/scripts/render_robots.py [--size 640x420]`.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

import mujoco  # noqa: E402
from PIL import Image  # noqa: E402

from linkforge.build import build  # noqa: E402
from linkforge.design import for_limb  # noqa: E402

LIMBS = ("bennett", "planar", "spherical", "bennett-wheel")
OUT = Path(__file__).resolve().parents[1] / "img"


def render(scene: Path, width: int, height: int) -> Image.Image:
    m = mujoco.MjModel.from_xml_path(str(scene))
    d = mujoco.MjData(m)
    if m.nkey:
        mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = [0.0, 0.0, 0.5 * d.qpos[2]]
    cam.distance, cam.azimuth, cam.elevation = 0.95, 145.0, -18.0
    opt = mujoco.MjvOption()
    for g in range(6):  # visual meshes (group 2) only: no collision shapes or closure sites
        opt.geomgroup[g] = g in (0, 2)
        opt.sitegroup[g] = 0
    renderer = mujoco.Renderer(m, height=height, width=width)
    try:
        renderer.update_scene(d, camera=cam, scene_option=opt)
        return Image.fromarray(renderer.render())
    finally:
        renderer.close()  # its destructor at interpreter exit prints an OpenGL error otherwise


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="640x420", help="WIDTHxHEIGHT in pixels")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--limbs", default=",".join(LIMBS))
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="linkforge-render-") as tmp:
        for limb in args.limbs.split(","):
            out = Path(tmp) / limb
            build(for_limb(limb), out, formats="mjcf")
            img = render(out / "mjcf" / "scene.xml", w, h)
            path = args.out / f"robot_{limb.replace('bennett-wheel', 'wheel')}.png"
            img.save(path, optimize=True)
            print(f"wrote {path} ({w}x{h})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
