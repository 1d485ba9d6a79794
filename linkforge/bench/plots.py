"""PNG plots like the paper's Fig. 4: top-view trajectories (C, D), mean horizontal speed against
distance (E) and mean Cost-of-Transport against distance (F), with 95% confidence bands.

Reads only the results document written by `linkforge.bench.traverse` (results.json).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

LIMB_COLORS = {"bennett": "#d62728", "planar": "#1f77b4", "spherical": "#2ca02c", "bennett-wheel": "#9467bd"}
BLOCK_COLORS = {"flat": "#f2f2f2", "slope": "#e3d7c3", "rough_slope": "#cdbb9c"}


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _color(limb: str) -> str:
    return LIMB_COLORS.get(limb, "#555555")


def _shade_blocks(ax, course: dict, vertical: bool = True):
    edges = course["edges"]
    for _name, kind, lo, hi in zip(course["block_names"], course["block_kinds"], edges[:-1], edges[1:], strict=False):
        ax.axvspan(lo, hi, color=BLOCK_COLORS.get(kind, "#eeeeee"), zorder=0, lw=0)
        if vertical:
            ax.axvline(lo, color="#999999", lw=0.6, ls="--", zorder=1)
    ax.axvline(edges[-1], color="#999999", lw=0.6, ls="--", zorder=1)


def _runs(results: dict):
    limbs = list(dict.fromkeys(r["limb"] for r in results["runs"].values()))
    directions = list(dict.fromkeys(r["direction"] for r in results["runs"].values()))
    return limbs, directions


def plot_trajectories(results: dict, path: Path) -> Path:
    """Top view: one panel per limb (rows) and direction (columns); failures end in a cross."""
    plt = _plt()
    limbs, directions = _runs(results)
    course = results["course"]
    fig, axes = plt.subplots(len(limbs), len(directions), figsize=(6.5 * len(directions), 2.6 * len(limbs)),
                             squeeze=False, sharex=True, sharey=True)
    for i, limb in enumerate(limbs):
        for j, direction in enumerate(directions):
            ax = axes[i][j]
            _shade_blocks(ax, course)
            run = results["runs"].get(f"{limb}/{direction}")
            if run is None:
                ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center")
                continue
            for r in run["robots"]:
                xy = np.asarray(r["trajectory"], dtype=float).reshape(-1, 2)
                if len(xy) == 0:
                    continue
                ax.plot(xy[:, 0], xy[:, 1], color=_color(limb), lw=0.7, alpha=0.6)
                if not r["completed"]:
                    ax.plot(xy[-1, 0], xy[-1, 1], "x", color="k", ms=4)
            s = run["summary"]
            ax.set_title(f"{limb}, {direction}: {s['completed']}/{s['robots']} completed", fontsize=9)
            if j == 0:
                ax.set_ylabel("lateral y (m)")
            if i == len(limbs) - 1:
                ax.set_xlabel("distance along the course x (m)")
    w = course["width"] / 2
    for ax in axes.ravel():
        ax.set_ylim(-w, w)
        ax.set_xlim(course["edges"][0] - course["run_up"], course["edges"][-1] + course["run_out"])
    fig.suptitle("Trajectories, top view (cf. paper Fig. 4C-D)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _profile(course: dict, x: np.ndarray) -> np.ndarray:
    from linkforge.terrain.course import Block, CourseSpec

    spec = CourseSpec(blocks=tuple(Block(**b) for b in course["blocks"]))
    return spec.profile(x)


def _plot_curve(results: dict, key: str, ylabel: str, title: str, path: Path) -> Path:
    plt = _plt()
    limbs, directions = _runs(results)
    course = results["course"]
    fig, axes = plt.subplots(2, len(directions), figsize=(6.5 * len(directions), 4.4), squeeze=False,
                             gridspec_kw={"height_ratios": [4, 1]}, sharex="col")
    xs = np.linspace(course["edges"][0], course["edges"][-1], 481)
    for j, direction in enumerate(directions):
        pa = axes[1][j]
        pa.fill_between(xs, 0, _profile(course, xs), color="#b39b72", lw=0)
        pa.set_ylabel("ground (m)", fontsize=8)
        pa.set_xlabel("distance along the course (m)")
        pa.set_xlim(course["edges"][0], course["edges"][-1])
        ax = axes[0][j]
        _shade_blocks(ax, course)
        for limb in limbs:
            run = results["runs"].get(f"{limb}/{direction}")
            if run is None:
                continue
            c = run["curves"]
            x = np.asarray(c["distance"], dtype=float)
            m = np.asarray([np.nan if v is None else v for v in c[key]["mean"]], dtype=float)
            lo = np.asarray([np.nan if v is None else v for v in c[key]["lo"]], dtype=float)
            hi = np.asarray([np.nan if v is None else v for v in c[key]["hi"]], dtype=float)
            ax.plot(x, m, color=_color(limb), lw=1.5, marker="o", ms=2, label=limb)
            ax.fill_between(x, lo, hi, color=_color(limb), alpha=0.2, lw=0)
        ax.set_ylabel(ylabel)
        ax.set_title(f"{direction}", fontsize=9)
        ax.set_xlim(course["edges"][0], course["edges"][-1])
        ax.legend(fontsize=8, loc="best")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_speed(results: dict, path: Path) -> Path:
    return _plot_curve(results, "speed", "horizontal speed (m/s)",
                       "Mean horizontal speed over robots, 95% CI (cf. paper Fig. 4E)", path)


def plot_cot(results: dict, path: Path) -> Path:
    return _plot_curve(results, "cot", "Cost-of-Transport E/(m g d)",
                       "Mean Cost-of-Transport over robots, 95% CI (cf. paper Fig. 4F)", path)


def write_plots(results: dict, out: Path) -> list[Path]:
    """All three plots into `out`: trajectories.png, speed.png, cot.png."""
    out = Path(out)
    return [plot_trajectories(results, out / "trajectories.png"),
            plot_speed(results, out / "speed.png"),
            plot_cot(results, out / "cot.png")]
