"""DIR/report.md: how the sweep ran, the table, the lowest COT per command (and whether its interval separates it
from the runner-up), the failed trials with their errors, and the plots. It states what the numbers are; what they
mean is for the reader (the figures come from results.json, nothing is typed in)."""

from __future__ import annotations

import math
from pathlib import Path

from linkforge.sweep.results import command_keys


def _f(v):
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


def _est(r: dict, col: str, fmt: str = "{:.2f}") -> str:
    m, lo, hi = _f(r.get(col)), _f(r.get(f"{col}_lo")), _f(r.get(f"{col}_hi"))
    if m is None:
        return "-"
    return fmt.format(m) + (f" [{fmt.format(lo)}, {fmt.format(hi)}]" if lo is not None and hi is not None else "")


def _name(r: dict) -> str:
    return r["label"] + (" (did not walk)" if r.get("walked") is False else "")


def _lowest(rows: list[dict], col: str) -> str:
    ok = sorted((r for r in rows if _f(r.get(col)) is not None), key=lambda r: r[col])
    if not ok:
        return "no design has a COT here (every robot fell, or none moved forward)"
    best = ok[0]
    text = f"lowest COT {_est(best, col)} for **{_name(best)}**"
    if len(ok) > 1:
        nxt = ok[1]
        bh, nl = _f(best.get(f"{col}_hi")), _f(nxt.get(f"{col}_lo"))
        if bh is None or nl is None:
            sep = "no interval to compare (one robot)"
        elif bh < nl:
            sep = "the intervals do not overlap: the lowest is resolved"
        else:
            sep = "the intervals overlap: the sweep does not separate them"
        text += f"; next {_est(nxt, col)} for {_name(nxt)} ({sep})"
    return text


def render(cfg: dict, rows: list[dict], meta: dict, plots: list[str]) -> str:
    t, w, e = cfg["train"], cfg["walk"], cfg["evaluate"]
    keys = command_keys(cfg)
    ok = [r for r in rows if r["status"] == "ok"]
    failed = [r for r in rows if r["status"] == "failed"]
    walls = [float(r["wall_s"]) for r in ok if _f(r.get("wall_s")) is not None]
    init = {"shipped": "the shipped flat-terrain policy of its type (examples/policies/<type>)", "": "scratch"}
    lines = [
        f"# linkforge sweep: {cfg['grid']['type']} family" + (f" and the paper's {', '.join(cfg['grid']['anchors'])}"
                                                             if cfg["grid"]["anchors"] else ""), "",
        f"Command: `{meta.get('command') or 'run_sweep()'}` (linkforge {meta.get('linkforge_version')}), driver "
        f"{meta.get('driver')}.", "",
        f"{len(rows)} designs: {len(ok)} finished, {len(failed)} failed, "
        f"{len(rows) - len(ok) - len(failed)} pending. The last run of the command took "
        f"{meta.get('wall_s', 0.0):.0f} s; the finished trials' own wall times sum to {sum(walls):.0f} s.", "",
        f"Training: terrain `{t['terrain']}`, {t['envs']} robots x 24 steps per PPO iteration, at most "
        f"{t['max_iterations']} iterations, a walking check every {t['eval_every']} (and at the last), starting from "
        f"{init.get(t['init_from'], '`' + str(t['init_from']) + '`')}. "
        + (f"Walking (benchmarks/train.py's criterion): mean forward speed >= {w['target']:g} m/s at a "
           f"{w['speed']:g} m/s command with fewer than {100 * w['max_falls']:g}% falls, {w['robots']} robots, "
           f"{w['seconds']:g} s after {w['warmup']:g} s; training stops at the first check that walks."
           if w["enabled"] else "No walking check: every design trains the full iterations."), "",
        f"Evaluation on flat ground: {e['robots']} robots per command for {e['seconds']:g} s, measured after "
        f"{e['warmup']:g} s; speed along the command and COT = E / (m g d) per robot, mean and 95% t interval "
        "over the robots that did not fall. The intervals are over the robots of one trained policy per design: "
        "they do not hold the spread between training runs (seeds), which a second sweep with another "
        "`train.seed` measures.", "",
        "## Results", "",
    ]
    head = ["design", "paper", "status", "iterations", "walks at"]
    for k in keys:
        head += [f"{k} speed (m/s)", f"{k} COT", f"{k} falls"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["label"], r.get("paper") or "", r["status"], str(r.get("iterations") or "-"),
                 str(r.get("walked_at")) if r.get("walked") else ("no" if r["status"] == "ok" else "-")]
        for k in keys:
            falls = _f(r.get(f"{k}_falls"))
            cells += [_est(r, f"{k}_speed"), _est(r, f"{k}_cot"), "-" if falls is None else f"{100 * falls:.0f}%"]
        lines.append("| " + " | ".join(cells) + " |")
    if cfg["traverse"]["enabled"]:
        dirs = cfg["traverse"]["directions"]
        lines += ["", "## Traverse course", "", "| design | " + " | ".join(
            f"{d} completed | {d} COT | {d} speed (m/s)" for d in dirs) + " |", "|---|" + "---|---|---|" * len(dirs)]
        for r in ok:
            cells = [r["label"]]
            for d in dirs:
                c = _f(r.get(f"traverse_{d}_completion"))
                cells += ["-" if c is None else f"{100 * c:.0f}%", _est(r, f"traverse_{d}_cot"),
                          _est(r, f"traverse_{d}_speed")]
            lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "## Lowest Cost-of-Transport per command", ""]
    for k in keys:
        lines.append(f"- {k.replace('_', ' at ')} m/s: {_lowest(ok, f'{k}_cot')}")
    not_walked = [r["label"] for r in ok if r.get("walked") is False]
    if w["enabled"] and not_walked:
        lines += ["", f"Did not reach the walking criterion within {t['max_iterations']} iterations (their figures "
                      f"are of the last checkpoint): {', '.join(not_walked)}."]
    if failed:
        lines += ["", "## Failed trials", ""]
        for r in failed:
            lines.append(f"- {r['label']} (trials/{r['trial']}, {r.get('attempts') or 0} attempts): {r.get('error')}")
    if plots:
        lines += ["", "## Plots", ""]
        for p in plots:
            lines += [f"![{p}]({p})", ""]
    else:
        lines += ["", "No plots: no design parameter takes two or more values."]
    return "\n".join(lines).rstrip() + "\n"


def write_report(out: Path, cfg: dict, rows: list[dict], meta: dict) -> None:
    from linkforge.export.writer import write_atomic
    from linkforge.sweep.plots import write_plots

    plots = [p.name for p in write_plots(out, cfg, rows)]
    write_atomic(out / "report.md", render(cfg, rows, meta, plots))
