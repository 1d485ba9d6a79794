"""Render the printable parts of one limb of each type, and fill docs/printing.md's tables.

docs/img/parts_<limb>.png: the limb assembled at its home pose, then each printed part of it (hip
bracket, links 1-4, and the wheel hub with --wheel) in its own frame. Drawn with matplotlib's Agg
backend (offscreen, CPU); faces shaded by their normals. The bill of hardware and the printed-part
table in docs/printing.md (between the `<!-- ...:start -->` / `<!-- ...:end -->` markers) are
generated from the same hardware tables the mass properties use.

Run from the repository root: `python docs/scripts/render_parts.py [--no-images]`.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from linkforge.design import for_limb  # noqa: E402
from linkforge.design.hardware import MATERIALS  # noqa: E402
from linkforge.kinematics.limb import CoaxialLimb, limb_frames  # noqa: E402
from linkforge.mesh import build_parts  # noqa: E402
from linkforge.mesh.bom import bom_markdown  # noqa: E402

LIMBS = ("bennett", "planar", "spherical", "bennett-wheel")
DOCS = Path(__file__).resolve().parents[1]
COLOURS = {"hip": "#8c8c8c", "link1": "#d95f02", "link2": "#1b9e77", "link3": "#7570b3", "link4": "#e7298a",
           "wheel": "#444444"}
LIGHT = np.array([0.4, -0.5, 0.77])


def _draw(ax, mesh, colour, T=None):
    v = mesh.vertices if T is None else mesh.vertices @ T[:3, :3].T + T[:3, 3]
    tri = v[mesh.faces] * 1000.0  # mm
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-12
    shade = 0.45 + 0.55 * np.clip(n @ (LIGHT / np.linalg.norm(LIGHT)), 0, 1)
    rgb = np.array(matplotlib.colors.to_rgb(colour))
    ax.add_collection3d(Poly3DCollection(tri, facecolors=np.clip(rgb[None] * shade[:, None], 0, 1),
                                         edgecolors="none", linewidths=0))
    return tri.reshape(-1, 3)


def _frame(ax, pts, title):
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2 * 1.05
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1), zoom=1.35)
    ax.set_axis_off()
    ax.set_title(title, fontsize=9)


def render(limb: str, out: Path) -> None:
    d = for_limb(limb)
    parts = build_parts(d)
    fr = limb_frames(CoaxialLimb(d.limb))
    bodies = ["hip", "link1", "link2", "link3", "link4"] + (["wheel"] if d.limb.wheel else [])
    fig = plt.figure(figsize=(12, 6), dpi=100)
    gs = fig.add_gridspec(2, 5)
    ax = fig.add_subplot(gs[:, :2], projection="3d")
    pts = []
    for b in bodies:
        T = fr["link2"] @ parts.frames["wheel"] if b == "wheel" else fr[b]
        mesh = parts.parts[f"FL_{'wheel_hub' if b == 'wheel' else b}"].mesh
        pts.append(_draw(ax, mesh, COLOURS[b], T))
    ax.view_init(elev=12, azim=-60)
    _frame(ax, np.vstack(pts), f"{limb}: left limb at home (mm, hip-mount frame)")
    rho = MATERIALS[d.material].density
    cells = [(r, c) for r in range(2) for c in range(2, 5)]
    for b, (r, c) in zip(bodies, cells, strict=False):
        ax = fig.add_subplot(gs[r, c], projection="3d")
        part = parts.parts[f"FL_{'wheel_hub' if b == 'wheel' else b}"]
        p = _draw(ax, part.mesh, COLOURS[b])
        ax.view_init(elev=30, azim=-55)
        _frame(ax, p, f"{part.name[3:]}: {part.mesh.volume * rho * 1000:.0f} g {d.material}")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def printed_table() -> str:
    """One row per limb type: printed mass of each part, robot total, and the contact-sweep range."""
    cols = ["body_front", "body_rear", "hip", "link1", "link2", "link3", "link4", "wheel_hub"]
    rows = ["| limb | " + " | ".join(cols) + " | robot total | theta1 range (deg) |",
            "|---|" + "---:|" * len(cols) + "---:|---|"]
    for limb in LIMBS:
        d = for_limb(limb)
        p = build_parts(d)
        rho = MATERIALS[d.material].density
        lo, hi = np.degrees(p.joint_limits["theta1"])
        cells = []
        for c in cols:
            k = c if c.startswith("body") else f"FL_{c}"
            cells.append(f"{p.parts[k].mesh.volume * rho * 1000:.1f} g" if k in p.parts else "-")
        rows.append(f"| {limb} | " + " | ".join(cells) + f" | {p.total_mass():.3f} kg | {lo:.1f} to {hi:.1f} |")
    return ("Printed mass of each part (one of each per limb; two trays per robot), the robot's total "
            "(printed parts and hardware) and the loop's range from the contact sweep:\n\n" + "\n".join(rows))


def fill(md: Path) -> None:
    text = md.read_text()
    blocks = {"bom": bom_markdown(for_limb("bennett")), "bom-wheel": bom_markdown(for_limb("bennett-wheel")),
              "printed": printed_table()}
    for key, body in blocks.items():
        pat = re.compile(rf"(<!-- {key}:start -->\n).*?(<!-- {key}:end -->)", re.S)
        if not pat.search(text):
            raise SystemExit(f"docs/printing.md has no {key} markers")
        text = pat.sub(lambda m, body=body: m.group(1) + body + "\n" + m.group(2), text)
    md.write_text(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-images", action="store_true", help="only regenerate the tables")
    args = ap.parse_args()
    if not args.no_images:
        (DOCS / "img").mkdir(exist_ok=True)
        for limb in LIMBS:
            name = "wheel" if limb == "bennett-wheel" else limb
            render(limb, DOCS / "img" / f"parts_{name}.png")
    fill(DOCS / "printing.md")


if __name__ == "__main__":
    main()
