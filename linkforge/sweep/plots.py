"""PNG plots of the sweep: each metric (tracking speed, COT; the traverse's COT when it ran) against each swept
parameter, one panel per command, mean with its 95% interval, and the paper's three limbs marked: the paper's
Bennett value of the parameter as a dotted line, and every row that is a paper preset (an anchor, or the family's
point at the preset) as its own marker at its own parameter value (planar at alpha 0, spherical at a = 0, ...).

Reads only the rows (linkforge.sweep.results).
"""

from __future__ import annotations

import io
import math
from pathlib import Path

from linkforge.sweep.grid import AXES, FLAG, UNIT

PAPER_STYLE = {"bennett": ("*", "#d62728"), "planar": ("s", "#1f77b4"), "spherical": ("^", "#2ca02c")}


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def swept_axes(cfg: dict) -> list[str]:
    """The family's parameters with two or more values."""
    from linkforge.sweep.grid import parse_values

    return [a for a in AXES if len(parse_values(a, cfg["grid"][a])) >= 2]


def _f(v):
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


def _paper_value(axis: str):
    from linkforge.design.presets import for_limb
    from linkforge.sweep.grid import design_params

    return design_params(for_limb("bennett"))[axis]


def _series(rows, axis, swept):
    """Family rows grouped by the other swept parameters' values: {label: [rows sorted by axis]}."""
    others = [a for a in swept if a != axis]
    groups: dict[str, list] = {}
    for r in rows:
        if r.get("role") == "anchor":
            continue
        label = ", ".join(f"{FLAG[a]}={r[a]:g}" if isinstance(r[a], float) else f"{FLAG[a]}={r[a]}" for a in others)
        groups.setdefault(label, []).append(r)
    return {k: sorted(v, key=lambda r: r[axis]) for k, v in groups.items()}


def _panel(ax, rows, axis, swept, col, family, commanded=None):
    for label, rs in _series(rows, axis, swept).items():
        pts = [(r[axis], _f(r.get(col)), _f(r.get(f"{col}_lo")), _f(r.get(f"{col}_hi"))) for r in rs]
        pts = [p for p in pts if p[1] is not None]
        if not pts:
            continue
        x = [p[0] for p in pts]
        y = [p[1] for p in pts]
        lo = [p[1] - p[2] if p[2] is not None else 0.0 for p in pts]
        hi = [p[3] - p[1] if p[3] is not None else 0.0 for p in pts]
        line = ax.errorbar(x, y, yerr=[lo, hi], marker="o", ms=4, capsize=3, lw=1.2,
                           color="#444444" if not label else None, label=f"{family}" + (f" ({label})" if label else ""))
        fails = [(r[axis], _f(r.get(col))) for r in rs if r.get("walked") is False and _f(r.get(col)) is not None]
        if fails:  # below the walking criterion: an open ring, the figure is of its last checkpoint
            ax.plot([p[0] for p in fails], [p[1] for p in fails], "o", ms=10, mfc="none", color=line[0].get_color(),
                    label="did not walk")
    for r in rows:
        if not r.get("paper") or _f(r.get(col)) is None or not isinstance(r.get(axis), (int, float)):
            continue
        m, c = PAPER_STYLE[r["paper"]]
        lo, hi = _f(r.get(f"{col}_lo")), _f(r.get(f"{col}_hi"))
        yerr = [[r[col] - lo], [hi - r[col]]] if lo is not None and hi is not None else None
        ax.errorbar([r[axis]], [r[col]], yerr=yerr, marker=m, ms=11 if m == "*" else 8, color=c, capsize=3, ls="none",
                    zorder=5, label=f"{r['paper']} (paper)")
    if family == "bennett" and axis != "motor":
        ax.axvline(_paper_value(axis), color=PAPER_STYLE["bennett"][1], ls=":", lw=1, label="paper's Bennett value")
    if commanded is not None:
        ax.axhline(commanded, color="#999999", ls="--", lw=0.8, label="commanded")
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    seen = {}
    for h, lab in zip(handles, labels, strict=True):
        seen.setdefault(lab, h)
    ax.legend(seen.values(), seen.keys(), fontsize=7)


def _save(fig, path: Path) -> Path:
    from linkforge.export.writer import write_atomic

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    write_atomic(path, buf.getvalue())
    return path


def write_plots(out: Path, cfg: dict, rows: list[dict]) -> list[Path]:
    """The PNGs into `out`; [] when nothing has two values."""
    plt = _plt()
    family = cfg["grid"]["type"]
    rows = [r for r in rows if r.get("status") == "ok"]
    swept = swept_axes(cfg)
    e = cfg["evaluate"]
    written = []
    for axis in swept:
        xl = f"{FLAG[axis]} ({UNIT[axis]})" if UNIT[axis] else FLAG[axis]
        for q, name in (("speed", "tracking speed (m/s)"), ("cot", "Cost-of-Transport")):
            nd, ns = len(e["directions"]), len(e["speeds"])
            fig, axes = plt.subplots(nd, ns, figsize=(4.2 * ns, 3.3 * nd), squeeze=False)
            for i, d in enumerate(e["directions"]):
                for j, v in enumerate(e["speeds"]):
                    ax = axes[i][j]
                    key = f"{d}_{v:g}"
                    _panel(ax, rows, axis, swept, f"{key}_{q}", family, commanded=v if q == "speed" else None)
                    ax.set_title(f"{d}, commanded {v:g} m/s", fontsize=9)
                    ax.set_xlabel(xl)
                    ax.set_ylabel(name)
            fig.suptitle(f"{name} against {FLAG[axis]}: mean and 95% interval over robots", fontsize=10)
            fig.tight_layout()
            written.append(_save(fig, out / f"{q}_vs_{axis}.png"))
            plt.close(fig)
        if cfg["traverse"]["enabled"]:
            dirs = cfg["traverse"]["directions"]
            fig, axes = plt.subplots(1, len(dirs), figsize=(4.2 * len(dirs), 3.3), squeeze=False)
            for j, d in enumerate(dirs):
                _panel(axes[0][j], rows, axis, swept, f"traverse_{d}_cot", family)
                axes[0][j].set_title(f"traverse course, {d}", fontsize=9)
                axes[0][j].set_xlabel(xl)
                axes[0][j].set_ylabel("Cost-of-Transport (robots that finished)")
            fig.tight_layout()
            written.append(_save(fig, out / f"traverse_cot_vs_{axis}.png"))
            plt.close(fig)
    return written

