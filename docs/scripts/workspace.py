"""Draw the foot workspace of the three preset limbs side by side: docs/img/workspace.png.

Each limb's motors are sampled uniformly in its default ranges (CoaxialLimb.default_limits: hip
+-0.6 rad, motor A +-90 deg, the loop within 5..175 deg of its flat poses), the foot is placed by
forward kinematics in the hip frame (x forward, y left, z up; origin on the hip axis) of a left
limb. Top row: side view (x, z); bottom row: front view (y, z).

Run from the repository root: `python docs/scripts/workspace.py [--n N] [--out PATH]`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from linkforge.design import design  # noqa: E402
from linkforge.kinematics.limb import CoaxialLimb  # noqa: E402

TYPES = ("bennett", "planar", "spherical")
COLORS = {"bennett": "tab:blue", "planar": "tab:orange", "spherical": "tab:green"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=6000, help="motor samples per limb")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "img" / "workspace.png")
    args = ap.parse_args(argv)
    fig, axes = plt.subplots(2, 3, figsize=(12, 7.6), constrained_layout=True)
    data = {}
    for kind in TYPES:
        d = design(type=kind)
        limb = CoaxialLimb(d.limb)
        data[kind] = d, limb.workspace(args.n, seed=0), limb.fk(np.zeros(3))
    allpts = np.concatenate([v[1] for v in data.values()] + [np.zeros((1, 3))])
    lo, hi = allpts.min(axis=0) - 0.02, allpts.max(axis=0) + 0.02
    for col, kind in enumerate(TYPES):
        d, pts, home = data[kind]
        lp = d.loop
        if kind == "planar":
            geo = f"a = b = {lp.a:g} m, twists 0"
        elif kind == "spherical":
            geo = f"a = b = 0, twists {np.degrees(lp.alpha):g} / {np.degrees(lp.beta):g} deg"
        else:
            geo = f"a = b = {lp.a:g} m, twists {np.degrees(lp.alpha):g} / {np.degrees(lp.beta):g} deg"
        for row, (i, label) in enumerate(((0, "x forward (m)"), (1, "y left (m)"))):
            ax = axes[row, col]
            ax.scatter(pts[:, i], pts[:, 2], s=1.5, alpha=0.25, color=COLORS[kind], rasterized=True, linewidths=0)
            ax.plot([0.0], [0.0], "k+", ms=10, mew=1.5, label="hip axis")
            ax.plot([home[i]], [home[2]], "ko", ms=5, label="home foot")
            ax.set_xlabel(label)
            ax.set_xlim(lo[i], hi[i])
            ax.set_ylim(lo[2], hi[2])
            ax.set_aspect("equal", adjustable="box")
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel("z up (m)")
        axes[0, col].set_title(f"{kind} (branch {lp.branch})\n{geo}, foot {d.limb.foot_ext:g} m", fontsize=10)
    axes[0, 0].legend(loc="upper left", fontsize=8)
    fig.suptitle("Foot workspace of the preset co-axial limbs (left limb, hip frame; top: side view, bottom: front view)",
                 fontsize=11)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
