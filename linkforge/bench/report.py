"""report.md of one traverse benchmark: the measured figures next to the paper's, and a verdict on each claim.

The verdicts come from the claims registry (linkforge.bench.claims), here with one policy per limb: its
intervals and tests are over that policy's robots only (the two-level bootstrap with K = 1), so they
measure the simulator's noise, not the limb; `linkforge study` judges the same claims across K trained
policies per limb. The speed claim is judged on the capability test's top speed, which a traverse
benchmark does not run: here it is "not measured".
"""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from linkforge.bench.claims import DIRECTION, NOT, PAPER, REPRODUCED, UNMEASURED, claims_section, judge
from linkforge.bench.policy_results import from_traverse

__all__ = ["DIRECTION", "NOT", "PAPER", "REPRODUCED", "UNMEASURED", "claims", "render"]


def claims(results: dict) -> list[dict]:
    """Each claim of the paper on one traverse results document: key, claim, paper, measured, verdict,
    detail, holds."""
    return [asdict(v) for v in judge(from_traverse(results))]


def _block_table(results: dict, key: str, unit: str, digits: int) -> list[str]:
    course = results["course"]
    names = course["block_names"]
    lines = ["| limb | direction | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for _k, run in results["runs"].items():
        cells = []
        for n in names:
            e = run["summary"]["blocks"][n][key]
            if e["mean"] is None:
                cells.append("n/a")
            elif e["lo"] is None:
                cells.append(f"{e['mean']:.{digits}f} (n={e['n']})")
            else:
                cells.append(f"{e['mean']:.{digits}f} ± {(e['hi'] - e['lo']) / 2:.{digits}f}")
        lines.append(f"| {run['limb']} | {run['direction']} | " + " | ".join(cells) + " |")
    return lines


def _crossed_table(results: dict) -> list[str]:
    """Per run and block: how many robots crossed it (the course's per-terrain success)."""
    names = results["course"]["block_names"]
    lines = ["| limb | direction | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for run in results["runs"].values():
        s = run["summary"]
        cells = [f"{s['blocks'][n]['crossed']}/{s['robots']}" for n in names]
        lines.append(f"| {run['limb']} | {run['direction']} | " + " | ".join(cells) + " |")
    return lines


def render(results: dict, plots: list[str] | None = None) -> str:
    """The report as markdown."""
    meta = results["meta"]
    lines = [
        "# Traverse benchmark: this run next to the paper",
        "",
        f"Course: {' + '.join(results['course']['block_names'])} "
        f"({' / '.join(f'{x:g}' for x in np.diff(results['course']['edges']))} m), commanded "
        f"{meta['command_speed']:g} m/s, {meta['robots']} robots per limb and direction from the same pose, "
        f"time limit {meta['time_limit']:g} s (a robot gaining under 0.25 m in {meta.get('stall_time', 0):g} s "
        f"is stuck and stops), heading held at 0 by a yaw-rate command of {meta.get('heading_gain', 0.5):g} /s per rad "
        f"of heading error, simulation seed {meta['seed']}, course seed {results['course'].get('seed', 'n/a')} "
        f"(the rough block's surface). Figures are means over robots with "
        f"95% t-intervals; completion time and total energy over the robots that completed, block figures "
        f"over the robots that crossed the block.",
        "",
    ]
    stale = [f"{r['limb']} {r['direction']}" for r in results["runs"].values() if r.get("model_matches_policy") is False]
    if stale:
        lines += [f"**Warning**: the robot model simulated for {', '.join(stale)} is not the one its policy was trained "
                  "on (robot.xml changed after training); those figures measure a policy on a robot it has not seen.",
                  ""]
    lines += claims_section(judge(from_traverse(results)), "one policy per limb: intervals over its robots only "
                            "(what the simulator's noise scatters), not across training runs")
    lines += ["## Per run", "",
              "| limb | direction | policy | mass (kg) | completed | reached (m) | time (s) | energy (J) | COT |",
              "|---|---|---|---|---|---|---|---|---|"]
    for run in results["runs"].values():
        s = run["summary"]

        def f(e, d):
            if e["mean"] is None:
                return "n/a"
            return f"{e['mean']:.{d}f}" + (f" ± {(e['hi'] - e['lo']) / 2:.{d}f}" if e["lo"] is not None else "")

        lines.append(f"| {run['limb']} | {run['direction']} | `{run['policy']}` | {run['mass']:.3f} | "
                     f"{s['completed']}/{s['robots']} | {f(s['progress'], 1)} | {f(s['time'], 1)} | {f(s['energy'], 0)} | {f(s['cot'], 3)} |")
    lines += ["", "### Robots crossing each block", ""] + _crossed_table(results)
    lines += ["", "### Speed per block (m/s, mean ± 95% CI half-width)", ""] + _block_table(results, "speed", "", 3)
    lines += ["", "### COT per block (mean ± 95% CI half-width)", ""] + _block_table(results, "cot", "", 3)
    lines += ["", "### Energy per block (J)", ""] + _block_table(results, "energy", "", 1)
    if plots:
        lines += ["", "## Plots (cf. the paper's Fig. 4)", ""]
        for p in plots:
            lines.append(f"![{p}]({p})")
    lines += ["", "## How this run was made", "", f"- command: `{meta.get('command', 'n/a')}`",
              f"- linkforge {meta.get('linkforge_version', '?')}, wall time {meta.get('wall_time_s', float('nan')):.0f} s"
              f" on {meta.get('machine', '?')}", ""]
    for run in results["runs"].values():
        match = run.get("model_matches_policy")
        note = {True: "the robot model is the one the policy was trained on",
                False: "**the robot model differs from the one the policy was trained on** (the model changed "
                       "after training; the policy meets a robot it has not seen)",
                None: "the policy does not record its training model"}[match]
        lines.append(f"- {run['limb']} {run['direction']}: policy `{run['policy']}`, mass {run['mass']:.3f} kg "
                     f"(from the model), control dt {run['dt']:g} s; {note}")
    lines.append("")
    return "\n".join(lines)
